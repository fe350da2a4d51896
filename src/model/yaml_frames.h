/* Private: the `frames` section (named attachment frames with a unit) and
 * the `unit` / `frame` keys of curves and via points, which map the points
 * given there to the model frame (mm) on load. */
#ifndef JAW_MODEL_YAML_FRAMES_H
#define JAW_MODEL_YAML_FRAMES_H

#include "model/yaml_doc.h"

#define JAW_Y_MAX_FRAMES 32 /* frames of one model (all files) */

/* A point p maps to origin_mm + scale (p.x axis[0] + p.y axis[1] + p.z axis[2]). */
typedef struct jaw_yframe_xform {
  double origin_mm[3];
  double scale;      /* mm per unit of the points */
  double axis[3][3]; /* the frame's unit axes in model axes */
} jaw_yframe_xform;

/* Forget the frames of a previous load (called when a load starts). */
void jaw_yframes_reset(void);
/* frames: mapping name -> {unit, origin_mm, x_axis, y_axis, z_axis}. */
void jaw_yload_frames(jaw_yctx *c, yaml_node_t *node);
/* The transform selected by the optional `unit` and `frame` keys of m
 * (identity in mm without them); `who` names the place in messages.
 * Returns 0 (and reports) on an unknown frame or bad unit; *out is identity then. */
int jaw_yframes_get(jaw_yctx *c, const jaw_ymap *m, const char *who, jaw_yframe_xform *out);
/* Map p (in the frame's unit) to model coordinates, mm. */
void jaw_yframe_apply(const jaw_yframe_xform *x, const double p[3], double out[3]);

#endif
