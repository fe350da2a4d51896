/* Private: the geometry of registering a template anatomy onto a patient's: the model frame
 * from landmarks, a least-squares similarity between landmark sets, and a thin-plate spline
 * through the residuals. Lengths mm. */
#ifndef JAW_PATIENT_REGISTER_H
#define JAW_PATIENT_REGISTER_H

#include "jawsim/error.h"

/* The occlusal frame of five landmarks (points in any one frame, mm): origin o at the
 * condylar midpoint; z the unit normal of the plane through the incisal point and both
 * first molars, pointing to the side of the condyles; x the direction from o to the incisal
 * point projected into that plane; y = z x x (to the subject's left when the landmarks are
 * named as the subject's). R holds the axes as columns (row-major), so a point p of the
 * frame has coordinates R^T (p - o). JAW_STATUS_ERR_INVALID (naming the fault in err) when
 * the points do not span a frame: the incisal point within 1 mm of the condylar midpoint,
 * the occlusal triangle degenerate (area below 1 mm^2), or the condyles on the wrong side
 * (their left-right axis against y). */
jaw_status jaw_reg_occlusal_frame(const double condyle_left[3], const double condyle_right[3],
                                  const double incisal[3], const double molar_left[3],
                                  const double molar_right[3], double R[9], double o[3],
                                  jaw_error *err);

/* A similarity y = s R x + t. */
typedef struct jaw_similarity {
  double s;    /* scale, dimensionless (> 0) */
  double R[9]; /* rotation, row-major */
  double t[3]; /* translation, mm */
} jaw_similarity;

/* The identity similarity. */
jaw_similarity jaw_similarity_identity(void);
/* y = s R x + t. */
void jaw_similarity_apply(const jaw_similarity *S, const double x[3], double y[3]);

/* The least-squares similarity taking the n points x onto y (Umeyama 1991: the rotation
 * from the SVD of the cross-covariance, reflections excluded). JAW_STATUS_ERR_INVALID when
 * n < 3 or the x are collinear (no rotation is determined). */
jaw_status jaw_reg_similarity(int n, const double (*x)[3], const double (*y)[3],
                              jaw_similarity *out, jaw_error *err);

/* The 3D thin-plate spline (kernel |r|) d(p) = sum_i w_i |p - c_i| + a0 + A p interpolating
 * the displacements d_i at the centres c_i (n of them, at most JAW_TPS_MAX). */
#define JAW_TPS_MAX 64
typedef struct jaw_tps {
  int n;
  double c[JAW_TPS_MAX][3];
  double w[JAW_TPS_MAX][3];
  double a[4][3]; /* a[0]: constant; a[1..3]: the linear part's rows for x, y, z */
} jaw_tps;

/* Fit the spline through (c_i, d_i). JAW_STATUS_ERR_INVALID when n > JAW_TPS_MAX, n < 4 or
 * the centres are coplanar (the affine part is not determined). */
jaw_status jaw_tps_fit(int n, const double (*c)[3], const double (*d)[3], jaw_tps *out,
                       jaw_error *err);
/* The displacement at p. */
void jaw_tps_eval(const jaw_tps *t, const double p[3], double d[3]);

#endif
