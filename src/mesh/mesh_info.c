/* Self-intersections of a mesh (jaw_mesh_self_intersections): triangle pairs that share no
 * vertex and cross, found through a uniform grid of triangle boxes. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/geom.h"
#include "core/vec.h"
#include "jawsim/mesh.h"

/* At most this many (cell, triangle) entries: some 800 MB. */
#define JAW_SELF_MAX_ENTRIES 50000000L

typedef struct cell_entry {
  long key;
  int tri;
} cell_entry;

static int by_key(const void *a, const void *b) {
  const cell_entry *x = a, *y = b;
  if (x->key != y->key) return x->key < y->key ? -1 : 1;
  return x->tri - y->tri;
}

static int share_vertex(const int *a, const int *b) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (a[i] == b[j]) return 1;
  return 0;
}

jaw_status jaw_mesh_self_intersections(const jaw_mesh *m, int max_pairs, int *pairs, long *count,
                                       jaw_error *err) {
  if (count) *count = 0;
  if (!m || !count || max_pairs < 0 || (max_pairs > 0 && !pairs))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "self-intersections: bad arguments");
  int nt = m->num_triangles;
  if (nt < 2) return JAW_STATUS_OK;
  /* grid cell: twice the mean triangle box edge */
  double lo[3], hi[3], mean = 0;
  jaw_mesh_bounds(m, lo, hi);
  for (int t = 0; t < nt; ++t) {
    const int *T = &m->triangles[3 * t];
    for (int k = 0; k < 3; ++k) {
      double a = m->vertices[3 * T[0] + k], b = m->vertices[3 * T[1] + k],
             c = m->vertices[3 * T[2] + k];
      mean += fmax(fmax(a, b), c) - fmin(fmin(a, b), c);
    }
  }
  double cell = fmax(2.0 * mean / (3.0 * nt), 1e-9);
  long dim[3];
  for (int k = 0; k < 3; ++k) {
    dim[k] = (long)floor((hi[k] - lo[k]) / cell) + 1;
    if (dim[k] > 200000) dim[k] = 200000;
  }
  /* every (cell, triangle) of the triangles' boxes */
  int *range = malloc(sizeof(int) * 6 * (size_t)nt);
  size_t cap = (size_t)nt * 8, n = 0;
  cell_entry *e = malloc(sizeof(*e) * cap);
  if (!e || !range) {
    free(e);
    free(range);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                         "self-intersections: out of memory");
  }
  for (int t = 0; t < nt; ++t) {
    const int *T = &m->triangles[3 * t];
    int *c0 = &range[6 * t], *c1 = c0 + 3;
    long cells = 1;
    for (int k = 0; k < 3; ++k) {
      double a = m->vertices[3 * T[0] + k], b = m->vertices[3 * T[1] + k],
             c = m->vertices[3 * T[2] + k];
      long l = (long)floor((fmin(fmin(a, b), c) - lo[k]) / cell);
      long h = (long)floor((fmax(fmax(a, b), c) - lo[k]) / cell);
      c0[k] = (int)(l < 0 ? 0 : l);
      c1[k] = (int)(h >= dim[k] ? dim[k] - 1 : h);
      cells *= c1[k] - c0[k] + 1;
    }
    if (n + (size_t)cells > (size_t)JAW_SELF_MAX_ENTRIES) {
      free(e);
      free(range);
      return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, t,
                           "self-intersections: triangle %d spans too many cells (a few very "
                           "large triangles among many small ones)",
                           t);
    }
    for (long x = c0[0]; x <= c1[0]; ++x)
      for (long y = c0[1]; y <= c1[1]; ++y)
        for (long z = c0[2]; z <= c1[2]; ++z) {
          if (n == cap) {
            cell_entry *g = realloc(e, sizeof(*e) * cap * 2);
            if (!g) {
              free(e);
              free(range);
              return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                                   "self-intersections: out of memory");
            }
            e = g;
            cap *= 2;
          }
          e[n].key = (x * dim[1] + y) * dim[2] + z;
          e[n].tri = t;
          ++n;
        }
  }
  qsort(e, n, sizeof(*e), by_key);
  long found = 0;
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j < n && e[j].key == e[i].key)
      ++j;
    for (size_t a = i; a < j; ++a)
      for (size_t b = a + 1; b < j; ++b) {
        int ta = e[a].tri, tb = e[b].tri;
        const int *A = &m->triangles[3 * ta], *B = &m->triangles[3 * tb];
        if (share_vertex(A, B)) continue;
        /* the pair is looked at in the lowest cell both boxes share only */
        const int *ra = &range[6 * ta], *rb = &range[6 * tb];
        long lx = ra[0] > rb[0] ? ra[0] : rb[0], ly = ra[1] > rb[1] ? ra[1] : rb[1],
             lz = ra[2] > rb[2] ? ra[2] : rb[2];
        if ((lx * dim[1] + ly) * dim[2] + lz != e[i].key) continue;
        jaw_v3 pa[3], pb[3];
        for (int k = 0; k < 3; ++k) {
          pa[k] = jaw_v3_load(&m->vertices[3 * A[k]]);
          pb[k] = jaw_v3_load(&m->vertices[3 * B[k]]);
        }
        if (jaw_triangle_distance(pa, pb, NULL, NULL) > 0) continue;
        if (found < max_pairs) {
          pairs[2 * found] = ta < tb ? ta : tb;
          pairs[2 * found + 1] = ta < tb ? tb : ta;
        }
        ++found;
      }
    i = j;
  }
  free(range);
  free(e);
  *count = found;
  return JAW_STATUS_OK;
}
