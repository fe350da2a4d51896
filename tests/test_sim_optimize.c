/* jawsim optimize (jawsim/study.h): the opener-strength example recovers a 28 mm opening from
 * a start far away; a target trace made by a known strength gives that strength back; several
 * starts on two workers with a global algorithm; errors of an optimisation file; best.yaml
 * runs. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cjson/cJSON.h>
#include <cmocka.h>

#include "jawsim/jawsim.h"
#include "sim_util.h"

static char g_dir[64];

static int setup(void **state) {
  (void)state;
  return make_temp_dir(g_dir, "optim");
}

static int teardown(void **state) {
  (void)state;
  rm_rf(g_dir);
  return 0;
}

static int cli(const char *args) {
  char cmd[1400];
  snprintf(cmd, sizeof(cmd), "%s %s", JAW_CLI_PATH, args);
  int st = system(cmd);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static cJSON *read_json(const char *path) {
  char *t = read_all(path, NULL);
  assert_non_null(t);
  cJSON *o = cJSON_Parse(t);
  free(t);
  assert_non_null(o);
  return o;
}

/* examples/sweeps/fit_opening.yaml: from 0.5 (37.3 mm) to a strength whose opening is within
 * 0.5 mm of 28 mm, checked by running best.yaml again. */
static void test_example(void **state) {
  (void)state;
#ifdef JAW_TEST_SANITIZED
  /* sixteen 0.8 s runs; the Release build runs it, the short fits below run here */
  printf("skipped in the sanitizer build (the Release build runs it)\n");
  skip();
#endif
  char args[1200], out[128], path[256];
  snprintf(out, sizeof(out), "%s/fit", g_dir);
  snprintf(args, sizeof(args), "optimize %s/examples/sweeps/fit_opening.yaml -o %s -q",
           JAW_SOURCE_DIR, out);
  assert_int_equal(cli(args), 0);
  snprintf(path, sizeof(path), "%s/optimize.json", out);
  cJSON *o = read_json(path);
  const cJSON *best = cJSON_GetObjectItemCaseSensitive(o, "best");
  double s = cJSON_GetObjectItemCaseSensitive(best, "strength.openers")->valuedouble;
  double f0 = cJSON_GetObjectItemCaseSensitive(o, "first_objective")->valuedouble;
  print_message("best strength %.9g (start 0.5), objective %g from %g, %d evaluations\n", s,
                cJSON_GetObjectItemCaseSensitive(o, "best_objective")->valuedouble, f0,
                (int)cJSON_GetObjectItemCaseSensitive(o, "evaluations")->valuedouble);
  assert_true(fabs(0.5 - s) / s >= 0.3); /* the start is at least 30 % away */
  cJSON_Delete(o);
  /* best.yaml is a model file: its run opens 28 +- 0.5 mm */
  snprintf(args, sizeof(args), "run %s/best.yaml -o %s/best_run -q", out, out);
  assert_int_equal(cli(args), 0);
  snprintf(path, sizeof(path), "%s/best_run/summary.json", out);
  o = read_json(path);
  double opening = cJSON_GetObjectItemCaseSensitive(o, "max_opening_mm")->valuedouble;
  print_message("best.yaml opens %.4f mm\n", opening);
  assert_true(fabs(opening - 28.0) < 0.5);
  cJSON_Delete(o);
  snprintf(path, sizeof(path), "%s/history.svg", out);
  struct stat sb;
  assert_int_equal(stat(path, &sb), 0);
}

/* The short opening (0.15 s), its trace at strength 0.6 the target: fitted from 0.9. */
static void test_trace(void **state) {
  (void)state;
  char path[256], text[1200], args[1200];
  snprintf(path, sizeof(path), "%s/short.yaml", g_dir);
  snprintf(text, sizeof(text),
           "include: %s/examples/opening.yaml\nsimulation:\n  duration_s: 0.15\n", JAW_SOURCE_DIR);
  assert_int_equal(write_text_file(path, text), 0);
  snprintf(path, sizeof(path), "%s/target.yaml", g_dir);
  snprintf(text, sizeof(text), "include: %s/short.yaml\nstrength:\n  openers: 0.6\n", g_dir);
  assert_int_equal(write_text_file(path, text), 0);
  snprintf(args, sizeof(args), "run %s -o %s/target -q", path, g_dir);
  assert_int_equal(cli(args), 0);
  snprintf(path, sizeof(path), "%s/trace_fit.yaml", g_dir);
  snprintf(text, sizeof(text),
           "model: short.yaml\nparameters:\n  - {path: strength.openers, start: 0.9, bounds: "
           "[0.1, 1.2]}\ntrace:\n  file: target/trace.csv\n  columns: [opening_mm, incisal_z_mm]\n"
           "max_evaluations: 30\nx_tolerance: 1e-5\n");
  assert_int_equal(write_text_file(path, text), 0);
  snprintf(args, sizeof(args), "optimize %s -o %s/trace_out -q", path, g_dir);
  assert_int_equal(cli(args), 0);
  snprintf(path, sizeof(path), "%s/trace_out/optimize.json", g_dir);
  cJSON *o = read_json(path);
  double s = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(o, "best"),
                                              "strength.openers")
                 ->valuedouble;
  double f = cJSON_GetObjectItemCaseSensitive(o, "best_objective")->valuedouble;
  print_message("trace fit: strength %.6f (target 0.6), objective (RMS^2) %g mm^2\n", s, f);
  assert_true(fabs(s - 0.6) < 0.01);
  assert_true(f < 1e-4);
  cJSON_Delete(o);
}

