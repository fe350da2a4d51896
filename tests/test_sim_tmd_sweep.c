/* The TMD opening sweep of Jehn 2021 Sec. 4.3.1 (Fig. 4.5) on the default model:
 * maximal opening at full opener strength in the healthy band, little change
 * down to 50 %, below 35 mm at 17 %, the rest opening of a few mm at 0 %. The sanitizer
 * build sweeps two of the four strengths (the Release build checks all four; the same code). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "jawsim/jawsim.h"
#include "sim_util.h"

static void test_opening_vs_strength(void **state) {
  (void)state;
  jaw_model_def *def = NULL;
  assert_int_equal(jaw_model_def_create(&def, NULL), JAW_STATUS_OK);
  jaw_error err;
  assert_int_equal(jaw_model_def_load(JAW_SOURCE_DIR "/examples/opening.yaml", def, NULL, &err),
                   JAW_STATUS_OK);
  char dir[] = "/tmp/jawsim-tmd-XXXXXX";
  assert_non_null(mkdtemp(dir));
  jaw_sweep_def sw = jaw_sweep_def_default();
  sw.target = "openers";
#ifdef JAW_TEST_SANITIZED
  const double f[] = {1.0, 0.17};
#else
  const double f[] = {1.0, 0.5, 0.17, 0.0};
#endif
  const int n = (int)(sizeof(f) / sizeof(f[0]));
  sw.num_factors = n;
  memcpy(sw.factors, f, sizeof(f));
  sw.out_dir = dir;
  jaw_run_summary s[4];
  jaw_status st = jaw_sweep_strength(def, &sw, s, &err);
  if (st != JAW_STATUS_OK) print_error("%s\n", err.message);
  assert_int_equal(st, JAW_STATUS_OK);
  for (int k = 0; k < n; ++k) {
    double o = s[k].max_opening_mm;
    print_message("openers x %.2f: opening %.2f mm, condyle forward %.2f mm\n", f[k], o,
                  s[k].max_condyle_forward_mm);
    if (f[k] == 1.0) assert_true(o >= 35 && o <= 55);
    if (f[k] == 0.5) assert_true(o >= 0.85 * s[0].max_opening_mm);
    if (f[k] == 0.17) assert_true(o < 35);
    if (f[k] == 0.0) assert_true(o > 0.5 && o < 8);
    /* monotonic in strength */
    if (k > 0) assert_true(o < s[k - 1].max_opening_mm);
  }
  jaw_model_def_destroy(def);
  rm_rf(dir);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_opening_vs_strength)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
