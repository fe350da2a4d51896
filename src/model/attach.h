/* Muscle attachment points against their bones' surfaces. */
#ifndef JAW_MODEL_ATTACH_H
#define JAW_MODEL_ATTACH_H

#include "jawsim/model.h"

/* Default distance (mm) beyond which an attachment point is reported as off
 * its bone's surface. */
#define JAW_ATTACH_TOLERANCE_MM 2.0
/* Default longest snap of a point onto its bone, mm (attachments.max_snap_mm). */
#define JAW_ATTACH_MAX_SNAP_MM 5.0
/* Points further than this (mm) outside every mesh box of their body lie
 * where the body's anatomy is not modelled (e.g. the temporal fossa on a
 * skull given only as maxilla and fossae): they are not checked. */
#define JAW_ATTACH_UNMODELLED_MM 0.0

/* Nearest point (mm) on the meshes of body `b` to `p`; returns the distance
 * (mm), or -1 if the body has no meshes. */
double jaw_attach_nearest(const jaw_model *m, int b, const double p[3], double out[3]);

/* Project every checked curve point of every muscle onto its body's nearest
 * surface point (in m->def), logging how far each moved. */
void jaw_attach_snap(jaw_model *m);

/* Warn (into m->warnings) about every curve point of every muscle further
 * than `tolerance_mm` from its body's surface, naming the muscle and point. */
void jaw_attach_check(jaw_model *m, double tolerance_mm);

/* Distance (mm) from p to the surface of body b and the nearest point q,
 * or -1 where the body's anatomy is not modelled (p outside its mesh boxes,
 * or no meshes). Used by the ligament attachments. */
double jaw_attach_surface_distance(const jaw_model *m, int b, const double p[3], double q[3]);

#endif
