/* Landmark files: 3D Slicer markups (.mrk.json, .fcsv) and plain CSV read into named points
 * in the frame asked for (LPS or RAS), with units, points Slicer marks as not placed left
 * out, and every bad file stopped at its line, column or key. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include <cmocka.h>

#include "jawsim/jawsim.h"
#include "sim_util.h"

static char g_dir[64];

static int setup(void **state) {
  (void)state;
  snprintf(g_dir, sizeof(g_dir), "/tmp/jaw_test_landmarks_XXXXXX");
  return mkdtemp(g_dir) ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  rm_rf(g_dir);
  return 0;
}

static const char *put(const char *name, const char *text) {
  static char path[4][256];
  static int k;
  k = (k + 1) % 4;
  snprintf(path[k], sizeof(path[k]), "%s/%s", g_dir, name);
  FILE *f = fopen(path[k], "wb");
  assert_non_null(f);
  fputs(text, f);
  assert_int_equal(fclose(f), 0);
  return path[k];
}

static const jaw_landmark_point *find(const jaw_landmark_set *s, const char *name) {
  for (int i = 0; i < s->count; ++i)
    if (strcmp(s->points[i].name, name) == 0) return &s->points[i];
  fail_msg("no point '%s'", name);
  return NULL;
}

static void near3(const double *got, double x, double y, double z) {
  assert_true(fabs(got[0] - x) < 1e-12 && fabs(got[1] - y) < 1e-12 && fabs(got[2] - z) < 1e-12);
}

static const char *k_json =
    "{\n"
    "  \"@schema\": \"https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/"
    "Markups/Resources/Schema/markups-schema-v1.0.3.json#\",\n"
    "  \"markups\": [\n"
    "    {\n"
    "      \"type\": \"Fiducial\",\n"
    "      \"coordinateSystem\": \"%s\",\n"
    "      \"coordinateUnits\": \"mm\",\n"
    "      \"controlPoints\": [\n"
    "        {\"id\": \"1\", \"label\": \"condyle_left\", \"position\": [45.4, 0.5, 0.0],\n"
    "         \"positionStatus\": \"defined\"},\n"
    "        {\"id\": \"2\", \"label\": \"condyle_right\", \"position\": [-45.4, 0.5, 0.0]},\n"
    "        {\"id\": \"3\", \"label\": \"menton\", \"position\": [0, 0, 0],\n"
    "         \"positionStatus\": \"undefined\"},\n"
    "        {\"id\": \"4\", \"label\": \"incisal_point\", \"position\": [0, -84.1, -42.1]}\n"
    "      ]\n"
    "    }\n"
    "  ]\n"
    "}\n";

/* A Slicer markups file in LPS and in RAS, read in either frame. */
static void test_markups_json(void **state) {
  (void)state;
  char text[2000];
  snprintf(text, sizeof(text), k_json, "LPS");
  const char *lps = put("points.mrk.json", text);
  snprintf(text, sizeof(text), k_json, "RAS");
  const char *ras = put("points_ras.mrk.json", text);
  jaw_landmark_set *s = malloc(sizeof(*s));
  jaw_warnings *w = calloc(1, sizeof(*w));
  assert_non_null(s);
  assert_non_null(w);
  jaw_error err;
  jaw_landmark_read_def d = jaw_landmark_read_def_default();
  assert_int_equal(jaw_landmark_file_read(lps, &d, s, w, &err), JAW_STATUS_OK);
  assert_int_equal(s->count, 3);
  near3(find(s, "condyle_left")->point_mm, 45.4, 0.5, 0.0);
  near3(find(s, "incisal_point")->point_mm, 0, -84.1, -42.1);
  assert_int_equal(find(s, "condyle_left")->line, 9);
  assert_int_equal(w->count, 1);
  assert_non_null(strstr(w->msg[0], "'menton'"));
  assert_non_null(strstr(w->msg[0], "not placed"));
  /* the same numbers written in RAS are the mirror in x and y */
  assert_int_equal(jaw_landmark_file_read(ras, &d, s, NULL, &err), JAW_STATUS_OK);
  near3(find(s, "condyle_left")->point_mm, -45.4, -0.5, 0.0);
  d.frame = JAW_POINT_FRAME_RAS;
  assert_int_equal(jaw_landmark_file_read(ras, &d, s, NULL, &err), JAW_STATUS_OK);
  near3(find(s, "condyle_left")->point_mm, 45.4, 0.5, 0.0);
  free(w);
  free(s);
}

