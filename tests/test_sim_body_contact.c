/* Contact on a dynamic body other than the mandible, in a real Bullet world with meshes loaded
 * through assimp: a 10 g block dropped 3 mm onto a fixed plate comes to rest on it, the plate
 * carrying its weight through the block's own contact pair (implicit solver), while the
 * mandible (hung from the skull, no contact of its own) feels nothing of it. Such pairs are
 * refused with Bullet's solver, with regions or probes, and by the pose query. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "jawsim/jawsim.h"
#include "sim_util.h"

static char g_dir[256];

static int setup(void **state) {
  (void)state;
  return make_temp_dir(g_dir, "body-contact");
}

static int teardown(void **state) {
  (void)state;
  rm_rf(g_dir);
  return 0;
}

#define G_MM_S2 9810.0
#define BLOCK_KG 0.01

/* The model: skull with the plate, a 0.1 kg jaw on two ligaments (the mandible: the first
 * dynamic body), the block above the plate; `extra` appended. Returns the load status. */
static jaw_status load(const char *name, const char *extra, jaw_model **m, jaw_error *err) {
  char plate[300], block[300], path[300];
  snprintf(plate, sizeof(plate), "%s/plate.obj", g_dir);
  snprintf(block, sizeof(block), "%s/block.obj", g_dir);
  const double plo[3] = {-30, -30, -52}, phi[3] = {30, 30, -48};
  const double blo[3] = {-5, -5, -45}, bhi[3] = {5, 5, -35};
  assert_int_equal(write_aabb_obj(plate, plo, phi), 0);
  assert_int_equal(write_aabb_obj(block, blo, bhi), 0);
  snprintf(path, sizeof(path), "%s/%s.yaml", g_dir, name);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f,
          "name: %s\n"
          "simulation: {step_s: 0.001, substeps: 2, duration_s: 0.6, gravity_mm_s2: [0, 0, "
          "-%g]}\n"
          "bodies:\n"
          "  - name: skull\n"
          "    type: static\n"
          "    meshes: [{name: plate, file: %s, unit: mm}]\n"
          "  - name: jaw\n"
          "    type: dynamic\n"
          "    mass: {mass_kg: 0.1, com_mm: [0, 0, 40], inertia_kg_mm2: [100, 120, 140]}\n"
          "    damping: {linear_N_s_mm: 0.005, angular_N_mm_s_rad: 20}\n"
          "  - name: block\n"
          "    type: dynamic\n"
          "    meshes: [{name: block, file: %s, unit: mm}]\n"
          "    mass: {mesh: block, mass_kg: %g}\n"
          "ligaments:\n"
          "  - {name: jaw_l, origin: {body: skull, point_mm: [0, 20, 70]}, insertion: {body: jaw, "
          "point_mm: [0, 20, 40]}, stiffness_N_mm: 10, toe_mm: 0, damping_N_s_mm: 0.01}\n"
          "  - {name: jaw_r, origin: {body: skull, point_mm: [0, -20, 70]}, insertion: {body: "
          "jaw, point_mm: [0, -20, 40]}, stiffness_N_mm: 10, toe_mm: 0, damping_N_s_mm: 0.01}\n"
          "contact:\n"
          "  pairs:\n"
          "    - {name: block_on_plate, kind: other, moving: block, fixed: plate, law: "
          "foundation, stiffness_N_mm3: 40, damping_s: 0.01}\n"
          "%s",
          name, G_MM_S2, plate, block, BLOCK_KG, extra);
  assert_int_equal(fclose(f), 0);
  *m = NULL;
  jaw_error_clear(err);
  return jaw_model_load(path, m, err);
}

