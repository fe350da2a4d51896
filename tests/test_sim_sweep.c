/* Strength sweeps and force probes on the default anatomy: the bite force
 * scales with closer strength, sweep.csv has a row per run, and a probe that
 * covers a whole pair reads exactly the pair's force. The probe and progress cases share one
 * compiled model (its program holds the closers at 0.5 from 0.15 s on; the run is 0.05 s)
 * with coarser distance grids than the example's (1 mm cells): a probe is its pair's force
 * and a run reports its progress on any grid, and the model compiles at once. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "jawsim/jawsim.h"
#include "model_util.h"

static jaw_model_def *clench_def(const char *dir, double duration) {
  char path[512];
  snprintf(path, sizeof(path), "%s/clench.yaml", dir);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f,
          "include: %s/examples/jaw_default.yaml\n"
          "name: clench_test\n"
          "simulation: {step_s: 0.001, substeps: 2, duration_s: %g}\n"
          "contact:\n"
          "  probes:\n"
          "    - {name: all_teeth, pair: occlusion, landmark: incisal_point, radius_mm: 200}\n"
          "    - {name: molar_right, pair: occlusion, landmark: first_molar_right, radius_mm: 5}\n"
          "program:\n"
          "  - {target: closers, keyframes: [[0, 0], [0.15, 0.5], [%g, 0.5]]}\n",
          JAW_SOURCE_DIR, duration, duration);
  fclose(f);
  return test_load_def(path);
}

/* The clench of clench_def(0.2) run for 0.05 s, compiled on first use. */
static jaw_model *g_clench;

static const jaw_model *short_clench(void) {
  if (!g_clench) {
    char dir[] = "/tmp/jawsim-probe-XXXXXX";
    assert_non_null(mkdtemp(dir));
    jaw_model_def *def = clench_def(dir, 0.2);
    def->sim.duration_s = 0.05;
    def->contact.grid_cell_mm = 1.0;
    jaw_error err;
    assert_int_equal(jaw_model_compile(def, &g_clench, &err), JAW_STATUS_OK);
    jaw_model_def_destroy(def);
    rm_rf(dir);
  }
  return g_clench;
}

static int teardown(void **state) {
  (void)state;
  jaw_model_destroy(g_clench);
  return 0;
}

/* 0.3 s of stepping (past the model's duration: the program holds its last keyframe). */
static void test_probe_matches_pair(void **state) {
  (void)state;
  const jaw_model *m = short_clench();
  jaw_error err;
  jaw_sim *sim = NULL;
  assert_int_equal(jaw_sim_create(m, NULL, &sim, &err), JAW_STATUS_OK);
  jaw_sim_state s;
  double worst = 0, peak = 0;
  for (int i = 0; i < 300; ++i) {
    assert_int_equal(jaw_sim_step(sim, &err), JAW_STATUS_OK);
    jaw_sim_get_state(sim, &s);
    assert_int_equal(s.num_probes, 2);
    for (int k = 0; k < 3; ++k) {
      double d = fabs(s.probe_force_N[0][k] - s.contact[JAW_CONTACT_KIND_OCCLUSION].force_N[k]);
      if (d > worst) worst = d;
    }
    double f = fabs(s.contact[JAW_CONTACT_KIND_OCCLUSION].force_N[2]);
    if (f > peak) peak = f;
  }
  print_message("probe vs pair: worst difference %.3g N, peak occlusal %.1f N\n", worst, peak);
  assert_true(peak > 50);
  assert_true(worst < 1e-6 * peak);
  jaw_sim_destroy(sim);
}

/* Progress reports of a sweep: runs done of all runs, with the wall time. */
typedef struct progress_log {
  int calls;
  double done[4], total[4], wall[4];
  jaw_progress_unit unit[4];
} progress_log;

static void log_progress(void *user, double done, double total, jaw_progress_unit unit,
                         double wall_s) {
  progress_log *l = user;
  if (l->calls < 4) {
    l->done[l->calls] = done, l->total[l->calls] = total, l->wall[l->calls] = wall_s;
    l->unit[l->calls] = unit;
  }
  l->calls++;
}

