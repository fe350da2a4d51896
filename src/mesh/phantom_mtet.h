/* Marching tetrahedra: watertight, manifold, outward-oriented triangle meshes
 * of implicit solids {f < 0} (see phantom_mtet.c). */
#ifndef JAW_MESH_PHANTOM_MTET_H
#define JAW_MESH_PHANTOM_MTET_H

#include "jawsim/mesh.h"

/* Implicit function: negative inside, a distance bound in mm. */
typedef double (*jaw_mtet_fn)(const void *user, const double p[3]);

typedef struct jaw_mtet_def {
  jaw_mtet_fn f;
  const void *user;
  double lo[3], hi[3]; /* box containing the solid, mm (f > 0 on and outside it) */
  double lipschitz;    /* bound on |grad f| used to skip empty blocks (>= 1) */
  int mirror_y;        /* f(x, -y, z) == f(x, y, z): mesh mirror-symmetric about y = 0 */
} jaw_mtet_def;

/* Statistics of one meshing pass. */
typedef struct jaw_mtet_stats {
  double spacing;         /* grid spacing used, mm */
  long evaluations;       /* calls of f */
  int blocks_total;       /* 8^3-cell blocks in the grid */
  int blocks_visited;     /* blocks not skipped */
  int components_dropped; /* small connected components removed */
  int triangles_dropped;  /* their triangles */
} jaw_mtet_stats;

/* Mesh {f < 0} on a grid of spacing h (mm); keeps the largest connected component. */
jaw_status jaw_mtet_mesh(const jaw_mtet_def *d, double h, jaw_mesh **out, jaw_mtet_stats *stats,
                         jaw_error *err);

/* Grid spacing (mm) at which marching tetrahedra give about `target`
 * triangles, from coarse counting passes (no mesh is built). */
double jaw_mtet_spacing_for(const jaw_mtet_def *d, int target);

/* The half of a mirror-symmetric mesh with y >= 0 (open along y = 0, where
 * its boundary vertices have y == 0 exactly). */
jaw_status jaw_mesh_half_y(const jaw_mesh *m, jaw_mesh **half, jaw_error *err);
/* Glue a y >= 0 half to its mirror image, sharing the y == 0 vertices. */
jaw_status jaw_mesh_mirror_y(const jaw_mesh *half, jaw_mesh **full, jaw_error *err);

#endif