/* Slicer's older .fcsv, in both ways of naming RAS, and a plain CSV in metres. */
static void test_fcsv_and_csv(void **state) {
  (void)state;
  jaw_landmark_set *s = malloc(sizeof(*s));
  assert_non_null(s);
  jaw_error err;
  static const char *const ras_names[] = {"RAS", "0"};
  for (int k = 0; k < 2; ++k) {
    char text[800];
    snprintf(text, sizeof(text),
             "# Markups fiducial file version = 4.11\n"
             "# CoordinateSystem = %s\n"
             "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n"
             "vtkMRMLMarkupsFiducialNode_0,45.4,0.5,0,0,0,0,1,1,1,0,condyle_left,,n4\n"
             "vtkMRMLMarkupsFiducialNode_1,-45.4,0.5,0,0,0,0,1,1,1,0,\"condyle_right\",\"a, b\",\n",
             ras_names[k]);
    const char *p = put("ras.fcsv", text);
    assert_int_equal(jaw_landmark_file_read(p, NULL, s, NULL, &err), JAW_STATUS_OK);
    assert_int_equal(s->count, 2);
    near3(find(s, "condyle_left")->point_mm, -45.4, -0.5, 0);
    near3(find(s, "condyle_right")->point_mm, 45.4, -0.5, 0);
    assert_int_equal(find(s, "condyle_right")->line, 5);
  }
  const char *csv = put("points.csv", "name, x, y, z\n"
                                      "condyle_left, 0.0454, 0.0005, 0\n"
                                      "\n"
                                      "incisal_point, 0, -0.0841, -0.0421\r\n");
  jaw_landmark_read_def d = jaw_landmark_read_def_default();
  d.unit = JAW_LENGTH_UNIT_M;
  assert_int_equal(jaw_landmark_file_read(csv, &d, s, NULL, &err), JAW_STATUS_OK);
  assert_int_equal(s->count, 2);
  const double *q = find(s, "incisal_point")->point_mm;
  assert_true(fabs(q[1] + 84.1) < 1e-9 && fabs(q[2] + 42.1) < 1e-9);
  assert_int_equal(find(s, "incisal_point")->line, 4);
  free(s);
}

/* Every bad file stops at its place, and nothing of it is kept. */
static void test_errors(void **state) {
  (void)state;
  static const struct {
    const char *name, *text, *want;
    int line, column;
  } cases[] = {
      {"syntax.mrk.json", "{\"markups\": [\n  {\"controlPoints\": [\n    {\"label\": x}]}]}\n",
       "not valid JSON", 3, 15},
      {"nopos.mrk.json",
       "{\"markups\": [{\"controlPoints\": [\n  {\"label\": \"menton\", \"position\": [1, "
       "2]}]}]}\n",
       "markups[0].controlPoints[0].position ('menton') must be 3 finite numbers", 2, -1},
      {"frame.mrk.json", "{\"markups\": [{\"coordinateSystem\": \"IJK\", \"controlPoints\": []}]}",
       "must be \"LPS\" or \"RAS\"", -1, -1},
      {"unit.mrk.json", "{\"markups\": [{\"coordinateUnits\": \"um\", \"controlPoints\": []}]}",
       "must be \"mm\"", -1, -1},
      {"nomarkups.mrk.json", "{\"points\": []}", "no 'markups' list", -1, -1},
      {"number.csv", "name,x,y,z\nmenton,1,2x,3\n", "'2x' is not a number", 2, 3},
      {"short.csv", "name,x,y,z\nmenton,1,2\n", "3 fields, the point needs 4", 2, -1},
      {"header.csv", "label,x,y,z\nmenton,1,2,3\n", "must name the columns name, x, y and z", 1,
       -1},
      {"twice.csv", "name,x,y,z\nmenton,1,2,3\nmenton,1,2,3\n",
       "label 'menton' again (first at "
       "line 2)",
       3, -1},
      {"label.csv", "name,x,y,z\ncondyle left,1,2,3\n", "is not a jawsim name", 2, -1},
      {"far.csv", "name,x,y,z\nmenton,1e300,2,3\n", "beyond", 2, -1},
      {"frame.fcsv", "# CoordinateSystem = XYZ\n", "CoordinateSystem must be", 1, -1},
      {"points.txt", "name,x,y,z\n", "unknown format", -1, -1},
  };
  jaw_landmark_set *s = malloc(sizeof(*s));
  assert_non_null(s);
  for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); ++i) {
    const char *p = put(cases[i].name, cases[i].text);
    jaw_error err;
    jaw_error_clear(&err);
    jaw_status st = jaw_landmark_file_read(p, NULL, s, NULL, &err);
    print_message("%s -> %d:%d: %s\n", cases[i].name, err.line, err.column, err.message);
    assert_int_not_equal(st, JAW_STATUS_OK);
    if (!strstr(err.message, cases[i].want)) fail_msg("wanted '%s'", cases[i].want);
    assert_int_equal(err.line, cases[i].line);
    assert_int_equal(err.column, cases[i].column);
    assert_string_equal(err.file, p);
    assert_int_equal(s->count, 0);
  }
  /* a FIFO is refused at once, naming what it is */
  char fifo[128];
  snprintf(fifo, sizeof(fifo), "%s/pipe.fcsv", g_dir);
  assert_int_equal(mkfifo(fifo, 0600), 0);
  jaw_error err;
  assert_int_equal(jaw_landmark_file_read(fifo, NULL, s, NULL, &err), JAW_STATUS_ERR_IO);
  assert_non_null(strstr(err.message, "FIFO"));
  free(s);
}

