/* Short-edge collapse for marching-tetrahedra meshes (see phantom_simplify.c). */
#ifndef JAW_MESH_PHANTOM_SIMPLIFY_H
#define JAW_MESH_PHANTOM_SIMPLIFY_H

#include "mesh/phantom_mtet.h"

/* Collapse edges shorter than min_len (mm), shortest first, into their
 * midpoints projected onto f = 0. A collapse is skipped when it would break
 * the manifold (link condition), flip or flatten a triangle, or create an
 * edge longer than max_len. Edges on the boundary are kept; with keep_y0,
 * vertices on y = 0 stay and no vertex moves to y <= 0 (for a half mesh). */
jaw_status jaw_collapse_short_edges(jaw_mesh *m, jaw_mtet_fn f, const void *fuser, double min_len,
                                    double max_len, int keep_y0, jaw_error *err);

#endif
