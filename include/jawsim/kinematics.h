/* The 4-DOF kinematic model of the mandible (Jehn 2021 Sec. 5.1, after Wen et al.): the
 * transform of the instantaneous frame (Eq. 5.1) with both condyles on their condylar paths,
 * forward kinematics from (X, Y, beta, gamma), inverse kinematics of the incisal point by
 * NLopt's SLSQP within the bounds of Table 5.1, and the torques about the instantaneous axes
 * for a force at the incisal point (Eq. 5.4).
 *
 * Frames: the model frame (x anterior, y left, z superior, origin at the condylar midpoint
 * at rest); the instantaneous frame moves with the mandible and coincides with the model
 * frame at rest. The pose q = (X, Y, Z, alpha, beta, gamma): the instantaneous frame's
 * origin, mm, and its rotations about x, y and z, degrees, composed as
 * R = Rz(gamma) Ry(beta) Rx(alpha) (Eq. 5.1). Each condyle centre keeps to its path
 * (jawsim/condylar_path.h): z - z_rest = Z(x - x_rest), and the two paths fix alpha and Z
 * for given X, Y, beta, gamma. Lengths mm, angles degrees, forces N, torques N mm. */
#ifndef JAWSIM_KINEMATICS_H
#define JAWSIM_KINEMATICS_H

#include "jawsim/condylar_path.h"
#include "jawsim/error.h"
#include "jawsim/export.h"
#include "jawsim/model.h"

JAW_API_BEGIN
#ifdef __cplusplus
extern "C" {
#endif

/* A pose of the instantaneous frame. */
typedef struct jaw_kin_pose {
  double X, Y, Z;            /* mm */
  double alpha, beta, gamma; /* degrees: about x (roll), y (opening), z (yaw) */
} jaw_kin_pose;

/* The kinematic model. */
typedef struct jaw_kin_def {
  double condyle_right_mm[3]; /* condyle centres at rest, model frame, mm */
  double condyle_left_mm[3];
  double incisal_mm[3];          /* incisal point at rest, model frame, mm */
  jaw_condylar_path_def path[2]; /* left [0], right [1] */
  jaw_kin_pose lo, hi;           /* bounds (Table 5.1) */
} jaw_kin_def;

/* The ArtiSynth jaw model's kinematics of Jehn 2021: condyles at (0, -+45.425, 0), incisal
 * point (79.41, 0, -37.87) mm, slope group CG on both sides, the bounds of Table 5.1 with
 * X up to 16 mm (Sec. 6.1): X 0..16, Y -2..2, Z -7..0 mm, alpha -4..4, beta -4..34,
 * gamma -10..10 degrees. */
jaw_kin_def jaw_kin_def_default(void);

/* The kinematics of a compiled model: its condyle_left, condyle_right and incisal_point
 * landmarks, its joints' condylar paths (`tmj.path`), the default bounds.
 * JAW_STATUS_ERR_INVALID (naming the landmark) when one is missing. */
jaw_status jaw_kin_def_from_model(const jaw_model *m, jaw_kin_def *out, jaw_error *err);

/* The model transform of a pose (Eq. 5.1): x_model = R x_instantaneous + t; R row-major,
 * t mm. */
void jaw_kin_transform(const jaw_kin_pose *q, double R[9], double t[3]);

/* The distance of each condyle centre from its path at pose q, mm: res[0] left, res[1]
 * right (z - Z(x), both relative to the rest position). */
void jaw_kin_path_residual(const jaw_kin_def *k, const jaw_kin_pose *q, double res[2]);

/* Forward kinematics: for q->X, Y, beta, gamma, solve alpha and Z (Newton) so that both
 * condyles are on their paths; the incisal point to ip_mm (may be NULL). JAW_STATUS_ERR_INVALID
 * when no solution is found within |alpha| <= 30 degrees and |Z| <= 30 mm. */
jaw_status jaw_kin_forward(const jaw_kin_def *k, jaw_kin_pose *q, double ip_mm[3], jaw_error *err);

/* Inverse kinematics: the pose within the bounds with both condyles on their paths that puts
 * the incisal point at target_mm, by SLSQP (NLopt) from *q (the warm start; the previous
 * pose along a path) to *q. *miss_mm gets the remaining distance. JAW_STATUS_ERR_INVALID when
 * the target is out of reach (miss above 1e-4 mm: *q is still the best pose found). */
jaw_status jaw_kin_inverse(const jaw_kin_def *k, const double target_mm[3], jaw_kin_pose *q,
                           double *miss_mm, jaw_error *err);

/* The torques about the instantaneous axes for a force f_N (model frame) at the incisal point
 * at pose q: T = IP_I x (R^T F) (Eq. 5.4), N mm. */
void jaw_kin_torque(const jaw_kin_def *k, const jaw_kin_pose *q, const double f_N[3],
                    double torque_Nmm[3]);

#ifdef __cplusplus
}
#endif
JAW_API_END
#endif
