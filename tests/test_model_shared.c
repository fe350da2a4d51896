/* jaw_model_compile_shared: models that differ from a base in muscles, strength, program or
 * simulation borrow its meshes and contact data, those that differ in mass or contact get
 * their own, and either way a simulation of the model gives the same bits as one of the
 * model compiled on its own (jaw_model_compile). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "core/clock.h"
#include "jawsim/jawsim.h"

#define CHEW JAW_SOURCE_DIR "/examples/chew.yaml"

static jaw_model_def *g_def; /* the chew example as loaded */
static jaw_model *g_base;    /* compiled from it */
static double g_base_wall_s; /* how long that took, s */

static int setup(void **state) {
  (void)state;
  jaw_error err;
  if (jaw_model_def_create(&g_def, &err) != JAW_STATUS_OK) return -1;
  if (jaw_model_def_load(CHEW, g_def, NULL, &err) != JAW_STATUS_OK) return -1;
  g_def->sim.duration_s = 0.05; /* 50 output steps are enough to compare */
  double t0 = jaw_clock_s();
  if (jaw_model_compile(g_def, &g_base, &err) != JAW_STATUS_OK) return -1;
  g_base_wall_s = jaw_clock_s() - t0;
  return 0;
}

static int teardown(void **state) {
  (void)state;
  jaw_model_destroy(g_base);
  jaw_model_def_destroy(g_def);
  return 0;
}

/* Run `m` for its duration; the mandible's pose and the contact forces of every output step
 * go into `out` (7 + 12 numbers per step); returns the steps. */
static int run(const jaw_model *m, double *out, int cap) {
  jaw_sim *sim = NULL;
  jaw_error err;
  assert_int_equal(jaw_sim_create(m, NULL, &sim, &err), JAW_STATUS_OK);
  int n = 0;
  long steps = lround(m->def.sim.duration_s / m->def.sim.step_s);
  for (long i = 0; i < steps && n < cap; ++i, ++n) {
    assert_int_equal(jaw_sim_step(sim, &err), JAW_STATUS_OK);
    jaw_sim_state st;
    jaw_sim_get_state(sim, &st);
    double *o = out + 19 * n;
    memcpy(o, st.position_mm, 3 * sizeof(double));
    memcpy(o + 3, st.orientation, 4 * sizeof(double));
    for (int c = 0; c < 4; ++c)
      memcpy(o + 7 + 3 * c, st.contact[c].force_N, 3 * sizeof(double));
  }
  jaw_sim_destroy(sim);
  return n;
}

/* `d` compiled both ways: the same warnings and the same simulation, bit for bit; whether
 * the shared one borrowed the meshes and the contact data. */
static void compare(const jaw_model_def *d, int want_meshes, int want_contact) {
  jaw_error err;
  jaw_model *own = NULL, *shared = NULL;
  double t0 = jaw_clock_s();
  assert_int_equal(jaw_model_compile(d, &own, &err), JAW_STATUS_OK);
  double t1 = jaw_clock_s();
  assert_int_equal(jaw_model_compile_shared(d, g_base, &shared, &err), JAW_STATUS_OK);
  double t2 = jaw_clock_s();
  print_message("compile %.3f s, shared %.3f s (meshes %s, contact data %s)\n", t1 - t0, t2 - t1,
                shared->shares_meshes ? "borrowed" : "own",
                shared->shares_contact ? "borrowed" : "own");
  assert_int_equal(shared->shares_meshes, want_meshes);
  assert_int_equal(shared->shares_contact, want_contact);
  assert_ptr_equal(shared->shared_from, want_meshes ? g_base : NULL);
  assert_null(own->shared_from);
  assert_int_equal(shared->warnings.count, own->warnings.count);
  for (int i = 0; i < own->warnings.count; ++i)
    assert_string_equal(shared->warnings.msg[i], own->warnings.msg[i]);
  enum { CAP = 64 };
  double *a = calloc(19 * CAP, sizeof(double)), *b = calloc(19 * CAP, sizeof(double));
  assert_non_null(a);
  assert_non_null(b);
  int na = run(own, a, CAP), nb = run(shared, b, CAP);
  assert_int_equal(na, nb);
  assert_true(na > 0);
  assert_memory_equal(a, b, (size_t)na * 19 * sizeof(double));
  free(a);
  free(b);
  /* the borrower goes first or last: neither frees what the other owns */
  jaw_model_destroy(shared);
  jaw_model_destroy(own);
}

/* Muscles, strength, program and simulation settings: everything geometric is borrowed. */
static void test_borrows(void **state) {
  (void)state;
  print_message("base compile %.3f s\n", g_base_wall_s);
  jaw_model_def *d = NULL;
  jaw_error err;
  assert_int_equal(jaw_model_def_create(&d, &err), JAW_STATUS_OK);
  *d = *g_def;
  d->muscles[0].hill.max_force_N *= 0.5;
  assert_true(d->num_strength < JAW_MAX_STRENGTH);
  snprintf(d->strength[d->num_strength].target, JAW_NAME_LEN, "%s", d->muscles[3].name);
  d->strength[d->num_strength++].factor = 0.25;
  d->sim.duration_s = 0.04;
  compare(d, 1, 1);
  jaw_model_def_destroy(d);
}

/* A heavier mandible moves its principal frame: the meshes are borrowed, the contact data
 * (sample points in that frame) is built anew. A changed contact pair: the same. */
static void test_builds_own(void **state) {
  (void)state;
#ifdef JAW_TEST_SANITIZED
  /* four more full compiles; the Release build runs them, the borrowing above runs here */
  printf("skipped in the sanitizer build (the Release build runs it)\n");
  skip();
#endif
  jaw_model_def *d = NULL;
  jaw_error err;
  assert_int_equal(jaw_model_def_create(&d, &err), JAW_STATUS_OK);
  *d = *g_def;
  int mb = -1;
  for (int b = 0; b < d->num_bodies; ++b)
    if (!strcmp(d->bodies[b].name, "mandible")) mb = b;
  assert_true(mb >= 0);
  assert_true(d->bodies[mb].mass_kg > 0);
  d->bodies[mb].mass_kg *= 1.5;
  compare(d, 1, 0);
  *d = *g_def;
  assert_true(d->num_contacts > 0);
  d->contacts[0].margin_mm += 0.01;
  compare(d, 1, 0);
  jaw_model_def_destroy(d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_borrows),
      cmocka_unit_test(test_builds_own),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
