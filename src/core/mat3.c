/* 3x3 matrix helpers and a cyclic Jacobi eigen-solver. */
#include <math.h>
#include <string.h>

#include "core/mat3.h"

void jaw_mat3_mul(const double A[9], const double B[9], double C[9]) {
  double T[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      T[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
  memcpy(C, T, sizeof(T));
}

void jaw_mat3_transpose(const double A[9], double B[9]) {
  double T[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      T[3 * j + i] = A[3 * i + j];
  memcpy(B, T, sizeof(T));
}

int jaw_mat3_is_rotation(const double R[9], double tol) {
  for (int i = 0; i < 9; ++i)
    if (!isfinite(R[i])) return 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double d = R[3 * i] * R[3 * j] + R[3 * i + 1] * R[3 * j + 1] + R[3 * i + 2] * R[3 * j + 2];
      if (fabs(d - (i == j)) > tol) return 0;
    }
  double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
               R[2] * (R[3] * R[7] - R[4] * R[6]);
  return det > 0;
}

void jaw_mat3_axis_angle(const double axis[3], double angle_deg, double R[9]) {
  double l = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  double k[3] = {axis[0] / l, axis[1] / l, axis[2] / l};
  double a = angle_deg * (JAW_PI / 180.0), c = cos(a), s = sin(a), t = 1.0 - c;
  R[0] = c + t * k[0] * k[0];
  R[1] = t * k[0] * k[1] - s * k[2];
  R[2] = t * k[0] * k[2] + s * k[1];
  R[3] = t * k[1] * k[0] + s * k[2];
  R[4] = c + t * k[1] * k[1];
  R[5] = t * k[1] * k[2] - s * k[0];
  R[6] = t * k[2] * k[0] - s * k[1];
  R[7] = t * k[2] * k[1] + s * k[0];
  R[8] = c + t * k[2] * k[2];
}

void jaw_mat3_sym_eigen(const double Ain[9], double w[3], double V[9]) {
  double A[9];
  memcpy(A, Ain, sizeof(A));
  double v[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (int sweep = 0; sweep < 50; ++sweep) {
    double off = fabs(A[1]) + fabs(A[2]) + fabs(A[5]);
    double scale = fabs(A[0]) + fabs(A[4]) + fabs(A[8]);
    if (off <= 1e-15 * (scale > 0 ? scale : 1)) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        double apq = A[3 * p + q];
        if (apq == 0) continue;
        double app = A[3 * p + p], aqq = A[3 * q + q];
        double theta = (aqq - app) / (2 * apq);
        double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1));
        double c = 1 / sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; ++k) { /* A = J^T A J */
          double akp = A[3 * k + p], akq = A[3 * k + q];
          A[3 * k + p] = c * akp - s * akq;
          A[3 * k + q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {
          double apk = A[3 * p + k], aqk = A[3 * q + k];
          A[3 * p + k] = c * apk - s * aqk;
          A[3 * q + k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          double vkp = v[3 * k + p], vkq = v[3 * k + q];
          v[3 * k + p] = c * vkp - s * vkq;
          v[3 * k + q] = s * vkp + c * vkq;
        }
      }
  }
  double d[3] = {A[0], A[4], A[8]};
  int idx[3] = {0, 1, 2};
  for (int i = 0; i < 2; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (d[idx[j]] < d[idx[i]]) {
        int t = idx[i];
        idx[i] = idx[j];
        idx[j] = t;
      }
  for (int j = 0; j < 3; ++j) {
    w[j] = d[idx[j]];
    /* sign convention: the largest-magnitude component of each eigenvector is positive */
    int big = 0;
    for (int k = 1; k < 3; ++k)
      if (fabs(v[3 * k + idx[j]]) > fabs(v[3 * big + idx[j]])) big = k;
    double sgn = v[3 * big + idx[j]] < 0 ? -1.0 : 1.0;
    for (int k = 0; k < 3; ++k)
      V[3 * k + j] = sgn * v[3 * k + idx[j]];
  }
  double det = V[0] * (V[4] * V[8] - V[5] * V[7]) - V[1] * (V[3] * V[8] - V[5] * V[6]) +
               V[2] * (V[3] * V[7] - V[4] * V[6]);
  if (det < 0)
    for (int k = 0; k < 3; ++k)
      V[3 * k + 2] = -V[3 * k + 2];
}

jaw_quat jaw_mat3_to_quat(const double R[9]) {
  jaw_quat q;
  double tr = R[0] + R[4] + R[8];
  if (tr > 0) {
    double s = sqrt(tr + 1.0) * 2;
    q.w = 0.25 * s;
    q.x = (R[7] - R[5]) / s;
    q.y = (R[2] - R[6]) / s;
    q.z = (R[3] - R[1]) / s;
  } else if (R[0] > R[4] && R[0] > R[8]) {
    double s = sqrt(1.0 + R[0] - R[4] - R[8]) * 2;
    q.w = (R[7] - R[5]) / s;
    q.x = 0.25 * s;
    q.y = (R[1] + R[3]) / s;
    q.z = (R[2] + R[6]) / s;
  } else if (R[4] > R[8]) {
    double s = sqrt(1.0 + R[4] - R[0] - R[8]) * 2;
    q.w = (R[2] - R[6]) / s;
    q.x = (R[1] + R[3]) / s;
    q.y = 0.25 * s;
    q.z = (R[5] + R[7]) / s;
  } else {
    double s = sqrt(1.0 + R[8] - R[0] - R[4]) * 2;
    q.w = (R[3] - R[1]) / s;
    q.x = (R[2] + R[6]) / s;
    q.y = (R[5] + R[7]) / s;
    q.z = 0.25 * s;
  }
  if (q.w < 0) {
    q.w = -q.w;
    q.x = -q.x;
    q.y = -q.y;
    q.z = -q.z;
  }
  double n = sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  q.w /= n;
  q.x /= n;
  q.y /= n;
  q.z /= n;
  return q;
}

void jaw_quat_to_mat3(jaw_quat q, double R[9]) {
  double w = q.w, x = q.x, y = q.y, z = q.z;
  R[0] = 1 - 2 * (y * y + z * z);
  R[1] = 2 * (x * y - w * z);
  R[2] = 2 * (x * z + w * y);
  R[3] = 2 * (x * y + w * z);
  R[4] = 1 - 2 * (x * x + z * z);
  R[5] = 2 * (y * z - w * x);
  R[6] = 2 * (x * z - w * y);
  R[7] = 2 * (y * z + w * x);
  R[8] = 1 - 2 * (x * x + y * y);
}

/* The trace bounds it: the other two eigenvalues are >= 0. */
double jaw_mat3_sym_psd_max_eigenvalue(const double A[9]) {
  double tr = A[0] + A[4] + A[8];
  double p1 = A[1] * A[1] + A[2] * A[2] + A[5] * A[5];
  double q = tr / 3.0;
  double d0 = A[0] - q, d1 = A[4] - q, d2 = A[8] - q;
  double p2 = d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1;
  if (!(p2 > 0)) return tr > 0 ? q : 0; /* a multiple of the identity */
  double p = sqrt(p2 / 6.0);
  /* B = (A - q I) / p; r = det(B) / 2 */
  double b0 = d0 / p, b4 = d1 / p, b8 = d2 / p, b1 = A[1] / p, b2 = A[2] / p, b5 = A[5] / p;
  double r = 0.5 * (b0 * (b4 * b8 - b5 * b5) - b1 * (b1 * b8 - b5 * b2) + b2 * (b1 * b5 - b4 * b2));
  r = r < -1 ? -1 : (r > 1 ? 1 : r);
  double l = q + 2.0 * p * cos(acos(r) / 3.0);
  l = l * (1 + 1e-12) + 1e-15 * tr;
  return l < tr ? (l > 0 ? l : 0) : tr;
}
