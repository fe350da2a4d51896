/* Point-triangle geometry shared by the distance grids and attachment checks. */
#ifndef JAW_CORE_GEOM_H
#define JAW_CORE_GEOM_H

#include "core/vec.h"

/* Feature of a triangle nearest to a point: vertices, edges (ab, bc, ca), face. */
enum {
  JAW_FEAT_A = 0,
  JAW_FEAT_B,
  JAW_FEAT_C,
  JAW_FEAT_AB,
  JAW_FEAT_BC,
  JAW_FEAT_CA,
  JAW_FEAT_FACE
};

/* Closest point on triangle abc to p (Ericson, Real-Time Collision Detection
 * 5.1.5); `feat` (may be NULL) gets the feature it lies on. */
jaw_v3 jaw_closest_on_triangle(jaw_v3 p, jaw_v3 a, jaw_v3 b, jaw_v3 c, int *feat);

#endif
