/* The 4-DOF kinematic model (jawsim/kinematics.h). */
#define _XOPEN_SOURCE 700
#include "jawsim/kinematics.h"

#include <math.h>
#include <nlopt.h>
#include <string.h>

#define DEG (M_PI / 180.0)

jaw_kin_def jaw_kin_def_default(void) {
  jaw_kin_def k;
  memset(&k, 0, sizeof(k));
  k.condyle_right_mm[1] = -45.425;
  k.condyle_left_mm[1] = 45.425;
  k.incisal_mm[0] = 79.41;
  k.incisal_mm[2] = -37.87;
  k.path[0] = k.path[1] = jaw_condylar_path_def_default();
  k.lo = (jaw_kin_pose){0, -2, -7, -4, -4, -10};
  k.hi = (jaw_kin_pose){16, 2, 0, 4, 34, 10};
  return k;
}

jaw_status jaw_kin_def_from_model(const jaw_model *m, jaw_kin_def *out, jaw_error *err) {
  if (!m || !out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "kinematics: no model or output");
  const int idx[3] = {m->landmark_condyle_left, m->landmark_condyle_right, m->landmark_incisal};
  static const char *const names[3] = {"condyle_left", "condyle_right", "incisal_point"};
  for (int i = 0; i < 3; ++i)
    if (idx[i] < 0)
      return jaw_error_set(err, JAW_STATUS_ERR_INVALID, m->def.source_file, -1, -1, "landmarks", -1,
                           "kinematics: the model has no landmark '%s'", names[i]);
  *out = jaw_kin_def_default();
  memcpy(out->condyle_left_mm, m->def.landmarks[idx[0]].point_mm, sizeof(out->condyle_left_mm));
  memcpy(out->condyle_right_mm, m->def.landmarks[idx[1]].point_mm, sizeof(out->condyle_right_mm));
  memcpy(out->incisal_mm, m->def.landmarks[idx[2]].point_mm, sizeof(out->incisal_mm));
  out->path[0] = m->def.tmj[0].path;
  out->path[1] = m->def.tmj[1].path;
  return JAW_STATUS_OK;
}

void jaw_kin_transform(const jaw_kin_pose *q, double R[9], double t[3]) {
  double ca = cos(q->alpha * DEG), sa = sin(q->alpha * DEG), cb = cos(q->beta * DEG),
         sb = sin(q->beta * DEG), cg = cos(q->gamma * DEG), sg = sin(q->gamma * DEG);
  const double M[9] = {cg * cb,
                       -sg * ca + cg * sb * sa,
                       sg * sa + cg * sb * ca,
                       sg * cb,
                       cg * ca + sg * sb * sa,
                       -cg * sa + sg * sb * ca,
                       -sb,
                       cb * sa,
                       cb * ca};
  memcpy(R, M, sizeof(M));
  t[0] = q->X;
  t[1] = q->Y;
  t[2] = q->Z;
}

/* Where the body point p (model frame at rest) is at pose q: the instantaneous frame's origin
 * is the condylar midpoint o at rest. */
static void place(const jaw_kin_def *k, const jaw_kin_pose *q, const double p[3], double out[3]) {
  double R[9], t[3], o[3];
  jaw_kin_transform(q, R, t);
  for (int i = 0; i < 3; ++i)
    o[i] = 0.5 * (k->condyle_left_mm[i] + k->condyle_right_mm[i]);
  for (int i = 0; i < 3; ++i) {
    double acc = o[i] + t[i];
    for (int j = 0; j < 3; ++j)
      acc += R[3 * i + j] * (p[j] - o[j]);
    out[i] = acc;
  }
}

void jaw_kin_path_residual(const jaw_kin_def *k, const jaw_kin_pose *q, double res[2]) {
  const double *c[2] = {k->condyle_left_mm, k->condyle_right_mm};
  for (int s = 0; s < 2; ++s) {
    double p[3];
    place(k, q, c[s], p);
    res[s] = (p[2] - c[s][2]) - jaw_condylar_path_z(&k->path[s], p[0] - c[s][0], NULL, NULL);
  }
}

