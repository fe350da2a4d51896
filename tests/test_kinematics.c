/* The 4-DOF kinematic model: forward kinematics at rest and along the bounds, inverse
 * kinematics back to the incisal point within 1e-4 mm (single targets and a warm-started
 * path), the torques of Eq. 5.4 against Table 5.2 and a finite-difference virtual-work
 * check. */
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

static void test_rest(void **state) {
  (void)state;
  jaw_kin_def k = jaw_kin_def_default();
  jaw_kin_pose q = {0};
  double ip[3];
  jaw_error err;
  assert_int_equal(jaw_kin_forward(&k, &q, ip, &err), JAW_STATUS_OK);
  assert_true(fabs(ip[0] - 79.41) < 1e-12 && fabs(ip[1]) < 1e-12 && fabs(ip[2] + 37.87) < 1e-12);
  assert_true(fabs(q.alpha) < 1e-12 && fabs(q.Z) < 1e-12);
}

/* A pure protrusion of X mm puts both condyles on the path: Z is the path's height. */
static void test_forward_on_path(void **state) {
  (void)state;
  jaw_kin_def k = jaw_kin_def_default();
  jaw_error err;
  for (double X = 0; X <= 15; X += 2.5) {
    jaw_kin_pose q = {X, 0, 0, 0, 0, 0};
    assert_int_equal(jaw_kin_forward(&k, &q, NULL, &err), JAW_STATUS_OK);
    assert_true(fabs(q.Z - jaw_condylar_path_z(&k.path[0], X, NULL, NULL)) < 1e-9);
    assert_true(fabs(q.alpha) < 1e-9);
    double r[2];
    jaw_kin_path_residual(&k, &q, r);
    assert_true(fabs(r[0]) < 1e-9 && fabs(r[1]) < 1e-9);
  }
  /* a laterotrusion tilts the frame: alpha takes up the two condyles' different heights */
  jaw_kin_pose q = {4, 0.5, 0, 0, 10, 8};
  assert_int_equal(jaw_kin_forward(&k, &q, NULL, &err), JAW_STATUS_OK);
  assert_true(fabs(q.alpha) > 1e-3);
}

/* Poses drawn across the bounds: forward, then inverse from rest, to within 1e-4 mm. */
static void test_inverse(void **state) {
  (void)state;
  jaw_kin_def k = jaw_kin_def_default();
  jaw_error err;
  int tried = 0, reached = 0;
  double worst = 0;
  for (int i = 0; i < 40; ++i) {
    double u = (i * 0.6180339887) - floor(i * 0.6180339887), v = (i * 0.4142) - floor(i * 0.4142),
           w = (i * 0.7320) - floor(i * 0.7320), z = (i * 0.2360) - floor(i * 0.2360);
    jaw_kin_pose q = {15 * u, -1.5 + 3 * v, 0, 0, 32 * w, -8 + 16 * z};
    double ip[3];
    if (jaw_kin_forward(&k, &q, ip, &err) != JAW_STATUS_OK) continue;
    if (q.alpha < k.lo.alpha || q.alpha > k.hi.alpha || q.Z < k.lo.Z || q.Z > k.hi.Z) continue;
    ++tried;
    jaw_kin_pose s = {0};
    double miss = 0;
    jaw_status st = jaw_kin_inverse(&k, ip, &s, &miss, &err);
    if (st != JAW_STATUS_OK) print_message("missed: %s\n", err.message);
    reached += st == JAW_STATUS_OK;
    worst = fmax(worst, miss);
  }
  print_message("inverse kinematics: %d of %d targets reached, worst miss %.3g mm\n", reached,
                tried, worst);
  assert_true(tried >= 20);
  assert_int_equal(reached, tried);
}

/* An opening path, warm-started pose to pose (Jehn 2021 Sec. 6.1: every point within 1e-4 mm),
 * and a chewing-like loop with side shifts. */
