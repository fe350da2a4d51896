/* A symmetric bilateral activation on the default anatomy keeps the incisal
 * point on the midline: lateral drift below 0.1 mm over 1 s, for a clench
 * and for a digastric opening (one compiled model, the muscles driven by excitation
 * overrides). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "jawsim/jawsim.h"
#include "sim_util.h"

/* The default anatomy (no program) with a 1 s run, compiled once for the file. */
static jaw_model *g_model;

static const jaw_model *model(void) {
  if (!g_model) {
    char dir[] = "/tmp/jawsim-sym-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[512];
    snprintf(path, sizeof(path), "%s/sym.yaml", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f,
            "include: %s/examples/jaw_default.yaml\n"
            "name: symmetric\n"
            "simulation: {step_s: 0.001, substeps: 2, duration_s: 1.0}\n",
            JAW_SOURCE_DIR);
    fclose(f);
    jaw_error err;
    assert_int_equal(jaw_model_load(path, &g_model, &err), JAW_STATUS_OK);
    rm_rf(dir);
  }
  return g_model;
}

static int teardown(void **state) {
  (void)state;
  jaw_model_destroy(g_model);
  return 0;
}

/* The group `target` excited from 0 at t = 0 to `excitation` at 0.2 s, then held (excitation
 * overrides, set before each step for its middle), every other muscle at rest, for 1 s; the
 * largest lateral drift of the incisal point, mm. */
static double max_drift(const char *target, double excitation) {
  const jaw_model *m = model();
  int g = jaw_model_find_group(m, target);
  assert_true(g >= 0);
  jaw_sim_def sd = jaw_sim_def_default();
  sd.use_program = 0;
  jaw_sim *sim = NULL;
  jaw_error err;
  assert_int_equal(jaw_sim_create(m, &sd, &sim, &err), JAW_STATUS_OK);
  jaw_sim_state s0, s;
  jaw_sim_get_state(sim, &s0);
  double drift = 0, open = 0, h = m->def.sim.step_s;
  for (int i = 0; i < 1000; ++i) {
    double t = (i + 0.5) * h, e = excitation * (t >= 0.2 ? 1.0 : t / 0.2);
    for (int k = 0; k < m->def.num_muscles; ++k)
      if (m->group_muscles[g][k])
        assert_int_equal(jaw_sim_set_excitation(sim, k, JAW_EXCITATION_MODE_REPLACE, e, &err),
                         JAW_STATUS_OK);
    assert_int_equal(jaw_sim_step(sim, &err), JAW_STATUS_OK);
    jaw_sim_get_state(sim, &s);
    double d = fabs(s.incisal_mm[1] - s0.incisal_mm[1]);
    if (d > drift) drift = d;
    double o = fabs(s.incisal_mm[2] - s0.incisal_mm[2]);
    if (o > open) open = o;
  }
  print_message("%s at %.2f: lateral drift %.4f mm (vertical excursion %.2f mm)\n", target,
                excitation, drift, open);
  jaw_sim_destroy(sim);
  return drift;
}

static void test_clench(void **state) {
  (void)state;
  assert_true(max_drift("closers", 0.3) < 0.1);
}

static void test_digastric_opening(void **state) {
  (void)state;
  assert_true(max_drift("digastrics", 0.5) < 0.1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_clench),
      cmocka_unit_test(test_digastric_opening),
  };
  return cmocka_run_group_tests(tests, NULL, teardown);
}
