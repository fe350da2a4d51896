/* Registration geometry (register.h). */
#include "patient/register.h"

#include <math.h>
#include <string.h>

#include "core/mat3.h"
#include "core/vec.h"

jaw_status jaw_reg_occlusal_frame(const double cl[3], const double cr[3], const double inc[3],
                                  const double ml[3], const double mr[3], double R[9], double o[3],
                                  jaw_error *err) {
  jaw_v3 L = jaw_v3_load(cl), Rr = jaw_v3_load(cr), I = jaw_v3_load(inc);
  jaw_v3 M1 = jaw_v3_load(ml), M2 = jaw_v3_load(mr);
  jaw_v3 O = jaw_v3_scale(jaw_v3_add(L, Rr), 0.5);
  jaw_v3 n = jaw_v3_cross(jaw_v3_sub(M1, I), jaw_v3_sub(M2, I));
  double area2 = jaw_v3_norm(n);
  if (!(area2 >= 2.0))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "the incisal point and the first molars span no occlusal plane "
                         "(triangle area %.3g mm^2; at least 1 mm^2)",
                         0.5 * area2);
  jaw_v3 z = jaw_v3_scale(n, 1.0 / area2);
  if (jaw_v3_dot(z, jaw_v3_sub(O, I)) < 0) z = jaw_v3_scale(z, -1.0);
  jaw_v3 d = jaw_v3_sub(I, O);
  jaw_v3 x = jaw_v3_sub(d, jaw_v3_scale(z, jaw_v3_dot(d, z)));
  double lx = jaw_v3_norm(x);
  if (!(lx >= 1.0))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "the incisal point lies %.3g mm in front of the condylar midpoint along "
                         "the occlusal plane (at least 1 mm)",
                         lx);
  x = jaw_v3_scale(x, 1.0 / lx);
  jaw_v3 y = jaw_v3_cross(z, x);
  if (jaw_v3_dot(y, jaw_v3_sub(L, Rr)) <= 0)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "condyle_left lies to the right of condyle_right in the frame of the "
                         "incisal point and the molars: are left and right swapped, or the "
                         "meshes mirrored?");
  const jaw_v3 ax[3] = {x, y, z};
  for (int c = 0; c < 3; ++c) {
    R[0 + c] = ax[c].x;
    R[3 + c] = ax[c].y;
    R[6 + c] = ax[c].z;
  }
  jaw_v3_store(O, o);
  return JAW_STATUS_OK;
}

jaw_similarity jaw_similarity_identity(void) {
  jaw_similarity S = {1.0, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0}};
  return S;
}

void jaw_similarity_apply(const jaw_similarity *S, const double x[3], double y[3]) {
  jaw_v3 r = jaw_mat3_apply(S->R, jaw_v3_load(x));
  for (int k = 0; k < 3; ++k)
    y[k] = S->s * (&r.x)[k] + S->t[k];
}

jaw_status jaw_reg_similarity(int n, const double (*x)[3], const double (*y)[3],
                              jaw_similarity *out, jaw_error *err) {
  if (n < 3)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "a similarity needs at least 3 landmark pairs, got %d", n);
  double mx[3] = {0}, my[3] = {0};
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      mx[k] += x[i][k] / n;
      my[k] += y[i][k] / n;
    }
  /* cross-covariance C = 1/n sum (y - my)(x - mx)^T and the variance of x */
  double C[9] = {0}, var = 0;
  for (int i = 0; i < n; ++i) {
    double a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      a[k] = x[i][k] - mx[k];
      b[k] = y[i][k] - my[k];
      var += a[k] * a[k] / n;
    }
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        C[3 * r + c] += b[r] * a[c] / n;
  }
  /* C = U D V^T from the eigen decomposition of C^T C = V D^2 V^T */
  double Ct[9], CtC[9], w[3], V[9];
  jaw_mat3_transpose(C, Ct);
  jaw_mat3_mul(Ct, C, CtC);
  jaw_mat3_sym_eigen(CtC, w, V);
  /* order the singular values descending */
  int ord[3] = {0, 1, 2};
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (w[ord[j]] > w[ord[i]]) {
        int t = ord[i];
        ord[i] = ord[j];
        ord[j] = t;
      }
  jaw_v3 v[3], u[3];
  double sv[3];
  for (int i = 0; i < 3; ++i) {
    v[i] = jaw_v3_make(V[ord[i]], V[3 + ord[i]], V[6 + ord[i]]);
    sv[i] = sqrt(fmax(w[ord[i]], 0.0));
  }
  if (!(sv[1] > 1e-9 * fmax(sv[0], 1e-300)) || !(var > 0))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "the %d landmarks are collinear: they fix no rotation", n);
  for (int i = 0; i < 2; ++i)
    u[i] = jaw_v3_scale(jaw_mat3_apply(C, v[i]), 1.0 / sv[i]);
  /* Gram-Schmidt against rounding, third column completing a right-handed basis */
  u[0] = jaw_v3_normalize(u[0]);
  u[1] = jaw_v3_normalize(jaw_v3_sub(u[1], jaw_v3_scale(u[0], jaw_v3_dot(u[0], u[1]))));
  u[2] = jaw_v3_cross(u[0], u[1]);
  v[2] = jaw_v3_cross(v[0], v[1]);
  /* the sign of the third singular value: C's orientation against the proper basis */
  double s3 = jaw_v3_dot(u[2], jaw_mat3_apply(C, v[2]));
  /* R = sum u_i v_i^T (proper rotation); scale = (sv0 + sv1 + s3) / var */
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double acc = 0;
      for (int i = 0; i < 3; ++i)
        acc += (&u[i].x)[r] * (&v[i].x)[c];
      out->R[3 * r + c] = acc;
    }
  out->s = (sv[0] + sv[1] + s3) / var;
  if (!(out->s > 0))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "the landmarks match only mirrored (scale %.3g): are left and right "
                         "swapped?",
                         out->s);
  jaw_v3 rm = jaw_mat3_apply(out->R, jaw_v3_load(mx));
  for (int k = 0; k < 3; ++k)
    out->t[k] = my[k] - out->s * (&rm.x)[k];
  return JAW_STATUS_OK;
}