/* Two starts of a global algorithm on two workers: both logged, the best of both taken. */
static void test_starts(void **state) {
  (void)state;
  char path[256], text[1200], args[1200];
  snprintf(path, sizeof(path), "%s/starts.yaml", g_dir);
  snprintf(text, sizeof(text),
           "model: short.yaml\nalgorithm: crs2\nstarts: 2\nseed: 3\nparameters:\n"
           "  - {path: strength.openers, bounds: [0.2, 1.0]}\n"
           "targets:\n  - {metric: max_opening_mm, value: 9.0, weight: 1.0}\n"
           "max_evaluations: 6\n");
  assert_int_equal(write_text_file(path, text), 0);
  snprintf(args, sizeof(args), "optimize %s -o %s/starts_out -j 2 -q", path, g_dir);
  assert_int_equal(cli(args), 0);
  snprintf(path, sizeof(path), "%s/starts_out/optimize.json", g_dir);
  cJSON *o = read_json(path);
  const cJSON *starts = cJSON_GetObjectItemCaseSensitive(o, "starts");
  assert_int_equal(cJSON_GetArraySize(starts), 2);
  int evals = (int)cJSON_GetObjectItemCaseSensitive(o, "evaluations")->valuedouble;
  double best = cJSON_GetObjectItemCaseSensitive(o, "best_objective")->valuedouble;
  double b0 = cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(starts, 0), "best_objective")
                  ->valuedouble;
  double b1 = cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(starts, 1), "best_objective")
                  ->valuedouble;
  assert_true(best == fmin(b0, b1));
  assert_int_equal(evals, 12);
  cJSON_Delete(o);
  /* evaluations.csv: the header and one row per evaluation */
  snprintf(path, sizeof(path), "%s/starts_out/evaluations.csv", g_dir);
  char *csv = read_all(path, NULL);
  assert_non_null(csv);
  int lines = 0;
  for (const char *p = csv; *p; ++p)
    lines += *p == '\n';
  assert_int_equal(lines, 1 + evals);
  free(csv);
}

/* test_starts' two starts under mpirun -np 2: the same evaluations and best as on two local
 * workers. Skipped, with the reason, without MPI or mpirun, and in the sanitizer build. */
static void test_mpi(void **state) {
  (void)state;
  JAW_SKIP_WITHOUT_MPI();
  char args[1400], a[256], b[256];
  snprintf(args, sizeof(args),
           "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np 2 --oversubscribe "
           "%s optimize %s/starts.yaml -o %s/starts_mpi -q",
           JAW_CLI_PATH, g_dir, g_dir);
  int st = system(args);
  assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
  snprintf(a, sizeof(a), "%s/starts_out/evaluations.csv", g_dir);
  snprintf(b, sizeof(b), "%s/starts_mpi/evaluations.csv", g_dir);
  char *x = read_csv_without_last_column(a), *y = read_csv_without_last_column(b);
  assert_non_null(x);
  assert_non_null(y);
  assert_string_equal(x, y);
  free(x);
  free(y);
  snprintf(a, sizeof(a), "%s/starts_mpi/best.yaml", g_dir);
  struct stat sb;
  assert_int_equal(stat(a, &sb), 0);
}

/* Errors name the file, line and key. */
static void test_errors(void **state) {
  (void)state;
  jaw_optim_def *def = malloc(sizeof(*def));
  assert_non_null(def);
  char path[256];
  snprintf(path, sizeof(path), "%s/bad.yaml", g_dir);
  static const struct {
    const char *body, *key, *text;
  } bad[] = {
      {"model: short.yaml\nparameters:\n  - {path: strength.openers, start: 2, bounds: [0, 1]}\n"
       "targets:\n  - {metric: max_opening_mm, value: 28}\n",
       "parameters[0]", "outside its bounds"},
      {"model: short.yaml\nparameters:\n  - {path: strength.openers, bounds: [0, 1]}\n", "targets",
       "no target"},
      {"model: short.yaml\nalgorithm: newton\nparameters:\n  - {path: strength.openers, bounds: "
       "[0, 1]}\ntargets:\n  - {metric: max_opening_mm, value: 28}\n",
       "algorithm", "bobyqa"},
      {"model: short.yaml\nparameters:\n  - {path: strength.openers, bounds: [0, 1]}\n"
       "targets:\n  - {metric: max_opening_mm}\n",
       "targets[0]", "'metric' and 'value'"},
  };
  for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); ++i) {
    assert_int_equal(write_text_file(path, bad[i].body), 0);
    jaw_error err;
    jaw_error_clear(&err);
    assert_int_equal(jaw_optim_load(path, def, &err), JAW_STATUS_ERR_FORMAT);
    print_message("%s\n", err.message);
    assert_string_equal(err.key, bad[i].key);
    assert_non_null(strstr(err.message, bad[i].text));
    assert_true(err.line > 0);
  }
  free(def);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_example), cmocka_unit_test(test_trace),  cmocka_unit_test(test_starts),
      cmocka_unit_test(test_mpi),     cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
