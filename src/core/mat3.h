/* 3x3 matrices (row-major double[9]) and symmetric eigen-decomposition. */
#ifndef JAW_CORE_MAT3_H
#define JAW_CORE_MAT3_H

#include "core/vec.h"

/* Eigen-decomposition of a symmetric matrix A = V diag(w) V^T by cyclic
 * Jacobi. Columns of V are eigenvectors; V is a proper rotation (det +1);
 * eigenvalues sorted ascending. Deterministic. */
void jaw_mat3_sym_eigen(const double A[9], double w[3], double V[9]);
/* The largest eigenvalue of a symmetric positive semi-definite A (row-major), from the
 * trigonometric solution of its characteristic cubic: a few dozen operations where
 * jaw_mat3_sym_eigen sweeps; rounded up by 1e-12 relative, never above the trace. */
double jaw_mat3_sym_psd_max_eigenvalue(const double A[9]);
/* Quaternion (w,x,y,z) of a rotation matrix. */
jaw_quat jaw_mat3_to_quat(const double R[9]);
/* Rotation matrix of a unit quaternion. */
void jaw_quat_to_mat3(jaw_quat q, double R[9]);
/* C = A B */
void jaw_mat3_mul(const double A[9], const double B[9], double C[9]);
/* B = A^T */
void jaw_mat3_transpose(const double A[9], double B[9]);
/* Is R a rotation: rows orthonormal within tol, determinant positive (no mirror)? */
int jaw_mat3_is_rotation(const double R[9], double tol);
/* R = the rotation by angle_deg degrees about axis (any non-zero length; right hand). */
void jaw_mat3_axis_angle(const double axis[3], double angle_deg, double R[9]);
/* y = A x */
static inline jaw_v3 jaw_mat3_apply(const double A[9], jaw_v3 x) {
  return jaw_v3_make(A[0] * x.x + A[1] * x.y + A[2] * x.z, A[3] * x.x + A[4] * x.y + A[5] * x.z,
                     A[6] * x.x + A[7] * x.y + A[8] * x.z);
}
/* y = A^T x */
static inline jaw_v3 jaw_mat3_apply_t(const double A[9], jaw_v3 x) {
  return jaw_v3_make(A[0] * x.x + A[3] * x.y + A[6] * x.z, A[1] * x.x + A[4] * x.y + A[7] * x.z,
                     A[2] * x.x + A[5] * x.y + A[8] * x.z);
}

#endif
