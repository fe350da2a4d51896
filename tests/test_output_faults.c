/* Output faults: a run's result set is committed as a whole (output/result_dir.h). After a
 * failed rename, a full disk, a signal, a kill or a vanished directory, the output directory
 * holds either its previous complete content or the complete new result, never a mix, and
 * no staging or temporary file is left. Real runs of the shipped clench model write the
 * results (with coarser distance grids, 1 mm cells: what is checked here is the files, and
 * such a model compiles at once); renames fail through the commit's fault hook, the disk
 * fills through a file-size limit (ulimit -f). */
#include <dirent.h>
#include <errno.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "jawsim/jawsim.h"
#include "output/result_dir.h"
#include "sim_util.h"

static char g_dir[256];
static jaw_model *g_short, *g_long; /* clench for 0.01 s and for 0.02 s of simulated time */
static jaw_model *g_longer;         /* clench for 30 s, no pressure map (compiled on first use) */

static jaw_model *compile_clench(double duration_s, int maps) {
  char path[600];
  snprintf(path, sizeof(path), "%s/examples/clench.yaml", JAW_SOURCE_DIR);
  jaw_error err;
  jaw_model_def *def = NULL;
  jaw_model *m = NULL;
  if (jaw_model_def_create(&def, &err) != JAW_STATUS_OK) return NULL;
  if (jaw_model_def_load(path, def, NULL, &err) == JAW_STATUS_OK) {
    def->sim.duration_s = duration_s;
    def->contact.grid_cell_mm = 1.0;
    def->contact.num_pressure_times = maps; /* a pressure map and contact points in the set */
    def->contact.pressure_times_s[0] = 0.005;
    if (jaw_model_compile(def, &m, &err) != JAW_STATUS_OK) m = NULL;
  }
  jaw_model_def_destroy(def);
  return m;
}

static int setup(void **state) {
  (void)state;
  snprintf(g_dir, sizeof(g_dir), "/tmp/jaw_test_outfaults_XXXXXX");
  if (!mkdtemp(g_dir)) return -1;
  g_short = compile_clench(0.01, 1);
  g_long = compile_clench(0.02, 1);
  return g_short && g_long ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  jaw_model_destroy(g_short);
  jaw_model_destroy(g_long);
  jaw_model_destroy(g_longer);
  rm_rf(g_dir);
  return 0;
}

/* The 30 s clench of the runs that are stopped long before their end. */
static const jaw_model *longer_clench(void) {
  if (!g_longer) g_longer = compile_clench(30.0, 0);
  assert_non_null(g_longer);
  return g_longer;
}

static const char *at(const char *name) {
  static char path[8][512];
  static int k;
  k = (k + 1) % 8;
  snprintf(path[k], sizeof(path[k]), "%s/%s", g_dir, name);
  return path[k];
}

/* A directory's regular files (name and bytes) and subdirectory names, sorted. */
typedef struct snapshot {
  int n;
  char name[64][128];
  char *data[64];
  long len[64];
} snapshot;

static int cmp_names(const void *a, const void *b) { return strcmp(a, b); }

static void snap(const char *dir, snapshot *s) {
  memset(s, 0, sizeof(*s));
  DIR *d = opendir(dir);
  assert_non_null(d);
  for (struct dirent *e; (e = readdir(d));)
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
      assert_true(s->n < 64);
      snprintf(s->name[s->n++], 128, "%s", e->d_name);
    }
  closedir(d);
  qsort(s->name, (size_t)s->n, sizeof(s->name[0]), cmp_names);
  for (int i = 0; i < s->n; ++i) {
    char p[700];
    snprintf(p, sizeof(p), "%s/%s", dir, s->name[i]);
    struct stat st;
    assert_int_equal(stat(p, &st), 0);
    if (S_ISREG(st.st_mode)) s->data[i] = read_all(p, &s->len[i]);
  }
}

static void snap_free(snapshot *s) {
  for (int i = 0; i < s->n; ++i)
    free(s->data[i]);
}

static int snap_equal(const snapshot *a, const snapshot *b) {
  if (a->n != b->n) return 0;
  for (int i = 0; i < a->n; ++i) {
    if (strcmp(a->name[i], b->name[i]) || a->len[i] != b->len[i] ||
        (a->data[i] == NULL) != (b->data[i] == NULL))
      return 0;
    if (a->data[i] && memcmp(a->data[i], b->data[i], (size_t)a->len[i])) return 0;
  }
  return 1;
}

static int leftovers(const char *sub) { return run_leftovers(g_dir, sub); }

