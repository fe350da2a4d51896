/* A glenoid fossa for a patient's condyle (jaw_fossa_sweep_condyle): the roof is the upper
 * surface of the condylar head, turned about the condylar axis through the rotations of
 * opening, rasterised on a fine grid, slope-limited to 60 degrees around it, raised by the
 * clearance and swept along the condylar path; the solid is the heightfield block of
 * jaw_fossa_heightfield_build. A real condylar head is no circle in the sagittal plane: a
 * cast of it swept without turning would lock the joint as soon as the jaw rotates. */
#define _XOPEN_SOURCE 700
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/phantom.h"

/* Envelope grid cell (mm, times the size), head radius, block extent (as the default
 * anatomy's, times the size), path step (mm). */
#define SWEEP_CELL 0.12
#define HEAD_RADIUS 12.0
#define BLOCK_BACK 14.0
#define BLOCK_HALF_Y 16.0
#define BLOCK_FLOOR 12.0
#define BLOCK_TOP 16.0
#define BLOCK_FRONT_MAX 29.0
#define PATH_MARGIN 6.0
#define PATH_DS 0.05
/* tan(60 degrees): the roof falls off no steeper than this around the head */
#define SLOPE 1.7320508075688772935
/* The head's turns about the condylar axis (y) it is swept through, degrees: from 5 degrees
 * of closing beyond rest to 35 of opening (the default anatomy opens about 30). */
#define TURN_MIN_DEG (-5.0)
#define TURN_MAX_DEG 35.0
#define TURN_STEP_DEG 2.5

typedef struct sweep {
  int nx, ny;
  double x0, y0, cell; /* grid origin (relative to the condyle centre) and cell, mm */
  double *E;           /* head's upper surface above the centre, mm (-INFINITY: none): the
                          highest over every turn */
  int ns;
  double *p; /* path height at s = k * ds */
  double ds;
  double clearance, floor_z, xc, yc, zc;
} sweep;

static double grid_at(const sweep *w, int i, int j) {
  if (i < 0 || j < 0 || i >= w->nx || j >= w->ny) return -INFINITY;
  return w->E[(size_t)j * w->nx + i];
}

/* The largest of the four grid values around (u, v): an upper bound of the surface there. */
static double env(const sweep *w, double u, double v) {
  double fx = (u - w->x0) / w->cell, fy = (v - w->y0) / w->cell;
  int i = (int)floor(fx), j = (int)floor(fy);
  return fmax(fmax(grid_at(w, i, j), grid_at(w, i + 1, j)),
              fmax(grid_at(w, i, j + 1), grid_at(w, i + 1, j + 1)));
}

static double sweep_h(const void *ctx, double x, double y) {
  const sweep *w = ctx;
  double u = x - w->xc, v = y - w->yc, best = w->floor_z;
  for (int k = 0; k < w->ns; ++k) {
    double e = env(w, u - k * w->ds, v);
    if (e == -INFINITY) continue;
    best = fmax(best, e + w->p[k] + w->clearance);
  }
  return best + w->zc;
}

/* Rasterise the upper surface of the head's triangles, turned by `deg` about the y axis
 * through the centre (opening is a positive turn: the chin goes down), onto the grid: the
 * highest value stays. */
