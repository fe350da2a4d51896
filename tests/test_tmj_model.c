/* Tests of the `tmj:` section of model files and its compilation: both-side
 * keys with per-side overrides, path kinds and presets, errors with their
 * lines and keys, generated fossae replacing the joint's fixed mesh, and the
 * analytic joints switching their mesh pairs off. Model files are written to
 * a temporary directory and include the project's default model. */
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
#include "model/contact_data.h"
#include "sim_util.h"

static char g_dir[256];

static int setup(void **state) {
  (void)state;
  snprintf(g_dir, sizeof(g_dir), "/tmp/jaw_tmj_model_XXXXXX");
  return mkdtemp(g_dir) ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  rm_rf(g_dir);
  return 0;
}

/* Write DIR/<name> = include of the default model + text; returns its path. */
static const char *write_model(const char *name, const char *text) {
  static char path[512];
  snprintf(path, sizeof(path), "%s/%s", g_dir, name);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f, "include: %s/examples/jaw_default.yaml\n%s", JAW_SOURCE_DIR, text);
  assert_int_equal(fclose(f), 0);
  return path;
}

/* Parse only; status, def, problems. */
static jaw_status parse(const char *text, jaw_model_def *def, jaw_warnings *w, jaw_error *e) {
  jaw_model_def_init(def);
  memset(w, 0, sizeof(*w));
  return jaw_model_def_load(write_model("m.yaml", text), def, w, e);
}

static int has_problem(const jaw_warnings *w, const char *needle) {
  for (int i = 0; i < w->count; ++i)
    if (strstr(w->msg[i], needle)) return 1;
  return 0;
}

/* Defaults: both joints mesh contact with the loaded fossae; CG slope path. */
static void test_defaults(void **state) {
  (void)state;
  jaw_model_def *d = NULL;
  assert_int_equal(jaw_model_def_create(&d, NULL), JAW_STATUS_OK);
  jaw_warnings w;
  jaw_error e;
  assert_int_equal(parse("", d, &w, &e), JAW_STATUS_OK);
  for (int s = 0; s < 2; ++s) {
    assert_int_equal(d->tmj[s].mode, JAW_TMJ_MODE_MESH);
    assert_int_equal(d->tmj[s].fossa, JAW_TMJ_FOSSA_FILE);
    assert_int_equal(d->tmj[s].path.kind, JAW_CONDYLAR_PATH_KIND_PIECEWISE);
    assert_string_equal(d->tmj[s].path.name, "CG");
    /* the implicit solver's law: rigid, 20 mm^2; the pig mastication model's 1000 N at 0.25 mm when
     * exponential */
    assert_int_equal(d->tmj[s].law, JAW_TMJ_LAW_RIGID);
    assert_true(d->tmj[s].area_mm2 == 20 && d->tmj[s].force_N == 1000);
    assert_true(d->tmj[s].at_depth_mm == 0.25 && d->tmj[s].shape == 3);
    assert_int_equal(d->tmj[s].medial_wall, 0);
    assert_true(d->tmj[s].margin_mm == 0.25);
  }
  jaw_model_def_destroy(d);
}