static jaw_status run_into(const jaw_model *m, const char *out, jaw_error *err) {
  jaw_run_def rd = jaw_run_def_default();
  rd.out_dir = out;
  rd.plots = 1;
  jaw_run_summary *sum = malloc(sizeof(*sum));
  assert_non_null(sum);
  jaw_error_clear(err);
  jaw_status st = jaw_run(m, &rd, sum, err);
  free(sum);
  return st;
}

static void write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  fputs(text, f);
  assert_int_equal(fclose(f), 0);
}

/* Renames counted through the hook; the one numbered g_fail_at (1-based) fails with EIO,
 * or every one when g_fail_at is -1. */
static int g_renames, g_fail_at;
static int rename_fault(const char *from, const char *to) {
  (void)from, (void)to;
  ++g_renames;
  return g_fail_at == -1 || g_renames == g_fail_at ? EIO : 0;
}

/* The whole set, plots and pressure map included, replaces the previous result; a user's
 * file in the directory stays (the same file), a previous run's result that the new one
 * does not write goes. */
static void test_commit_whole_set(void **state) {
  (void)state;
  const char *out = at("whole");
  jaw_error err;
  assert_int_equal(run_into(g_long, out, &err), JAW_STATUS_OK);
  char notes[600], stale_map[600];
  snprintf(notes, sizeof(notes), "%s/notes.txt", out);
  snprintf(stale_map, sizeof(stale_map), "%s/pressure_old_9.0000s.ply", out);
  write_text(notes, "the user's own notes\n");
  write_text(stale_map, "a map of an older run\n");
  struct stat n0, n1;
  assert_int_equal(stat(notes, &n0), 0);
  assert_int_equal(run_into(g_short, out, &err), JAW_STATUS_OK);
  snapshot s;
  snap(out, &s);
  static const char *const want[] = {
      "contact_points.csv", "contacts.csv", "forces.svg",  "incisal_path.svg", "ligaments.csv",
      "muscles.csv",        "notes.txt",    "report.html", "summary.json",     "trace.csv"};
  int maps = 0, found = 0;
  for (int i = 0; i < s.n; ++i) {
    maps += strncmp(s.name[i], "pressure_", 9) == 0;
    for (size_t k = 0; k < sizeof(want) / sizeof(want[0]); ++k)
      found += strcmp(s.name[i], want[k]) == 0;
    assert_true(strcmp(s.name[i], "pressure_old_9.0000s.ply") != 0);
  }
  printf("committed: %d entries, %d pressure map(s)\n", s.n, maps);
  assert_int_equal(found, (int)(sizeof(want) / sizeof(want[0])));
  assert_true(maps >= 1);
  assert_int_equal(s.n, found + maps);
  assert_int_equal(stat(notes, &n1), 0);
  assert_true(n0.st_ino == n1.st_ino); /* the user's file itself, not a copy */
  assert_int_equal(leftovers("whole"), 0);
  snap_free(&s);
}

/* A failed exchange (and in the inner mode every single failed rename) leaves the previous
 * complete result, byte for byte, and nothing else. */
static void check_faults(const char *sub, int with_subdir) {
  const char *out = at(sub);
  jaw_error err;
  assert_int_equal(run_into(g_long, out, &err), JAW_STATUS_OK);
  if (with_subdir) { /* a directory of the user's: the commit moves files one by one */
    char p[600];
    snprintf(p, sizeof(p), "%s/mine", out);
    assert_int_equal(mkdir(p, 0755), 0);
  }
  snapshot before, after;
  snap(out, &before);
  jaw_result_dir_rename_fault = rename_fault;
  for (int k = 1; k <= (with_subdir ? 40 : 1); ++k) {
    g_renames = 0;
    g_fail_at = with_subdir ? k : -1;
    jaw_status st = run_into(g_short, out, &err);
    if (st == JAW_STATUS_OK) { /* k beyond this commit's renames: it succeeded */
      assert_true(with_subdir && g_renames < k);
      break;
    }
    assert_int_equal(st, JAW_STATUS_ERR_IO);
    assert_non_null(strstr(err.message, "cannot commit the results"));
    snap(out, &after);
    if (!snap_equal(&before, &after))
      fail_msg("%s: rename %d failed: the directory changed", sub, k);
    snap_free(&after);
    assert_int_equal(leftovers(sub), 0);
  }
  jaw_result_dir_rename_fault = NULL;
  /* and without a fault the new result goes in */
  assert_int_equal(run_into(g_short, out, &err), JAW_STATUS_OK);
  snap(out, &after);
  assert_false(snap_equal(&before, &after));
  snap_free(&after);
  snap_free(&before);
  assert_int_equal(leftovers(sub), 0);
}

