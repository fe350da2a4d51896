/* Double-precision closeness assertion for cmocka tests (cmocka's
 * assert_float_equal compares floats). Include after <cmocka.h>. */
#ifndef JAW_TESTS_ASSERT_NEAR_H
#define JAW_TESTS_ASSERT_NEAR_H

#include <math.h>

/* Fails unless |a - b| <= tol (NaN fails), printing both at full precision. */
#define assert_near(a, b, tol)                                                                     \
  do {                                                                                             \
    double a_ = (a), b_ = (b), t_ = (tol);                                                         \
    if (!(fabs(a_ - b_) <= t_)) fail_msg("%s = %.17g, expected %.17g +- %g", #a, a_, b_, t_);      \
  } while (0)

#endif
