/* Tests of the fast double formatter (core/fmt.h): every text is compared byte for byte
 * with glibc's snprintf ("%.*f" for 0..9 decimals, "%.17g"), the value printed as %a on a
 * mismatch. Special values, exact rounding ties, powers of ten and carries, integers, the
 * fast paths' edges, and pseudo-random doubles over 1e-12..1e18 and all bit patterns. */
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "core/fmt.h"

/* Pseudo-random doubles: the sanitizer build checks fewer of them. */
#ifdef JAW_TEST_SANITIZED
#define RANDOM_COUNT 200000
#else
#define RANDOM_COUNT 2000000
#endif

static uint64_t g_rng = 0x9E3779B97F4A7C15u;

/* xorshift64*: the same sequence on every run. */
static uint64_t rnd(void) {
  g_rng ^= g_rng >> 12;
  g_rng ^= g_rng << 25;
  g_rng ^= g_rng >> 27;
  return g_rng * 0x2545F4914F6CDD1Du;
}

static double from_bits(uint64_t u) {
  double x;
  memcpy(&x, &u, sizeof(x));
  return x;
}

/* jaw_fmt_fixed(x, d) is snprintf's "%.*f", text and length. */
static void check_fixed(double x, int d) {
  char a[JAW_FMT_MAX], b[JAW_FMT_MAX];
  int na = jaw_fmt_fixed(a, x, d);
  int nb = snprintf(b, sizeof(b), "%.*f", d, x);
  if (na != nb || strcmp(a, b) != 0)
    fail_msg("%%.%df of %a: jaw_fmt_fixed \"%s\" (%d), snprintf \"%s\" (%d)", d, x, a, na, b, nb);
}

/* jaw_fmt_g17(x) is snprintf's "%.17g", text and length. */
static void check_g17(double x) {
  char a[JAW_FMT_MAX], b[JAW_FMT_MAX];
  int na = jaw_fmt_g17(a, x);
  int nb = snprintf(b, sizeof(b), "%.17g", x);
  if (na != nb || strcmp(a, b) != 0)
    fail_msg("%%.17g of %a: jaw_fmt_g17 \"%s\" (%d), snprintf \"%s\" (%d)", x, a, na, b, nb);
}

/* Every format, and a few ulps either side. */
static void check_all_near(double x, int ulps) {
  double lo = x, hi = x;
  for (int i = 0; i <= ulps; ++i) {
    for (int d = 0; d <= JAW_FMT_MAX_DECIMALS; ++d) {
      check_fixed(lo, d);
      check_fixed(hi, d);
    }
    check_g17(lo);
    check_g17(hi);
    lo = nextafter(lo, -INFINITY);
    hi = nextafter(hi, INFINITY);
  }
}

/* Zeros, infinities, NaNs, subnormals, DBL_MAX and the edges of the fast paths. */
static void test_special(void **state) {
  (void)state;
  const double v[] = {0.0,
                      -0.0,
                      INFINITY,
                      -INFINITY,
                      NAN,
                      -NAN,
                      DBL_MAX,
                      -DBL_MAX,
                      DBL_MIN,
                      -DBL_MIN,
                      DBL_TRUE_MIN,
                      -DBL_TRUE_MIN,
                      DBL_MIN / 2,
                      nextafter(DBL_MIN, 0.0),
                      DBL_EPSILON,
                      ldexp(1.0, 64),
                      -ldexp(1.0, 64),
                      ldexp(1.0, 63),
                      ldexp(1.0, 127),
                      ldexp(1.0, 128),
                      -ldexp(1.0, 127),
                      ldexp(1.0, -53),
                      ldexp(1.0, -54),
                      ldexp(1.0, -84),
                      ldexp(1.0, 53),
                      ldexp(1.0, 52),
                      1e-300,
                      1e300};
  for (size_t i = 0; i < sizeof(v) / sizeof(v[0]); ++i)
    check_all_near(v[i], isfinite(v[i]) ? 3 : 0);
  /* the buffer holds the longest text */
  char b[JAW_FMT_MAX];
  assert_int_equal(jaw_fmt_fixed(b, -DBL_MAX, 9) + 1, snprintf(NULL, 0, "%.9f", -DBL_MAX) + 1);
  assert_true(snprintf(NULL, 0, "%.9f", -DBL_MAX) < JAW_FMT_MAX);
  assert_true(snprintf(NULL, 0, "%.17g", -DBL_TRUE_MIN) < JAW_FMT_MAX);
  assert_int_equal(jaw_fmt_fixed(b, -0.0, 6), 9);
  assert_string_equal(b, "-0.000000");
  assert_int_equal(jaw_fmt_g17(b, -0.0), 2);
  assert_string_equal(b, "-0");
  /* the sign of a negative value that rounds to zero, at every decimal count */
  check_all_near(-1e-10, 2);
  check_all_near(-0.4, 2);
}

