/* The public C API alone: generate the phantom, build a model in code (no
 * YAML), simulate it and read results; excitation overrides that add to,
 * replace and release the activation program. Includes only <jawsim/jawsim.h>. One model,
 * compiled once for the file, serves both cases (the first runs it without its program). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <jawsim/jawsim.h>

static char g_dir[64];

static void add_mesh(jaw_body_def *b, const char *name) {
  jaw_mesh_ref_def *r = &b->meshes[b->num_meshes++];
  snprintf(r->name, sizeof(r->name), "%s", name);
  snprintf(r->path, sizeof(r->path), "%s/%s.ply", g_dir, name);
  r->unit = JAW_LENGTH_UNIT_MM;
}

/* The phantom anatomy (15k triangles) in a temporary directory, for every test. */
static int setup_phantom(void **state) {
  (void)state;
  snprintf(g_dir, sizeof(g_dir), "/tmp/jawsim-api-XXXXXX");
  if (!mkdtemp(g_dir)) return -1;
  jaw_error err;
  jaw_phantom_def pd = jaw_phantom_def_default();
  pd.triangles = 15000;
  jaw_phantom ph;
  memset(&ph, 0, sizeof(ph));
  jaw_status st = jaw_phantom_generate(&pd, &ph, &err);
  if (st == JAW_STATUS_OK) st = jaw_phantom_write(&ph, g_dir, &err);
  jaw_phantom_destroy(&ph);
  return st == JAW_STATUS_OK ? 0 : -1;
}

static jaw_model *g_model; /* compile_api_model(), on first use */

static int teardown_phantom(void **state) {
  (void)state;
  jaw_model_destroy(g_model);
  char cmd[128];
  snprintf(cmd, sizeof(cmd), "rm -rf %s", g_dir);
  return system(cmd) == 0 ? 0 : -1;
}

/* Skull and mandible of the phantom, the three landmarks, a pair of anterior temporales and
 * the two TMJ and the occlusal contact pairs, built in code; the right temporalis (muscle 0)
 * has a constant excitation 0.3 from the activation program. */