jaw_status jaw_kin_forward(const jaw_kin_def *k, jaw_kin_pose *q, double ip_mm[3], jaw_error *err) {
  /* Newton on (alpha, Z) with a finite-difference Jacobian */
  for (int it = 0; it < 50; ++it) {
    double r[2];
    jaw_kin_path_residual(k, q, r);
    if (fabs(r[0]) < 1e-12 && fabs(r[1]) < 1e-12) break;
    double J[2][2];
    const double h[2] = {1e-6, 1e-6};
    for (int v = 0; v < 2; ++v) {
      jaw_kin_pose d = *q;
      if (v == 0)
        d.alpha += h[0];
      else
        d.Z += h[1];
      double rd[2];
      jaw_kin_path_residual(k, &d, rd);
      J[0][v] = (rd[0] - r[0]) / h[v];
      J[1][v] = (rd[1] - r[1]) / h[v];
    }
    double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    if (!(fabs(det) > 1e-14)) break;
    q->alpha -= (J[1][1] * r[0] - J[0][1] * r[1]) / det;
    q->Z -= (-J[1][0] * r[0] + J[0][0] * r[1]) / det;
  }
  double r[2];
  jaw_kin_path_residual(k, q, r);
  if (!(fabs(r[0]) < 1e-9 && fabs(r[1]) < 1e-9) || !(fabs(q->alpha) <= 30) || !(fabs(q->Z) <= 30))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "kinematics: no pose puts both condyles on their paths at X %.3f mm, "
                         "Y %.3f mm, beta %.3f deg, gamma %.3f deg",
                         q->X, q->Y, q->beta, q->gamma);
  if (ip_mm) place(k, q, k->incisal_mm, ip_mm);
  return JAW_STATUS_OK;
}

/* ---- inverse kinematics: SLSQP over the 6 pose numbers ---- */

typedef struct ik_ctx {
  const jaw_kin_def *k;
  const double *target;
  int side; /* the constraint's condyle */
} ik_ctx;

static jaw_kin_pose pose_of(const double *x) {
  jaw_kin_pose q = {x[0], x[1], x[2], x[3], x[4], x[5]};
  return q;
}

static double ik_objective_at(const ik_ctx *c, const double *x) {
  jaw_kin_pose q = pose_of(x);
  double ip[3];
  place(c->k, &q, c->k->incisal_mm, ip);
  double d = 0;
  for (int i = 0; i < 3; ++i)
    d += (ip[i] - c->target[i]) * (ip[i] - c->target[i]);
  return d;
}

/* Central differences of f at x (n numbers) into grad. */
static void fd_gradient(double (*f)(const ik_ctx *, const double *), const ik_ctx *c,
                        const double *x, unsigned n, double *grad) {
  double y[6];
  memcpy(y, x, sizeof(y));
  for (unsigned i = 0; i < n; ++i) {
    const double h = 1e-7;
    y[i] = x[i] + h;
    double fp = f(c, y);
    y[i] = x[i] - h;
    double fm = f(c, y);
    y[i] = x[i];
    grad[i] = (fp - fm) / (2 * h);
  }
}

static double ik_objective(unsigned n, const double *x, double *grad, void *data) {
  if (grad) fd_gradient(ik_objective_at, data, x, n, grad);
  return ik_objective_at(data, x);
}

static double ik_constraint_at(const ik_ctx *c, const double *x) {
  jaw_kin_pose q = pose_of(x);
  double r[2];
  jaw_kin_path_residual(c->k, &q, r);
  return r[c->side];
}

static double ik_constraint(unsigned n, const double *x, double *grad, void *data) {
  if (grad) fd_gradient(ik_constraint_at, data, x, n, grad);
  return ik_constraint_at(data, x);
}