static void test_block_rests_on_plate(void **state) {
  (void)state;
  jaw_model *m = NULL;
  jaw_error err;
  if (load("drop", "", &m, &err) != JAW_STATUS_OK)
    fail_msg("%s:%d:%d: %s", err.file, err.line, err.column, err.message);
  assert_int_equal(m->num_dynamic, 2);
  assert_string_equal(m->bodies[m->dynamic[0]].def.name, "jaw");
  jaw_sim *s = NULL;
  assert_int_equal(jaw_sim_create(m, NULL, &s, &err), JAW_STATUS_OK);
  jaw_sim_state st;
  double min_z = INFINITY, max_pen = 0, t_touch = -1;
  long n = lround(m->def.sim.duration_s / m->def.sim.step_s);
  for (long k = 0; k < n; ++k) {
    if (jaw_sim_step(s, &err) != JAW_STATUS_OK) fail_msg("%s", err.message);
    jaw_sim_get_state(s, &st);
    const jaw_body_state *b = &st.other_bodies[0];
    min_z = fmin(min_z, b->position_mm[2]);
    max_pen = fmax(max_pen, st.max_penetration_mm);
    if (t_touch < 0 && b->contact_force_N[2] > 0) t_touch = st.time_s;
    /* the mandible carries none of it */
    for (int c = 0; c < JAW_CONTACT_KIND_COUNT; ++c)
      for (int i = 0; i < 3; ++i)
        assert_true(st.contact[c].force_N[i] == 0.0);
  }
  const jaw_body_state *b = &st.other_bodies[0];
  double w = BLOCK_KG * G_MM_S2 * 1e-3; /* N */
  double speed = sqrt(b->com_velocity_mm_s[0] * b->com_velocity_mm_s[0] +
                      b->com_velocity_mm_s[1] * b->com_velocity_mm_s[1] +
                      b->com_velocity_mm_s[2] * b->com_velocity_mm_s[2]);
  print_message("block: touches at %.4f s (free fall of 3 mm: %.4f s), rests %.4f mm lower, "
                "deepest penetration %.4f mm, plate pushes (%.3g, %.3g, %.6f) N against its "
                "weight %.6f N, speed %.3g mm/s, force balance %.3g N\n",
                t_touch, sqrt(2 * 3.0 / G_MM_S2), -b->position_mm[2], max_pen,
                b->contact_force_N[0], b->contact_force_N[1], b->contact_force_N[2], w, speed,
                fabs(b->force_residual_N[2]));
  /* it falls freely until the gap closes (within the speculative margin) */
  assert_true(fabs(t_touch - sqrt(2 * 3.0 / G_MM_S2)) < 0.004);
  /* and rests on the plate, its weight on the contact */
  assert_true(fabs(b->position_mm[2] + 3.0) < 0.05);
  assert_true(min_z > -3.1);
  assert_true(max_pen < 0.1);
  assert_true(fabs(b->contact_force_N[2] - w) < 1e-3 * w);
  assert_true(fabs(b->contact_force_N[0]) < 1e-6 && fabs(b->contact_force_N[1]) < 1e-6);
  assert_true(speed < 0.01);
  assert_true(fabs(b->force_residual_N[2]) < 1e-3 * w);
  /* upright: a flat face on a flat plate does not tip */
  assert_true(fabs(b->orientation[0]) > 1 - 1e-9);
  jaw_sim_destroy(s);
  jaw_model_destroy(m);
}

static void test_refused(void **state) {
  (void)state;
  jaw_model *m = NULL;
  jaw_error err;
  /* Bullet's solver */
  assert_int_equal(load("bullet", "  solver: bullet\n", &m, &err), JAW_STATUS_ERR_INVALID);
  print_message("%s\n", err.message);
  assert_non_null(strstr(err.message, "implicit"));
  assert_string_equal(err.key, "contact.solver");
  /* a force probe on it */
  assert_int_equal(load("probe",
                        "  probes:\n    - {name: p, pair: block_on_plate, landmark: b, "
                        "radius_mm: 20}\nlandmarks:\n  b: {body: block, point_mm: [0, 0, "
                        "-45]}\n",
                        &m, &err),
                   JAW_STATUS_ERR_INVALID);
  print_message("%s\n", err.message);
  assert_non_null(strstr(err.message, "probe 'p'"));
  /* a contact region on it */
  assert_int_equal(load("region",
                        "  regions:\n    - {name: r, pair: block_on_plate, landmark: b}\n"
                        "landmarks:\n  b: {body: block, point_mm: [0, 0, -45]}\n",
                        &m, &err),
                   JAW_STATUS_ERR_INVALID);
  print_message("%s\n", err.message);
  assert_non_null(strstr(err.message, "region 'r'"));
  assert_string_equal(err.key, "contact.regions.pair");
  /* the pose query poses the mandible alone */
  assert_int_equal(load("query", "", &m, &err), JAW_STATUS_OK);
  jaw_query *q = NULL;
  assert_int_equal(jaw_query_create(m, NULL, &q, &err), JAW_STATUS_ERR_INVALID);
  print_message("%s\n", err.message);
  assert_non_null(strstr(err.message, "block_on_plate"));
  assert_null(q);
  /* nor does a running simulation switch to Bullet's solver */
  jaw_sim *s = NULL;
  assert_int_equal(jaw_sim_create(m, NULL, &s, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_sim_set_solver(s, JAW_CONTACT_SOLVER_BULLET, &err), JAW_STATUS_ERR_INVALID);
  assert_int_equal(jaw_sim_get_solver(s), JAW_CONTACT_SOLVER_IMPLICIT);
  jaw_sim_destroy(s);
  jaw_model_destroy(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_block_rests_on_plate),
      cmocka_unit_test(test_refused),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
