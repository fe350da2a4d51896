/* Motions: pose series read from CSV (6-DOF poses, kinematic poses, a jawsim trace, an
 * incisal-point path by inverse kinematics), in the model frame or a named frame. */
#define _XOPEN_SOURCE 700
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/csv.h"
#include "core/mat3.h"
#include "jawsim/articulate.h"

jaw_status jaw_motion_create(int count, jaw_motion **out, jaw_error *err) {
  if (!out || count < 1)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "motion: needs at least one pose");
  *out = NULL;
  jaw_motion *m = calloc(1, sizeof(*m));
  if (m) {
    m->time_s = calloc((size_t)count, sizeof(double));
    m->pose = calloc((size_t)count, sizeof(jaw_pose));
  }
  if (!m || !m->time_s || !m->pose) {
    jaw_motion_destroy(m);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                         "motion: out of memory for %d poses", count);
  }
  m->count = count;
  for (int i = 0; i < count; ++i)
    m->pose[i] = jaw_pose_identity();
  strcpy(m->source, "poses");
  *out = m;
  return JAW_STATUS_OK;
}

void jaw_motion_destroy(jaw_motion *m) {
  if (!m) return;
  free(m->time_s);
  free(m->pose);
  free(m);
}

int jaw_motion_frame_from_name(const char *name) {
  static const char *const names[] = {"model", "condylar", "occlusal"};
  for (int i = 0; i < 3; ++i)
    if (name && !strcmp(name, names[i])) return i;
  return -1;
}

void jaw_kin_pose_to_pose(const jaw_kin_def *k, const jaw_kin_pose *q, jaw_pose *out) {
  double t[3], o[3];
  jaw_kin_transform(q, out->R, t);
  for (int i = 0; i < 3; ++i)
    o[i] = 0.5 * (k->condyle_left_mm[i] + k->condyle_right_mm[i]);
  for (int i = 0; i < 3; ++i)
    out->t_mm[i] =
        o[i] + t[i] - (out->R[3 * i] * o[0] + out->R[3 * i + 1] * o[1] + out->R[3 * i + 2] * o[2]);
}

/* The frame's transform to the model frame: x_model = F.R x + F.t. */
static jaw_status frame_of(const jaw_model *m, jaw_motion_frame f, const char *path, jaw_pose *F,
                           jaw_error *err) {
  *F = jaw_pose_identity();
  if (f == JAW_MOTION_FRAME_MODEL) return JAW_STATUS_OK;
  static const char *const need[2][3] = {
      {"condyle_left", "condyle_right", NULL},
      {"incisal_point", "first_molar_left", "first_molar_right"}};
  const int which = f == JAW_MOTION_FRAME_CONDYLAR ? 0 : 1;
  double p[3][3];
  for (int i = 0; i < 3 && need[which][i]; ++i) {
    int l = jaw_model_find_landmark(m, need[which][i]);
    if (l < 0)
      return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, "frame", -1,
                           "motion: the %s frame needs the model's landmark '%s'",
                           which ? "occlusal" : "condylar", need[which][i]);
    memcpy(p[i], m->def.landmarks[l].point_mm, sizeof(p[i]));
  }
  if (which == 0) {
    for (int i = 0; i < 3; ++i)
      F->t_mm[i] = 0.5 * (p[0][i] + p[1][i]);
    return JAW_STATUS_OK;
  }
  jaw_v3 ip = jaw_v3_load(p[0]),
         mid = jaw_v3_scale(jaw_v3_add(jaw_v3_load(p[1]), jaw_v3_load(p[2])), 0.5);
  jaw_v3 x = jaw_v3_sub(ip, mid), across = jaw_v3_sub(jaw_v3_load(p[1]), jaw_v3_load(p[2]));
  jaw_v3 z = jaw_v3_cross(x, across);
  if (!(jaw_v3_norm(x) > 1e-6) || !(jaw_v3_norm(z) > 1e-6))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, "frame", -1,
                         "motion: the occlusal frame's landmarks (incisal_point, first molars) "
                         "do not span a plane");
  x = jaw_v3_normalize(x);
  z = jaw_v3_normalize(z);
  if (z.z < 0) z = jaw_v3_scale(z, -1);
  jaw_v3 y = jaw_v3_cross(z, x);
  const jaw_v3 ax[3] = {x, y, z};
  for (int c = 0; c < 3; ++c) { /* columns are the frame's axes */
    F->R[c] = ax[c].x;
    F->R[3 + c] = ax[c].y;
    F->R[6 + c] = ax[c].z;
  }
  jaw_v3_store(ip, F->t_mm);
  return JAW_STATUS_OK;
}

