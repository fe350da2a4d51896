/* Reading a result directory's recorded motion (run_track.h). */
#include "output/run_track.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/csv.h"
#include "output/fs.h"

/* Columns of one body's pose in trace.csv: <body>_x_mm .. <body>_qz. */
static const char *const k_pose_suffix[7] = {"_x_mm", "_y_mm", "_z_mm", "_qw", "_qx", "_qy", "_qz"};
/* The point columns every trace has: incisal point and condyles. */
static const char *const k_points[9] = {
    "incisal_x_mm",       "incisal_y_mm",       "incisal_z_mm",
    "condyle_left_x_mm",  "condyle_left_y_mm",  "condyle_left_z_mm",
    "condyle_right_x_mm", "condyle_right_y_mm", "condyle_right_z_mm"};

void jaw_run_track_free(jaw_run_track *t) {
  if (!t) return;
  free(t->time_s);
  free(t->pose);
  free(t->incisal_mm);
  free(t->condyle_left_mm);
  free(t->condyle_right_mm);
  free(t->opening_mm);
  memset(t, 0, sizeof(*t));
}

/* Does the header of `path` have a column `name`? (-1: cannot read the header) */
static int has_column(const char *path, const char *name) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[65536];
  int found = 0;
  if (fgets(line, sizeof(line), f)) {
    size_t n = strlen(name);
    for (char *p = line; (p = strstr(p, name)) != NULL; p += n) {
      int start = p == line || p[-1] == ',' || p[-1] == ' ';
      char e = p[n];
      if (start && (e == ',' || e == '\n' || e == '\r' || e == '\0' || e == ' ')) found = 1;
    }
  }
  fclose(f);
  return found;
}

jaw_status jaw_run_track_read(const jaw_model *model, const char *dir, jaw_run_track *out,
                              jaw_error *err) {
  memset(out, 0, sizeof(*out));
  char path[JAW_ATOMIC_PATH_LEN];
  int trace = 1;
  if ((size_t)snprintf(path, sizeof(path), "%s/trace.csv", dir) >= sizeof(path))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, dir, -1, -1, NULL, -1,
                         "result directory path too long");
  if (!jaw_is_file(path)) {
    trace = 0;
    snprintf(path, sizeof(path), "%s/poses.csv", dir);
    if (!jaw_is_file(path))
      return jaw_error_set(err, JAW_STATUS_ERR_IO, dir, -1, -1, NULL, -1,
                           "no trace.csv (jawsim run) or poses.csv (jawsim articulate) in the "
                           "result directory");
  }
  /* the bodies a file has: the mandible always, the others in a trace (a hyoid) */
  int nb = trace ? model->num_dynamic : 1;
  int opening = has_column(path, "opening_mm") == 1;
  int ncol = 1 + 9 + 7 * nb + opening;
  char(*names)[JAW_NAME_LEN + 8] = calloc((size_t)ncol, sizeof(*names));
  const char **cols = calloc((size_t)ncol, sizeof(*cols));
  if (!names || !cols) {
    free(names);
    free(cols);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, -1, -1, NULL, -1, "out of memory");
  }
  int c = 0;
  snprintf(names[c++], sizeof(names[0]), "time_s");
  for (int i = 0; i < 9; ++i)
    snprintf(names[c++], sizeof(names[0]), "%s", k_points[i]);
  for (int k = 0; k < nb; ++k) {
    /* the mandible's columns are named "mandible" whatever the body's name */
    const char *bn = k == 0 ? "mandible" : model->bodies[model->dynamic[k]].def.name;
    for (int i = 0; i < 7; ++i)
      snprintf(names[c++], sizeof(names[0]), "%s%s", bn, k_pose_suffix[i]);
  }
  if (opening) snprintf(names[c++], sizeof(names[0]), "opening_mm");
  for (int i = 0; i < ncol; ++i)
    cols[i] = names[i];
  jaw_csv_table tab;
  memset(&tab, 0, sizeof(tab));
  jaw_status st = jaw_csv_read(path, cols, ncol, &tab, err);
  free(cols);
  free(names);
  if (st != JAW_STATUS_OK) return st;
  int nf = tab.num_rows;
  out->num_frames = nf;
  out->num_bodies = model->num_dynamic;
  snprintf(out->path, sizeof(out->path), "%s", path);
  out->time_s = malloc((size_t)nf * sizeof(double));
  out->pose = malloc((size_t)nf * (size_t)out->num_bodies * 7 * sizeof(double));
  out->incisal_mm = malloc((size_t)nf * 3 * sizeof(double));
  out->condyle_left_mm = malloc((size_t)nf * 3 * sizeof(double));
  out->condyle_right_mm = malloc((size_t)nf * 3 * sizeof(double));
  out->opening_mm = opening ? malloc((size_t)nf * sizeof(double)) : NULL;
  if (!out->time_s || !out->pose || !out->incisal_mm || !out->condyle_left_mm ||
      !out->condyle_right_mm || (opening && !out->opening_mm)) {
    jaw_csv_free(&tab);
    jaw_run_track_free(out);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, -1, -1, NULL, -1, "out of memory");
  }
  for (int r = 0; r < nf; ++r) {
    out->time_s[r] = jaw_csv_at(&tab, r, 0);
    if (r > 0 && !(out->time_s[r] > out->time_s[r - 1])) {
      int line = tab.row_line[r];
      jaw_csv_free(&tab);
      jaw_run_track_free(out);
      return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, "time_s", -1,
                           "time_s does not increase");
    }
    for (int i = 0; i < 3; ++i) {
      out->incisal_mm[3 * r + i] = jaw_csv_at(&tab, r, 1 + i);
      out->condyle_left_mm[3 * r + i] = jaw_csv_at(&tab, r, 4 + i);
      out->condyle_right_mm[3 * r + i] = jaw_csv_at(&tab, r, 7 + i);
    }
    for (int k = 0; k < out->num_bodies; ++k) {
      double *p = out->pose + ((size_t)k * (size_t)nf + (size_t)r) * 7;
      if (k >= nb) { /* not in the file: at rest */
        static const double rest[7] = {0, 0, 0, 1, 0, 0, 0};
        memcpy(p, rest, sizeof(rest));
        continue;
      }
      for (int i = 0; i < 7; ++i)
        p[i] = jaw_csv_at(&tab, r, 10 + 7 * k + i);
      double qn = sqrt(p[3] * p[3] + p[4] * p[4] + p[5] * p[5] + p[6] * p[6]);
      if (fabs(qn - 1.0) > 1e-6) {
        int line = tab.row_line[r];
        jaw_csv_free(&tab);
        jaw_run_track_free(out);
        return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, k_pose_suffix[3], -1,
                             "orientation quaternion of length %.9g, not 1", qn);
      }
    }
    if (opening) out->opening_mm[r] = jaw_csv_at(&tab, r, ncol - 1);
  }
  jaw_csv_free(&tab);
  return JAW_STATUS_OK;
}