/* One SLSQP solve from *q; the miss after forward kinematics (INFINITY: none). */
static double solve_once(const jaw_kin_def *k, const double target[3], jaw_kin_pose *q,
                         int *result) {
  double x[6] = {q->X, q->Y, q->Z, q->alpha, q->beta, q->gamma};
  const double lo[6] = {k->lo.X, k->lo.Y, k->lo.Z, k->lo.alpha, k->lo.beta, k->lo.gamma};
  const double hi[6] = {k->hi.X, k->hi.Y, k->hi.Z, k->hi.alpha, k->hi.beta, k->hi.gamma};
  for (int i = 0; i < 6; ++i)
    x[i] = fmin(fmax(x[i], lo[i]), hi[i]);
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, 6);
  if (!opt) {
    *result = NLOPT_OUT_OF_MEMORY;
    return INFINITY;
  }
  ik_ctx obj = {k, target, 0}, cl = {k, target, 0}, cr = {k, target, 1};
  nlopt_set_lower_bounds(opt, lo);
  nlopt_set_upper_bounds(opt, hi);
  nlopt_set_min_objective(opt, ik_objective, &obj);
  nlopt_add_equality_constraint(opt, ik_constraint, &cl, 1e-10);
  nlopt_add_equality_constraint(opt, ik_constraint, &cr, 1e-10);
  nlopt_set_ftol_abs(opt, 1e-16);
  nlopt_set_xtol_abs1(opt, 1e-12);
  nlopt_set_maxeval(opt, 2000);
  double f = 0;
  *result = nlopt_optimize(opt, x, &f);
  nlopt_destroy(opt);
  *q = pose_of(x);
  /* the condyles exactly on their paths for the X, Y, beta, gamma found */
  jaw_error e2;
  if (jaw_kin_forward(k, q, NULL, &e2) != JAW_STATUS_OK) return INFINITY;
  double ip[3];
  place(k, q, k->incisal_mm, ip);
  return sqrt((ip[0] - target[0]) * (ip[0] - target[0]) +
              (ip[1] - target[1]) * (ip[1] - target[1]) +
              (ip[2] - target[2]) * (ip[2] - target[2]));
}

/* The incisal point's miss at the 4-DOF pose (X, Y, beta, gamma) of *q (alpha and Z solved),
 * to r; 0 when the forward kinematics fails. */
static int ip_residual(const jaw_kin_def *k, const double target[3], jaw_kin_pose *q, double r[3]) {
  jaw_error e;
  double ip[3];
  if (jaw_kin_forward(k, q, ip, &e) != JAW_STATUS_OK) return 0;
  for (int i = 0; i < 3; ++i)
    r[i] = ip[i] - target[i];
  return 1;
}

/* Gauss-Newton on the four free numbers (minimum-norm steps, kept within the bounds): it
 * finishes what SLSQP leaves near a bound. Returns the miss. */
static double polish(const jaw_kin_def *k, const double target[3], jaw_kin_pose *q) {
  double r[3];
  if (!ip_residual(k, target, q, r)) return INFINITY;
  double *var[4] = {&q->X, &q->Y, &q->beta, &q->gamma};
  const double lo[4] = {k->lo.X, k->lo.Y, k->lo.beta, k->lo.gamma};
  const double hi[4] = {k->hi.X, k->hi.Y, k->hi.beta, k->hi.gamma};
  for (int it = 0; it < 30; ++it) {
    double miss = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    if (miss < 1e-10) break;
    double J[3][4];
    for (int v = 0; v < 4; ++v) {
      jaw_kin_pose d = *q;
      double *dv[4] = {&d.X, &d.Y, &d.beta, &d.gamma};
      double h = *var[v] + 1e-6 > hi[v] ? -1e-6 : 1e-6;
      *dv[v] += h;
      double rd[3];
      if (!ip_residual(k, target, &d, rd)) return miss;
      for (int i = 0; i < 3; ++i)
        J[i][v] = (rd[i] - r[i]) / h;
    }
    /* a free variable at its bound whose step would leave it is held: drop its column */
    int free_v[4] = {1, 1, 1, 1};
    double step[4] = {0};
    for (int pass = 0; pass < 2; ++pass) {
      double A[3][3] = {{0}}, b[3];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          for (int v = 0; v < 4; ++v)
            A[i][j] += free_v[v] * J[i][v] * J[j][v];
      for (int i = 0; i < 3; ++i)
        A[i][i] += 1e-12, b[i] = -r[i];
      /* solve A y = b (3x3, Cramer) */
      double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                   A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                   A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
      if (!(fabs(det) > 0)) return miss;
      double y[3];
      for (int c = 0; c < 3; ++c) {
        double M[3][3];
        memcpy(M, A, sizeof(M));
        for (int i = 0; i < 3; ++i)
          M[i][c] = b[i];
        y[c] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) /
               det;
      }
      int changed = 0;
      for (int v = 0; v < 4; ++v) {
        step[v] = free_v[v] * (J[0][v] * y[0] + J[1][v] * y[1] + J[2][v] * y[2]);
        if (free_v[v] && ((*var[v] <= lo[v] && step[v] < 0) || (*var[v] >= hi[v] && step[v] > 0)))
          free_v[v] = 0, changed = 1;
      }
      if (!changed) break;
    }
    jaw_kin_pose keep = *q;
    for (int v = 0; v < 4; ++v)
      *var[v] = fmin(fmax(*var[v] + step[v], lo[v]), hi[v]);
    double rn[3];
    if (!ip_residual(k, target, q, rn) ||
        sqrt(rn[0] * rn[0] + rn[1] * rn[1] + rn[2] * rn[2]) >= miss) {
      *q = keep;
      ip_residual(k, target, q, r);
      break;
    }
    memcpy(r, rn, sizeof(r));
  }
  return sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
}