/* A run reports simulated seconds of its duration, the last report at the end. */
typedef struct seconds_log {
  int calls, bad_unit, backwards;
  double last_done, last_total;
} seconds_log;

static void log_seconds(void *user, double done, double total, jaw_progress_unit unit,
                        double wall_s) {
  seconds_log *l = user;
  (void)wall_s;
  l->bad_unit += unit != JAW_PROGRESS_UNIT_SECONDS;
  l->backwards += done < l->last_done;
  l->last_done = done;
  l->last_total = total;
  l->calls++;
}

static void test_run_progress(void **state) {
  (void)state;
  const jaw_model *m = short_clench();
  jaw_error err;
  seconds_log slog = {0};
  jaw_run_def rd = jaw_run_def_default();
  rd.write_files = 0;
  rd.progress = log_seconds;
  rd.progress_user = &slog;
  jaw_run_summary sum;
  assert_int_equal(jaw_run(m, &rd, &sum, &err), JAW_STATUS_OK);
  assert_int_equal(slog.calls, 50); /* 50 output steps, fewer than 100: every step */
  assert_int_equal(slog.bad_unit, 0);
  assert_int_equal(slog.backwards, 0);
  assert_float_equal(slog.last_done, 0.05, 1e-9);
  assert_true(slog.last_total == 0.05);
}

static void test_bite_force_sweep(void **state) {
  (void)state;
  char dir[] = "/tmp/jawsim-sweep-XXXXXX";
  assert_non_null(mkdtemp(dir));
  jaw_model_def *def = clench_def(dir, 0.3);
  char out[600];
  snprintf(out, sizeof(out), "%s/out", dir);
  jaw_sweep_def sw = jaw_sweep_def_default();
  sw.target = "closers";
  sw.num_factors = 2;
  sw.factors[0] = 1.0;
  sw.factors[1] = 0.5;
  sw.out_dir = out;
  progress_log plog = {0};
  sw.progress = log_progress;
  sw.progress_user = &plog;
  jaw_run_summary sum[2];
  jaw_error err;
  jaw_status st = jaw_sweep_strength(def, &sw, sum, &err);
  if (st != JAW_STATUS_OK) print_error("%s\n", err.message);
  assert_int_equal(st, JAW_STATUS_OK);
  /* one report per run, counted in runs, wall time since the sweep began */
  assert_int_equal(plog.calls, 2);
  for (int k = 0; k < 2; ++k)
    assert_true(plog.unit[k] == JAW_PROGRESS_UNIT_RUNS && plog.done[k] == k + 1 &&
                plog.total[k] == 2 && plog.wall[k] > 0);
  assert_true(plog.wall[1] >= plog.wall[0]);
  double ratio = sum[1].peak_occlusal_force_N / sum[0].peak_occlusal_force_N;
  print_message("bite force %.1f N at 100 %%, %.1f N at 50 %% (ratio %.3f)\n",
                sum[0].peak_occlusal_force_N, sum[1].peak_occlusal_force_N, ratio);
  assert_true(ratio > 0.45 && ratio < 0.55);
  char p[700];
  snprintf(p, sizeof(p), "%s/sweep.csv", out);
  char *csv = read_all(p, NULL);
  assert_non_null(csv);
  int lines = 0;
  for (char *c = csv; *c; ++c)
    lines += *c == '\n';
  assert_int_equal(lines, 3);
  assert_non_null(strstr(csv, "strength_factor,max_opening_mm"));
  assert_non_null(strstr(csv, "peak_all_teeth_N"));
  free(csv);
  snprintf(p, sizeof(p), "%s/run_2/summary.json", out);
  assert_true(file_exists(p));
  /* an unknown target is refused before anything runs */
  sw.target = "no_such_group";
  assert_int_equal(jaw_sweep_strength(def, &sw, NULL, &err), JAW_STATUS_ERR_INVALID);
  jaw_model_def_destroy(def);
  rm_rf(dir);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_probe_matches_pair),
      cmocka_unit_test(test_run_progress),
      cmocka_unit_test(test_bite_force_sweep),
  };
  return cmocka_run_group_tests(tests, NULL, teardown);
}
