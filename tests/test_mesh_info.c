/* jaw_mesh_self_intersections and `jawsim mesh-info`: boxes that cross and boxes that do
 * not, the phantom's meshes, the JSON report and its unit guess. */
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

#include <cjson/cJSON.h>
#include <cmocka.h>

#include "jawsim/jawsim.h"
#include "model_util.h"

/* Boxes of half edge h centred at c[b] (n of them) as one mesh, outward. */
static jaw_mesh *boxes(int n, const double (*c)[3], double h) {
  static const int tri[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  double V[4 * 8 * 3];
  int T[4 * 12 * 3];
  assert_true(n <= 4);
  for (int b = 0; b < n; ++b) {
    for (int i = 0; i < 8; ++i) {
      V[24 * b + 3 * i] = c[b][0] + ((i & 1) ? h : -h);
      V[24 * b + 3 * i + 1] = c[b][1] + ((i & 2) ? h : -h);
      V[24 * b + 3 * i + 2] = c[b][2] + ((i & 4) ? h : -h);
    }
    for (int t = 0; t < 12; ++t)
      for (int k = 0; k < 3; ++k)
        T[36 * b + 3 * t + k] = 8 * b + tri[t][k];
  }
  jaw_mesh *m = NULL;
  jaw_error err;
  assert_int_equal(jaw_mesh_create(8 * n, V, 12 * n, T, &m, &err), JAW_STATUS_OK);
  return m;
}

static void test_boxes(void **state) {
  (void)state;
  const double apart[2][3] = {{0, 0, 0}, {30, 0, 0}}, crossing[2][3] = {{0, 0, 0}, {5, 3, 2}};
  jaw_error err;
  long n = -1;
  int pairs[2 * 64];
  jaw_mesh *a = boxes(2, apart, 10);
  assert_int_equal(jaw_mesh_self_intersections(a, 64, pairs, &n, &err), JAW_STATUS_OK);
  assert_int_equal(n, 0);
  jaw_mesh_destroy(a);
  jaw_mesh *b = boxes(2, crossing, 10);
  assert_int_equal(jaw_mesh_self_intersections(b, 64, pairs, &n, &err), JAW_STATUS_OK);
  print_message("crossing boxes: %ld triangle pairs\n", n);
  assert_true(n > 0 && n <= 64);
  for (long i = 0; i < n; ++i) {
    assert_true(pairs[2 * i] < 12 && pairs[2 * i + 1] >= 12); /* one of each box */
    for (long j = 0; j < i; ++j)                              /* each pair once */
      assert_false(pairs[2 * j] == pairs[2 * i] && pairs[2 * j + 1] == pairs[2 * i + 1]);
  }
  /* only the count asked for */
  long n2 = -1;
  assert_int_equal(jaw_mesh_self_intersections(b, 0, NULL, &n2, &err), JAW_STATUS_OK);
  assert_int_equal(n2, n);
  jaw_mesh_destroy(b);
}

/* The phantom's meshes cross nowhere (its crowns are separate solids). */
static void test_phantom_clean(void **state) {
  (void)state;
  static const char *const names[] = {"mandible", "maxilla", "lower_teeth", "fossa_left"};
  for (size_t i = 0; i < sizeof(names) / sizeof(names[0]); ++i) {
    char p[600];
    snprintf(p, sizeof(p), "%s/meshes/%s.ply", JAW_SOURCE_DIR, names[i]);
    jaw_mesh_load_def ld = jaw_mesh_load_def_default();
    jaw_mesh *m = NULL;
    jaw_error err;
    assert_int_equal(jaw_mesh_load(p, &ld, &m, NULL, NULL, &err), JAW_STATUS_OK);
    long n = -1;
    assert_int_equal(jaw_mesh_self_intersections(m, 0, NULL, &n, &err), JAW_STATUS_OK);
    print_message("%s: %d triangles, %ld self-intersecting pairs\n", names[i], m->num_triangles, n);
    assert_int_equal(n, 0);
    jaw_mesh_destroy(m);
  }
}

/* `jawsim mesh-info --json` of a file: its parsed report (cJSON_Delete it). */
static cJSON *info(const char *file, const char *args) {
  char cmd[1200];
  snprintf(cmd, sizeof(cmd), "'%s' mesh-info %s '%s' --json", JAW_CLI_PATH, args, file);
  FILE *f = popen(cmd, "r");
  assert_non_null(f);
  static char text[65536];
  size_t n = fread(text, 1, sizeof(text) - 1, f);
  text[n] = 0;
  assert_int_equal(pclose(f), 0);
  cJSON *j = cJSON_Parse(text);
  if (!j) print_message("%s\n", text);
  assert_non_null(j);
  return j;
}

static void test_cli(void **state) {
  (void)state;
  char p[600];
  snprintf(p, sizeof(p), "%s/meshes/mandible.ply", JAW_SOURCE_DIR);
  cJSON *j = info(p, "");
  assert_true(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(j, "closed")));
  assert_int_equal(cJSON_GetObjectItemCaseSensitive(j, "self_intersecting_pairs")->valueint, 0);
  assert_string_equal(cJSON_GetObjectItemCaseSensitive(j, "unit_guess")->valuestring, "mm");
  assert_true(cJSON_GetObjectItemCaseSensitive(j, "volume_mm3")->valuedouble > 1e4);
  cJSON_Delete(j);
  /* the export in metres: read as mm it is 0.2 mm across, and says so */
  snprintf(p, sizeof(p), "%s/examples/patient/mandible.ply", JAW_SOURCE_DIR);
  j = info(p, "");
  assert_string_equal(cJSON_GetObjectItemCaseSensitive(j, "unit_guess")->valuestring, "m");
  assert_true(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(j, "warnings")) >= 1);
  cJSON_Delete(j);
  /* read as metres: the guess agrees with it, and the loader has nothing to warn about */
  j = info(p, "--unit m");
  assert_string_equal(cJSON_GetObjectItemCaseSensitive(j, "unit_guess")->valuestring, "m");
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(j, "warnings")), 0);
  cJSON_Delete(j);
  /* a missing file is an error naming it */
  char cmd[800];
  snprintf(cmd, sizeof(cmd), "'%s' mesh-info /nonexistent/x.ply 2>/dev/null", JAW_CLI_PATH);
  int rc = system(cmd);
  assert_true(WIFEXITED(rc) && WEXITSTATUS(rc) == 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_boxes),
      cmocka_unit_test(test_phantom_clean),
      cmocka_unit_test(test_cli),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
