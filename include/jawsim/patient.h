/* A patient's segmented meshes and landmarks to a jaw model (`jawsim patient`).
 *
 * The template model (by default the default anatomy, examples/jaw_default.yaml) is mapped
 * onto the patient:
 *  1. Model frame. The patient's meshes are placed into the template's model frame by the
 *     rigid motion that takes the occlusal frame of the patient's landmarks onto the
 *     template's (both built by the same rule: origin at the condylar midpoint, z normal to
 *     the occlusal plane through the lower incisal point and first molars, x towards the
 *     incisal point in that plane). The model frame is then the template's: origin at the
 *     condylar midpoint, x anterior, y to the subject's left, z superior, with the occlusal
 *     plane inclined to the x axis as in the template (the default anatomy's rises 5.7
 *     degrees towards the back).
 *  2. Similarity. The least-squares similarity (Umeyama 1991) taking the template's
 *     landmarks onto the patient's, over every landmark the two share.
 *  3. Warp. A thin-plate spline (Bookstein 1989) through the residuals of the similarity, so
 *     every shared landmark lands exactly on the patient's.
 *  4. Projection. Every muscle, ligament and landmark point that lies on its bone in the
 *     template is projected onto the same bone of the patient; a projection longer than
 *     max_move_mm, or onto a point nearer the other bone, is not made and is warned about
 *     naming the muscle or ligament.
 * Muscles keep their operating point: optimal and maximum lengths scale with the rest path
 * length; ligaments' slack margins likewise. Landmarks of the template the patient's file
 * lacks are estimated by the warp (a warning each). Fossae not given are the template's,
 * warped. The mandible's mass scales with its mesh volume when the mesh is closed, else
 * with the cube of the similarity's scale (a warning).
 * Lengths mm, masses kg, forces N. */
#ifndef JAWSIM_PATIENT_H
#define JAWSIM_PATIENT_H

#include "jawsim/export.h"
#include "jawsim/model.h"