/* Exact ties: with d decimals, i / 2^(d+1) (i odd) lies halfway between two texts; for 17
 * digits, i / 2^t with decimal exponent 17 - t. Half to even, as glibc. */
static void test_ties(void **state) {
  (void)state;
  const double named[] = {0.5, 1.5, 2.5, 3.5, 0.125, 0.375, 0.0625, 1.0625, 0.0000005, 2.675};
  for (size_t i = 0; i < sizeof(named) / sizeof(named[0]); ++i)
    check_all_near(named[i], 1), check_all_near(-named[i], 1);
  for (int d = 0; d <= JAW_FMT_MAX_DECIMALS; ++d) {
    for (uint64_t i = 1; i < 4000; i += 2) {
      check_fixed(ldexp((double)i, -(d + 1)), d);
      check_fixed(-ldexp((double)i, -(d + 1)), d);
    }
    for (int n = 0; n < 8000; ++n) {
      uint64_t i = (rnd() >> (11 + rnd() % 52)) | 1; /* odd, < 2^53, of any size */
      double x = ldexp((double)i, -(d + 1));
      check_fixed(x, d);
      check_fixed(nextafter(x, 0.0), d);
      check_fixed(nextafter(x, INFINITY), d);
    }
  }
  for (int t = 1; t <= 24; ++t) {
    /* 10^(17-t) <= i / 2^t < 10^(18-t) */
    double lo = ldexp(pow(10.0, 17 - t), t), hi = ldexp(pow(10.0, 18 - t), t);
    if (lo >= 0x1p53) continue;
    if (hi > 0x1p53) hi = 0x1p53;
    for (int n = 0; n < 3000; ++n) {
      double u = (double)(rnd() >> 11) * 0x1p-53;
      uint64_t i = (uint64_t)(lo + u * (hi - lo)) | 1;
      if (i >= (UINT64_C(1) << 53)) continue;
      double x = ldexp((double)i, -t);
      check_g17(x);
      check_g17(-x);
      check_g17(nextafter(x, 0.0));
      check_g17(nextafter(x, INFINITY));
    }
  }
}

/* Powers of ten and their neighbours; values just below one that round up to it
 * (9.9999996 -> "10.000000", 9.99...e22 -> "1e+23"). */
static void test_powers_and_carries(void **state) {
  (void)state;
  char s[64];
  for (int n = -330; n <= 310; ++n) {
    snprintf(s, sizeof(s), "1e%d", n);
    double x = strtod(s, NULL);
    check_all_near(x, 2);
    check_all_near(-x, 1);
  }
  /* 10^a - 5 10^-(d+1): halfway below a power of ten at d decimals */
  for (int d = 0; d <= JAW_FMT_MAX_DECIMALS; ++d)
    for (int a = -d; a <= 18; ++a) {
      snprintf(s, sizeof(s), "1e%d", a);
      double x = strtod(s, NULL) - 5 * pow(10.0, -(d + 1));
      double y = x;
      for (int u = 0; u < 4; ++u) {
        check_fixed(x, d), check_fixed(y, d), check_fixed(-x, d);
        x = nextafter(x, 0.0), y = nextafter(y, INFINITY);
      }
    }
  const char *const named[] = {"9.9999996",
                               "9.9999995",
                               "9.99999949",
                               "0.99999995",
                               "99.9999995",
                               "9999999.99",
                               "0.0000005",
                               "0.00000049999",
                               "9.99999999999999999",
                               "99999999999999999",
                               "9.999999999999999e22",
                               "9.9999999999999999e-5",
                               "0.000099999999999999999",
                               "9.99999999999999999e15",
                               "9.99999999999999999e16"};
  for (size_t i = 0; i < sizeof(named) / sizeof(named[0]); ++i)
    check_all_near(strtod(named[i], NULL), 3);
}