static jaw_model *compile_api_model(void) {
  jaw_error err;
  jaw_error_clear(&err);
  jaw_model_def *def = NULL;
  assert_int_equal(jaw_model_def_create(&def, NULL), JAW_STATUS_OK);
  snprintf(def->name, sizeof(def->name), "api_test");
  jaw_body_def *skull = &def->bodies[def->num_bodies++];
  *skull = jaw_body_def_default();
  snprintf(skull->name, sizeof(skull->name), "skull");
  skull->type = JAW_BODY_TYPE_STATIC;
  add_mesh(skull, "upper_teeth");
  add_mesh(skull, "fossa_left");
  add_mesh(skull, "fossa_right");
  jaw_body_def *mand = &def->bodies[def->num_bodies++];
  *mand = jaw_body_def_default();
  snprintf(mand->name, sizeof(mand->name), "mandible");
  mand->type = JAW_BODY_TYPE_DYNAMIC;
  add_mesh(mand, "mandible");
  add_mesh(mand, "lower_teeth");
  snprintf(mand->mass_mesh, sizeof(mand->mass_mesh), "mandible");
  mand->mass_kg = 0.1;
  const char *lm_names[3] = {"incisal_point", "condyle_left", "condyle_right"};
  const double lm_pts[3][3] = {{84.058, 0, -42.117}, {0, 45.425, 0}, {0, -45.425, 0}};
  for (int i = 0; i < 3; ++i) {
    jaw_landmark_def *l = &def->landmarks[def->num_landmarks++];
    snprintf(l->name, sizeof(l->name), "%s", lm_names[i]);
    snprintf(l->body, sizeof(l->body), "mandible");
    memcpy(l->point_mm, lm_pts[i], sizeof(l->point_mm));
  }
  /* one pair of elevators: anterior temporalis (the UBC jaw thesis points, Peck parameters) */
  for (int side = 0; side < 2; ++side) {
    jaw_muscle_def *m = &def->muscles[def->num_muscles++];
    *m = jaw_muscle_def_default();
    double s = side ? 1 : -1;
    snprintf(m->name, sizeof(m->name), "%s_anterior_temporalis", side ? "left" : "right");
    snprintf(m->side, sizeof(m->side), "%s", side ? "left" : "right");
    m->hill.max_force_N = 158.0;
    m->hill.opt_length_mm = 75.54;
    m->hill.max_length_mm = 95.92;
    m->hill.tendon_ratio = 0.50;
    m->num_fibres = 2;
    snprintf(m->origin.body, sizeof(m->origin.body), "skull");
    m->origin.num_points = 2;
    double o[2][3] = {{37.0, 48.5 * s, 41.6}, {49.0, 48.5 * s, 41.6}};
    memcpy(m->origin.points_mm, o, sizeof(o));
    snprintf(m->insertion.body, sizeof(m->insertion.body), "mandible");
    m->insertion.num_points = 2;
    double in[2][3] = {{27.8, 37.4 * s, -37.1}, {30.2, 37.4 * s, -25.3}};
    memcpy(m->insertion.points_mm, in, sizeof(in));
  }
  const char *pair_names[3] = {"tmj_left", "tmj_right", "occlusion"};
  const char *moving[3] = {"mandible", "mandible", "lower_teeth"};
  const char *fixed[3] = {"fossa_left", "fossa_right", "upper_teeth"};
  const char *region[3] = {"condyle_left", "condyle_right", ""};
  jaw_contact_kind kinds[3] = {JAW_CONTACT_KIND_TMJ_LEFT, JAW_CONTACT_KIND_TMJ_RIGHT,
                               JAW_CONTACT_KIND_OCCLUSION};
  for (int i = 0; i < 3; ++i) {
    jaw_contact_def *c = &def->contacts[def->num_contacts++];
    *c = jaw_contact_def_default();
    snprintf(c->name, sizeof(c->name), "%s", pair_names[i]);
    c->kind = kinds[i];
    snprintf(c->moving_mesh, sizeof(c->moving_mesh), "%s", moving[i]);
    snprintf(c->fixed_mesh, sizeof(c->fixed_mesh), "%s", fixed[i]);
    snprintf(c->region_landmark, sizeof(c->region_landmark), "%s", region[i]);
    c->region_radius_mm = region[i][0] ? 12 : 0;
  }
  def->sim.duration_s = 0.3;
  jaw_channel_def *ch = &def->channels[def->num_channels++];
  *ch = jaw_channel_def_default();
  snprintf(ch->target, sizeof(ch->target), "right_anterior_temporalis");
  ch->kind = JAW_CHANNEL_KIND_KEYFRAMES;
  ch->num_points = 2;
  ch->points[0][0] = 0, ch->points[0][1] = 0.3;
  ch->points[1][0] = 10, ch->points[1][1] = 0.3;

  jaw_model *model = NULL;
  jaw_status st = jaw_model_compile(def, &model, &err);
  if (st != JAW_STATUS_OK) print_error("%s\n", err.message);
  assert_int_equal(st, JAW_STATUS_OK);
  jaw_model_def_destroy(def);
  return model;
}

/* The model of both cases: compile_api_model(), compiled on first use. */
static const jaw_model *api_model(void) {
  if (!g_model) g_model = compile_api_model();
  return g_model;
}