static void test_failed_exchange(void **state) {
  (void)state;
  check_faults("exchange", 0);
}

static void test_failed_inner_renames(void **state) {
  (void)state;
  check_faults("inner", 1);
}

/* A full disk (a file-size limit: writes past it fail with EFBIG) stops the run at once
 * with an error naming the file and the reason (not after simulating to the end); the
 * previous result stays and nothing is left. */
static void test_full_disk(void **state) {
  (void)state;
  const char *out = at("full");
  jaw_error err;
  assert_int_equal(run_into(g_short, out, &err), JAW_STATUS_OK);
  snapshot before, after;
  snap(out, &before);
  const jaw_model *longer = longer_clench();
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    struct rlimit rl = {65536, 65536}; /* bytes: the muscles' CSV outgrows it within 0.1 s */
    setrlimit(RLIMIT_FSIZE, &rl);
    jaw_run_def rd = jaw_run_def_default();
    rd.out_dir = out;
    jaw_run_summary *sum = malloc(sizeof(*sum));
    jaw_error e;
    jaw_status st = jaw_run(longer, &rd, sum, &e);
    int ok = st == JAW_STATUS_ERR_IO && strstr(e.message, "File too large") &&
             strstr(e.message, ".csv") && sum->sim_time_s < 1.0;
    if (!ok)
      fprintf(stderr, "full disk: status %d at %.3f s: %s\n", (int)st, sum->sim_time_s, e.message);
    _exit(ok ? 0 : 1);
  }
  int status = 0;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  assert_true(WIFEXITED(status));
  assert_int_equal(WEXITSTATUS(status), 0);
  snap(out, &after);
  assert_true(snap_equal(&before, &after));
  assert_int_equal(leftovers("full"), 0);
  snap_free(&before);
  snap_free(&after);
}

/* A run killed outright (SIGKILL) leaves its staging directory; the previous result is
 * intact, and the next run into the directory removes the leftovers (and says so). */
static void test_killed_run(void **state) {
  (void)state;
  const char *out = at("killed");
  jaw_error err;
  assert_int_equal(run_into(g_short, out, &err), JAW_STATUS_OK);
  snapshot before, after;
  snap(out, &before);
  const jaw_model *longer = longer_clench();
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    jaw_error e;
    run_into(longer, out, &e);
    _exit(0);
  }
  const struct timespec tick = {0, 10000000};
  for (int i = 0; i < 3000 && leftovers("killed") == 0; ++i)
    nanosleep(&tick, NULL);
  nanosleep(&tick, NULL);
  assert_int_equal(kill(pid, SIGKILL), 0);
  int status;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  assert_true(leftovers("killed") > 0);
  snap(out, &after);
  assert_true(snap_equal(&before, &after));
  snap_free(&after);
  jaw_run_def rd = jaw_run_def_default();
  rd.out_dir = out;
  jaw_run_summary *sum = malloc(sizeof(*sum));
  assert_non_null(sum);
  assert_int_equal(jaw_run(g_short, &rd, sum, &err), JAW_STATUS_OK);
  int warned = 0;
  for (int i = 0; i < sum->warnings.count; ++i)
    warned += strstr(sum->warnings.msg[i], "an interrupted run left") != NULL;
  assert_int_equal(warned, 1);
  assert_int_equal(leftovers("killed"), 0);
  free(sum);
  snap_free(&before);
}

/* A process that died inside a commit is repaired by the next begin: between the two
 * renames of the fallback (the output directory renamed aside), and inside the inner
 * commit's file moves (with and without the marker that all previous files were moved). */
