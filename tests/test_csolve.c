/* The implicit contact solve (src/physics/csolve.c) against hand-computed values: one spring,
 * a gap that is not closed, a gap that is closed within the substep, symmetric and tilted
 * supports, the exactness of the solution (momentum balance to rounding) and the rigid limit. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "physics/csolve.h"

static jaw_csolve_body body(double m, double I) {
  jaw_csolve_body b;
  memset(&b, 0, sizeof(b));
  b.mass = m;
  b.inertia[0] = b.inertia[4] = b.inertia[8] = I;
  return b;
}

static jaw_csolve_contact spring(double rx, double ry, double rz, double nx, double ny, double nz,
                                 double depth, double k, double c) {
  jaw_csolve_contact s;
  memset(&s, 0, sizeof(s));
  s.r[0] = rx;
  s.r[1] = ry;
  s.r[2] = rz;
  s.n[0] = nx;
  s.n[1] = ny;
  s.n[2] = nz;
  s.depth = depth;
  s.k = k;
  s.c = c;
  return s;
}

/* One spring under the centre of mass, body moving into it at v0:
 * F = k (d - h u) - c u, u = v0 + h F / m  ->  F = (k d - (k h + c) v0) / (1 + h (k h + c) / m). */
static void test_single_spring(void **state) {
  (void)state;
  jaw_csolve_body b = body(0.1, 50.0);
  b.v[2] = -20.0; /* mm/s, into the spring (n = +z) */
  double h = 5e-4, k = 2e5, c = 30.0, d = 0.01;
  jaw_csolve_contact s = spring(0, 0, 0, 0, 0, 1, d, k, c);
  double dv[3] = {0, 0, 0}, dw[3] = {0, 0, 0};
  jaw_csolve_stats st;
  assert_int_equal(jaw_csolve(&b, &s, 1, h, 50, dv, dw, &st), 0);
  double a = k * h + c, F = (k * d - a * b.v[2]) / (1.0 + h * a / b.mass);
  assert_float_equal(s.force, F, 1e-9 * F);
  assert_float_equal(dv[2], h * F / b.mass, 1e-9 * fabs(dv[2]));
  assert_float_equal(dv[0], 0.0, 1e-15);
  assert_float_equal(dw[0], 0.0, 1e-15);
  assert_true(st.iterations <= 2);
  /* any start converges to the same answer (the problem is convex) */
  double wild[3] = {3e4, -2e4, 5e3}, wildw[3] = {-40, 25, 10}, F0 = s.force;
  assert_int_equal(jaw_csolve(&b, &s, 1, h, 50, wild, wildw, &st), 0);
  assert_float_equal(s.force, F0, 1e-9 * F0);
  assert_float_equal(wild[2], h * F0 / b.mass, 1e-9 * fabs(wild[2]));
}

/* A gap larger than the approach of the substep: no force; closed within it: a force. */
static void test_speculative_gap(void **state) {
  (void)state;
  jaw_csolve_body b = body(0.1, 50.0);
  b.v[2] = -100.0; /* covers 0.05 mm in 0.5 ms */
  double h = 5e-4, k = 2e5, dv[3] = {0, 0, 0}, dw[3] = {0, 0, 0};
  jaw_csolve_contact s = spring(0, 0, 0, 0, 0, 1, -0.06, k, 0);
  assert_int_equal(jaw_csolve(&b, &s, 1, h, 50, dv, dw, NULL), 0);
  assert_float_equal(s.force, 0.0, 0.0);
  assert_float_equal(dv[2], 0.0, 0.0);
  s = spring(0, 0, 0, 0, 0, 1, -0.04, k, 0); /* 0.01 mm deep at the end, unless pushed back */
  assert_int_equal(jaw_csolve(&b, &s, 1, h, 50, dv, dw, NULL), 0);
  double F = (k * -0.04 - k * h * b.v[2]) / (1.0 + h * h * k / b.mass);
  assert_float_equal(s.force, F, 1e-9 * F);
  assert_true(s.force > 0);
}

