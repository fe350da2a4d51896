/* Sweep files and their runs (jawsim/study.h, jawsim sweep SWEEP.yaml): the file's errors,
 * the samples of grid, list and lhs sampling, and real sweeps of a short opening through the
 * command: the same results.csv serially and on 2 workers, a failing run recorded while the
 * others complete, and a sweep killed halfway that a second call finishes with every row
 * once. */
#define _GNU_SOURCE /* kill, setpgid */
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "jawsim/jawsim.h"
#include "sim_util.h"

static char g_dir[64]; /* temporary directory */

static int setup(void **state) {
  (void)state;
  return make_temp_dir(g_dir, "study");
}

static int teardown(void **state) {
  (void)state;
  rm_rf(g_dir);
  return 0;
}

/* A sweep file in the temporary directory: the base model line, then `body`. */
static void sweep_file(char *path, size_t cap, const char *name, const char *body) {
  snprintf(path, cap, "%s/%s", g_dir, name);
  char text[4096];
  snprintf(text, sizeof(text), "model: %s/short.yaml\n%s", g_dir, body);
  assert_int_equal(write_text_file(path, text), 0);
}

/* The base model of the real sweeps: the opening task, 0.15 s. */
static void base_model(void) {
  char path[256], text[512];
  snprintf(path, sizeof(path), "%s/short.yaml", g_dir);
  snprintf(text, sizeof(text),
           "include: %s/examples/opening.yaml\nsimulation:\n  duration_s: 0.15\n", JAW_SOURCE_DIR);
  assert_int_equal(write_text_file(path, text), 0);
}

static jaw_status load(const char *body, jaw_study_def *def, jaw_error *err) {
  char path[256];
  sweep_file(path, sizeof(path), "s.yaml", body);
  jaw_error_clear(err);
  return jaw_study_load(path, def, err);
}

/* Every problem names the file, its line and column and the key. */
static void test_load_errors(void **state) {
  (void)state;
  base_model();
  jaw_study_def *def = malloc(sizeof(*def));
  assert_non_null(def);
  jaw_error err;
  static const struct {
    const char *body, *key, *text;
    int line;
  } bad[] = {
      {"paramters: []\n", "paramters", "unknown key", 2},
      {"parameters:\n  - {path: strength, values: [1]}\n", "parameters[0].path", "dotted path", 3},
      {"parameters:\n  - {path: strength.openers, values: [1, x]}\n", "parameters[0].values",
       "finite number", 3},
      {"parameters:\n  - {path: strength.openers}\n", "parameters[0]", "either 'values'", 3},
      {"sampling: list\nparameters:\n  - {path: strength.openers, values: [1, 2]}\n  - {path: "
       "strength.closers, values: [1]}\n",
       "parameters", "as many values", 1},
      {"sampling: lhs\nparameters:\n  - {path: strength.openers, range: [0, 1]}\n", "samples",
       "wants 'samples'", 1},
      {"sampling: grid\nparameters:\n  - {path: strength.openers, range: [0, 1]}\n", "parameters",
       "wants 'steps'", 1},
      {"parameters:\n  - {path: strength.openers, range: [1, 0], steps: 2}\n",
       "parameters[0].range", "lo < hi", 3},
      {"parameters:\n  - {path: strength.openers, values: [1]}\n  - {path: strength.openers, "
       "values: [2]}\n",
       "parameters", "swept twice", 4},
      {"sampling: random\nparameters:\n  - {path: strength.openers, values: [1]}\n", "sampling",
       "grid, list or lhs", 2},
  };
  for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); ++i) {
    assert_int_equal(load(bad[i].body, def, &err), JAW_STATUS_ERR_FORMAT);
    print_message("%s\n", err.message);
    assert_non_null(strstr(err.file, "s.yaml"));
    assert_string_equal(err.key, bad[i].key);
    assert_non_null(strstr(err.message, bad[i].text));
    assert_int_equal(err.line, bad[i].line);
  }
  /* YAML syntax */
  assert_int_equal(load("parameters: [\n", def, &err), JAW_STATUS_ERR_FORMAT);
  assert_true(err.line >= 2);
  free(def);
}

/* grid: the last parameter fastest; list: values together; lhs: one point per stratum and
 * parameter, the same for the same seed. */