/* P in frame F to the model: F P F^-1. */
static void conjugate(const jaw_pose *F, const jaw_pose *P, jaw_pose *out) {
  double Ft[9], tmp[9];
  jaw_mat3_transpose(F->R, Ft);
  jaw_mat3_mul(F->R, P->R, tmp);
  jaw_mat3_mul(tmp, Ft, out->R);
  /* t = F.t + F.R P.t - (F.R P.R F.R^T) F.t */
  jaw_v3 ft = jaw_v3_load(F->t_mm);
  jaw_v3 a = jaw_v3_add(ft, jaw_mat3_apply(F->R, jaw_v3_load(P->t_mm)));
  jaw_v3_store(jaw_v3_sub(a, jaw_mat3_apply(out->R, ft)), out->t_mm);
}

static int col(const jaw_csv_table *t, const char *name) {
  for (int c = 0; c < t->num_columns; ++c)
    if (!strcmp(t->names[c], name)) return c;
  return -1;
}

static void axis_rot(int axis, double deg, double R[9]) {
  double a[3] = {0, 0, 0};
  a[axis] = 1;
  jaw_mat3_axis_angle(a, deg, R);
}

jaw_status jaw_motion_read_csv(const char *path, const jaw_model *model, jaw_motion_frame frame,
                               jaw_motion **out, jaw_error *err) {
  if (!path || !model || !out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, NULL, -1,
                         "motion: no file, model or output");
  *out = NULL;
  jaw_csv_table t;
  memset(&t, 0, sizeof(t));
  jaw_status st = jaw_csv_read(path, NULL, 0, &t, err);
  if (st != JAW_STATUS_OK) return st;
  int ct = col(&t, "time_s");
  enum { QUAT, EULER, KIN, TRACE, INCISAL } kind;
  static const char *const quat_cols[] = {"x_mm", "y_mm", "z_mm", "qw", "qx", "qy", "qz"};
  static const char *const kin_cols[] = {"X_mm",      "Y_mm",     "Z_mm",
                                         "alpha_deg", "beta_deg", "gamma_deg"};
  static const char *const trace_cols[] = {"mandible_x_mm", "mandible_y_mm", "mandible_z_mm",
                                           "mandible_qw",   "mandible_qx",   "mandible_qy",
                                           "mandible_qz"};
  static const char *const ip_cols[] = {"incisal_x_mm", "incisal_y_mm", "incisal_z_mm"};
  static const char *const euler_cols[] = {"rx_deg", "ry_deg", "rz_deg"};
  int found[5] = {1, 1, 1, 1, 1};
  int cq[7], ck[6], ctr[7], cip[3], ce[3];
  for (int i = 0; i < 7; ++i) {
    if ((cq[i] = col(&t, quat_cols[i])) < 0) found[QUAT] = 0;
    if ((ctr[i] = col(&t, trace_cols[i])) < 0) found[TRACE] = 0;
  }
  for (int i = 0; i < 6; ++i)
    if ((ck[i] = col(&t, kin_cols[i])) < 0) found[KIN] = 0;
  for (int i = 0; i < 3; ++i) {
    if ((cip[i] = col(&t, ip_cols[i])) < 0) found[INCISAL] = 0;
    if ((ce[i] = col(&t, euler_cols[i])) < 0) found[EULER] = 0;
    if (cq[i] < 0) found[EULER] = 0;
  }
  if (found[TRACE])
    kind = TRACE;
  else if (found[QUAT])
    kind = QUAT;
  else if (found[EULER])
    kind = EULER;
  else if (found[KIN])
    kind = KIN;
  else if (found[INCISAL])
    kind = INCISAL;
  else {
    int line = t.header_line;
    jaw_csv_free(&t);
    return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, NULL, -1,
                         "motion: the header names no known set of columns (time_s with x_mm, "
                         "y_mm, z_mm and qw, qx, qy, qz or rx_deg, ry_deg, rz_deg; X_mm .. "
                         "gamma_deg; a trace's mandible_* columns; or incisal_x_mm, "
                         "incisal_y_mm, incisal_z_mm)");
  }
  if (ct < 0) {
    int line = t.header_line;
    jaw_csv_free(&t);
    return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, "time_s", -1,
                         "motion: the header has no time_s column");
  }
  /* Euler order: the three columns in header order */
  int order[3] = {0, 1, 2};
  if (kind == EULER) {
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b)
        if (t.field[ce[order[b]]] < t.field[ce[order[a]]]) {
          int s = order[a];
          order[a] = order[b];
          order[b] = s;
        }
  }
  jaw_pose F;
  jaw_kin_def k;
  if ((kind == QUAT || kind == EULER) && (st = frame_of(model, frame, path, &F, err)) != 0) {
    jaw_csv_free(&t);
    return st;
  }
  if ((kind == KIN || kind == INCISAL) && (st = jaw_kin_def_from_model(model, &k, err)) != 0) {
    jaw_csv_free(&t);
    return st;
  }
  jaw_motion *m = NULL;
  if ((st = jaw_motion_create(t.num_rows, &m, err)) != JAW_STATUS_OK) {
    jaw_csv_free(&t);
    return st;
  }
  static const char *const src[] = {"poses", "poses", "poses", "trace", "incisal_path"};
  strcpy(m->source, src[kind]);
  jaw_kin_pose q = {0, 0, 0, 0, 0, 0};
  for (int r = 0; r < t.num_rows && st == JAW_STATUS_OK; ++r) {
    m->time_s[r] = jaw_csv_at(&t, r, ct);
    if (r > 0 && m->time_s[r] < m->time_s[r - 1]) {
      st = jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, t.row_line[r], t.field[ct], "time_s", r,
                         "motion: time %g s is before the previous row's %g s", m->time_s[r],
                         m->time_s[r - 1]);
      break;
    }
    jaw_pose P = jaw_pose_identity();
    if (kind == QUAT || kind == TRACE) {
      const int *cc = kind == QUAT ? cq : ctr;
      double w = jaw_csv_at(&t, r, cc[3]), x = jaw_csv_at(&t, r, cc[4]),
             y = jaw_csv_at(&t, r, cc[5]), z = jaw_csv_at(&t, r, cc[6]);
      double n = sqrt(w * w + x * x + y * y + z * z);
      if (!(fabs(n - 1) <= 1e-3)) {
        st = jaw_error_set(
            err, JAW_STATUS_ERR_FORMAT, path, t.row_line[r], t.field[cc[3]], t.names[cc[3]], r,
            "motion: the quaternion (%g, %g, %g, %g) has length %g, not 1", w, x, y, z, n);
        break;
      }
      jaw_quat_to_mat3((jaw_quat){w / n, x / n, y / n, z / n}, P.R);
      for (int i = 0; i < 3; ++i)
        P.t_mm[i] = jaw_csv_at(&t, r, cc[i]);
    } else if (kind == EULER) {
      double A[9], B[9], C[9], AB[9];
      axis_rot(order[0], jaw_csv_at(&t, r, ce[order[0]]), A);
      axis_rot(order[1], jaw_csv_at(&t, r, ce[order[1]]), B);
      axis_rot(order[2], jaw_csv_at(&t, r, ce[order[2]]), C);
      jaw_mat3_mul(A, B, AB);
      jaw_mat3_mul(AB, C, P.R);
      for (int i = 0; i < 3; ++i)
        P.t_mm[i] = jaw_csv_at(&t, r, cq[i]);
    } else if (kind == KIN) {
      jaw_kin_pose kq = {jaw_csv_at(&t, r, ck[0]), jaw_csv_at(&t, r, ck[1]),
                         jaw_csv_at(&t, r, ck[2]), jaw_csv_at(&t, r, ck[3]),
                         jaw_csv_at(&t, r, ck[4]), jaw_csv_at(&t, r, ck[5])};
      jaw_kin_pose_to_pose(&k, &kq, &P);
    } else {
      double target[3] = {jaw_csv_at(&t, r, cip[0]), jaw_csv_at(&t, r, cip[1]),
                          jaw_csv_at(&t, r, cip[2])};
      double miss = 0;
      jaw_error e2;
      jaw_error_clear(&e2);
      if (jaw_kin_inverse(&k, target, &q, &miss, &e2) != JAW_STATUS_OK) {
        st = jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, t.row_line[r], t.field[cip[0]],
                           "incisal_x_mm", r,
                           "motion: the incisal point (%.3f, %.3f, %.3f) mm is out of the "
                           "kinematic model's reach under its condylar guidance (%.4f mm off)",
                           target[0], target[1], target[2], miss);
        break;
      }
      if (miss > m->max_ik_miss_mm) m->max_ik_miss_mm = miss;
      jaw_kin_pose_to_pose(&k, &q, &P);
    }
    if (kind == QUAT || kind == EULER)
      conjugate(&F, &P, &m->pose[r]);
    else
      m->pose[r] = P;
  }
  jaw_csv_free(&t);
  if (st != JAW_STATUS_OK) {
    jaw_motion_destroy(m);
    return st;
  }
  *out = m;
  return JAW_STATUS_OK;
}
