/* Helpers of the jawsim patient tests (include after <cmocka.h>, "jawsim/jawsim.h" and
 * "model_util.h"): the default anatomy as a patient, its landmarks, its export. */
#ifndef JAW_TESTS_PATIENT_UTIL_H
#define JAW_TESTS_PATIENT_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static inline void src_path(char *out, size_t n, const char *rel) {
  snprintf(out, n, "%s/%s", JAW_SOURCE_DIR, rel);
}

/* A CSV landmark file of every landmark of the default anatomy, the one named `moved` (may
 * be NULL) shifted by `shift` mm. */
static inline void write_template_csv(const char *path, const char *moved, const double *shift) {
  char p[600];
  src_path(p, sizeof(p), "examples/jaw_default.yaml");
  jaw_model_def *d = test_load_def(p);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f, "name,x,y,z\n");
  for (int i = 0; i < d->num_landmarks; ++i) {
    int m = moved && strcmp(moved, d->landmarks[i].name) == 0;
    fprintf(f, "%s,%.17g,%.17g,%.17g\n", d->landmarks[i].name,
            d->landmarks[i].point_mm[0] + (m ? shift[0] : 0),
            d->landmarks[i].point_mm[1] + (m ? shift[1] : 0),
            d->landmarks[i].point_mm[2] + (m ? shift[2] : 0));
  }
  fclose(f);
  jaw_model_def_destroy(d);
}

/* The default anatomy's meshes as a patient's, with the landmark file `landmarks`. */
static inline jaw_patient_def phantom_def(const char *landmarks) {
  jaw_patient_def d = jaw_patient_def_default();
  src_path(d.template_model, sizeof(d.template_model), "examples/jaw_default.yaml");
  src_path(d.mandible, sizeof(d.mandible), "meshes/mandible.ply");
  src_path(d.lower_teeth, sizeof(d.lower_teeth), "meshes/lower_teeth.ply");
  src_path(d.skull, sizeof(d.skull), "meshes/maxilla.ply");
  src_path(d.upper_teeth, sizeof(d.upper_teeth), "meshes/upper_teeth.ply");
  src_path(d.fossa_left, sizeof(d.fossa_left), "meshes/fossa_left.ply");
  src_path(d.fossa_right, sizeof(d.fossa_right), "meshes/fossa_right.ply");
  snprintf(d.landmarks, sizeof(d.landmarks), "%s", landmarks);
  return d;
}

/* The default anatomy exported as examples/patient/ holds it (export_phantom) into `dir`,
 * and the def of it: meshes in metres, the .mrk.json landmarks. */
static inline jaw_patient_def export_def(const char *dir) {
  char cmd[1200];
  snprintf(cmd, sizeof(cmd), "mkdir -p '%s' && '%s' '%s' '%s' > /dev/null", dir,
           JAW_EXPORT_PHANTOM_PATH, JAW_SOURCE_DIR, dir);
  assert_int_equal(system(cmd), 0);
  jaw_patient_def d = jaw_patient_def_default();
  src_path(d.template_model, sizeof(d.template_model), "examples/jaw_default.yaml");
  snprintf(d.mandible, sizeof(d.mandible), "%s/mandible.ply", dir);
  snprintf(d.lower_teeth, sizeof(d.lower_teeth), "%s/lower_teeth.ply", dir);
  snprintf(d.skull, sizeof(d.skull), "%s/maxilla.ply", dir);
  snprintf(d.upper_teeth, sizeof(d.upper_teeth), "%s/upper_teeth.ply", dir);
  snprintf(d.fossa_left, sizeof(d.fossa_left), "%s/fossa_left.ply", dir);
  snprintf(d.fossa_right, sizeof(d.fossa_right), "%s/fossa_right.ply", dir);
  snprintf(d.landmarks, sizeof(d.landmarks), "%s/landmarks.mrk.json", dir);
  d.unit = JAW_LENGTH_UNIT_M;
  return d;
}

/* jaw_patient_build into `out`; warnings into *w. */
static inline jaw_status patient_build(const jaw_patient_def *d, const char *out,
                                       jaw_patient_summary *s, jaw_warnings *w) {
  jaw_error err;
  memset(w, 0, sizeof(*w));
  jaw_status st = jaw_patient_build(d, out, s, w, &err);
  if (st != JAW_STATUS_OK) print_message("patient: %s\n", err.message);
  return st;
}

#endif