static void test_samples(void **state) {
  (void)state;
  base_model();
  jaw_study_def *def = malloc(sizeof(*def));
  assert_non_null(def);
  jaw_error err;
  assert_int_equal(load("parameters:\n  - {path: strength.openers, values: [1, 2]}\n"
                        "  - {path: strength.closers, range: [10, 30], steps: 3}\n",
                        def, &err),
                   JAW_STATUS_OK);
  assert_int_equal(jaw_study_count(def), 6);
  double t[12];
  assert_int_equal(jaw_study_samples(def, t, &err), JAW_STATUS_OK);
  static const double want[12] = {1, 10, 1, 20, 1, 30, 2, 10, 2, 20, 2, 30};
  assert_memory_equal(t, want, sizeof(want));
  assert_int_equal(
      load("sampling: list\nparameters:\n  - {path: strength.openers, values: [1, 2]}\n"
           "  - {path: strength.closers, values: [5, 6]}\n",
           def, &err),
      JAW_STATUS_OK);
  assert_int_equal(jaw_study_count(def), 2);
  assert_int_equal(jaw_study_samples(def, t, &err), JAW_STATUS_OK);
  static const double want_list[4] = {1, 5, 2, 6};
  assert_memory_equal(t, want_list, sizeof(want_list));
  enum { N = 50 };
  assert_int_equal(
      load("sampling: lhs\nsamples: 50\nseed: 7\nparameters:\n"
           "  - {path: strength.openers, range: [0, 1]}\n"
           "  - {path: muscles.right_anterior_digastric.max_force_N, range: [20, 60]}\n",
           def, &err),
      JAW_STATUS_OK);
  assert_int_equal(jaw_study_count(def), N);
  double a[2 * N], b[2 * N];
  assert_int_equal(jaw_study_samples(def, a, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_study_samples(def, b, &err), JAW_STATUS_OK);
  assert_memory_equal(a, b, sizeof(a)); /* the same seed, the same samples */
  for (int i = 0; i < 2; ++i) {
    double lo = i ? 20 : 0, hi = i ? 60 : 1;
    int used[N] = {0};
    for (int k = 0; k < N; ++k) {
      double x = a[2 * k + i];
      assert_true(x >= lo && x < hi);
      used[(int)floor((x - lo) / (hi - lo) * N)]++;
    }
    for (int s = 0; s < N; ++s)
      assert_int_equal(used[s], 1); /* every stratum once */
  }
  def->seed = 8;
  assert_int_equal(jaw_study_samples(def, b, &err), JAW_STATUS_OK);
  assert_true(memcmp(a, b, sizeof(a)) != 0);
  free(def);
}

/* results.csv without its last column (wall_s): what must not depend on the workers. */
static char *results_without_wall(const char *dir) {
  char path[300];
  snprintf(path, sizeof(path), "%s/results.csv", dir);
  char *s = read_csv_without_last_column(path);
  assert_non_null(s);
  return s;
}

static int count_lines(const char *s, const char *needle) {
  int n = 0;
  for (const char *p = s; (p = strstr(p, needle)); ++p)
    ++n;
  return n;
}

static int cli(const char *args) {
  char cmd[1024];
  snprintf(cmd, sizeof(cmd), "%s sweep %s", JAW_CLI_PATH, args);
  int st = system(cmd);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* A 2 x 2 grid and a run whose parameter the model refuses: serially and on 2 workers, the
 * same rows; the bad run recorded as failed with the loader's message, the others ok. */
static void test_workers(void **state) {
  (void)state;
  base_model();
  char path[256], args[800];
  sweep_file(path, sizeof(path), "grid.yaml",
             "parameters:\n  - {path: strength.openers, values: [0.5, 1.0]}\n"
             "  - {path: muscles.right_anterior_digastric.max_force_N, values: [30, -5]}\n"
             "metrics: [max_opening_mm, peak_tmj_force_left_N]\n");
  snprintf(args, sizeof(args), "%s -o %s/serial -q", path, g_dir);
  assert_int_equal(cli(args), 0);
  snprintf(args, sizeof(args), "%s -o %s/two -j 2 -q", path, g_dir);
  assert_int_equal(cli(args), 0);
  char d1[128], d2[128];
  snprintf(d1, sizeof(d1), "%s/serial", g_dir);
  snprintf(d2, sizeof(d2), "%s/two", g_dir);
  char *a = results_without_wall(d1), *b = results_without_wall(d2);
  print_message("%s", a);
  assert_string_equal(a, b);
  assert_int_equal(count_lines(a, ",ok,"), 2);
  assert_int_equal(count_lines(a, ",failed,"), 2);
  assert_non_null(strstr(a, "max_force_N")); /* the loader's message names the key */
  assert_non_null(strstr(a, "must be > 0"));
  free(a);
  free(b);
  char svg[160];
  snprintf(svg, sizeof(svg), "%s/sweep.svg", d2);
  char *plot = read_all(svg, NULL);
  assert_non_null(plot);
  assert_non_null(strstr(plot, "strength.openers")); /* a parameter's axis */
  free(plot);
  /* a second call finds everything finished: nothing is run again */
  snprintf(path, sizeof(path), "%s/runs/0001/result.json", d1);
  struct stat s0, s1;
  assert_int_equal(stat(path, &s0), 0);
  snprintf(args, sizeof(args), "%s/grid.yaml -o %s -q", g_dir, d1);
  assert_int_equal(cli(args), 0);
  assert_int_equal(stat(path, &s1), 0);
  assert_true(s0.st_mtim.tv_sec == s1.st_mtim.tv_sec && s0.st_mtim.tv_nsec == s1.st_mtim.tv_nsec);
  /* another sweep into the same directory is refused */
  sweep_file(path, sizeof(path), "other.yaml",
             "parameters:\n  - {path: strength.openers, values: [0.7]}\n");
  snprintf(args, sizeof(args), "%s -o %s -q 2>/dev/null", path, d1);
  assert_int_equal(cli(args), 1);
}

/* Killed halfway (SIGKILL to the sweep and its workers), then called again: every run once. */
static void test_resume(void **state) {
  (void)state;
#ifdef JAW_TEST_SANITIZED
  /* the same runner as test_workers, killed and run again; the Release build runs it */
  printf("skipped in the sanitizer build (the Release build runs it)\n");
  skip();
#endif
  base_model();
  char path[256], out[128], cmd[1024];
  sweep_file(path, sizeof(path), "six.yaml",
             "parameters:\n  - {path: strength.openers, range: [0.4, 0.9], steps: 6}\n");
  snprintf(out, sizeof(out), "%s/resume", g_dir);
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    setpgid(0, 0); /* its own process group, killed as a whole below */
    execl(JAW_CLI_PATH, JAW_CLI_PATH, "sweep", path, "-o", out, "-q", (char *)NULL);
    _exit(127);
  }
  setpgid(pid, pid);
  /* wait for two finished runs, then kill the sweep and its workers outright */
  int finished = 0;
  for (int tries = 0; tries < 600 && finished < 2; ++tries) {
    struct timespec ts = {0, 50000000};
    nanosleep(&ts, NULL);
    finished = 0;
    for (int k = 1; k <= 6; ++k) {
      char rp[300];
      snprintf(rp, sizeof(rp), "%s/runs/%04d/result.json", out, k);
      struct stat sb;
      finished += stat(rp, &sb) == 0;
    }
  }
  kill(-pid, SIGKILL);
  waitpid(pid, NULL, 0);
  print_message("killed after %d finished runs\n", finished);
  assert_true(finished >= 2 && finished < 6);
  snprintf(cmd, sizeof(cmd), "%s -o %s -j 2 -q", path, out);
  assert_int_equal(cli(cmd), 0);
  char *a = results_without_wall(out);
  print_message("%s", a);
  assert_int_equal(count_lines(a, ",ok,"), 6);
  for (int k = 1; k <= 6; ++k) {
    char id[16];
    snprintf(id, sizeof(id), "\n%04d,", k);
    assert_int_equal(count_lines(a, id), 1);
  }
  /* the same as a sweep that was never interrupted */
  char fresh[128];
  snprintf(fresh, sizeof(fresh), "%s/fresh", g_dir);
  snprintf(cmd, sizeof(cmd), "%s -o %s -j 2 -q", path, fresh);
  assert_int_equal(cli(cmd), 0);
  char *b = results_without_wall(fresh);
  assert_string_equal(a, b);
  free(a);
  free(b);
}

/* The grid of test_workers under mpirun -np 2: the same rows as the serial sweep. Skipped,
 * with the reason, where jawsim was built without MPI, mpirun is missing, or in the
 * sanitizer build (Open MPI's own allocations at exit would read as leaks). */
static void test_mpi(void **state) {
  (void)state;
  JAW_SKIP_WITHOUT_MPI();
  base_model();
  char path[256], cmd[1400], serial[128], mpi[128];
  snprintf(path, sizeof(path), "%s/grid.yaml", g_dir);
  snprintf(serial, sizeof(serial), "%s/serial", g_dir);
  snprintf(mpi, sizeof(mpi), "%s/mpi", g_dir);
  struct stat sb;
  if (stat(serial, &sb) != 0) {
    snprintf(cmd, sizeof(cmd), "%s -o %s -q", path, serial);
    assert_int_equal(cli(cmd), 0);
  }
  /* Open MPI refuses root without these (containers and CI run as root) */
  snprintf(cmd, sizeof(cmd),
           "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np 2 --oversubscribe "
           "%s sweep %s -o %s",
           JAW_CLI_PATH, path, mpi);
  FILE *p = popen(cmd, "r");
  assert_non_null(p);
  char out[4096] = "";
  size_t n = fread(out, 1, sizeof(out) - 1, p);
  out[n] = 0;
  int st = pclose(p);
  print_message("%s", out);
  assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
  assert_non_null(strstr(out, "(MPI, 2 ranks)")); /* it says which mode it ran in */
  char *a = results_without_wall(serial), *b = results_without_wall(mpi);
  assert_string_equal(a, b);
  free(a);
  free(b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_load_errors), cmocka_unit_test(test_samples),
      cmocka_unit_test(test_workers),     cmocka_unit_test(test_resume),
      cmocka_unit_test(test_mpi),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