jaw_status jaw_kin_inverse(const jaw_kin_def *k, const double target[3], jaw_kin_pose *q,
                           double *miss_mm, jaw_error *err) {
  /* from the warm start; when that misses, from starts spread over the opening range (SLSQP
   * is local), the yaw aimed at the target */
  jaw_kin_pose best = *q, s;
  int rc = 0, r2;
  double miss = solve_once(k, target, &best, &rc);
  if (!(miss <= 1e-4)) miss = polish(k, target, &best);
  double o[3], ip0[3];
  for (int i = 0; i < 3; ++i) {
    o[i] = 0.5 * (k->condyle_left_mm[i] + k->condyle_right_mm[i]);
    ip0[i] = k->incisal_mm[i] - o[i];
  }
  double yaw = atan2(target[1] - o[1], target[0] - o[0]) / DEG - atan2(ip0[1], ip0[0]) / DEG;
  static const double starts[][2] = {{3, 8}, {7.5, 16}, {11, 24}, {15, 32}};
  for (size_t i = 0; i < sizeof(starts) / sizeof(starts[0]) && !(miss <= 1e-4); ++i) {
    s = (jaw_kin_pose){
        starts[i][0], 0, 0, 0, starts[i][1], fmin(fmax(yaw, k->lo.gamma), k->hi.gamma)};
    double m = solve_once(k, target, &s, &r2);
    if (!(m <= 1e-4)) m = polish(k, target, &s);
    if (m < miss) {
      miss = m;
      best = s;
      rc = r2;
    }
  }
  *q = best;
  if (miss_mm) *miss_mm = miss;
  if (!(miss <= 1e-4))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "kinematics: the incisal point (%.3f, %.3f, %.3f) mm is out of reach "
                         "(missed by %.3g mm; SLSQP %d)",
                         target[0], target[1], target[2], miss, rc);
  return JAW_STATUS_OK;
}

void jaw_kin_torque(const jaw_kin_def *k, const jaw_kin_pose *q, const double f[3], double T[3]) {
  double R[9], t[3], o[3], fb[3], ip[3];
  jaw_kin_transform(q, R, t);
  for (int i = 0; i < 3; ++i) {
    o[i] = 0.5 * (k->condyle_left_mm[i] + k->condyle_right_mm[i]);
    ip[i] = k->incisal_mm[i] - o[i];
  }
  for (int i = 0; i < 3; ++i)
    fb[i] = R[i] * f[0] + R[3 + i] * f[1] + R[6 + i] * f[2]; /* R^T F */
  T[0] = ip[1] * fb[2] - ip[2] * fb[1];
  T[1] = ip[2] * fb[0] - ip[0] * fb[2];
  T[2] = ip[0] * fb[1] - ip[1] * fb[0];
}