/* Keys at the top apply to both joints; left:/right: override one. */
static void test_both_and_sides(void **state) {
  (void)state;
  jaw_model_def *d = NULL;
  assert_int_equal(jaw_model_def_create(&d, NULL), JAW_STATUS_OK);
  jaw_warnings w;
  jaw_error e;
  const char *text = "tmj:\n"
                     "  mode: analytic\n"
                     "  path: {kind: line, angle_deg: 25}\n"
                     "  medial_wall: true\n"
                     "  margin_mm: 0.4\n"
                     "  right:\n"
                     "    path: {kind: cubic, a: 0.001, b: -0.02, c: -0.5, length_mm: 12}\n"
                     "    medial_clearance_mm: 0.1\n"
                     "    posterior: extend\n";
  /* posterior belongs to the path, not the joint: reported with the allowed keys */
  assert_int_equal(parse(text, d, &w, &e), JAW_STATUS_ERR_INVALID);
  assert_true(has_problem(&w, "posterior"));
  assert_int_equal(e.line, 10);
  const char *ok = "tmj:\n"
                   "  mode: analytic\n"
                   "  path: {kind: line, angle_deg: 25}\n"
                   "  medial_wall: true\n"
                   "  margin_mm: 0.4\n"
                   "  right:\n"
                   "    path: {kind: cubic, a: 0.001, b: -0.02, c: -0.5, length_mm: 12, "
                   "posterior: extend}\n"
                   "    medial_clearance_mm: 0.1\n";
  if (parse(ok, d, &w, &e) != JAW_STATUS_OK) fail_msg("%s", e.message);
  assert_int_equal(d->tmj[0].mode, JAW_TMJ_MODE_ANALYTIC);
  assert_int_equal(d->tmj[1].mode, JAW_TMJ_MODE_ANALYTIC);
  assert_int_equal(d->tmj[0].path.kind, JAW_CONDYLAR_PATH_KIND_LINE);
  assert_true(d->tmj[0].path.angle_deg == 25);
  assert_int_equal(d->tmj[1].path.kind, JAW_CONDYLAR_PATH_KIND_CUBIC);
  assert_true(d->tmj[1].path.b == -0.02 && d->tmj[1].path.length_mm == 12);
  assert_int_equal(d->tmj[1].path.posterior, JAW_PATH_POSTERIOR_EXTEND);
  assert_int_equal(d->tmj[0].path.posterior, JAW_PATH_POSTERIOR_MIRROR);
  assert_int_equal(d->tmj[0].medial_wall, 1);
  assert_int_equal(d->tmj[1].medial_wall, 1);
  assert_true(d->tmj[0].margin_mm == 0.4 && d->tmj[1].margin_mm == 0.4);
  assert_true(d->tmj[0].medial_clearance_mm == 0 && d->tmj[1].medial_clearance_mm == 0.1);
  /* presets with overrides; piecewise from numbers; mesh with a generated fossa */
  const char *more = "tmj:\n"
                     "  left: {path: {kind: slope_group, name: TG, alpha_deg: 20}}\n"
                     "  right: {mode: mesh, fossa: generate, fossa_triangles: 3000,\n"
                     "          path: {kind: piecewise, alpha_deg: 35, x_ats_mm: 8, x_pp_mm: 4}}\n";
  if (parse(more, d, &w, &e) != JAW_STATUS_OK) fail_msg("%s", e.message);
  assert_int_equal(d->tmj[0].mode, JAW_TMJ_MODE_MESH);
  assert_int_equal(d->tmj[0].path.kind, JAW_CONDYLAR_PATH_KIND_PIECEWISE);
  assert_true(d->tmj[0].path.alpha_deg == 20 && d->tmj[0].path.x_ats_mm == 11.42);
  assert_int_equal(d->tmj[1].fossa, JAW_TMJ_FOSSA_GENERATE);
  assert_int_equal(d->tmj[1].fossa_triangles, 3000);
  assert_true(d->tmj[1].path.x_atc_mm == 2 && d->tmj[1].path.x_pp_mm == 4);
  jaw_model_def_destroy(d);
}

/* Parsing `text` fails with a problem mentioning `needle` (NULL: any). */
static void expect_invalid(jaw_model_def *d, const char *text, const char *needle) {
  jaw_warnings w;
  jaw_error e;
  assert_int_equal(parse(text, d, &w, &e), JAW_STATUS_ERR_INVALID);
  if (needle && !has_problem(&w, needle)) fail_msg("%s: no problem mentions '%s'", text, needle);
}

/* Errors name the line and the key. */
static void test_errors(void **state) {
  (void)state;
  jaw_model_def *d = NULL;
  assert_int_equal(jaw_model_def_create(&d, NULL), JAW_STATUS_OK);
  jaw_warnings w;
  jaw_error e;
  assert_int_equal(parse("tmj: {mode: hinge}\n", d, &w, &e), JAW_STATUS_ERR_INVALID);
  assert_int_equal(e.line, 2);
  assert_true(has_problem(&w, "mesh"));
  static const char *const cases[][2] = {
      {"tmj: {path: {kind: spline}}\n", "slope_group"},
      {"tmj: {path: {kind: slope_group}}\n", "name"},
      {"tmj: {path: {kind: slope_group, name: XG}}\n", "RG, CG, TG"},
      {"tmj: {path: {kind: line, a: 1}}\n", "does not apply"},
      {"tmj: {path: {kind: line, angle_deg: 91}}\n", "angle_deg"},
      {"tmj: {path: {kind: piecewise, alpha_deg: 30}}\n", "x_ats_mm"},
      {"tmj: {hinge: true}\n", "medial_wall"},
      {"tmj: {left: {right: {}}}\n", NULL},
      {"tmj: {margin_mm: -1}\n", NULL},
  };
  for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); ++i)
    expect_invalid(d, cases[i][0], cases[i][1]);
  jaw_model_def_destroy(d);
}

/* The implicit solver's law (defaults: test_defaults): per joint, keys of the other law
 * are errors, ranges are checked at compile. */
