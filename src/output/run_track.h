/* Private: the recorded motion of a result directory, every dynamic body's pose at every
 * frame, read back from trace.csv (jawsim run) or poses.csv (jawsim articulate: the mandible
 * alone, the other bodies at rest), for the glTF export and the viewer. */
#ifndef JAW_OUTPUT_RUN_TRACK_H
#define JAW_OUTPUT_RUN_TRACK_H

#include <stddef.h>

#include "core/atomic_file.h"
#include "jawsim/model.h"

typedef struct jaw_run_track {
  int num_frames; /* >= 1 */
  double *time_s; /* [num_frames], s, increasing */
  /* The dynamic bodies, in jaw_model.dynamic order: track k is body model->dynamic[k]. */
  int num_bodies;
  /* [num_bodies][num_frames][7]: position x, y, z (mm) and orientation qw, qx, qy, qz of the
   * body's model frame: a point x of the model frame at rest is at R(q) x + p (trace.csv's
   * mandible_* columns) */
  double *pose;
  double *incisal_mm;             /* [num_frames][3], mm */
  double *condyle_left_mm;        /* [num_frames][3], mm */
  double *condyle_right_mm;       /* [num_frames][3], mm */
  double *opening_mm;             /* [num_frames], mm, or NULL: the file has no opening_mm */
  char path[JAW_ATOMIC_PATH_LEN]; /* the file read */
} jaw_run_track;

/* Read DIR/trace.csv, or DIR/poses.csv when there is no trace.csv. Errors name the file and
 * line (jaw_csv_read): JAW_STATUS_ERR_IO (neither file), JAW_STATUS_ERR_FORMAT (a column the
 * model needs is missing, a non-number, times that do not increase, a quaternion that is not
 * of unit length within 1e-6), JAW_STATUS_ERR_NOMEM. On failure *out is empty. */
jaw_status jaw_run_track_read(const jaw_model *model, const char *dir, jaw_run_track *out,
                              jaw_error *err);

/* Free; a zeroed track is fine. */
void jaw_run_track_free(jaw_run_track *t);

/* The pose (7 numbers, above) of track `k` at `frame`. */
static inline const double *jaw_run_track_pose(const jaw_run_track *t, int k, int frame) {
  return t->pose + ((size_t)k * (size_t)t->num_frames + (size_t)frame) * 7;
}

#endif
