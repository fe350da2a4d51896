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

int main(void) {
  g_solver = SOLVER_BULLET;
  const struct CMUnitTest tests[] = {TMJ_COMMON_TESTS};
  return cmocka_run_group_tests(tests, setup, teardown);
}
