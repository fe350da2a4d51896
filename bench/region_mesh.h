/* Bench helper: the meshes of a model's contact pair as the mesh-mesh
 * methods see them: the moving mesh cropped to the pair's region (the part
 * the shipped method samples) and the whole fixed mesh. */
#ifndef JAW_BENCH_REGION_MESH_H
#define JAW_BENCH_REGION_MESH_H

#include "jawsim/jawsim.h"

/* Triangles of `m` with at least one vertex within radius_mm of centre (all
 * of them when radius_mm <= 0), as a new mesh (unused vertices dropped). */
jaw_status bench_region_mesh(const jaw_mesh *m, const double centre[3], double radius_mm,
                             jaw_mesh **out, jaw_error *err);

/* Contact pair `pair` of a compiled model: *moving is a new mesh (destroy
 * it), *fixed points into the model. Both in the model frame at rest, mm. */
jaw_status bench_pair_meshes(const jaw_model *model, int pair, jaw_mesh **moving,
                             const jaw_mesh **fixed, jaw_error *err);

#endif