static void rasterise(sweep *w, const jaw_mesh *m, const double c[3], double radius, double deg) {
  double an = deg * M_PI / 180.0, ca = cos(an), sa = sin(an);
  for (int t = 0; t < m->num_triangles; ++t) {
    const int *T = &m->triangles[3 * t];
    double P[3][3];
    int near = 0;
    for (int k = 0; k < 3; ++k) {
      double q[3];
      for (int b = 0; b < 3; ++b)
        q[b] = m->vertices[3 * T[k] + b] - c[b];
      if (hypot(q[0], q[1]) < radius && q[2] > -radius) near = 1;
      P[k][0] = ca * q[0] + sa * q[2];
      P[k][1] = q[1];
      P[k][2] = -sa * q[0] + ca * q[2];
    }
    if (!near) continue;
    double d =
        (P[1][1] - P[2][1]) * (P[0][0] - P[2][0]) + (P[2][0] - P[1][0]) * (P[0][1] - P[2][1]);
    if (fabs(d) < 1e-12) continue;
    double lo[2], hi[2];
    for (int a = 0; a < 2; ++a) {
      lo[a] = fmin(fmin(P[0][a], P[1][a]), P[2][a]);
      hi[a] = fmax(fmax(P[0][a], P[1][a]), P[2][a]);
    }
    int i0 = (int)ceil((lo[0] - w->x0) / w->cell), i1 = (int)floor((hi[0] - w->x0) / w->cell);
    int j0 = (int)ceil((lo[1] - w->y0) / w->cell), j1 = (int)floor((hi[1] - w->y0) / w->cell);
    if (i0 < 0) i0 = 0;
    if (j0 < 0) j0 = 0;
    if (i1 >= w->nx) i1 = w->nx - 1;
    if (j1 >= w->ny) j1 = w->ny - 1;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        double x = w->x0 + i * w->cell, y = w->y0 + j * w->cell;
        double l1 = ((P[1][1] - P[2][1]) * (x - P[2][0]) + (P[2][0] - P[1][0]) * (y - P[2][1])) / d;
        double l2 = ((P[2][1] - P[0][1]) * (x - P[2][0]) + (P[0][0] - P[2][0]) * (y - P[2][1])) / d;
        double l3 = 1 - l1 - l2;
        if (l1 < -1e-12 || l2 < -1e-12 || l3 < -1e-12) continue;
        double z = l1 * P[0][2] + l2 * P[1][2] + l3 * P[2][2];
        double *e = &w->E[(size_t)j * w->nx + i];
        if (z > *e) *e = z;
      }
  }
}

/* E(p) = max over q of E(q) - SLOPE |p - q|, by forward and backward chamfer passes (8
 * neighbours), repeated until nothing changes. */
static void slope_limit(sweep *w) {
  const double dc = SLOPE * w->cell, dd = SLOPE * w->cell * 1.4142135623730951;
  for (int pass = 0, changed = 1; changed && pass < 8; ++pass) {
    changed = 0;
    for (int dir = 0; dir < 2; ++dir)
      for (int jj = 0; jj < w->ny; ++jj)
        for (int ii = 0; ii < w->nx; ++ii) {
          int i = dir ? w->nx - 1 - ii : ii, j = dir ? w->ny - 1 - jj : jj, s = dir ? 1 : -1;
          double *e = &w->E[(size_t)j * w->nx + i];
          double c = fmax(fmax(grid_at(w, i + s, j) - dc, grid_at(w, i, j + s) - dc),
                          fmax(grid_at(w, i + s, j + s) - dd, grid_at(w, i - s, j + s) - dd));
          if (c > *e) {
            *e = c;
            changed = 1;
          }
        }
  }
}