JAW_API_BEGIN
#ifdef __cplusplus
extern "C" {
#endif

#define JAW_PATIENT_MAX_PROGRAMS 8

/* What to build. Mesh paths "" are absent (the teeth then are part of the bone meshes). */
typedef struct jaw_patient_def {
  char name[JAW_NAME_LEN];           /* model name (default "patient") */
  char template_model[JAW_PATH_LEN]; /* the template model file (required) */
  char mandible[JAW_PATH_LEN];       /* mandible mesh (required) */
  char skull[JAW_PATH_LEN];          /* maxilla or skull mesh (required) */
  char lower_teeth[JAW_PATH_LEN];    /* separate lower teeth mesh, or "" */
  char upper_teeth[JAW_PATH_LEN];    /* separate upper teeth mesh, or "" */
  char fossa_left[JAW_PATH_LEN];     /* left glenoid fossa mesh, or "": template's, warped */
  char fossa_right[JAW_PATH_LEN];    /* right glenoid fossa mesh, or "" */
  jaw_length_unit unit;              /* unit of every mesh file (default mm) */
  jaw_point_frame mesh_frame;        /* anatomical frame of the meshes (default LPS) */
  char landmarks[JAW_PATH_LEN];      /* landmark file (.mrk.json, .fcsv, .csv; required) */
  jaw_length_unit landmark_unit;     /* plain CSV landmark files: their unit (default mm) */
  double max_move_mm;                /* longest projection onto bone, mm (default 5) */
  int scale_forces;                  /* 1: max forces x scale^2 (default 0) */
  int keep_overlap; /* 1: report the rest pose's interpenetration, do not resolve it */
  /* 1: the fossae are the skull mesh's underside around each condyle, made closed solids
   * (fossa_left.ply, fossa_right.ply of the model directory); fossa_left/right unused */
  int fossae_from_skull;
  int num_programs; /* model files whose program is carried over */
  char programs[JAW_PATIENT_MAX_PROGRAMS][JAW_PATH_LEN]; /* each includes the template */
} jaw_patient_def;

/* Name "patient", unit mm, frame LPS, projections up to 5 mm, forces unscaled; no files. */
jaw_patient_def jaw_patient_def_default(void);

/* What the registration found (the report file has every point and muscle). */
typedef struct jaw_patient_summary {
  int landmarks_used;      /* landmark pairs of the similarity and the warp */
  int landmarks_estimated; /* template landmarks placed by the warp */
  double scale;            /* of the similarity, dimensionless */
  double rotation_deg;     /* of the similarity (the frames already agree), degrees */
  double residual_rms_mm;  /* landmark residuals of the similarity, mm */
  double residual_max_mm;  /* mm */
  char residual_max_landmark[JAW_NAME_LEN];
  double warp_max_mm;       /* largest displacement of the warp at a template point */
  int points_projected;     /* points placed on bone (projected, or on it already) */
  int points_refused;       /* projections refused (too long or the other bone) */
  double projection_max_mm; /* longest projection made, mm */
  char projection_max_what[2 * JAW_NAME_LEN]; /* its muscle, ligament or landmark */
  double length_ratio_min, length_ratio_max;  /* muscle rest length, patient / template */
  char length_ratio_min_muscle[JAW_NAME_LEN], length_ratio_max_muscle[JAW_NAME_LEN];
  double mass_kg;       /* mandible (with its teeth), kg */
  int mass_from_volume; /* 1: closed mesh volume; 0: estimated */
  /* left, right: 1 = generated (the patient's condyle swept along the condylar path) */
  int fossa_generated[2];
  int fossae_from_skull;       /* 1: the fossae are the skull's underside around each condyle */
  int fossa_from_landmarks[2]; /* 1: that path runs through the eminence and roof landmarks */
  int tmj_analytic[2];       /* 1: no condylar head on the mandible mesh: the analytic constraint */
  double fossa_slope_deg[2]; /* the path's articular tubercle slope, degrees */
  int num_programs_written;
  /* lower teeth found as connected components of the teeth mesh (one each; 0: the teeth
   * regions come from the template's bite points, warped) */
  int teeth_found;
  double mandible_moved_mm;  /* moved down (-z) out of the rest pose's interpenetration, mm */
  double fossa_raised_mm[2]; /* generated fossae raised (+z) off the condyles, mm */
  double max_penetration_mm; /* the rest pose's deepest interpenetration before, mm */
  char max_penetration_pair[JAW_NAME_LEN];
} jaw_patient_summary;

/* Register the template onto the patient and write into `dir` (made if missing) the model
 * directory: model.yaml (the patient's meshes named relative to it, placed by transforms),
 * registration.json (every landmark, point, muscle and ligament: template, patient, moves,
 * length changes), the generated fossae (fossa_left.ply, fossa_right.ply) and one file per
 * program of def->programs (same base name, `include: model.yaml`). The set is committed as
 * a whole: `dir` holds the previous content or the complete new set. Warnings (estimated
 * landmarks, refused projections, an estimated mass) go to `warnings`. Errors name the file
 * and the landmark, key or mesh: JAW_STATUS_ERR_INVALID (a required landmark missing,
 * landmarks that span no frame), the loaders' errors for the meshes, the landmark file and
 * the template, JAW_STATUS_ERR_IO for `dir`. */
jaw_status jaw_patient_build(const jaw_patient_def *def, const char *dir,
                             jaw_patient_summary *summary, jaw_warnings *warnings, jaw_error *err);

/* What looks wrong in a compiled model of a patient's anatomy, one warning each into `out`
 * (*count gets how many): a muscle fibre whose straight path crosses a mesh (other than a
 * joint's fossa) more than 1.5 mm from both its ends (its line of action runs inside bone); a
 * joint's condyle landmark with nothing of its fossa mesh within 30 mm above it; contact pairs
 * interpenetrating at rest (the pose query); and, when `model_file` (may be NULL) has a
 * registration.json beside it, every point projected more than 2 mm onto its bone or not projected.
 * The model's own load warnings (attachments off their bone) are in m->warnings.
 * JAW_STATUS_ERR_INVALID for NULL arguments; the pose query's errors. */
jaw_status jaw_patient_check(const jaw_model *m, const char *model_file, jaw_warnings *out,
                             int *count, jaw_error *err);

#ifdef __cplusplus
}
#endif
JAW_API_END
#endif
