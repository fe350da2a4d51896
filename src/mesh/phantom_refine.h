/* Local red-green refinement of a closed triangle mesh towards an implicit
 * surface (see phantom_refine.c). */
#ifndef JAW_MESH_PHANTOM_REFINE_H
#define JAW_MESH_PHANTOM_REFINE_H

#include "mesh/phantom_mtet.h"

/* Region test: 1 if the triangle with these corner points may be refined. */
typedef int (*jaw_refine_region_fn)(const void *user, const double *a, const double *b,
                                    const double *c);

/* Split triangles inside the region whose edge midpoints lie farther than
 * tol_mm from the zero set of f (1-to-4, neighbours closed by 1-to-2 or 1-to-4
 * splits), placing new vertices on the zero set; up to max_levels rounds.
 * Keeps the mesh closed, manifold and consistently oriented. */
jaw_status jaw_refine_to_surface(jaw_mesh *m, jaw_mtet_fn f, const void *fuser,
                                 jaw_refine_region_fn region, const void *ruser, double tol_mm,
                                 int max_levels, jaw_error *err);

#endif