static void test_build_and_step(void **state) {
  (void)state;
  jaw_error err;
  const jaw_model *model = api_model();
  jaw_status st;
  assert_int_equal(model->num_fibres, 4);
  assert_true(model->bodies[model->dynamic_body].mass.mass_kg > 0.099);

  jaw_sim_def sd = jaw_sim_def_default();
  sd.use_program = 0; /* the overrides below alone */
  jaw_sim *sim = NULL;
  assert_int_equal(jaw_sim_create(model, &sd, &sim, &err), JAW_STATUS_OK);
  /* clench with the temporales: the teeth meet and carry the load */
  assert_int_equal(jaw_sim_set_excitation(sim, 0, JAW_EXCITATION_MODE_REPLACE, 0.2, NULL),
                   JAW_STATUS_OK);
  assert_int_equal(jaw_sim_set_excitation(sim, 1, JAW_EXCITATION_MODE_REPLACE, 0.2, NULL),
                   JAW_STATUS_OK);
  for (int i = 0; i < 300; ++i) {
    st = jaw_sim_step(sim, &err);
    if (getenv("JAW_TRACE")) {
      jaw_sim_state t;
      jaw_sim_get_state(sim, &t);
      print_message("%d inc %.3f %.3f %.3f  cl %.3f %.3f  v %.1f %.1f %.1f w %.1f %.1f %.1f occl "
                    "%d tl %d tr %d pen %.3f\n",
                    i, t.incisal_mm[0], t.incisal_mm[1], t.incisal_mm[2], t.condyle_left_mm[0],
                    t.condyle_left_mm[2], t.velocity_mm_s[0], t.velocity_mm_s[1],
                    t.velocity_mm_s[2], t.angular_velocity_deg_s[0], t.angular_velocity_deg_s[1],
                    t.angular_velocity_deg_s[2], t.contact[2].count, t.contact[0].count,
                    t.contact[1].count, t.max_penetration_mm);
    }
    if (st != JAW_STATUS_OK) print_error("step %d: %s\n", i, err.message);
    assert_int_equal(st, JAW_STATUS_OK);
  }
  jaw_sim_state s;
  jaw_sim_get_state(sim, &s);
  assert_true(fabs(s.time_s - 0.3) < 1e-9);
  jaw_muscle_probe mp[2];
  assert_int_equal(jaw_sim_get_muscles(sim, mp, 2), 2);
  /* array getters copy at most `cap` entries and return how many there are */
  jaw_muscle_probe first = {0};
  assert_int_equal(jaw_sim_get_muscles(sim, &first, 1), 2);
  assert_memory_equal(&first, &mp[0], sizeof(first));
  assert_int_equal(jaw_sim_get_muscles(sim, NULL, 0), 2);
  assert_int_equal(jaw_sim_get_ligaments(sim, NULL, 0), 0);
  assert_int_equal(jaw_sim_get_boluses(sim, NULL, 0), 0);
  assert_int_equal(jaw_sim_get_loads(sim, NULL, 0), 0);
  jaw_warnings w;
  int nw = jaw_sim_get_warnings(sim, &w);
  assert_int_equal(nw, w.count);
  assert_int_equal(jaw_sim_get_warnings(sim, NULL), nw);
  double occl = sqrt(s.contact[JAW_CONTACT_KIND_OCCLUSION].force_N[0] *
                         s.contact[JAW_CONTACT_KIND_OCCLUSION].force_N[0] +
                     s.contact[JAW_CONTACT_KIND_OCCLUSION].force_N[1] *
                         s.contact[JAW_CONTACT_KIND_OCCLUSION].force_N[1] +
                     s.contact[JAW_CONTACT_KIND_OCCLUSION].force_N[2] *
                         s.contact[JAW_CONTACT_KIND_OCCLUSION].force_N[2]);
  print_message("api: temporalis forces %.2f / %.2f N, occlusal force %.2f N (%d points), "
                "penetration %.4f mm, reaction z %.2f N\n",
                mp[0].force_N, mp[1].force_N, occl, s.contact[JAW_CONTACT_KIND_OCCLUSION].count,
                s.max_penetration_mm, s.skull_reaction_N[2]);
  assert_true(mp[0].force_N > 5 && mp[1].force_N > 5);
  /* first-order activation dynamics (10 ms) have converged after 0.3 s */
  assert_float_equal(mp[0].activation, 0.2, 1e-9);
  assert_true(occl > 5);
  /* teeth push the mandible down, so the occlusal force on it points down */
  assert_true(s.contact[JAW_CONTACT_KIND_OCCLUSION].force_N[2] < 0);
  assert_true(s.max_penetration_mm < 0.3);
  /* the skull takes the muscles' reaction: downward pull on the origins */
  assert_true(s.skull_reaction_N[2] < 0);
  jaw_sim_destroy(sim);
}

/* Excitations of both muscles after one more output step. */
static void step_excitations(jaw_sim *sim, double e[2]) {
  jaw_error err;
  assert_int_equal(jaw_sim_step(sim, &err), JAW_STATUS_OK);
  jaw_muscle_probe mp[2];
  assert_int_equal(jaw_sim_get_muscles(sim, mp, 2), 2);
  e[0] = mp[0].excitation;
  e[1] = mp[1].excitation;
}

/* An override adds to the program's excitation (clamped to [0, 1]), replaces it, or is
 * released back to it; JAW_ALL_MUSCLES is every muscle (-1, a failed lookup, is refused); save and
 * restore keep overrides, reset releases them; bad arguments change nothing. */
