/* Narrow-band signed-distance grids of triangle meshes. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/geom.h"
#include "core/vec.h"
#include "mesh/sdf.h"

/* Pseudo-normals of a mesh: per face, per vertex (angle-weighted), per triangle edge. */
typedef struct pseudo_normals {
  jaw_v3 *face;
  jaw_v3 *vert;
  jaw_v3 *edge; /* 3 per triangle: ab, bc, ca */
} pseudo_normals;

static int cmp_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return x < y ? -1 : x > y;
}

static int build_normals(const jaw_mesh *m, pseudo_normals *pn) {
  int nt = m->num_triangles, nv = m->num_vertices;
  pn->face = calloc((size_t)nt, sizeof(jaw_v3));
  pn->vert = calloc((size_t)nv, sizeof(jaw_v3));
  pn->edge = calloc((size_t)nt * 3, sizeof(jaw_v3));
  /* key = (min vertex, max vertex) << 22 bits of slot would overflow; sort (edge key, slot) pairs
   */
  uint64_t *keys = malloc(sizeof(uint64_t) * 2 * (size_t)nt * 3);
  if (!pn->face || !pn->vert || !pn->edge || !keys) {
    free(keys);
    return -1;
  }
  const double *V = m->vertices;
  for (int t = 0; t < nt; ++t) {
    const int *T = &m->triangles[3 * t];
    jaw_v3 p[3];
    for (int k = 0; k < 3; ++k)
      p[k] = jaw_v3_load(&V[3 * T[k]]);
    jaw_v3 n = jaw_v3_normalize(jaw_v3_cross(jaw_v3_sub(p[1], p[0]), jaw_v3_sub(p[2], p[0])));
    pn->face[t] = n;
    for (int k = 0; k < 3; ++k) {
      jaw_v3 e1 = jaw_v3_normalize(jaw_v3_sub(p[(k + 1) % 3], p[k]));
      jaw_v3 e2 = jaw_v3_normalize(jaw_v3_sub(p[(k + 2) % 3], p[k]));
      double c = jaw_v3_dot(e1, e2);
      c = c > 1 ? 1 : (c < -1 ? -1 : c);
      pn->vert[T[k]] = jaw_v3_add(pn->vert[T[k]], jaw_v3_scale(n, acos(c)));
      uint32_t a = (uint32_t)T[k], b = (uint32_t)T[(k + 1) % 3];
      uint64_t key = a < b ? ((uint64_t)a << 32 | b) : ((uint64_t)b << 32 | a);
      keys[2 * (3 * t + k)] = key;
      keys[2 * (3 * t + k) + 1] = (uint64_t)(3 * t + k);
    }
  }
  /* sort (key, slot) pairs by key then slot: pack into a struct-like array of pairs */
  typedef struct {
    uint64_t key, slot;
  } pair;
  pair *pairs = (pair *)keys;
  qsort(pairs, (size_t)nt * 3, sizeof(pair), cmp_u64); /* key is the first member */
  size_t n = (size_t)nt * 3;
  for (size_t i = 0; i < n;) {
    size_t j = i;
    jaw_v3 sum = {0, 0, 0};
    while (j < n && pairs[j].key == pairs[i].key) {
      sum = jaw_v3_add(sum, pn->face[pairs[j].slot / 3]);
      ++j;
    }
    for (size_t k = i; k < j; ++k)
      pn->edge[pairs[k].slot] = sum;
    i = j;
  }
  free(keys);
  return 0;
}

static jaw_v3 feature_normal(const pseudo_normals *pn, const int *T, int t, int feat) {
  switch (feat) {
  case JAW_FEAT_A: return pn->vert[T[0]];
  case JAW_FEAT_B: return pn->vert[T[1]];
  case JAW_FEAT_C: return pn->vert[T[2]];
  case JAW_FEAT_AB: return pn->edge[3 * t + 0];
  case JAW_FEAT_BC: return pn->edge[3 * t + 1];
  case JAW_FEAT_CA: return pn->edge[3 * t + 2];
  default: return pn->face[t];
  }
}

/* Signed distance from p to triangle t. */
static double tri_signed_distance(const jaw_mesh *m, const pseudo_normals *pn, int t, jaw_v3 p) {
  const int *T = &m->triangles[3 * t];
  jaw_v3 a = jaw_v3_load(&m->vertices[3 * T[0]]);
  jaw_v3 b = jaw_v3_load(&m->vertices[3 * T[1]]);
  jaw_v3 c = jaw_v3_load(&m->vertices[3 * T[2]]);
  int feat;
  jaw_v3 q = jaw_closest_on_triangle(p, a, b, c, &feat);
  jaw_v3 d = jaw_v3_sub(p, q);
  double dist = jaw_v3_norm(d);
  jaw_v3 n = feature_normal(pn, T, t, feat);
  return jaw_v3_dot(d, n) < 0 ? -dist : dist;
}

