/* Export the default anatomy as a patient's CT segmentation would arrive: scaled, in
 * scanner coordinates (LPS: x to the subject's left, y posterior, z superior), turned and
 * shifted as in a scanner, in metres, with a 3D Slicer markups file (.mrk.json, LPS, mm) of
 * the anatomical landmarks. examples/patient/ holds its output with the defaults:
 *
 *   export_phantom SOURCE_DIR OUT_DIR [SCALE [ANGLE_DEG]]
 *
 * scanner point (mm) = T + Rot(axis (1, 2, 3), ANGLE_DEG) * SCALE * L * model point, where L
 * takes the model frame (x anterior, y left, z superior) to LPS and T = (12, -140, 95) mm;
 * the meshes are written in metres (PLY), the landmarks in mm. Defaults: SCALE 1.1,
 * ANGLE_DEG 30. Uses only the public API. */
#define _XOPEN_SOURCE 700
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "jawsim/jawsim.h"

static const char *const k_meshes[] = {"mandible",    "lower_teeth", "maxilla",
                                       "upper_teeth", "fossa_left",  "fossa_right"};

static void fail(const jaw_error *err) {
  char buf[2048];
  jaw_error_format(err, buf, sizeof(buf));
  fprintf(stderr, "export_phantom: %s\n", buf);
  exit(1);
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: export_phantom SOURCE_DIR OUT_DIR [SCALE [ANGLE_DEG]]\n");
    return 2;
  }
  double scale = argc > 3 ? atof(argv[3]) : 1.1, angle = argc > 4 ? atof(argv[4]) : 30.0;
  const double T[3] = {12.0, -140.0, 95.0};
  /* L: model (x anterior, y left, z up) -> LPS (left, posterior, superior) */
  const double L[9] = {0, 1, 0, -1, 0, 0, 0, 0, 1};
  double k[3] = {1, 2, 3}, n = sqrt(14.0);
  for (int i = 0; i < 3; ++i)
    k[i] /= n;
  double a = angle * M_PI / 180.0, c = cos(a), s = sin(a), u = 1 - c;
  const double Rot[9] = {
      c + u * k[0] * k[0],        u * k[0] * k[1] - s * k[2], u * k[0] * k[2] + s * k[1],
      u * k[1] * k[0] + s * k[2], c + u * k[1] * k[1],        u * k[1] * k[2] - s * k[0],
      u * k[2] * k[0] - s * k[1], u * k[2] * k[1] + s * k[0], c + u * k[2] * k[2]};
  double A[9]; /* mm -> mm, without the translation */
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double acc = 0;
      for (int m = 0; m < 3; ++m)
        acc += Rot[3 * i + m] * L[3 * m + j];
      A[3 * i + j] = scale * acc;
    }
  jaw_error err;
  jaw_error_clear(&err);
  char path[2048];
  for (size_t i = 0; i < sizeof(k_meshes) / sizeof(k_meshes[0]); ++i) {
    snprintf(path, sizeof(path), "%s/meshes/%s.ply", argv[1], k_meshes[i]);
    jaw_mesh_load_def ld = jaw_mesh_load_def_default();
    jaw_mesh *m = NULL;
    if (jaw_mesh_load(path, &ld, &m, NULL, NULL, &err) != JAW_STATUS_OK) fail(&err);
    double Am[9], Tm[3] = {T[0] / 1000, T[1] / 1000, T[2] / 1000};
    for (int j = 0; j < 9; ++j)
      Am[j] = A[j] / 1000;
    jaw_mesh_transform(m, Am, Tm);
    snprintf(path, sizeof(path), "%s/%s.ply", argv[2], k_meshes[i]);
    jaw_mesh_write_def wd = jaw_mesh_write_def_default();
    wd.double_precision = 1; /* metres: floats would keep only about 0.01 mm */
    if (jaw_mesh_write_as(m, path, &wd, &err) != JAW_STATUS_OK) fail(&err);
    jaw_mesh_destroy(m);
  }
  /* the anatomical landmarks the default anatomy has */
  jaw_model_def *def = NULL;
  snprintf(path, sizeof(path), "%s/examples/jaw_default.yaml", argv[1]);
  if (jaw_model_def_create(&def, &err) != JAW_STATUS_OK ||
      jaw_model_def_load(path, def, NULL, &err) != JAW_STATUS_OK)
    fail(&err);
  snprintf(path, sizeof(path), "%s/landmarks.mrk.json", argv[2]);
  FILE *f = fopen(path, "w");
  if (!f) {
    perror(path);
    return 1;
  }
  fprintf(f, "{\n  \"@schema\": \"https://raw.githubusercontent.com/slicer/slicer/master/"
             "Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#\",\n"
             "  \"markups\": [\n    {\n      \"type\": \"Fiducial\",\n"
             "      \"coordinateSystem\": \"LPS\",\n      \"coordinateUnits\": \"mm\",\n"
             "      \"controlPoints\": [\n");
  int count = 0;
  for (int i = 0; i < def->num_landmarks; ++i) {
    const jaw_landmark_def *l = &def->landmarks[i];
    const jaw_anatomical_landmark *an = jaw_anatomical_landmark_find(l->name);
    /* the anatomical set without the lower teeth beyond the first molars */
    if (!an ||
        (!an->required && strcmp(an->body, "mandible") == 0 &&
         (strstr(l->name, "incisor") || strstr(l->name, "canine") || strstr(l->name, "premolar") ||
          strstr(l->name, "second_molar") || strstr(l->name, "third_molar"))))
      continue;
    double p[3];
    for (int r = 0; r < 3; ++r)
      p[r] = T[r] + A[3 * r] * l->point_mm[0] + A[3 * r + 1] * l->point_mm[1] +
             A[3 * r + 2] * l->point_mm[2];
    fprintf(f,
            "%s        {\"id\": \"%d\", \"label\": \"%s\", \"position\": [%.17g, %.17g, "
            "%.17g], \"positionStatus\": \"defined\"}",
            count ? ",\n" : "", count + 1, l->name, p[0], p[1], p[2]);
    ++count;
  }
  fprintf(f, "\n      ]\n    }\n  ]\n}\n");
  if (fclose(f) != 0) {
    perror(path);
    return 1;
  }
  jaw_model_def_destroy(def);
  printf("export_phantom: %s: 6 meshes (m), %d landmarks (mm, LPS), scale %g, %g deg\n", argv[2],
         count, scale, angle);
  return 0;
}
