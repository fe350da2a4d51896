/* jawsim: the Posselt envelope, the border movements of the incisal point traced with the
 * 4-DOF kinematic model (jawsim/kinematics.h; Jehn 2021 Sec. 5.1.2, Fig. 5.2, after
 * Posselt's figure, Fig. 2.3), with the upper border limited by tooth contact (the pose
 * query, jawsim/contact.h) where a model is given.
 *
 * The sagittal envelope (Y = 0, gamma = 0) is the closed path, in the X-beta plane of the
 * instantaneous frame's forward translation X and opening rotation beta, through the corners
 * of Fig. 5.2:
 *   A-B  hinge opening: X at its lower bound, beta from the closed position A to hinge_deg;
 *   B-C  opening with translation: X and beta rise together (linearly) to their upper bounds
 *        C, the maximal opening (Jehn: 1.2 degrees per mm);
 *   C-D  closing with the condyles at maximal protrusion (X at its upper bound) down to D;
 *   D-A  the upper border back to the rest position. The kinematic model alone has no teeth:
 *        its upper border joins D (X upper bound, beta lower bound) to the rest pose A (X lower
 *        bound, beta 0) linearly in X and beta, Fig. 5.2's smooth D-A. With tooth contact, at
 *        each X the upper border is the highest incisal position (the smallest beta at or
 *        above that line) at which the occlusion pair does not penetrate, found by bisection
 *        on beta with the query's minimum gap; A and D move with it.
 * The frontal envelope is the closed path of the lateral border movements: from the rest,
 * laterotrusion to the subject's left along the upper border (gamma and Y rising to their
 * upper bounds together, X such that the working (left) condyle keeps its rest x, beta at the
 * upper border: the kinematic line or tooth contact), opening at full laterotrusion straight
 * in X-beta to the maximal opening C, back to the midline at C, and the same to the right
 * (mirrored bounds) back to the rest.
 *
 * Frames and units as in kinematics.h: model frame x anterior, y to the subject's left, z
 * superior, origin at the condylar midpoint at rest; lengths mm, angles degrees. */
#ifndef JAWSIM_ENVELOPE_H
#define JAWSIM_ENVELOPE_H

#include "error.h"
#include "export.h"
#include "kinematics.h"
#include "model.h"