jaw_status jaw_fossa_sweep_condyle(const jaw_mesh *mandible, const double condyle_mm[3],
                                   double size, const jaw_condylar_path_def *path,
                                   double clearance_mm, int triangles, jaw_mesh **out,
                                   jaw_error *err) {
  if (out) *out = NULL;
  if (!mandible || !condyle_mm || !path || !out || !(size > 0) || !(clearance_mm >= 0))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "fossa: no mandible, condyle, path or output, or a bad size");
  jaw_status st = jaw_condylar_path_check(path, err);
  if (st != JAW_STATUS_OK) return st;
  double travel = jaw_condylar_path_length(path);
  double radius = HEAD_RADIUS * size;
  sweep w;
  memset(&w, 0, sizeof(w));
  w.cell = SWEEP_CELL * size;
  w.x0 = w.y0 = -radius - 10.0 * size;
  w.nx = w.ny = (int)ceil(2 * -w.x0 / w.cell) + 1;
  w.ds = PATH_DS;
  w.ns = (int)ceil((travel + PATH_MARGIN) / w.ds) + 1;
  w.clearance = clearance_mm;
  w.floor_z = -BLOCK_FLOOR * size;
  w.xc = condyle_mm[0];
  w.yc = condyle_mm[1];
  w.zc = condyle_mm[2];
  w.E = malloc(sizeof(double) * (size_t)w.nx * w.ny);
  w.p = malloc(sizeof(double) * (size_t)w.ns);
  if (!w.E || !w.p) {
    free(w.E);
    free(w.p);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "fossa: out of memory");
  }
  for (int k = 0; k < w.ns; ++k)
    w.p[k] = jaw_condylar_path_z(path, k * w.ds, NULL, NULL);
  for (size_t q = 0; q < (size_t)w.nx * w.ny; ++q)
    w.E[q] = -INFINITY;
  for (double deg = TURN_MIN_DEG; deg <= TURN_MAX_DEG + 1e-9; deg += TURN_STEP_DEG)
    rasterise(&w, mandible, condyle_mm, radius, deg);
  int any = 0;
  for (size_t q = 0; q < (size_t)w.nx * w.ny && !any; ++q)
    any = w.E[q] > -INFINITY;
  if (!any) {
    free(w.E);
    free(w.p);
    return jaw_error_set(err, JAW_STATUS_ERR_MESH, NULL, -1, -1, NULL, -1,
                         "fossa: the mandible has no surface within %.1f mm of the condyle "
                         "(%.2f, %.2f, %.2f) mm",
                         radius, condyle_mm[0], condyle_mm[1], condyle_mm[2]);
  }
  slope_limit(&w);
  jaw_fossa_shape sh;
  sh.h = sweep_h;
  sh.ctx = &w;
  sh.xlo = w.xc - BLOCK_BACK * size;
  sh.xhi = w.xc + fmin(travel + 2 * PATH_MARGIN, BLOCK_FRONT_MAX * size);
  sh.ylo = w.yc - BLOCK_HALF_Y * size;
  sh.yhi = w.yc + BLOCK_HALF_Y * size;
  sh.dxa = w.xc - radius * 0.6;
  sh.dxb = fmin(w.xc + travel + radius * 0.6, sh.xhi);
  sh.dya = w.yc - radius * 0.8;
  sh.dyb = w.yc + radius * 0.8;
  sh.top_z = w.zc + BLOCK_TOP * size;
  /* the roof must stay below the top */
  double hmax = -INFINITY;
  for (int j = 0; j <= 8; ++j)
    for (int i = 0; i <= 8; ++i)
      hmax = fmax(hmax, sweep_h(&w, sh.xlo + (sh.xhi - sh.xlo) * i / 8.0,
                                sh.ylo + (sh.yhi - sh.ylo) * j / 8.0));
  if (hmax > sh.top_z - 1.0) sh.top_z = hmax + 1.0 + 4.0 * size;
  st = jaw_fossa_heightfield_build(&sh, 1, triangles, out, err);
  free(w.E);
  free(w.p);
  return st;
}

/* ---- a fossa from the skull's surface ---- */

typedef struct roofgrid {
  int nx, ny;
  double x0, y0, cell; /* absolute, mm */
  double *H;           /* roof height, mm */
} roofgrid;

static double roof_h(const void *ctx, double x, double y) {
  const roofgrid *g = ctx;
  double fx = (x - g->x0) / g->cell, fy = (y - g->y0) / g->cell;
  int i = (int)floor(fx), j = (int)floor(fy);
  if (i < 0) i = 0;
  if (j < 0) j = 0;
  if (i > g->nx - 2) i = g->nx - 2;
  if (j > g->ny - 2) j = g->ny - 2;
  double u = fx - i, v = fy - j;
  u = u < 0 ? 0 : (u > 1 ? 1 : u);
  v = v < 0 ? 0 : (v > 1 ? 1 : v);
  const double *H = g->H;
  size_t q = (size_t)j * g->nx + i;
  return (1 - u) * (1 - v) * H[q] + u * (1 - v) * H[q + 1] + (1 - u) * v * H[q + g->nx] +
         u * v * H[q + g->nx + 1];
}

