/* The analytic TMJ on the default anatomy with the default (implicit) contact
 * solver, where each joint constraint is a one-sided spring row of the
 * implicit solve: on the open/close task and the opening task each condyle
 * centre stays on its path (003's line, the phantom's profile, the ArtiSynth
 * and Wen cubics, 001's CG slope with its corner) within 0.05 mm while the
 * joint carries force, the joint only pushes, it lifts off when the mandible
 * is pulled away, and the medial wall stops medial condyle motion. In a held
 * clench the forces balance, a rigid joint sinks as its stiffness says (far
 * below 0.05 mm) and an exponential one follows seed 004's law. The same
 * tasks with Bullet's solver: test_sim_tmj_bullet.c. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "tmj_sim_util.h"

/* open_close.yaml: open, then the closers bring the teeth back together. */
static void test_open_close_line(void **state) {
  (void)state;
  check_task("oc_line", "open_close.yaml", "{kind: line, angle_deg: 30}", 1, SOLVER_IMPLICIT);
}

static void test_open_close_phantom(void **state) {
  (void)state;
  check_task("oc_phantom", "open_close.yaml", "{kind: phantom, name: CG}", 1, SOLVER_IMPLICIT);
}

static void test_open_close_artisynth(void **state) {
  (void)state;
  check_task("oc_artisynth", "open_close.yaml", "{kind: cubic, name: artisynth}", 1,
             SOLVER_IMPLICIT);
}

/* opening.yaml: maximal opening, over the corner of Eq. 4.1 and the Wen crest. */
static void test_opening_cg(void **state) {
  (void)state;
  check_task("open_cg", "opening.yaml", "{kind: slope_group, name: CG}", 0, SOLVER_IMPLICIT);
}

static void test_opening_wen(void **state) {
  (void)state;
  check_task("open_wen", "opening.yaml", "{kind: cubic, name: wen}", 0, SOLVER_IMPLICIT);
}

static void test_lift_off(void **state) {
  (void)state;
  check_lift_off(SOLVER_IMPLICIT);
}

static void test_medial_wall(void **state) {
  (void)state;
  check_medial_wall(SOLVER_IMPLICIT);
}

/* Force of a joint of law `t` at penetration d (mm), N. */
static double joint_law_N(const jaw_tmj_def *t, double stiffness_N_mm3, double d) {
  if (d <= 0) return 0;
  if (t->law == JAW_TMJ_LAW_EXPONENTIAL)
    return t->force_N * expm1(t->shape * d / t->at_depth_mm) / expm1(t->shape);
  return stiffness_N_mm3 * t->area_mm2 * d;
}

/* examples/clench.yaml with analytic joints of `law`: over the last 0.1 s (full activation,
 * held) the forces balance within 2 % and each joint's normal force is its law at the
 * condyle centre's penetration of the path within 3 %; returns the largest penetration and
 * the joints' mean force, N. */
static void check_clench(const char *law, double *max_pen, double *mean_force) {
  char extra[256], name[64];
  snprintf(extra, sizeof(extra),
           "tmj: {mode: analytic, path: {kind: phantom, name: CG}, medial_wall: true, law: %s}",
           law);
  snprintf(name, sizeof(name), "clench_%s", law);
  jaw_model *m = load_variant(name, "clench.yaml", extra);
  assert_int_equal(m->def.contact.solver, JAW_SOLVER_IMPLICIT);
  jaw_sim *s = NULL;
  jaw_error err;
  assert_int_equal(jaw_sim_create(m, NULL, &s, &err), JAW_OK);
  jaw_sim_state st;
  double worst_balance = 0, worst_law = 0, sum_f = 0;
  int n = 0;
  *max_pen = 0;
  while (jaw_sim_time(s) < m->def.sim.duration_s - 1e-9) {
    assert_int_equal(jaw_sim_step(s, &err), JAW_OK);
    if (jaw_sim_time(s) < m->def.sim.duration_s - 0.1) continue;
    jaw_sim_get_state(s, &st);
    const double *r = st.force_residual_N;
    double rel = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) / st.largest_force_N;
    if (rel > worst_balance) worst_balance = rel;
    for (int side = 0; side < 2; ++side) {
      double nrm[3], pen = -path_gap(m, side, &st, nrm);
      const double *F =
          st.contact[side == 0 ? JAW_CONTACT_TMJ_LEFT : JAW_CONTACT_TMJ_RIGHT].force_N;
      double fn = F[0] * nrm[0] + F[1] * nrm[1] + F[2] * nrm[2];
      double dev =
          fabs(fn - joint_law_N(&m->def.tmj[side], m->def.contact.rigid_stiffness_N_mm3, pen)) / fn;
      if (dev > worst_law) worst_law = dev;
      if (pen > *max_pen) *max_pen = pen;
      sum_f += fn;
      n++;
    }
  }
  *mean_force = sum_f / n;
  print_message("clench, %s joints: joint force %.1f N, penetration up to %.4f mm, force "
                "balance within %.3f %%, force vs law within %.3f %%\n",
                law, *mean_force, *max_pen, 100 * worst_balance, 100 * worst_law);
  assert_true(*mean_force > 100); /* a real clench loads the joints */
  assert_true(worst_balance <= 0.02);
  assert_true(worst_law <= 0.03);
  jaw_sim_destroy(s);
  jaw_model_destroy(m);
}

/* rigid (default): contact.rigid_stiffness_N_mm3 x area_mm2 holds the clench within 0.02 mm. */
static void test_clench_rigid(void **state) {
  (void)state;
  double pen, f;
  check_clench("rigid", &pen, &f);
  assert_true(pen > 0 && pen <= 0.02);
}

/* exponential: 004's condyle law (1000 N at 0.25 mm), so a few hundred N sink 0.1-0.2 mm. */
static void test_clench_exponential(void **state) {
  (void)state;
  double pen, f;
  check_clench("exponential", &pen, &f);
  assert_true(pen > 0.1 && pen < 0.25);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_open_close_line),      cmocka_unit_test(test_open_close_phantom),
      cmocka_unit_test(test_open_close_artisynth), cmocka_unit_test(test_opening_cg),
      cmocka_unit_test(test_opening_wen),          cmocka_unit_test(test_lift_off),
      cmocka_unit_test(test_medial_wall),          cmocka_unit_test(test_clench_rigid),
      cmocka_unit_test(test_clench_exponential),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
