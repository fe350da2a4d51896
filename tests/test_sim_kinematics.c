/* Inverse kinematics along simulated motion (Jehn 2021 Sec. 6.1): every 5th incisal point of
 * the default model's open_close and chew runs, reached by the 4-DOF model warm-started
 * pose to pose, within 1e-4 mm. examples/open_close.yaml is compiled once; the chew run is
 * its model under chew.yaml's program (program_util.h). */
#define _XOPEN_SOURCE 700
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "jawsim/jawsim.h"
#include "model_util.h"
#include "program_util.h"

/* Every STRIDE-th output step is a target (the sanitizer build, 3-4 times slower, takes fewer). */
#ifdef JAW_TEST_SANITIZED
#define STRIDE 40
#else
#define STRIDE 5
#endif

/* examples/open_close.yaml, compiled on first use. */
static jaw_model *g_model;

static int teardown(void **state) {
  (void)state;
  jaw_model_destroy(g_model);
  return 0;
}

/* Follow the run of examples/<example>.yaml: the open_close model under that file's program. */
static void follow(const char *example) {
  char p[600];
  if (!g_model) {
    snprintf(p, sizeof(p), "%s/examples/open_close.yaml", JAW_SOURCE_DIR);
    g_model = test_load_model(p);
    test_program_check_bits(g_model, 50); /* program_util.h's runs are the simulation's */
  }
  const jaw_model *m = g_model;
  snprintf(p, sizeof(p), "%s/examples/%s.yaml", JAW_SOURCE_DIR, example);
  test_program prog;
  test_program_load(p, m, &prog);
  jaw_kin_def k;
  jaw_error err;
  assert_int_equal(jaw_kin_def_from_model(m, &k, &err), JAW_STATUS_OK);
  /* the simulated condyles settle into their fossae's 0.05 mm clearance at the start, slightly
   * behind the rest position: X from -0.5 mm (Jehn 2021 Sec. 6.1 widened X's upper bound to 16
   * mm for the same reason) */
  k.lo.X = -0.5;
  jaw_sim_def sd = jaw_sim_def_default();
  sd.use_program = 0;
  jaw_sim *sim = NULL;
  assert_int_equal(jaw_sim_create(m, &sd, &sim, &err), JAW_STATUS_OK);
  int steps = (int)lround(prog.duration_s / m->def.sim.step_s);
  jaw_kin_pose q = {0};
  double worst = 0, beta_max = 0, x_max = 0;
  int n = 0;
  for (int i = 0; i < steps; ++i) {
    assert_int_equal(test_program_step(sim, m, prog.program, &err), JAW_STATUS_OK);
    if (i % STRIDE) continue;
    jaw_sim_state s;
    jaw_sim_get_state(sim, &s);
    double miss;
    jaw_status st = jaw_kin_inverse(&k, s.incisal_mm, &q, &miss, &err);
    if (st != JAW_STATUS_OK) print_message("%s t = %.3f s: %s\n", example, s.time_s, err.message);
    assert_int_equal(st, JAW_STATUS_OK);
    worst = fmax(worst, miss);
    beta_max = fmax(beta_max, q.beta);
    x_max = fmax(x_max, q.X);
    ++n;
  }
  print_message("%s: %d incisal points, worst miss %.3g mm, up to beta %.1f deg and X %.1f mm\n",
                example, n, worst, beta_max, x_max);
  assert_true(worst <= 1e-4);
  jaw_sim_destroy(sim);
  test_program_destroy(&prog);
}

static void test_open_close(void **state) {
  (void)state;
  follow("open_close");
}

static void test_chew(void **state) {
  (void)state;
  follow("chew");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_open_close),
      cmocka_unit_test(test_chew),
  };
  return cmocka_run_group_tests(tests, NULL, teardown);
}
