/* Force balance at static equilibrium on the default anatomy (examples/clench.yaml): the
 * muscle forces, gravity and the reported TMJ and occlusal contact forces sum to zero
 * within 2 % of the largest force, while the teeth and joints stay within 0.3 mm of
 * penetration. The sum is formed here from the separately reported parts (muscle reaction
 * on the skull, each contact kind, the body's weight) and must agree with the simulation's
 * own force_residual_N. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "core/units.h"
#include "jawsim/jawsim.h"
#include "sim_util.h"

/* examples/clench.yaml, compiled once for the file (on first use). */
static jaw_model *g_clench;

static const jaw_model *clench(void) {
  jaw_error err;
  if (!g_clench)
    assert_int_equal(jaw_model_load(JAW_SOURCE_DIR "/examples/clench.yaml", &g_clench, &err),
                     JAW_STATUS_OK);
  return g_clench;
}

static int teardown(void **state) {
  (void)state;
  jaw_model_destroy(g_clench);
  return 0;
}

static void test_clench_balance(void **state) {
  (void)state;
  const jaw_model *m = clench();
  jaw_error err;
  const double mass = m->bodies[m->dynamic_body].mass.mass_kg;
  const double *g = m->def.sim.gravity_mm_s2;
  jaw_sim *sim = NULL;
  assert_int_equal(jaw_sim_create(m, NULL, &sim, &err), JAW_STATUS_OK);
  jaw_sim_state s;
  double worst = 0, sum_rel = 0, max_pen = 0, occl = 0, tmj = 0;
  int n = 0, steps = (int)floor(m->def.sim.duration_s / m->def.sim.step_s + 0.5);
  for (int i = 0; i < steps; ++i) {
    assert_int_equal(jaw_sim_step(sim, &err), JAW_STATUS_OK);
    jaw_sim_get_state(sim, &s);
    if (s.max_penetration_mm > max_pen) max_pen = s.max_penetration_mm;
    if (s.time_s < m->def.sim.duration_s - 0.1) continue; /* hold at full activation */
    double r[3], largest = JAW_N_PER_MN * mass * sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    for (int k = 0; k < 3; ++k)
      r[k] = -s.skull_reaction_N[k] + JAW_N_PER_MN * mass * g[k];
    for (int c = 0; c < 4; ++c) {
      double f2 = 0;
      for (int k = 0; k < 3; ++k) {
        r[k] += s.contact[c].force_N[k];
        f2 += s.contact[c].force_N[k] * s.contact[c].force_N[k];
      }
      if (sqrt(f2) > largest) largest = sqrt(f2);
    }
    for (int k = 0; k < 3; ++k) /* the simulation's own sum agrees */
      assert_float_equal(r[k], s.force_residual_N[k], 1e-6 * (1.0 + largest));
    double rel = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) / largest;
    if (rel > worst) worst = rel;
    sum_rel += rel;
    n++;
    occl = fabs(s.contact[JAW_CONTACT_KIND_OCCLUSION].force_N[2]);
    tmj = fabs(s.contact[JAW_CONTACT_KIND_TMJ_LEFT].force_N[2]) +
          fabs(s.contact[JAW_CONTACT_KIND_TMJ_RIGHT].force_N[2]);
  }
  print_message("clench hold (last 0.1 s, %d steps): force residual max %.3f %% mean %.3f %% of "
                "the largest force; occlusal %.1f N, TMJ %.1f N, max penetration %.4f mm\n",
                n, 100 * worst, 100 * sum_rel / n, occl, tmj, max_pen);
  assert_true(n > 50);
  assert_true(occl > 100.0 && tmj > 100.0); /* a real clench, loaded teeth and joints */
  assert_true(worst <= 0.02);
  assert_true(max_pen <= 0.3);
  jaw_sim_destroy(sim);
}

/* The CLI summary reports the residual of the last substep next to the penetration. */
static void test_clench_summary(void **state) {
  (void)state;
  char dir[] = "/tmp/jawsim-fb-XXXXXX";
  assert_non_null(mkdtemp(dir));
  const jaw_model *m = clench();
  jaw_error err;
  jaw_run_def rd = jaw_run_def_default();
  rd.out_dir = dir;
  rd.write_files = 1;
  jaw_run_summary sum;
  assert_int_equal(jaw_run(m, &rd, &sum, &err), JAW_STATUS_OK);
  char path[600];
  snprintf(path, sizeof(path), "%s/summary.json", dir);
  char *json = read_all(path, NULL);
  assert_non_null(json);
  double rel = json_number(json, "relative"), pen = json_number(json, "max_penetration_mm");
  print_message("summary.json: force_balance.relative %.5f, max_penetration_mm %.4f\n", rel, pen);
  assert_true(strstr(json, "\"force_balance\"") != NULL);
  assert_true(rel >= 0 && rel <= 0.02);
  assert_true(pen >= 0 && pen <= 0.3);
  assert_float_equal(rel, sum.final_force_balance, 1e-6);
  free(json);
  rm_rf(dir);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_clench_balance),
      cmocka_unit_test(test_clench_summary),
  };
  return cmocka_run_group_tests(tests, NULL, teardown);
}