static void test_law(void **state) {
  (void)state;
  jaw_model_def *d = NULL;
  assert_int_equal(jaw_model_def_create(&d, NULL), JAW_STATUS_OK);
  jaw_warnings w;
  jaw_error e;
  const char *text = "tmj:\n"
                     "  mode: analytic\n"
                     "  law: exponential\n"
                     "  force_N: 900\n"
                     "  right: {at_depth_mm: 0.3, shape: 4}\n"
                     "  left: {law: rigid, area_mm2: 12}\n";
  if (parse(text, d, &w, &e) != JAW_STATUS_OK) fail_msg("%s", e.message);
  assert_int_equal(d->tmj[0].law, JAW_TMJ_LAW_RIGID);
  assert_true(d->tmj[0].area_mm2 == 12);
  assert_int_equal(d->tmj[1].law, JAW_TMJ_LAW_EXPONENTIAL);
  assert_true(d->tmj[1].force_N == 900 && d->tmj[1].at_depth_mm == 0.3 && d->tmj[1].shape == 4);
  assert_true(d->tmj[1].area_mm2 == 20);
  expect_invalid(d, "tmj: {law: soft}\n", "exponential");
  expect_invalid(d, "tmj: {law: rigid, force_N: 900}\n", "force_N does not apply to law rigid");
  expect_invalid(d, "tmj: {law: exponential, area_mm2: 9}\n",
                 "area_mm2 does not apply to law exponential");
  expect_invalid(d, "tmj: {shape: -1}\n", NULL);
  /* zero area and too steep a shape parse, and fail to compile with their key */
  static const char *const bad[][2] = {{"tmj: {right: {area_mm2: 0}}\n", "tmj.right.area_mm2"},
                                       {"tmj: {law: exponential, shape: 60}\n", "tmj.left.shape"}};
  for (int i = 0; i < 2; ++i) {
    jaw_model *m = NULL;
    assert_int_equal(jaw_model_load(write_model("law.yaml", bad[i][0]), &m, &e),
                     JAW_STATUS_ERR_INVALID);
    assert_string_equal(e.key, bad[i][1]);
  }
  jaw_model_def_destroy(d);
}

/* fossa: generate replaces the joint's fixed mesh by the generated fossa at
 * the condyle landmark; analytic joints leave their mesh pair empty; an
 * analytic joint needs its condyle landmark. */
static void test_compile(void **state) {
  (void)state;
  /* coarse distance grids (1 mm cells): the generated fossa and the pairs' sample points do
   * not depend on them, and the model compiles at once */
  const char *text = "tmj:\n"
                     "  left: {mode: mesh, fossa: generate, path: {kind: line}}\n"
                     "  right: {mode: analytic, path: {kind: cubic, name: wen}}\n"
                     "contact: {grid_cell_mm: 1}\n";
  jaw_model *m = NULL;
  jaw_error e;
  if (jaw_model_load(write_model("gen.yaml", text), &m, &e) != JAW_STATUS_OK)
    fail_msg("%s", e.message);
  int fl = jaw_model_find_mesh(m, "fossa_left");
  assert_true(fl >= 0);
  jaw_mesh *g = NULL;
  const double *cl = m->def.landmarks[m->landmark_condyle_left].point_mm;
  assert_int_equal(jaw_phantom_fossa_generate(&m->def.tmj[0].path, cl, 4000, &g, NULL),
                   JAW_STATUS_OK);
  const jaw_mesh *got = m->meshes[fl].mesh;
  assert_int_equal(got->num_vertices, g->num_vertices);
  assert_memory_equal(got->vertices, g->vertices, sizeof(double) * 3 * (size_t)g->num_vertices);
  assert_true(m->meshes[fl].report.closed);
  jaw_mesh_destroy(g);
  for (int i = 0; i < m->contact_data->num_pairs; ++i) {
    const jaw_contact_pair_data *p = &m->contact_data->pairs[i];
    if (p->kind == JAW_CONTACT_KIND_TMJ_RIGHT) assert_int_equal(p->num_patches, 0);
    if (p->kind == JAW_CONTACT_KIND_TMJ_LEFT) assert_true(p->num_patches > 10);
  }
  jaw_model_destroy(m);
  /* without the condyle landmarks an analytic joint cannot be placed */
  jaw_model_def *d = NULL;
  assert_int_equal(jaw_model_def_create(&d, NULL), JAW_STATUS_OK);
  jaw_warnings w;
  memset(&w, 0, sizeof(w));
  assert_int_equal(
      jaw_model_def_load(write_model("nolm.yaml", "tmj: {mode: analytic}\n"), d, &w, &e),
      JAW_STATUS_OK);
  for (int i = 0; i < d->num_landmarks; ++i)
    if (!strcmp(d->landmarks[i].name, "condyle_left")) strcpy(d->landmarks[i].name, "other");
  for (int i = 0; i < d->num_contacts; ++i)
    if (!strcmp(d->contacts[i].region_landmark, "condyle_left"))
      strcpy(d->contacts[i].region_landmark, "other");
  assert_int_equal(jaw_model_compile(d, &m, &e), JAW_STATUS_ERR_INVALID);
  assert_string_equal(e.key, "tmj.left.mode");
  assert_non_null(strstr(e.message, "condyle_left"));
  jaw_model_def_destroy(d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_defaults), cmocka_unit_test(test_both_and_sides),
      cmocka_unit_test(test_errors),   cmocka_unit_test(test_compile),
      cmocka_unit_test(test_law),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