/* Four equal springs at the corners of a square under the centre of mass share the load
 * equally and cause no rotation; a tilted approach (spinning body) loads the leading side. */
static void test_square_support(void **state) {
  (void)state;
  jaw_csolve_body b = body(0.2, 100.0);
  b.v[2] = -10.0;
  double h = 5e-4, k = 1e5, dv[3] = {0, 0, 0}, dw[3] = {0, 0, 0};
  jaw_csolve_contact s[4];
  const double cx[4] = {5, -5, -5, 5}, cy[4] = {5, 5, -5, -5};
  for (int i = 0; i < 4; ++i)
    s[i] = spring(cx[i], cy[i], -3, 0, 0, 1, 0.002, k, 0);
  assert_int_equal(jaw_csolve(&b, s, 4, h, 50, dv, dw, NULL), 0);
  for (int i = 1; i < 4; ++i)
    assert_float_equal(s[i].force, s[0].force, 1e-9 * s[0].force);
  assert_true(fabs(dw[0]) < 1e-12 && fabs(dw[1]) < 1e-12 && fabs(dw[2]) < 1e-12);
  /* spinning about x: w x r has v_z = w_x y, so the corners with y < 0 move down */
  b.w[0] = 2.0; /* rad/s: v_z = w_x y at the corners */
  for (int i = 0; i < 4; ++i)
    s[i] = spring(cx[i], cy[i], -3, 0, 0, 1, 0.002, k, 0);
  assert_int_equal(jaw_csolve(&b, s, 4, h, 50, dv, dw, NULL), 0);
  assert_true(s[3].force > s[0].force && s[2].force > s[1].force);
  assert_true(dw[0] < 0); /* the supports slow the spin */
}

/* The solution satisfies M dV = h sum J^T F with the returned forces (the minimiser's
 * optimality condition), for many random-ish contacts, some of which stay inactive. */
static void test_exact_balance(void **state) {
  (void)state;
  jaw_csolve_body b = body(0.15, 80.0);
  b.inertia[1] = b.inertia[3] = 5.0; /* not diagonal */
  b.v[0] = 3.0;
  b.v[2] = -40.0;
  b.w[1] = 0.7;
  double h = 5e-4, dv[3] = {0, 0, 0}, dw[3] = {0, 0, 0};
  enum { N = 200 };
  jaw_csolve_contact s[N];
  uint32_t x = 12345u;
  for (int i = 0; i < N; ++i) {
    double u[6];
    for (int k = 0; k < 6; ++k) {
      x = x * 1664525u + 1013904223u;
      u[k] = (double)(x >> 8) / 16777216.0 - 0.5; /* [-0.5, 0.5) */
    }
    double nn = sqrt(u[0] * u[0] + u[1] * u[1] + 4.0);
    s[i] = spring(40 * u[3], 40 * u[4], -20 + 4 * u[5], u[0] / nn, u[1] / nn, 2.0 / nn, 0.02 * u[2],
                  5e4 + 1e5 * (u[3] + 0.5), 10.0 * (u[4] + 0.5));
  }
  jaw_csolve_stats st;
  assert_int_equal(jaw_csolve(&b, s, N, h, 50, dv, dw, &st), 0);
  double P[6] = {0, 0, 0, 0, 0, 0}, fmax = 0;
  int active = 0;
  for (int i = 0; i < N; ++i) {
    const jaw_csolve_contact *c = &s[i];
    double J[6] = {c->n[0],
                   c->n[1],
                   c->n[2],
                   c->r[1] * c->n[2] - c->r[2] * c->n[1],
                   c->r[2] * c->n[0] - c->r[0] * c->n[2],
                   c->r[0] * c->n[1] - c->r[1] * c->n[0]};
    /* each force obeys its law at the final velocity */
    double u = 0, V[6] = {b.v[0] + dv[0], b.v[1] + dv[1], b.v[2] + dv[2],
                          b.w[0] + dw[0], b.w[1] + dw[1], b.w[2] + dw[2]};
    for (int k = 0; k < 6; ++k)
      u += J[k] * V[k];
    double law = c->k * (c->depth - h * u) - c->c * u;
    assert_float_equal(c->force, law > 0 ? law : 0, 1e-9 * (1 + fabs(law)));
    for (int k = 0; k < 6; ++k)
      P[k] += h * J[k] * c->force;
    if (c->force > 0) active++;
    if (c->force > fmax) fmax = c->force;
  }
  double Mdv[6] = {b.mass * dv[0], b.mass * dv[1], b.mass * dv[2], 0, 0, 0};
  for (int r = 0; r < 3; ++r)
    for (int q = 0; q < 3; ++q)
      Mdv[3 + r] += b.inertia[3 * r + q] * dw[q];
  for (int k = 0; k < 6; ++k)
    assert_float_equal(Mdv[k], P[k], 1e-9 * h * fmax * N);
  print_message("%d contacts, %d active, %d Newton iterations\n", N, active, st.iterations);
  assert_true(active > 10 && active < N);
  assert_true(st.iterations < 20);
}

