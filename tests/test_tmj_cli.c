/* The command line of condylar guidance: `jawsim phantom --path` (fossae along
 * a path; the phantom profile reproduces the shipped meshes byte for byte)
 * and `jawsim plot --compare` (sagittal paths of several runs in one SVG). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include <cmocka.h>

#include "sim_util.h"

static char g_dir[256];

static int setup(void **state) {
  (void)state;
  snprintf(g_dir, sizeof(g_dir), "/tmp/jaw_tmj_cli_XXXXXX");
  return mkdtemp(g_dir) ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  rm_rf(g_dir);
  return 0;
}

/* Exit code of a shell command (output to /dev/null). */
static int sh(const char *cmd) {
  char full[2048];
  snprintf(full, sizeof(full), "%s >/dev/null 2>&1", cmd);
  int st = system(full);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* Are two files byte-identical? */
static int same_file(const char *a, const char *b) {
  long na = 0, nb = 0;
  char *x = read_all(a, &na), *y = read_all(b, &nb);
  int same = x && y && na == nb && memcmp(x, y, (size_t)na) == 0;
  free(x);
  free(y);
  return same;
}

static void test_phantom_path(void **state) {
  (void)state;
  char cmd[1024], a[512], b[512];
  /* the phantom profile of CG: the shipped fossae */
  snprintf(cmd, sizeof(cmd), "%s phantom -o %s/ph --path phantom:CG", JAW_CLI_PATH, g_dir);
  assert_int_equal(sh(cmd), 0);
  const char *sides[2] = {"fossa_left", "fossa_right"};
  for (int s = 0; s < 2; ++s) {
    snprintf(a, sizeof(a), "%s/ph/%s.ply", g_dir, sides[s]);
    snprintf(b, sizeof(b), "%s/meshes/%s.ply", JAW_SOURCE_DIR, sides[s]);
    assert_true(same_file(a, b));
  }
  /* Eq. 4.1's RG: other fossae, same other parts */
  snprintf(cmd, sizeof(cmd), "%s phantom -o %s/rg --path RG", JAW_CLI_PATH, g_dir);
  assert_int_equal(sh(cmd), 0);
  snprintf(a, sizeof(a), "%s/rg/fossa_left.ply", g_dir);
  snprintf(b, sizeof(b), "%s/ph/fossa_left.ply", g_dir);
  assert_true(file_exists(a));
  assert_false(same_file(a, b));
  snprintf(a, sizeof(a), "%s/rg/mandible.ply", g_dir);
  snprintf(b, sizeof(b), "%s/ph/mandible.ply", g_dir);
  assert_true(same_file(a, b));
  /* a bad path spec is a usage error */
  snprintf(cmd, sizeof(cmd), "%s phantom -o %s/bad --path line:95x", JAW_CLI_PATH, g_dir);
  assert_int_equal(sh(cmd), 2);
  snprintf(cmd, sizeof(cmd), "%s phantom -o %s/bad --path piecewise:95,1,1", JAW_CLI_PATH, g_dir);
  assert_int_equal(sh(cmd), 1); /* parsed, but alpha out of range */
}

/* A trace.csv of a straight incisal and condyle movement. */
static void write_trace(const char *dir, double slope) {
  char p[512];
  snprintf(p, sizeof(p), "mkdir -p %s", dir);
  assert_int_equal(sh(p), 0);
  snprintf(p, sizeof(p), "%s/trace.csv", dir);
  FILE *f = fopen(p, "w");
  assert_non_null(f);
  fprintf(f, "time_s,incisal_x_mm,incisal_y_mm,incisal_z_mm,condyle_left_x_mm,"
             "condyle_left_y_mm,condyle_left_z_mm,condyle_right_x_mm,condyle_right_y_mm,"
             "condyle_right_z_mm\n");
  for (int k = 0; k <= 10; ++k)
    fprintf(f, "%g,%g,0,%g,%g,45.4,%g,%g,-45.4,%g\n", 0.01 * k, 84 - 0.5 * k, -42 - 4.0 * k,
            1.0 * k, -slope * k, 1.0 * k, -slope * k);
  assert_int_equal(fclose(f), 0);
}

static void test_plot_compare(void **state) {
  (void)state;
  char a[512], b[512], cmd[2048], svg[512];
  snprintf(a, sizeof(a), "%s/run_a", g_dir);
  snprintf(b, sizeof(b), "%s/run_b", g_dir);
  write_trace(a, 0.6);
  write_trace(b, 0.3);
  snprintf(svg, sizeof(svg), "%s/cmp.svg", g_dir);
  snprintf(cmd, sizeof(cmd), "%s plot --compare %s --title 'Two runs' 'steep slope=%s' flat=%s",
           JAW_CLI_PATH, svg, a, b);
  assert_int_equal(sh(cmd), 0);
  long n;
  char *text = read_all(svg, &n);
  assert_non_null(text);
  assert_non_null(strstr(text, "<svg"));
  assert_non_null(strstr(text, "Two runs"));
  assert_non_null(strstr(text, "steep slope"));
  assert_non_null(strstr(text, ">flat<"));
  int lines = 0;
  for (const char *p = text; (p = strstr(p, "<polyline")); ++p)
    lines++;
  assert_int_equal(lines, 4); /* incisal and condyle path of each run */
  free(text);
  /* errors: no LABEL=DIR, a missing directory, too many runs */
  snprintf(cmd, sizeof(cmd), "%s plot --compare %s %s", JAW_CLI_PATH, svg, a);
  assert_int_equal(sh(cmd), 2);
  snprintf(cmd, sizeof(cmd), "%s plot --compare %s x=%s/none", JAW_CLI_PATH, svg, g_dir);
  assert_int_equal(sh(cmd), 1);
  snprintf(cmd, sizeof(cmd), "%s plot --compare %s a=%s b=%s c=%s d=%s e=%s", JAW_CLI_PATH, svg, a,
           a, a, a, a);
  assert_int_equal(sh(cmd), 2);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_phantom_path),
      cmocka_unit_test(test_plot_compare),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
