/* Private: checking a rigid pose (jaw_pose, collide.h) once for every module that takes one. */
#ifndef JAW_COLLIDE_POSE_H
#define JAW_COLLIDE_POSE_H

#include "core/mat3.h"
#include "jawsim/collide.h"

/* Tolerance on R R^T - I (largest entry) and on det R - 1. */
#define JAW_POSE_TOLERANCE 1e-6

/* JAW_STATUS_OK for a rigid motion: every entry finite, R orthonormal with determinant +1 within
 * JAW_POSE_TOLERANCE. Otherwise JAW_STATUS_ERR_INVALID with a message "<what>: ..." giving the
 * offending entry or the deviation. */
jaw_status jaw_pose_check(const jaw_pose *p, const char *what, jaw_error *err);

/* Where a point x of the posed mesh's own frame is: R x + t, mm. */
static inline jaw_v3 jaw_pose_apply(const jaw_pose *p, const double x[3]) {
  return jaw_v3_add(jaw_mat3_apply(p->R, jaw_v3_load(x)), jaw_v3_load(p->t_mm));
}

#endif