/* A model's landmark_files: a Slicer file in RAS, digitised on meshes turned 90 degrees about
 * z and shifted, becomes landmarks in the model frame with the meshes' transform; points of
 * the anatomical set get their body, another one its `bodies` entry; an unplaced point is a
 * warning; an unknown point without a body is an error at the file's line. */
static void test_model_landmark_files(void **state) {
  (void)state;
  char p[256];
  snprintf(p, sizeof(p), "%s/jaw.obj", g_dir);
  assert_int_equal(write_box_obj(p, 0, 0, 0, 10), 0);
  snprintf(p, sizeof(p), "%s/skull.obj", g_dir);
  assert_int_equal(write_box_obj(p, 0, 0, 40, 10), 0);
  /* model = Rz(90) scanner + (1, 2, 3); scanner = Rz(-90) (model - t); RAS = (-x, -y, z) */
  static const struct {
    const char *name;
    double model[3];
  } pts[] = {{"condyle_left", {0, 45.4, 0}},
             {"condyle_right", {0, -45.4, 0}},
             {"incisal_point", {84.1, 0, -42.1}},
             {"pin", {10, 0, 30}}};
  char text[3000] = "{\"markups\": [{\"coordinateSystem\": \"RAS\", \"controlPoints\": [\n";
  for (int i = 0; i < 4; ++i) {
    double q[3] = {pts[i].model[0] - 1, pts[i].model[1] - 2, pts[i].model[2] - 3};
    double sc[3] = {q[1], -q[0], q[2]}; /* Rz(-90) */
    snprintf(text + strlen(text), sizeof(text) - strlen(text),
             "  {\"label\": \"%s\", \"position\": [%.17g, %.17g, %.17g]},\n", pts[i].name, -sc[0],
             -sc[1], sc[2]);
  }
  strcat(text, "  {\"label\": \"menton\", \"position\": [0, 0, 0], \"positionStatus\": "
               "\"missing\"}]}]}\n");
  put("patient.mrk.json", text);
  const char *model =
      "bodies:\n"
      "  - {name: skull, type: static, meshes: [{name: s, file: skull.obj}]}\n"
      "  - {name: mandible, type: dynamic, meshes: [{name: j, file: jaw.obj}],\n"
      "     mass: {mass_kg: 0.1}}\n"
      "landmark_files:\n"
      "  - file: patient.mrk.json\n"
      "    transform: {axis_angle: {axis: [0, 0, 1], angle_deg: 90}, translation_mm: [1, 2, 3]}\n"
      "    bodies: {pin: skull}\n";
  const char *path = put("patient.yaml", model);
  jaw_model_def *def = NULL;
  jaw_error err;
  assert_int_equal(jaw_model_def_create(&def, &err), JAW_STATUS_OK);
  jaw_warnings *w = calloc(1, sizeof(*w));
  assert_non_null(w);
  jaw_status st = jaw_model_def_load(path, def, w, &err);
  if (st != JAW_STATUS_OK) fail_msg("%s:%d:%d: %s", err.file, err.line, err.column, err.message);
  assert_int_equal(def->num_landmarks, 4);
  for (int i = 0; i < 4; ++i) {
    const jaw_landmark_def *l = &def->landmarks[i];
    assert_string_equal(l->name, pts[i].name);
    assert_string_equal(l->body, i < 3 ? "mandible" : "skull");
    for (int k = 0; k < 3; ++k)
      assert_true(fabs(l->point_mm[k] - pts[i].model[k]) < 1e-9);
  }
  assert_int_equal(w->count, 1);
  assert_non_null(strstr(w->msg[0], "'menton'"));
  /* without `bodies` the extra point is an error at the file's line */
  const char *bad = put("bad.yaml", "bodies:\n"
                                    "  - {name: skull, type: static, meshes: [{name: s, file: "
                                    "skull.obj}]}\n"
                                    "landmark_files:\n"
                                    "  - {file: patient.mrk.json}\n");
  jaw_model_def_init(def);
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_load(bad, def, w, &err), JAW_STATUS_ERR_INVALID);
  print_message("%s:%d:%d: %s\n", err.file, err.line, err.column, err.message);
  int named = 0, body = 0;
  for (int i = 0; i < w->count; ++i) {
    named += strstr(w->msg[i], "point 'pin'") != NULL && strstr(w->msg[i], "bad.yaml:4:") != NULL;
    body += strstr(w->msg[i], "unknown body 'mandible'") != NULL;
  }
  assert_int_equal(named, 1);
  assert_true(body >= 1); /* the set's points need the model's mandible */
  free(w);
  jaw_model_def_destroy(def);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_markups_json),
      cmocka_unit_test(test_fcsv_and_csv),
      cmocka_unit_test(test_errors),
      cmocka_unit_test(test_model_landmark_files),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
