/* The jawsim command: exit codes and messages for good and bad input. */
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

/* Run a shell command; capture stdout+stderr into buf; return the exit code. */
static int run(const char *cmd, char *buf, size_t n) {
  char full[2048];
  snprintf(full, sizeof(full), "%s 2>&1", cmd);
  FILE *p = popen(full, "r");
  assert_non_null(p);
  size_t k = fread(buf, 1, n - 1, p);
  buf[k] = 0;
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void test_validate_good(void **state) {
  (void)state;
  char out[8192];
  int rc =
      run(JAW_CLI_PATH " validate " JAW_SOURCE_DIR "/examples/open_close.yaml", out, sizeof(out));
  print_message("%s", out);
  assert_int_equal(rc, 0);
  assert_non_null(strstr(out, "ok"));
}

static void test_validate_bad_key(void **state) {
  (void)state;
  char dir[] = "/tmp/jawsim-cli-XXXXXX";
  assert_non_null(mkdtemp(dir));
  char path[256];
  snprintf(path, sizeof(path), "%s/bad.yaml", dir);
  FILE *f = fopen(path, "w");
  fprintf(f, "name: bad\nsimulation:\n  step_s: 0.001\n  durration_s: 2\n");
  fclose(f);
  char cmd[512], out[8192];
  snprintf(cmd, sizeof(cmd), "%s validate %s", JAW_CLI_PATH, path);
  int rc = run(cmd, out, sizeof(out));
  print_message("%s", out);
  assert_int_equal(rc, 1);
  char where[300];
  snprintf(where, sizeof(where), "%s:4:3:", path);
  assert_non_null(strstr(out, where));
  assert_non_null(strstr(out, "durration_s"));
  assert_non_null(strstr(out, "duration_s")); /* the allowed keys are listed */
  /* run refuses the same file and writes nothing */
  snprintf(cmd, sizeof(cmd), "%s run %s -o %s/out", JAW_CLI_PATH, path, dir);
  assert_int_equal(run(cmd, out, sizeof(out)), 1);
  snprintf(cmd, sizeof(cmd), "%s/out/summary.json", dir);
  assert_false(file_exists(cmd));
  rm_rf(dir);
}

static void test_bad_arguments(void **state) {
  (void)state;
  char out[8192];
  assert_int_equal(run(JAW_CLI_PATH " run /nonexistent/model.yaml -o /tmp/x", out, sizeof(out)), 1);
  assert_non_null(strstr(out, "/nonexistent/model.yaml"));
  assert_int_equal(run(JAW_CLI_PATH " phantom -o /tmp/x --slope XX", out, sizeof(out)), 2);
  assert_int_equal(run(JAW_CLI_PATH " frobnicate", out, sizeof(out)), 2);
  assert_int_equal(run(JAW_CLI_PATH " --help", out, sizeof(out)), 0);
  assert_non_null(strstr(out, "jawsim run MODEL.yaml"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_validate_good),
      cmocka_unit_test(test_validate_bad_key),
      cmocka_unit_test(test_bad_arguments),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
