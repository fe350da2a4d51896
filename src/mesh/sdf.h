/* Signed-distance grids of fixed meshes, sampled at moving-mesh points to
 * generate contacts. Distances in mm, positive outside the solid. */
#ifndef JAW_MESH_SDF_H
#define JAW_MESH_SDF_H

#include "jawsim/error.h"
#include "jawsim/mesh.h"

typedef struct jaw_sdf {
  double origin[3]; /* position of grid node (0,0,0), mm */
  double cell;      /* node spacing, mm */
  int nx, ny, nz;   /* node counts */
  double band;      /* |distance| is exact up to this, clamped beyond, mm */
  float *d;         /* nx*ny*nz signed distances, x fastest */
} jaw_sdf;

/* Largest grid jaw_sdf_build makes, in nodes (about 14 bytes each while it builds). */
#define JAW_SDF_MAX_NODES 600000000.0 /* = JAW_SDF_DEFAULT_MAX_NODES of jawsim/model.h */

/* Build a grid over the mesh bounds padded by `band_mm`. Exact
 * point-triangle distances within the band (sign from angle-weighted
 * pseudo-normals), sign-only (+-band) beyond it by flood fill from outside. Errors: a cell
 * or band that is not positive and finite, a mesh with non-finite bounds, or more than
 * JAW_SDF_MAX_NODES nodes (JAW_STATUS_ERR_INVALID, before anything is allocated). */
jaw_status jaw_sdf_build(const jaw_mesh *m, double cell_mm, double band_mm, jaw_sdf **out,
                         jaw_error *err);
/* jaw_sdf_build with a limit of max_nodes nodes instead of JAW_SDF_MAX_NODES (the model's
 * contact.max_grid_nodes). */
jaw_status jaw_sdf_build_capped(const jaw_mesh *m, double cell_mm, double band_mm, double max_nodes,
                                jaw_sdf **out, jaw_error *err);
void jaw_sdf_destroy(jaw_sdf *s);

/* Trilinear distance and its gradient (unnormalised) at p (mm). Returns 0 when
 * p is outside the grid (nothing is reported there). */
static inline int jaw_sdf_sample(const jaw_sdf *s, const double p[3], double *dist,
                                 double grad[3]) {
  double gx = (p[0] - s->origin[0]) / s->cell;
  double gy = (p[1] - s->origin[1]) / s->cell;
  double gz = (p[2] - s->origin[2]) / s->cell;
  if (!(gx >= 0 && gy >= 0 && gz >= 0)) return 0;
  int ix = (int)gx, iy = (int)gy, iz = (int)gz;
  if (ix >= s->nx - 1 || iy >= s->ny - 1 || iz >= s->nz - 1) return 0;
  double fx = gx - ix, fy = gy - iy, fz = gz - iz;
  long sx = 1, sy = s->nx, sz = (long)s->nx * s->ny;
  const float *c = s->d + ix + sy * iy + sz * iz;
  double c000 = c[0], c100 = c[sx], c010 = c[sy], c110 = c[sx + sy];
  double c001 = c[sz], c101 = c[sx + sz], c011 = c[sy + sz], c111 = c[sx + sy + sz];
  double x00 = c000 + (c100 - c000) * fx, x10 = c010 + (c110 - c010) * fx;
  double x01 = c001 + (c101 - c001) * fx, x11 = c011 + (c111 - c011) * fx;
  double y0 = x00 + (x10 - x00) * fy, y1 = x01 + (x11 - x01) * fy;
  *dist = y0 + (y1 - y0) * fz;
  if (grad) {
    double dx0 = (c100 - c000) + ((c110 - c010) - (c100 - c000)) * fy;
    double dx1 = (c101 - c001) + ((c111 - c011) - (c101 - c001)) * fy;
    grad[0] = (dx0 + (dx1 - dx0) * fz) / s->cell;
    double dy0 = x10 - x00, dy1 = x11 - x01;
    grad[1] = (dy0 + (dy1 - dy0) * fz) / s->cell;
    grad[2] = (y1 - y0) / s->cell;
  }
  return 1;
}

#endif