/* Integers: small ones, around 2^53 and 2^64, and large ones that %.17g writes as
 * d.ddde+XX. */
static void test_integers(void **state) {
  (void)state;
  for (int i = -2000; i <= 2000; ++i) {
    for (int d = 0; d <= JAW_FMT_MAX_DECIMALS; ++d)
      check_fixed((double)i, d);
    check_g17((double)i);
  }
  for (int b = 0; b < 128; ++b)
    for (int n = 0; n < 200; ++n) {
      double x = ldexp((double)(rnd() >> 11), b); /* integers up to 2^181 */
      check_fixed(x, (int)(rnd() % 10));
      check_g17(x);
      check_g17(nextafter(x, 0.0));
    }
  check_all_near(0x1p53, 4);
  check_all_near(0x1p64, 4);
  check_all_near(123456789012345678.0, 4);
  check_all_near(1e17, 4);
  check_all_near(1e16, 4);
}

/* Random signs, mantissas and binary exponents over 1e-12..1e18 (2^-40..2^60), and one in
 * eight a random bit pattern (any double, NaNs included); a random decimal count each.
 * Each value is checked at one decimal count and at %.17g: snprintf is most of the time. */
static void test_random(void **state) {
  (void)state;
  for (long n = 0; n < RANDOM_COUNT; ++n) {
    uint64_t r = rnd();
    double x;
    if (n % 8 == 7) {
      x = from_bits(r);
    } else {
      int b = -40 + (int)(rnd() % 101);
      x = ldexp(1.0 + (double)(r >> 12) * 0x1p-52, b);
      if (r & 1) x = -x;
    }
    /* beyond 2^70 "%f" is snprintf's own text (test_special has some), and slow */
    if (fabs(x) < 0x1p70) check_fixed(x, (int)(rnd() % 10));
    check_g17(x);
  }
}

/* strtod of the %.17g text gives the double back: values over 2^-60..2^130 and one in
 * eight any finite double. */
static void test_round_trip(void **state) {
  (void)state;
  char b[JAW_FMT_MAX];
  for (long n = 0; n < RANDOM_COUNT / 8; ++n) {
    uint64_t r = rnd();
    double x = n % 8 == 7 ? from_bits(r)
                          : ldexp(1.0 + (double)(r >> 12) * 0x1p-52, -60 + (int)(rnd() % 191));
    if (!isfinite(x)) continue;
    if (r & 1) x = -x;
    jaw_fmt_g17(b, x);
    double y = strtod(b, NULL);
    if (memcmp(&x, &y, sizeof(x)) != 0) fail_msg("%a: \"%s\" reads back as %a", x, b, y);
  }
}

/* The FILE* helpers write the text, as fprintf. */
static void test_put(void **state) {
  (void)state;
  char *text = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&text, &len);
  assert_non_null(f);
  jaw_fmt_put_fixed(f, -1.25, 1);
  fputc(',', f);
  jaw_fmt_put_fixed(f, 9.9999996, 6);
  fputc(',', f);
  jaw_fmt_put_g17(f, 0.1);
  fputc(',', f);
  jaw_fmt_put_g17(f, -1e-20);
  assert_int_equal(fclose(f), 0);
  assert_string_equal(text, "-1.2,10.000000,0.10000000000000001,-9.9999999999999995e-21");
  free(text);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_special),
      cmocka_unit_test(test_ties),
      cmocka_unit_test(test_powers_and_carries),
      cmocka_unit_test(test_integers),
      cmocka_unit_test(test_random),
      cmocka_unit_test(test_round_trip),
      cmocka_unit_test(test_put),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
