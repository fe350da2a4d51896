/* Simulations of models made by jawsim patient: the default anatomy registered onto itself
 * opens and closes exactly as the default model; registered onto its export x 1.1 (turned,
 * shifted, in metres: examples/patient/) it opens 1.1 times as far, within 3 %. */
#define _XOPEN_SOURCE 700
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "jawsim/jawsim.h"
#include "model_util.h"
#include "patient_util.h"

static char g_dir[64];

/* Under the sanitizers (3-4 times slower) the identity runs 0.2 s and the similarity's run is
 * left to the Release build: the builds themselves are checked there by test_patient. */
#ifdef JAW_TEST_SANITIZED
#define IDENTITY_S 0.2
#else
#define IDENTITY_S 1.6
#endif

static int setup(void **state) {
  (void)state;
  snprintf(g_dir, sizeof(g_dir), "/tmp/jaw_sim_patient_XXXXXX");
  return mkdtemp(g_dir) ? 0 : -1;
}

/* examples/open_close.yaml, the reference of both cases, compiled on first use. */
static jaw_model *g_default;

static const jaw_model *default_open_close(void) {
  if (!g_default) {
    char p[600];
    src_path(p, sizeof(p), "examples/open_close.yaml");
    g_default = test_load_model(p);
  }
  return g_default;
}

static int teardown(void **state) {
  (void)state;
  jaw_model_destroy(g_default);
  rm_rf(g_dir);
  return 0;
}

/* Run m for `duration_s`; the largest incisal displacement from rest (mm). Every state is
 * appended to `states` when it is not NULL (room for `cap`). */
static double run_model(const jaw_model *m, double duration_s, jaw_sim_state *states, int cap,
                        int *count) {
  jaw_sim_def sd = jaw_sim_def_default();
  jaw_sim *sim = NULL;
  jaw_error err;
  assert_int_equal(jaw_sim_create(m, &sd, &sim, &err), JAW_STATUS_OK);
  jaw_sim_state s0, s;
  jaw_sim_get_state(sim, &s0);
  int steps = (int)lround(duration_s / m->def.sim.step_s);
  double open = 0;
  for (int i = 0; i < steps; ++i) {
    jaw_status st = jaw_sim_step(sim, &err);
    if (st != JAW_STATUS_OK) print_error("%s\n", err.message);
    assert_int_equal(st, JAW_STATUS_OK);
    jaw_sim_get_state(sim, &s);
    if (states && i < cap) states[i] = s;
    double d2 = 0;
    for (int k = 0; k < 3; ++k)
      d2 += pow(s.incisal_mm[k] - s0.incisal_mm[k], 2);
    open = fmax(open, sqrt(d2));
  }
  if (count) *count = steps < cap ? steps : cap;
  jaw_sim_destroy(sim);
  return open;
}

/* run_model of the model file `path`. */
static double run(const char *path, double duration_s, jaw_sim_state *states, int cap, int *count) {
  jaw_model *m = test_load_model(path);
  double open = run_model(m, duration_s, states, cap, count);
  jaw_model_destroy(m);
  return open;
}

static jaw_status build(jaw_patient_def *d, const char *out) {
  d->num_programs = 1;
  src_path(d->programs[0], JAW_PATH_LEN, "examples/open_close.yaml");
  jaw_patient_summary s;
  jaw_warnings w;
  return patient_build(d, out, &s, &w);
}

static void test_identity_run(void **state) {
  (void)state;
  char csv[200], out[200], p[600];
  snprintf(csv, sizeof(csv), "%s/own.csv", g_dir);
  snprintf(out, sizeof(out), "%s/identity", g_dir);
  write_template_csv(csv, NULL, NULL);
  jaw_patient_def d = phantom_def(csv);
  assert_int_equal(build(&d, out), JAW_STATUS_OK);
  enum { CAP = 2000 };
  jaw_sim_state *a = calloc(CAP, sizeof(*a)), *b = calloc(CAP, sizeof(*b));
  assert_non_null(a);
  assert_non_null(b);
  int na = 0, nb = 0;
  double oa = run_model(default_open_close(), IDENTITY_S, a, CAP, &na);
  snprintf(p, sizeof(p), "%s/open_close.yaml", out);
  double ob = run(p, IDENTITY_S, b, CAP, &nb);
  assert_int_equal(na, nb);
  for (int i = 0; i < na; ++i) {
    assert_memory_equal(a[i].position_mm, b[i].position_mm, sizeof(a[i].position_mm));
    assert_memory_equal(a[i].orientation, b[i].orientation, sizeof(a[i].orientation));
  }
  print_message("identity: open_close opening %.3f mm, the default model's %.3f mm, %d steps "
                "identical\n",
                ob, oa, na);
  free(a);
  free(b);
}

static void test_similarity_opening(void **state) {
  (void)state;
#ifdef JAW_TEST_SANITIZED
  print_message("skipped under the sanitizers (the Release build runs it)\n");
  return;
#endif
  char exp[200], out[200], p[600];
  snprintf(exp, sizeof(exp), "%s/export", g_dir);
  snprintf(out, sizeof(out), "%s/similar", g_dir);
  jaw_patient_def d = export_def(exp);
  assert_int_equal(build(&d, out), JAW_STATUS_OK);
  /* the opening plateau ends at 0.7 s */
  double oa = run_model(default_open_close(), 0.8, NULL, 0, NULL);
  snprintf(p, sizeof(p), "%s/open_close.yaml", out);
  double ob = run(p, 0.8, NULL, 0, NULL);
  print_message("similarity: opening %.3f mm against the default model's %.3f mm: x%.4f\n", ob, oa,
                ob / oa);
  assert_true(fabs(ob / oa / 1.1 - 1.0) < 0.03);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_identity_run),
      cmocka_unit_test(test_similarity_opening),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