/* Very stiff springs: the approach speed is cancelled (rigid limit) and the force tends to
 * the impulse that stops the body, m v0 / h. */
static void test_rigid_limit(void **state) {
  (void)state;
  jaw_csolve_body b = body(0.1, 50.0);
  b.v[2] = -50.0;
  double h = 5e-4, dv[3] = {0, 0, 0}, dw[3] = {0, 0, 0};
  jaw_csolve_contact s = spring(0, 0, 0, 0, 0, 1, 0.0, 1e12, 0);
  assert_int_equal(jaw_csolve(&b, &s, 1, h, 50, dv, dw, NULL), 0);
  assert_float_equal(b.v[2] + dv[2], 0.0, 1e-4); /* u = -F / (k h) = -2e-5 mm/s */
  assert_float_equal(s.force, b.mass * 50.0 / h, 1e-6 * s.force);
}

/* Exponential law f(s) = A (e^(s / L) - 1): one contact, the body at rest, pressed by the
 * substep's depth only. The force solves F = A (e^((d - h^2 F / m) / L) - 1) (bisection). */
static void test_exponential(void **state) {
  (void)state;
  jaw_csolve_body b = body(0.1, 50.0);
  double h = 5e-4, A = 3e4, L = 0.25 / 3.0, d = 0.2, dv[3] = {0, 0, 0}, dw[3] = {0, 0, 0};
  jaw_csolve_contact s = spring(0, 0, 0, 0, 0, 1, d, 0, 0);
  s.e_amp = A;
  s.e_len = L;
  jaw_csolve_stats st;
  assert_int_equal(jaw_csolve(&b, &s, 1, h, 50, dv, dw, &st), 0);
  double lo = 0, hi = A * expm1(d / L);
  for (int i = 0; i < 200; ++i) {
    double F = 0.5 * (lo + hi), g = A * expm1((d - h * h * F / b.mass) / L) - F;
    if (g > 0)
      lo = F;
    else
      hi = F;
  }
  print_message("exponential: F %.6f (bisection %.6f), %d Newton iterations\n", s.force, lo,
                st.iterations);
  assert_float_equal(s.force, lo, 1e-7 * lo);
  assert_float_equal(dv[2], h * s.force / b.mass, 1e-9 * dv[2]);
  /* a very deep start does not overflow */
  s.depth = 200.0;
  assert_int_equal(jaw_csolve(&b, &s, 1, h, 50, dv, dw, &st), 0);
  assert_true(isfinite(s.force) && s.force > 0 && isfinite(dv[2]));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_single_spring),  cmocka_unit_test(test_speculative_gap),
      cmocka_unit_test(test_square_support), cmocka_unit_test(test_exact_balance),
      cmocka_unit_test(test_rigid_limit),    cmocka_unit_test(test_exponential),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