static void test_interrupted_commits(void **state) {
  (void)state;
  jaw_error err;
  pid_t dead = fork();
  assert_true(dead >= 0);
  if (dead == 0) _exit(0);
  int status;
  assert_int_equal(waitpid(dead, &status, 0), dead);
  /* fallback: D renamed to .D.old.<dead>, the staging directory not yet in place */
  const char *out = at("aside");
  assert_int_equal(run_into(g_short, out, &err), JAW_STATUS_OK);
  snapshot before, after;
  snap(out, &before);
  char aside[600];
  snprintf(aside, sizeof(aside), "%s/.aside.old.%ld", g_dir, (long)dead);
  assert_int_equal(rename(out, aside), 0);
  jaw_result_dir rd;
  assert_int_equal(jaw_result_dir_begin(&rd, out, &err), JAW_STATUS_OK);
  assert_int_equal(rd.restored, 1);
  jaw_result_dir_abort(&rd);
  snap(out, &after);
  assert_true(snap_equal(&before, &after));
  snap_free(&after);
  assert_int_equal(leftovers("aside"), 0);
  /* inner: previous files partly moved into D/.jawsim.old.<dead> (no marker), or all of them
   * (marker) and the new trace.csv already in D */
  for (int marker = 0; marker < 2; ++marker) {
    char old[700], p[800], q[800];
    snprintf(old, sizeof(old), "%s/.jawsim.old.%ld", out, (long)dead);
    assert_int_equal(mkdir(old, 0700), 0);
    for (int i = 0, moved = 0; i < before.n; ++i) /* two of them, or every one */
      if (jaw_result_name_is(before.name[i]) && (marker || moved < 2)) {
        snprintf(p, sizeof(p), "%s/%s", out, before.name[i]);
        snprintf(q, sizeof(q), "%s/%s", old, before.name[i]);
        assert_int_equal(rename(p, q), 0);
        ++moved;
      }
    if (marker) {
      snprintf(p, sizeof(p), "%s/.complete", old);
      write_text(p, "");
      snprintf(p, sizeof(p), "%s/trace.csv", out);
      write_text(p, "time_s\n0.5\n"); /* the new run's, partial */
    }
    assert_int_equal(jaw_result_dir_begin(&rd, out, &err), JAW_STATUS_OK);
    assert_int_equal(rd.restored, 1);
    jaw_result_dir_abort(&rd);
    snap(out, &after);
    if (!snap_equal(&before, &after)) fail_msg("inner commit (marker %d) not restored", marker);
    snap_free(&after);
    assert_int_equal(leftovers("aside"), 0);
  }
  snap_free(&before);
}

/* The output directory removed by someone else during the run: gone at the exchange, the
 * commit fails cleanly; gone before the commit, the complete result takes its place. */
static int g_vanish;
static int vanish_fault(const char *from, const char *to) {
  (void)from;
  if (!g_vanish++) rm_rf(to);
  return 0;
}

static void test_vanished_directory(void **state) {
  (void)state;
  const char *out = at("vanish");
  jaw_error err;
  assert_int_equal(run_into(g_long, out, &err), JAW_STATUS_OK);
  jaw_result_dir_rename_fault = vanish_fault;
  g_vanish = 0;
  jaw_status st = run_into(g_short, out, &err);
  jaw_result_dir_rename_fault = NULL;
  /* gone at the exchange: a clean error, nothing left */
  assert_int_equal(st, JAW_STATUS_ERR_IO);
  assert_non_null(strstr(err.message, "cannot commit the results"));
  assert_int_equal(leftovers("vanish"), 0);
  /* gone before the commit looks: the staged set becomes the directory */
  jaw_result_dir rd;
  assert_int_equal(jaw_result_dir_begin(&rd, out, &err), JAW_STATUS_OK);
  rm_rf(out);
  char staged[1300];
  snprintf(staged, sizeof(staged), "%s/summary.json", rd.stage);
  write_text(staged, "{}\n");
  assert_int_equal(jaw_result_dir_commit(&rd, &err), JAW_STATUS_OK);
  char p[600];
  snprintf(p, sizeof(p), "%s/summary.json", out);
  assert_true(file_exists(p));
  assert_int_equal(leftovers("vanish"), 0);
  assert_int_equal(run_into(g_short, out, &err), JAW_STATUS_OK);
  snapshot s;
  snap(out, &s);
  assert_true(s.n >= 9);
  snap_free(&s);
}

/* An output directory that cannot be made (under /proc, where not even root may create one)
 * or that is a regular file fails at once with a clean error, and the file stays as it was. */
static void test_unwritable_directory(void **state) {
  (void)state;
  jaw_error err;
  assert_int_equal(run_into(g_short, "/proc/jawsim_test_out", &err), JAW_STATUS_ERR_IO);
  assert_non_null(strstr(err.message, "cannot create output directory"));
  const char *file = at("a_file");
  write_text(file, "not a directory\n");
  assert_int_equal(run_into(g_short, file, &err), JAW_STATUS_ERR_IO);
  assert_non_null(strstr(err.message, "is not a directory"));
  long n = 0;
  char *text = read_all(file, &n);
  assert_non_null(text);
  assert_string_equal(text, "not a directory\n");
  free(text);
  assert_int_equal(leftovers("a_file"), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_commit_whole_set),     cmocka_unit_test(test_failed_exchange),
      cmocka_unit_test(test_failed_inner_renames), cmocka_unit_test(test_full_disk),
      cmocka_unit_test(test_killed_run),           cmocka_unit_test(test_interrupted_commits),
      cmocka_unit_test(test_vanished_directory),   cmocka_unit_test(test_unwritable_directory),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
