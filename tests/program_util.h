/* Helpers of tests that run the activation programs of several model files on one compiled
 * model (include after <cmocka.h>, "jawsim/jawsim.h" and "model_util.h"). The files must
 * describe the compiled model but for their program, name and duration (checked: their defs
 * and the model file's, written out, give the same bytes then), so one compile (the distance
 * grids) serves them all. A program is driven through excitation overrides set before every
 * substep to what it gives at that substep's start, where the simulation evaluates its own
 * program: the same excitations, the same bits (test_program_check_bits checks it). */
#ifndef JAW_TESTS_PROGRAM_UTIL_H
#define JAW_TESTS_PROGRAM_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/model_internal.h"
#include "model/program.h"

/* The program of a model file, for a compiled model it describes otherwise. */
typedef struct test_program {
  jaw_program *program;
  double duration_s; /* the file's simulated time, s */
} test_program;

/* def written out (every part) into dir/name; its bytes (free them), *len their count. */
static inline char *test_def_bytes(const jaw_model_def *def, const char *dir, const char *name,
                                   long *len) {
  char path[700];
  snprintf(path, sizeof(path), "%s/%s", dir, name);
  jaw_error err;
  jaw_status st =
      jaw_model_def_write_parts(def, path, NULL, NULL, JAW_WRITE_ANATOMY | JAW_WRITE_RUN, &err);
  if (st != JAW_STATUS_OK) print_error("%s: %s\n", path, err.message);
  assert_int_equal(st, JAW_STATUS_OK);
  char *b = read_all(path, len);
  assert_non_null(b);
  return b;
}

/* The program of model file `path`, which must describe the model m was compiled from (its
 * file, m->def.source_file) but for its program, name and duration. */
static inline void test_program_load(const char *path, const jaw_model *m, test_program *out) {
  jaw_model_def *d = test_load_def(path), *d0 = test_load_def(m->def.source_file);
  out->duration_s = d->sim.duration_s;
  /* the same model but for the program: a view of m with the file's channels */
  jaw_model *view = malloc(sizeof(*view));
  assert_non_null(view);
  memcpy(view, m, sizeof(*view));
  view->def.num_channels = d->num_channels;
  memcpy(view->def.channels, d->channels, sizeof(d->channels));
  memcpy(view->def.base_dir, d->base_dir, sizeof(d->base_dir)); /* its files resolve there */
  view->inputs = NULL; /* CSV and EMG series are read for the program itself */
  /* the file's description with the model file's program, name and duration is the model
   * file's, byte for byte */
  d->num_channels = d0->num_channels;
  memcpy(d->channels, d0->channels, sizeof(d->channels));
  memcpy(d->name, d0->name, sizeof(d->name));
  d->sim.duration_s = d0->sim.duration_s;
  char dir[] = "/tmp/jawsim-program-XXXXXX";
  assert_non_null(mkdtemp(dir));
  long la = 0, lb = 0;
  char *a = test_def_bytes(d, dir, "file.yaml", &la), *b = test_def_bytes(d0, dir, "m.yaml", &lb);
  if (la != lb || memcmp(a, b, (size_t)la) != 0)
    fail_msg("%s describes another model than %s beyond its program, name and duration (both "
             "written to %s)",
             path, m->def.source_file, dir);
  free(a);
  free(b);
  rm_rf(dir);
  jaw_model_def_destroy(d);
  jaw_model_def_destroy(d0);
  jaw_error err;
  jaw_status st = jaw_program_create(view, &out->program, &err);
  free(view);
  if (st != JAW_STATUS_OK) print_error("%s: %s\n", path, err.message);
  assert_int_equal(st, JAW_STATUS_OK);
}

static inline void test_program_destroy(test_program *p) {
  jaw_program_destroy(p->program);
  p->program = NULL;
}

/* One output step of sim (of model m, created with use_program = 0) driven by program p. */
static inline jaw_status test_program_step(jaw_sim *sim, const jaw_model *m, const jaw_program *p,
                                           jaw_error *err) {
  double e[JAW_MAX_MUSCLES];
  for (int k = 0; k < m->def.sim.substeps; ++k) {
    jaw_program_eval(p, jaw_sim_get_time(sim), e);
    for (int i = 0; i < m->def.num_muscles; ++i) {
      jaw_status st = jaw_sim_set_excitation(sim, i, JAW_EXCITATION_MODE_REPLACE, e[i], err);
      if (st != JAW_STATUS_OK) return st;
    }
    jaw_status st = jaw_sim_substep(sim, err);
    if (st != JAW_STATUS_OK) return st;
  }
  return JAW_STATUS_OK;
}

/* The mechanism itself: `steps` output steps of m under its own program, once by the
 * simulation and once through test_program_step with m's program, give the same bits. */
static inline void test_program_check_bits(const jaw_model *m, int steps) {
  jaw_error err;
  jaw_program *own = NULL;
  assert_int_equal(jaw_program_create(m, &own, &err), JAW_STATUS_OK);
  jaw_sim_def bare = jaw_sim_def_default();
  bare.use_program = 0;
  jaw_sim *a = NULL, *b = NULL;
  assert_int_equal(jaw_sim_create(m, NULL, &a, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_sim_create(m, &bare, &b, &err), JAW_STATUS_OK);
  for (int i = 0; i < steps; ++i) {
    assert_int_equal(jaw_sim_step(a, &err), JAW_STATUS_OK);
    assert_int_equal(test_program_step(b, m, own, &err), JAW_STATUS_OK);
    jaw_sim_state sa, sb;
    jaw_sim_get_state(a, &sa);
    jaw_sim_get_state(b, &sb);
    assert_memory_equal(sa.position_mm, sb.position_mm, sizeof(sa.position_mm));
    assert_memory_equal(sa.orientation, sb.orientation, sizeof(sa.orientation));
  }
  jaw_sim_destroy(a);
  jaw_sim_destroy(b);
  jaw_program_destroy(own);
}

#endif