static double dist3(const double a[3], const double b[3]) {
  double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

jaw_status jaw_tps_fit(int n, const double (*c)[3], const double (*d)[3], jaw_tps *out,
                       jaw_error *err) {
  if (n < 4 || n > JAW_TPS_MAX)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "a thin-plate spline takes 4 to %d landmarks, got %d", JAW_TPS_MAX, n);
  /* coplanar centres (the smallest spread across them below 1e-6 of the largest) leave the
   * affine part undetermined */
  double mean[3] = {0, 0, 0}, cov[9] = {0}, ev[3], V[9];
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      mean[k] += c[i][k] / n;
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k)
        cov[3 * r + k] += (c[i][r] - mean[r]) * (c[i][k] - mean[k]) / n;
  jaw_mat3_sym_eigen(cov, ev, V);
  if (!(sqrt(fmax(ev[0], 0.0)) > 1e-6 * sqrt(fmax(ev[2], 0.0))))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "the %d landmarks are coplanar: a thin-plate spline through them is not "
                         "determined",
                         n);
  /* [K P; P^T 0] [w; a] = [d; 0], K_ij = |c_i - c_j|, P_i = [1 x y z] */
  enum { M = JAW_TPS_MAX + 4 };
  static _Thread_local double A[M][M], B[M][3];
  int m = n + 4;
  memset(A, 0, sizeof(A));
  memset(B, 0, sizeof(B));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j)
      A[i][j] = dist3(c[i], c[j]);
    A[i][n] = A[n][i] = 1.0;
    for (int k = 0; k < 3; ++k) {
      A[i][n + 1 + k] = A[n + 1 + k][i] = c[i][k];
      B[i][k] = d[i][k];
    }
  }
  /* Gaussian elimination with partial pivoting; the scale of a pivot is judged against its
   * row's largest entry so that millimetre and unit entries compare fairly */
  for (int col = 0; col < m; ++col) {
    int piv = col;
    for (int r = col + 1; r < m; ++r)
      if (fabs(A[r][col]) > fabs(A[piv][col])) piv = r;
    double rowmax = 0;
    for (int k = 0; k < m; ++k)
      rowmax = fmax(rowmax, fabs(A[piv][k]));
    if (!(fabs(A[piv][col]) > 1e-12 * rowmax))
      return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                           "two of the %d landmarks coincide: a thin-plate spline through "
                           "them is not determined",
                           n);
    if (piv != col) {
      for (int k = 0; k < m; ++k) {
        double t = A[col][k];
        A[col][k] = A[piv][k];
        A[piv][k] = t;
      }
      for (int k = 0; k < 3; ++k) {
        double t = B[col][k];
        B[col][k] = B[piv][k];
        B[piv][k] = t;
      }
    }
    for (int r = col + 1; r < m; ++r) {
      double f = A[r][col] / A[col][col];
      if (f == 0) continue;
      for (int k = col; k < m; ++k)
        A[r][k] -= f * A[col][k];
      for (int k = 0; k < 3; ++k)
        B[r][k] -= f * B[col][k];
    }
  }
  for (int r = m - 1; r >= 0; --r)
    for (int k = 0; k < 3; ++k) {
      double acc = B[r][k];
      for (int j = r + 1; j < m; ++j)
        acc -= A[r][j] * B[j][k];
      B[r][k] = acc / A[r][r];
    }
  out->n = n;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      out->c[i][k] = c[i][k];
      out->w[i][k] = B[i][k];
    }
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k)
      out->a[i][k] = B[n + i][k];
  return JAW_STATUS_OK;
}

void jaw_tps_eval(const jaw_tps *t, const double p[3], double d[3]) {
  for (int k = 0; k < 3; ++k)
    d[k] = t->a[0][k] + t->a[1][k] * p[0] + t->a[2][k] * p[1] + t->a[3][k] * p[2];
  for (int i = 0; i < t->n; ++i) {
    double r = dist3(p, t->c[i]);
    for (int k = 0; k < 3; ++k)
      d[k] += t->w[i][k] * r;
  }
}
