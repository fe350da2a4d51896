/* The analytic TMJ with Bullet's sequential-impulse solver (contact.solver:
 * bullet), where each joint constraint is a frictionless speculative contact
 * in a manifold of its own: the tasks of test_sim_tmj_analytic.c (path error
 * while loaded within 0.05 mm, never pulling, lift-off, the medial wall). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "tmj_sim_util.h"

static void test_open_close_line(void **state) {
  (void)state;
  check_task("oc_line", "open_close.yaml", "{kind: line, angle_deg: 30}", 1, SOLVER_BULLET);
}

static void test_open_close_phantom(void **state) {
  (void)state;
  check_task("oc_phantom", "open_close.yaml", "{kind: phantom, name: CG}", 1, SOLVER_BULLET);
}

static void test_open_close_artisynth(void **state) {
  (void)state;
  check_task("oc_artisynth", "open_close.yaml", "{kind: cubic, name: artisynth}", 1, SOLVER_BULLET);
}

static void test_opening_cg(void **state) {
  (void)state;
  check_task("open_cg", "opening.yaml", "{kind: slope_group, name: CG}", 0, SOLVER_BULLET);
}

static void test_opening_wen(void **state) {
  (void)state;
  check_task("open_wen", "opening.yaml", "{kind: cubic, name: wen}", 0, SOLVER_BULLET);
}

static void test_lift_off(void **state) {
  (void)state;
  check_lift_off(SOLVER_BULLET);
}

static void test_medial_wall(void **state) {
  (void)state;
  check_medial_wall(SOLVER_BULLET);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_open_close_line),      cmocka_unit_test(test_open_close_phantom),
      cmocka_unit_test(test_open_close_artisynth), cmocka_unit_test(test_opening_cg),
      cmocka_unit_test(test_opening_wen),          cmocka_unit_test(test_lift_off),
      cmocka_unit_test(test_medial_wall),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