static void test_inverse_path(void **state) {
  (void)state;
  jaw_kin_def k = jaw_kin_def_default();
  jaw_error err;
  jaw_kin_pose s = {0};
  double worst = 0;
  for (int i = 0; i <= 200; ++i) {
    double t = i / 200.0, ph = 2 * M_PI * t;
    jaw_kin_pose q = {12 * t, 0.8 * sin(ph), 0, 0, 30 * t, 6 * sin(ph)};
    double ip[3];
    assert_int_equal(jaw_kin_forward(&k, &q, ip, &err), JAW_STATUS_OK);
    double miss;
    jaw_status st = jaw_kin_inverse(&k, ip, &s, &miss, &err);
    if (st != JAW_STATUS_OK) print_message("step %d: %s\n", i, err.message);
    assert_int_equal(st, JAW_STATUS_OK);
    worst = fmax(worst, miss);
  }
  print_message("opening path: 201 poses, worst miss %.3g mm\n", worst);
  assert_true(worst <= 1e-4);
  /* out of reach: 20 mm above the incisal point */
  const double far[3] = {79.41, 0, -17.87};
  jaw_kin_pose q = {0};
  double miss;
  assert_int_equal(jaw_kin_inverse(&k, far, &q, &miss, &err), JAW_STATUS_ERR_INVALID);
  assert_true(miss > 1);
}

/* Table 5.2: 111 N up at the incisal point at rest is -8814 N mm about y (Eq. 5.4). */
static void test_torque_table(void **state) {
  (void)state;
  jaw_kin_def k = jaw_kin_def_default();
  jaw_kin_pose q = {0};
  const double f[3] = {0, 0, 111};
  double T[3];
  jaw_kin_torque(&k, &q, f, T);
  print_message("incisal torque for 111 N: (%.2f, %.2f, %.2f) N mm (Table 5.2: -8814.34 about y)\n",
                T[0], T[1], T[2]);
  assert_true(fabs(T[0]) < 1e-9 && fabs(T[2]) < 1e-9);
  assert_true(fabs(T[1] + 8814.34) < 0.5);
}

/* Virtual work: the torque about instantaneous axis k is d(F . IP) / d(theta_k) for a turn of
 * the instantaneous frame about its own axis k, at an arbitrary pose. */
static void test_torque_virtual_work(void **state) {
  (void)state;
  jaw_kin_def k = jaw_kin_def_default();
  jaw_kin_pose q = {6, 0.7, -2.5, 1.5, 20, -5};
  double R[9], t[3];
  jaw_kin_transform(&q, R, t);
  const double ip[3] = {79.41, 0, -37.87};
  for (int a = 0; a < 3; ++a) {
    double f[3] = {0, 0, 0}, T[3];
    f[a] = 1.0;
    jaw_kin_torque(&k, &q, f, T);
    for (int axis = 0; axis < 3; ++axis) {
      double work[2];
      for (int sgn = 0; sgn < 2; ++sgn) {
        double h = (sgn ? -1 : 1) * 1e-6;
        /* turn about the instantaneous axis: p' = p + h (e_axis x p) */
        double p[3] = {ip[0], ip[1], ip[2]}, e[3] = {0, 0, 0};
        e[axis] = 1;
        double cx[3] = {e[1] * p[2] - e[2] * p[1], e[2] * p[0] - e[0] * p[2],
                        e[0] * p[1] - e[1] * p[0]};
        double W = 0;
        for (int i = 0; i < 3; ++i) {
          double x = t[i];
          for (int j = 0; j < 3; ++j)
            x += R[3 * i + j] * (p[j] + h * cx[j]);
          W += f[i] * x;
        }
        work[sgn] = W;
      }
      double fd = (work[0] - work[1]) / 2e-6;
      assert_true(fabs(fd - T[axis]) < 1e-5 * fmax(1, fabs(T[axis])));
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rest),         cmocka_unit_test(test_forward_on_path),
      cmocka_unit_test(test_inverse),      cmocka_unit_test(test_inverse_path),
      cmocka_unit_test(test_torque_table), cmocka_unit_test(test_torque_virtual_work),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