JAW_API_BEGIN
#ifdef __cplusplus
extern "C" {
#endif

/* Which border movement a traced point lies on. */
typedef enum jaw_envelope_segment {
  JAW_ENVELOPE_SEGMENT_HINGE = 0,       /* sagittal A-B: rotation about the condylar axis */
  JAW_ENVELOPE_SEGMENT_OPENING,         /* sagittal B-C: rotation with translation */
  JAW_ENVELOPE_SEGMENT_ANTERIOR,        /* sagittal C-D: closing at maximal protrusion */
  JAW_ENVELOPE_SEGMENT_UPPER,           /* sagittal D-A: the upper border back to the rest */
  JAW_ENVELOPE_SEGMENT_LATERAL,         /* frontal: laterotrusion along the upper border */
  JAW_ENVELOPE_SEGMENT_LATERAL_OPENING, /* frontal: opening at full laterotrusion */
  JAW_ENVELOPE_SEGMENT_RETURN,          /* frontal: at maximal opening, to the midline */
  JAW_ENVELOPE_SEGMENT_COUNT
} jaw_envelope_segment;

/* The lower-case name of a segment ("hinge", "opening", "anterior", "upper", "lateral",
 * "lateral_opening", "return"); "?" for a value out of range. */
const char *jaw_envelope_segment_name(jaw_envelope_segment s);

/* The corners of Fig. 5.2. */
typedef enum jaw_envelope_corner {
  JAW_ENVELOPE_CORNER_A = 0, /* closed at the rest: X lower bound, upper border */
  JAW_ENVELOPE_CORNER_B,     /* end of the hinge opening: X lower bound, beta hinge_deg */
  JAW_ENVELOPE_CORNER_C,     /* maximal opening: X and beta at their upper bounds */
  JAW_ENVELOPE_CORNER_D,     /* closed at maximal protrusion: X upper bound, upper border */
  JAW_ENVELOPE_CORNER_COUNT
} jaw_envelope_corner;

/* What to trace. */
typedef struct jaw_envelope_def {
  /* resolution along the borders: the rotations (beta, and gamma in laterotrusion) in steps
   * of at most step_deg, degrees (0.01..10; default 0.5), X in steps of at most step_mm, mm
   * (0.01..10; default 0.25); the upper border is sampled at each X step */
  double step_deg;
  double step_mm;
  /* bounds of the instantaneous frame (default Table 5.1 of Jehn 2021: X 0..15, Y -2..2,
   * Z -7..0 mm, alpha -4..4, beta -4..34, gamma -10..10 degrees; the envelope uses these, not
   * the kinematic def's, whose X reaches 16 mm). X, Y, beta and gamma shape the borders; a
   * border pose whose solved alpha or Z leaves its bounds is counted
   * (jaw_envelope_summary.out_of_bounds). Need lo.X < hi.X, lo.beta < 0 <= hinge_deg <
   * hi.beta, lo.Y <= 0 <= hi.Y, lo.gamma <= 0 <= hi.gamma. */
  jaw_kin_pose lo, hi;
  /* end of the hinge opening B, degrees (default 16: Fig. 5.2, about 20 mm of inter-incisal
   * opening by pure rotation) */
  double hinge_deg;
  /* 1 (default): tooth contact bounds the upper border (needs a model with an occlusion
   * contact pair); 0: the kinematic bounds alone, as Fig. 5.2 */
  int teeth;
  /* the contact band: the bisection ends when the occlusion gap at the border pose is within
   * [0, band_mm], mm (0..10; default 0.02) or the beta bracket is below tol_deg */
  double band_mm;
  double tol_deg; /* the bisection's bracket on beta, degrees (0..1; default 1e-3) */
  /* called (when set) after every traced point with the points done and an upper bound of
   * the points to come, and once more at the end with done == total; NULL by default */
  void (*progress)(void *user, int done, int total);
  void *progress_user;
} jaw_envelope_def;

/* The defaults above. */
jaw_envelope_def jaw_envelope_def_default(void);

/* Check a def's ranges (above): JAW_STATUS_ERR_INVALID with err->key naming the field. */
jaw_status jaw_envelope_def_check(const jaw_envelope_def *def, jaw_error *err);

/* One traced point. */
typedef struct jaw_envelope_point {
  jaw_envelope_segment segment;
  int side;          /* frontal: +1 to the subject's left, -1 to the right; sagittal: 0 */
  jaw_kin_pose q;    /* the pose (alpha and Z from forward kinematics): mm, degrees */
  double ip_mm[3];   /* the incisal point, model frame, mm */
  double gap_mm;     /* the occlusion pair's minimum gap at the pose, mm (> 0 apart, < 0
                        penetrating; +INFINITY beyond the query's reach; NAN without a model
                        or without an occlusion pair) */
  int penetrating;   /* 1: the teeth penetrate at the pose (the query's verdict) */
  int tooth_limited; /* 1: tooth contact holds this point below the kinematic upper border */
} jaw_envelope_point;

/* What the traced envelope measures. */
typedef struct jaw_envelope_summary {
  jaw_envelope_point corner[JAW_ENVELOPE_CORNER_COUNT]; /* A, B, C, D */
  double rest_ip_mm[3];           /* the incisal point at the rest pose, model frame, mm */
  double max_opening_mm;          /* largest descent of the incisal point below its rest, mm */
  double max_opening_distance_mm; /* largest distance of the incisal point from its rest, mm */
  double max_protrusion_mm;       /* largest forward (+x) travel of the incisal point, mm */
  double laterotrusion_left_mm;   /* largest travel to the subject's left (+y), mm (>= 0) */
  double laterotrusion_right_mm;  /* largest travel to the subject's right (-y), mm (>= 0) */
  double min_gap_mm; /* smallest occlusion gap over all traced points, mm (NAN: not queried) */
  int penetrating;   /* traced points at which the teeth penetrate */
  int tooth_limited; /* traced points that tooth contact holds below the kinematic border */
  int out_of_bounds; /* traced points whose solved alpha or Z leave the def's bounds */
  double max_abs_alpha_deg; /* largest |alpha| of the traced poses, degrees */
  long queries;             /* pose queries asked */
  int num_sagittal;         /* traced points of each view */
  int num_frontal;
} jaw_envelope_summary;

typedef struct jaw_envelope jaw_envelope;

/* An envelope of `kin` (copied; NULL: jaw_kin_def_from_model of `model`, or
 * jaw_kin_def_default() without a model). `model` (may be NULL; must outlive the envelope)
 * gives the teeth: with one, the occlusion pair (the contact pair of kind occlusion) is
 * queried at every traced pose, and with def->teeth it bounds the upper border. Everything a
 * trace needs is allocated here. JAW_STATUS_ERR_INVALID for a bad def (err->key names the
 * field), for def->teeth with no model or a model without an occlusion pair, or for a model
 * whose kinematics cannot be made; JAW_STATUS_ERR_NOMEM. */
jaw_status jaw_envelope_create(const jaw_model *model, const jaw_kin_def *kin,
                               const jaw_envelope_def *def, jaw_envelope **out, jaw_error *err);

/* Free an envelope; NULL is ignored. */
void jaw_envelope_destroy(jaw_envelope *e);

/* Trace both views (see the top of this header); no allocation. JAW_STATUS_ERR_INVALID when
 * the forward kinematics fail at a border pose or the teeth penetrate at every opening up to
 * the posterior border (the message names X); the pose query's errors. */
jaw_status jaw_envelope_trace(jaw_envelope *e, jaw_error *err);

/* Copy up to `cap` traced points (out may be NULL with cap 0); each returns the number there
 * are. Both paths are closed: the last point repeats the first. Sagittal order A, B, C, D, A;
 * frontal: rest, left laterotrusion, left opening, maximal opening, right, back to the rest. */
int jaw_envelope_get_sagittal(const jaw_envelope *e, jaw_envelope_point *out, int cap);
int jaw_envelope_get_frontal(const jaw_envelope *e, jaw_envelope_point *out, int cap);

/* The summary of the last trace (zeros before one). */
void jaw_envelope_get_summary(const jaw_envelope *e, jaw_envelope_summary *out);

/* The def and the kinematics the envelope traces with. */
void jaw_envelope_get_def(const jaw_envelope *e, jaw_envelope_def *out);
void jaw_envelope_get_kin(const jaw_envelope *e, jaw_kin_def *out);

/* Write the traced envelope into the directory `dir` as one result set (all files or, on an
 * error, none; an earlier set in dir is replaced whole): sagittal.csv and frontal.csv (one row
 * a point: segment, side, pose, incisal point, gap), envelope.svg (both views, corners marked)
 * and envelope.json (corners, extents, bounds, condylar paths, `model_path`, which may be
 * NULL). Implemented by the output layer. JAW_STATUS_ERR_INVALID before a trace;
 * JAW_STATUS_ERR_IO naming the file. */
jaw_status jaw_envelope_write(const jaw_envelope *e, const char *dir, const char *model_path,
                              jaw_error *err);

#ifdef __cplusplus
}
#endif
JAW_API_END
#endif