static void test_excitation_override(void **state) {
  (void)state;
  const jaw_model *model = api_model();
  jaw_sim *sim = NULL;
  jaw_error err;
  assert_int_equal(jaw_sim_create(model, NULL, &sim, &err), JAW_STATUS_OK);
  const jaw_excitation_mode ADD = JAW_EXCITATION_MODE_ADD, REPLACE = JAW_EXCITATION_MODE_REPLACE,
                            RELEASE = JAW_EXCITATION_MODE_RELEASE;
  double e[2];
  step_excitations(sim, e); /* the program alone: 0.3 and nothing */
  assert_true(e[0] == 0.3 && e[1] == 0.0);

  assert_int_equal(jaw_sim_set_excitation(sim, 0, ADD, 0.2, &err), JAW_STATUS_OK);
  step_excitations(sim, e);
  assert_float_equal(e[0], 0.5, 1e-15);
  assert_true(e[1] == 0.0);
  assert_int_equal(jaw_sim_set_excitation(sim, 0, ADD, 0.9, &err), JAW_STATUS_OK);
  step_excitations(sim, e);
  assert_true(e[0] == 1.0); /* 1.2, clamped */
  assert_int_equal(jaw_sim_set_excitation(sim, 0, ADD, -0.5, &err), JAW_STATUS_OK);
  step_excitations(sim, e);
  assert_true(e[0] == 0.0); /* -0.2, clamped */

  assert_int_equal(jaw_sim_set_excitation(sim, 0, REPLACE, 0.1, &err), JAW_STATUS_OK);
  step_excitations(sim, e);
  assert_true(e[0] == 0.1);
  assert_int_equal(jaw_sim_set_excitation(sim, 1, REPLACE, 1.7, &err), JAW_STATUS_OK);
  step_excitations(sim, e);
  assert_true(e[0] == 0.1 && e[1] == 1.0);

  assert_int_equal(jaw_sim_set_excitation(sim, 0, RELEASE, 0, &err), JAW_STATUS_OK);
  step_excitations(sim, e);
  assert_true(e[0] == 0.3 && e[1] == 1.0);

  /* every muscle at once */
  assert_int_equal(jaw_sim_set_excitation(sim, JAW_ALL_MUSCLES, ADD, 0.25, &err), JAW_STATUS_OK);
  step_excitations(sim, e);
  assert_float_equal(e[0], 0.55, 1e-15);
  assert_true(e[1] == 0.25);
  assert_int_equal(jaw_sim_set_excitation(sim, JAW_ALL_MUSCLES, RELEASE, NAN, &err), JAW_STATUS_OK);
  step_excitations(sim, e);
  assert_true(e[0] == 0.3 && e[1] == 0.0);

  /* bad arguments are refused and change nothing */
  assert_int_equal(jaw_sim_set_excitation(sim, 1, REPLACE, 0.6, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_sim_set_excitation(sim, 2, ADD, 0.1, &err), JAW_STATUS_ERR_INVALID);
  assert_string_equal(err.key, "muscle");
  assert_int_equal(err.index, 2);
  assert_int_equal(jaw_sim_set_excitation(sim, -1, ADD, 0.1, &err), JAW_STATUS_ERR_INVALID);
  assert_int_equal(
      jaw_sim_set_excitation(sim, jaw_model_find_muscle(model, "nobody"), ADD, 0.1, &err),
      JAW_STATUS_ERR_INVALID);
  assert_int_equal(jaw_sim_set_excitation(sim, 1, JAW_EXCITATION_MODE_COUNT, 0.1, &err),
                   JAW_STATUS_ERR_INVALID);
  assert_string_equal(err.key, "mode");
  assert_int_equal(jaw_sim_set_excitation(sim, 1, ADD, NAN, &err), JAW_STATUS_ERR_INVALID);
  assert_string_equal(err.key, "value");
  assert_int_equal(jaw_sim_set_excitation(sim, 1, REPLACE, INFINITY, &err), JAW_STATUS_ERR_INVALID);
  step_excitations(sim, e);
  assert_true(e[0] == 0.3 && e[1] == 0.6);

  /* a saved state holds the overrides; reset releases them */
  size_t n = jaw_sim_save_size(sim);
  void *buf = malloc(n);
  assert_non_null(buf);
  assert_int_equal(jaw_sim_save(sim, buf, n, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_sim_set_excitation(sim, JAW_ALL_MUSCLES, RELEASE, 0, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_sim_restore(sim, buf, n, &err), JAW_STATUS_OK);
  step_excitations(sim, e);
  assert_true(e[0] == 0.3 && e[1] == 0.6);
  jaw_sim_reset(sim);
  step_excitations(sim, e);
  assert_true(e[0] == 0.3 && e[1] == 0.0);
  free(buf);

  /* without the program an override is the whole excitation */
  jaw_sim_def sd = jaw_sim_def_default();
  sd.use_program = 0;
  jaw_sim *bare = NULL;
  assert_int_equal(jaw_sim_create(model, &sd, &bare, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_sim_set_excitation(bare, 0, ADD, 0.4, &err), JAW_STATUS_OK);
  step_excitations(bare, e);
  assert_true(e[0] == 0.4 && e[1] == 0.0);
  jaw_sim_destroy(bare);
  jaw_sim_destroy(sim);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_build_and_step),
      cmocka_unit_test(test_excitation_override),
  };
  return cmocka_run_group_tests(tests, setup_phantom, teardown_phantom);
}