jaw_status jaw_fossa_from_skull(const jaw_mesh *skull, const double c[3], double size,
                                int triangles, jaw_mesh **out, jaw_error *err) {
  if (out) *out = NULL;
  if (!skull || !c || !out || !(size > 0))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "fossa: no skull, condyle or output, or a bad size");
  jaw_fossa_shape sh;
  sh.xlo = c[0] - BLOCK_BACK * size;
  sh.xhi = c[0] + BLOCK_FRONT_MAX * size;
  sh.ylo = c[1] - BLOCK_HALF_Y * size;
  sh.yhi = c[1] + BLOCK_HALF_Y * size;
  sh.dxa = c[0] - HEAD_RADIUS * 0.6 * size;
  sh.dxb = c[0] + HEAD_RADIUS * 1.6 * size;
  sh.dya = c[1] - HEAD_RADIUS * 0.8 * size;
  sh.dyb = c[1] + HEAD_RADIUS * 0.8 * size;
  sh.top_z = c[2] + BLOCK_TOP * size;
  double floor_z = c[2] - BLOCK_FLOOR * size, cap = sh.top_z - 1.0;
  roofgrid g;
  g.cell = SWEEP_CELL * size * 2;
  g.x0 = sh.xlo;
  g.y0 = sh.ylo;
  g.nx = (int)ceil((sh.xhi - sh.xlo) / g.cell) + 1;
  g.ny = (int)ceil((sh.yhi - sh.ylo) / g.cell) + 1;
  g.H = malloc(sizeof(double) * (size_t)g.nx * g.ny);
  if (!g.H)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "fossa: out of memory");
  for (size_t q = 0; q < (size_t)g.nx * g.ny; ++q)
    g.H[q] = INFINITY;
  for (int t = 0; t < skull->num_triangles; ++t) {
    const int *T = &skull->triangles[3 * t];
    const double *P[3] = {&skull->vertices[3 * T[0]], &skull->vertices[3 * T[1]],
                          &skull->vertices[3 * T[2]]};
    /* downward-facing: the skull's underside, seen by a condyle below it */
    double nz =
        (P[1][0] - P[0][0]) * (P[2][1] - P[0][1]) - (P[1][1] - P[0][1]) * (P[2][0] - P[0][0]);
    if (nz >= 0) continue;
    double lo[2], hi[2];
    for (int a = 0; a < 2; ++a) {
      lo[a] = fmin(fmin(P[0][a], P[1][a]), P[2][a]);
      hi[a] = fmax(fmax(P[0][a], P[1][a]), P[2][a]);
    }
    if (hi[0] < sh.xlo || lo[0] > sh.xhi || hi[1] < sh.ylo || lo[1] > sh.yhi) continue;
    double d =
        (P[1][1] - P[2][1]) * (P[0][0] - P[2][0]) + (P[2][0] - P[1][0]) * (P[0][1] - P[2][1]);
    if (fabs(d) < 1e-12) continue;
    int i0 = (int)ceil((lo[0] - g.x0) / g.cell), i1 = (int)floor((hi[0] - g.x0) / g.cell);
    int j0 = (int)ceil((lo[1] - g.y0) / g.cell), j1 = (int)floor((hi[1] - g.y0) / g.cell);
    if (i0 < 0) i0 = 0;
    if (j0 < 0) j0 = 0;
    if (i1 >= g.nx) i1 = g.nx - 1;
    if (j1 >= g.ny) j1 = g.ny - 1;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        double x = g.x0 + i * g.cell, y = g.y0 + j * g.cell;
        double l1 = ((P[1][1] - P[2][1]) * (x - P[2][0]) + (P[2][0] - P[1][0]) * (y - P[2][1])) / d;
        double l2 = ((P[2][1] - P[0][1]) * (x - P[2][0]) + (P[0][0] - P[2][0]) * (y - P[2][1])) / d;
        double l3 = 1 - l1 - l2;
        if (l1 < -1e-12 || l2 < -1e-12 || l3 < -1e-12) continue;
        double z = l1 * P[0][2] + l2 * P[1][2] + l3 * P[2][2];
        double *h = &g.H[(size_t)j * g.nx + i];
        if (z > floor_z && z < *h) *h = z;
      }
  }
  /* over the condyle there must be bone */
  int ic = (int)lround((c[0] - g.x0) / g.cell), jc = (int)lround((c[1] - g.y0) / g.cell);
  if (!(g.H[(size_t)jc * g.nx + ic] < cap)) {
    free(g.H);
    return jaw_error_set(err, JAW_STATUS_ERR_MESH, NULL, -1, -1, NULL, -1,
                         "fossa: the skull has no underside over the condyle (%.2f, %.2f, %.2f) "
                         "mm within %.1f mm above it",
                         c[0], c[1], c[2], BLOCK_TOP * size);
  }
  for (size_t q = 0; q < (size_t)g.nx * g.ny; ++q)
    if (!(g.H[q] < cap)) g.H[q] = cap;
  sh.h = roof_h;
  sh.ctx = &g;
  jaw_status st = jaw_fossa_heightfield_build(&sh, 1, triangles, out, err);
  free(g.H);
  return st;
}