/* Face neighbours of grid node i (x fastest) that lie inside the grid. */
static int face_neighbours(const int dims[3], size_t i, size_t out[6]) {
  /* order +x, -x, +y, -y, +z, -z */
  size_t sy = (size_t)dims[0], sz = (size_t)dims[0] * (size_t)dims[1];
  int c[3] = {(int)(i % sy), (int)((i / sy) % (size_t)dims[1]), (int)(i / sz)};
  size_t step[3] = {1, sy, sz};
  int n = 0;
  for (int a = 0; a < 3; ++a) {
    if (c[a] < dims[a] - 1) out[n++] = i + step[a];
    if (c[a] > 0) out[n++] = i - step[a];
  }
  return n;
}

void jaw_sdf_destroy(jaw_sdf *s) {
  if (!s) return;
  free(s->d);
  free(s);
}

jaw_status jaw_sdf_build(const jaw_mesh *m, double cell, double band, jaw_sdf **out,
                         jaw_error *err) {
  return jaw_sdf_build_capped(m, cell, band, JAW_SDF_MAX_NODES, out, err);
}

jaw_status jaw_sdf_build_capped(const jaw_mesh *m, double cell, double band, double max_nodes,
                                jaw_sdf **out, jaw_error *err) {
  *out = NULL;
  if (!(max_nodes >= 1) || !(max_nodes <= 1e11)) max_nodes = JAW_SDF_MAX_NODES;
  if (!m || m->num_triangles == 0)
    return jaw_error_set(err, JAW_STATUS_ERR_MESH, NULL, -1, -1, NULL, -1,
                         "distance grid: empty mesh");
  if (!(cell > 0) || !isfinite(cell) || !isfinite(band) || !(band >= 2 * cell))
    return jaw_error_set(
        err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
        "distance grid: cell %g mm and band %g mm (both finite, the band at least 2 "
        "cells; from grid_cell_mm, max_penetration_mm and margin_mm)",
        cell, band);
  double lo[3], hi[3];
  jaw_mesh_bounds(m, lo, hi);
  /* the node counts in double first: a huge cell, band or mesh extent must not overflow the
   * int dimensions (or their product) before the size check */
  double dimf[3], nodes = 1;
  for (int k = 0; k < 3; ++k) {
    dimf[k] = ceil((hi[k] - lo[k] + 2 * (band + cell)) / cell) + 1;
    nodes *= dimf[k];
  }
  if (!isfinite(nodes) || !(nodes <= max_nodes) || !isfinite(lo[0] + lo[1] + lo[2]) ||
      !isfinite(hi[0] + hi[1] + hi[2]))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "distance grid of %.3g x %.3g x %.3g nodes (cell %g mm, band %g mm, mesh "
                         "extent %.3g x %.3g x %.3g mm) exceeds the limit of %.0f nodes "
                         "(contact.max_grid_nodes): use a larger grid_cell_mm, a smaller "
                         "max_penetration_mm or margin_mm, or check the mesh's units",
                         dimf[0], dimf[1], dimf[2], cell, band, hi[0] - lo[0], hi[1] - lo[1],
                         hi[2] - lo[2], max_nodes);
  jaw_sdf *s = calloc(1, sizeof(*s));
  if (!s)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                         "distance grid: out of memory");
  s->cell = cell;
  s->band = band;
  int dims[3];
  for (int k = 0; k < 3; ++k) {
    s->origin[k] = lo[k] - band - cell;
    dims[k] = (int)dimf[k]; /* <= JAW_SDF_MAX_NODES: fits */
  }
  s->nx = dims[0];
  s->ny = dims[1];
  s->nz = dims[2];
  size_t N = (size_t)nodes;
  s->d = malloc(sizeof(float) * N);
  int *tri = malloc(sizeof(int) * N);
  pseudo_normals pn = {0};
  int *queue = NULL;
  if (!s->d || !tri || build_normals(m, &pn) != 0) goto nomem;
  for (size_t i = 0; i < N; ++i) {
    s->d[i] = FLT_MAX;
    tri[i] = -1;
  }
  long sy = s->nx, sz = (long)s->nx * s->ny;

  /* Seed: exact distances to each triangle at nodes within 1.5 cells of it. */
  for (int t = 0; t < m->num_triangles; ++t) {
    const int *T = &m->triangles[3 * t];
    double tlo[3] = {DBL_MAX, DBL_MAX, DBL_MAX}, thi[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) {
        double v = m->vertices[3 * T[k] + j];
        if (v < tlo[j]) tlo[j] = v;
        if (v > thi[j]) thi[j] = v;
      }
    int i0[3], i1[3];
    for (int j = 0; j < 3; ++j) {
      i0[j] = (int)floor((tlo[j] - 1.5 * cell - s->origin[j]) / cell);
      i1[j] = (int)ceil((thi[j] + 1.5 * cell - s->origin[j]) / cell);
      if (i0[j] < 0) i0[j] = 0;
      if (i1[j] > dims[j] - 1) i1[j] = dims[j] - 1;
    }
    for (int z = i0[2]; z <= i1[2]; ++z)
      for (int y = i0[1]; y <= i1[1]; ++y)
        for (int x = i0[0]; x <= i1[0]; ++x) {
          jaw_v3 p = {s->origin[0] + x * cell, s->origin[1] + y * cell, s->origin[2] + z * cell};
          double d = tri_signed_distance(m, &pn, t, p);
          size_t idx = (size_t)x + (size_t)sy * y + (size_t)sz * z;
          if (fabs(d) < fabs((double)s->d[idx])) {
            s->d[idx] = (float)d;
            tri[idx] = t;
          }
        }
  }

  /* Propagate nearest triangles outwards to the band (breadth-first wavefront). */
  queue = malloc(sizeof(int) * (N + 1));
  if (!queue) goto nomem;
  size_t qh = 0, qt = 0;
  unsigned char *inq = calloc(N, 1);
  if (!inq) goto nomem;
  for (size_t i = 0; i < N; ++i)
    if (tri[i] >= 0) {
      queue[qt++] = (int)i;
      inq[i] = 1;
    }
  /* circular queue of N + 1 slots: every node is in it at most once */
  while (qh != qt) {
    size_t i = (size_t)queue[qh];
    qh = (qh + 1) % (N + 1);
    inq[i] = 0;
    int t = tri[i];
    size_t nb[6];
    int nn = face_neighbours(dims, i, nb);
    for (int k = 0; k < nn; ++k) {
      size_t j = nb[k];
      if (tri[j] == t) continue;
      size_t X = j % (size_t)sy, Y = (j / (size_t)sy) % (size_t)s->ny, Z = j / (size_t)sz;
      jaw_v3 p = {s->origin[0] + (double)X * cell, s->origin[1] + (double)Y * cell,
                  s->origin[2] + (double)Z * cell};
      double d = tri_signed_distance(m, &pn, t, p);
      /* strict improvement beyond float rounding, or two triangles sharing the
       * nearest edge would hand a node back and forth forever */
      if (fabs(d) < fabs((double)s->d[j]) - 1e-6 && fabs(d) <= band) {
        s->d[j] = (float)d;
        tri[j] = t;
        if (!inq[j]) {
          queue[qt] = (int)j;
          qt = (qt + 1) % (N + 1);
          inq[j] = 1;
        }
      }
    }
  }
  free(inq);

  /* Beyond the band: flood fill "outside" from the grid boundary through
   * unreached or positive nodes; unreached nodes not reached by it are inside. */
  unsigned char *outside = calloc(N, 1);
  if (!outside) goto nomem;
  qh = qt = 0;
  for (int z = 0; z < dims[2]; ++z)
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x) {
        if (!(x == 0 || y == 0 || z == 0 || x == dims[0] - 1 || y == dims[1] - 1 ||
              z == dims[2] - 1))
          continue;
        size_t i = (size_t)x + (size_t)sy * y + (size_t)sz * z;
        if (tri[i] < 0 || s->d[i] > 0) {
          outside[i] = 1;
          queue[qt++] = (int)i;
        }
      }
  while (qh < qt) {
    size_t i = (size_t)queue[qh++];
    size_t nb[6];
    int nn = face_neighbours(dims, i, nb);
    for (int k = 0; k < nn; ++k) {
      size_t j = nb[k];
      if (outside[j] || tri[j] >= 0) continue; /* the band stops the fill */
      outside[j] = 1;
      queue[qt++] = (int)j;
    }
  }
  for (size_t i = 0; i < N; ++i) {
    if (tri[i] < 0)
      s->d[i] = (float)(outside[i] ? band : -band);
    else if (s->d[i] > band)
      s->d[i] = (float)band;
    else if (s->d[i] < -band)
      s->d[i] = (float)-band;
  }
  free(outside);
  free(queue);
  free(tri);
  free(pn.face);
  free(pn.vert);
  free(pn.edge);
  *out = s;
  return JAW_STATUS_OK;
nomem:
  free(queue);
  free(tri);
  free(pn.face);
  free(pn.vert);
  free(pn.edge);
  jaw_sdf_destroy(s);
  return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                       "distance grid: out of memory");
}
