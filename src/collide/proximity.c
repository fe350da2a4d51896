/* Proximity maps of two posed meshes (include/jawsim/proximity.h).
 *
 * Each mesh is prepared once in its own frame: a hierarchy over its vertices (nodes bounded by
 * spheres, which stay spheres under a rigid motion), a hierarchy over its triangles (axis-
 * aligned boxes) and a coarse grid (cell band / 2) that says which cells no triangle box
 * touches and, for a closed mesh, on which side each such free cell lies.
 *
 * At a pose the vertices of X are compared with the surface of Y in Y's frame. The vertex tree
 * is walked top down carrying the list of Y nodes within reach (the parent's list, narrowed and
 * opened where Y's nodes are larger than X's): a node whose ball (radius r) has no non-free
 * grid cell within r + band, or no Y box within reach, holds no surface point of Y within the
 * band, so all its vertices lie beyond it and on one side of a closed Y, which the grid cell
 * of its centre (or one nearest-point test) gives. At a leaf the Y leaves within reach are
 * bucketed by their distance from the ball's centre; each vertex (unless the grid settles it
 * alone) visits them roughly nearest first, culls by box, plane and bounding-sphere distance,
 * and takes the exact distance of the nearest triangle (Ericson's closest point), signed by the
 * angle-weighted pseudo-normal of the nearest feature (Baerentzen and Aanaes 2005). A vertex
 * with no triangle within the band takes the side of a vertex of its leaf whose surface-free
 * ball overlaps its own (the union is connected and holds no surface point), else that of its
 * grid cell or of a nearest-point test. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "collide/pose.h"
#include "core/atomic_file.h"
#include "core/geom.h"
#include "jawsim/proximity.h"

/* Vertices per leaf of a vertex tree and triangles per leaf of a triangle tree. */
#define PROX_LEAF_VERTICES 8
#define PROX_LEAF_TRIANGLES 4
/* Cells of a grid: edge band / 2, coarsened to at most this many (5 bytes each). */
#define PROX_GRID_MAX_CELLS 2000000.0
/* A triangle's record: offsets of its normal, corners, edge products and sphere, and its size. */
#define PROX_TN 0
#define PROX_TV 3
#define PROX_TDOT 12
#define PROX_TSPH 15
#define PROX_TRI 20
/* Distance buckets of the leaves gathered for a vertex leaf. */
#define PROX_BUCKETS 16
/* Vertices nearer than band * (1 - PROX_SIDE_SLACK) share their side (see top): the slack keeps
 * the argument safe from rounding. */
#define PROX_SIDE_SLACK 1e-9
/* Alpha of a vertex beyond the band when the PLY has an alpha channel. */
#define PROX_ALPHA_BEYOND 96

/* A node of either hierarchy: its box (own frame, mm), children (-1 for a leaf) and the
 * contiguous range of items (tree order) of its subtree. */
typedef struct prox_node {
  double lo[3], hi[3];
  int left, right;
  int first, count;
} prox_node;

typedef struct prox_tree {
  prox_node *nodes;
  int num_nodes, num_leaves, depth;
} prox_tree;

/* A uniform grid over a mesh's box, padded by a cell: which cells no triangle's box overlaps
 * (free cells), counted by prefix sums so that "no surface within this cube of cells" is eight
 * lookups, and on which side of a closed mesh each free cell lies (a free cell holds no surface
 * point, and face-adjacent free cells form connected surface-free regions: one nearest-point
 * test per region gives its side). */
typedef struct prox_grid {
  double origin[3];  /* corner of cell (0, 0, 0), mm */
  double h, inv_h;   /* cell edge, mm, and its inverse, 1/mm */
  int n[3];          /* cells per axis */
  int *sum;          /* (n0 + 1)(n1 + 1)(n2 + 1) prefix counts of the non-free cells */
  signed char *side; /* per cell: 0 not free, -1 inside, +1 outside (or side unknown) */
} prox_grid;

/* One mesh, prepared: its copy (original order, for writing), both hierarchies with their items
 * in tree order, the sign data and its values. */
typedef struct prox_mesh {
  jaw_mesh *mesh;
  int closed;    /* closed, manifold and consistently oriented */
  double orient; /* +1 when the triangles face outward (volume >= 0), -1 when inward */
  /* triangles, tree order */
  prox_tree tt;
  /* PROX_TRI doubles per triangle, together for locality: unit normal (0 when degenerate),
   * corners a, b, c (mm), ab.ab, ab.ac, ac.ac (mm^2), bounding sphere centre and radius (mm) */
  double *tri;
  int *tadj;   /* 3 per triangle: neighbour across edges ab, bc, ca (tree order), or -1 */
  int *tvi;    /* 3 per triangle: original vertex indices of the corners */
  double *vpn; /* 3 per original vertex: angle-weighted pseudo-normal */
  /* vertices, tree order */
  prox_tree vt;
  double *vs;        /* 4 per vertex-tree node: bounding sphere centre (mm) and radius (mm) */
  double *pv;        /* 3 per vertex, mm */
  int *vorig;        /* original index of a tree-order vertex */
  int *vpos;         /* tree-order position of an original vertex */
  double *varea;     /* vertex area (tree order), mm^2 */
  double *cur, *min; /* values (tree order), mm */
  prox_grid grid;
} prox_mesh;

/* A traversal stack entry: node and its squared box distance, mm^2. */
typedef struct prox_entry {
  int node;
  double d2;
} prox_entry;

/* A vertex-tree node to visit and its parent's list of Y nodes within reach (in `front`). */
typedef struct prox_walk {
  int node, first, count;
} prox_walk;

struct jaw_proximity {
  jaw_proximity_def def;
  prox_mesh m[2];
  int is_signed[2]; /* side s's values are signed */
  int inside[2];    /* side s classifies vertices beyond the band (its antagonist is closed) */
  long poses;
  /* scratch, sized at create */
  int *leaves;        /* gathered triangle-tree leaves */
  double *gbox;       /* their boxes (lo, hi), mm */
  double *cd2;        /* their squared box distances from the vertex leaf's centre, mm^2 */
  int *cand;          /* their buckets */
  int *gleaf;         /* the gathered leaves by bucket (boxes in gbox in the same order) */
  prox_walk *vstack;  /* vertex-tree walk */
  int *front;         /* lists of Y nodes along the walk's path */
  prox_entry *tstack; /* triangle-tree walks */
};

static const double prox_inf = INFINITY;

/* ---- geometry helpers ---------------------------------------------------- */

/* y = R x + t */
static inline void xf(const double R[9], const double t[3], const double *x, double *y) {
  y[0] = R[0] * x[0] + R[1] * x[1] + R[2] * x[2] + t[0];
  y[1] = R[3] * x[0] + R[4] * x[1] + R[5] * x[2] + t[1];
  y[2] = R[6] * x[0] + R[7] * x[1] + R[8] * x[2] + t[2];
}

/* Squared distance from q to a node's box, mm^2 (without branches: the comparisons are
 * unpredictable). */
static inline double box_d2(const prox_node *n, const double q[3]) {
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    double g0 = n->lo[k] - q[k], g1 = q[k] - n->hi[k];
    double g = g0 > g1 ? g0 : g1;
    g = g > 0 ? g : 0;
    s += g * g;
  }
  return s;
}

/* Squared distance from q to triangle t of Y, and the closest point's feature (JAW_FEAT_*) and
 * position. A degenerate triangle (zero normal) is its three edges. */
static inline double tri_d2(const prox_mesh *Y, int t, const double q[3], int *feat, double c[3]) {
  const double *r = Y->tri + PROX_TRI * (size_t)t;
  const double *v = r + PROX_TV, *dd = r + PROX_TDOT, *n = r + PROX_TN;
  if (n[0] == 0 && n[1] == 0 && n[2] == 0) {
    jaw_v3 p = jaw_v3_load(q), a = jaw_v3_load(v), b = jaw_v3_load(v + 3), cc = jaw_v3_load(v + 6);
    jaw_v3 e[3][2] = {{a, b}, {b, cc}, {cc, a}}, y, x = a;
    double best = INFINITY;
    for (int k = 0; k < 3; ++k) {
      jaw_v3 xk;
      double d2 = jaw_segment_distance2(p, p, e[k][0], e[k][1], &y, &xk);
      if (d2 < best) best = d2, x = xk, *feat = JAW_FEAT_AB + k;
    }
    jaw_v3_store(x, c);
    return best;
  }
  /* Ericson 5.1.5 with ab.ab, ab.ac and ac.ac precomputed. */
  double ab[3], ac[3], ap[3];
  for (int k = 0; k < 3; ++k)
    ab[k] = v[3 + k] - v[k], ac[k] = v[6 + k] - v[k], ap[k] = q[k] - v[k];
  double d1 = ab[0] * ap[0] + ab[1] * ap[1] + ab[2] * ap[2];
  double d2 = ac[0] * ap[0] + ac[1] * ap[1] + ac[2] * ap[2];
  double d3 = d1 - dd[0], d4 = d2 - dd[1], d5 = d1 - dd[1], d6 = d2 - dd[2];
  double va = 0, vb = 0, vc = 0, fu, fw;
  if (d1 <= 0 && d2 <= 0) {
    *feat = JAW_FEAT_A, fu = 0, fw = 0;
  } else if (d3 >= 0 && d4 <= d3) {
    *feat = JAW_FEAT_B, fu = 1, fw = 0;
  } else if ((vc = d1 * d4 - d3 * d2) <= 0 && d1 >= 0 && d3 <= 0) {
    *feat = JAW_FEAT_AB, fu = d1 / (d1 - d3), fw = 0;
  } else if (d6 >= 0 && d5 <= d6) {
    *feat = JAW_FEAT_C, fu = 0, fw = 1;
  } else if ((vb = d5 * d2 - d1 * d6) <= 0 && d2 >= 0 && d6 <= 0) {
    *feat = JAW_FEAT_CA, fu = 0, fw = d2 / (d2 - d6);
  } else if ((va = d3 * d6 - d5 * d4) <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    *feat = JAW_FEAT_BC, fw = (d4 - d3) / ((d4 - d3) + (d5 - d6)), fu = 1 - fw;
  } else {
    double den = 1 / (va + vb + vc);
    *feat = JAW_FEAT_FACE, fu = vb * den, fw = vc * den;
  }
  double s2 = 0;
  for (int k = 0; k < 3; ++k) {
    c[k] = *feat == JAW_FEAT_BC ? v[3 + k] + fw * (v[6 + k] - v[3 + k])
                                : v[k] + ab[k] * fu + ac[k] * fw;
    double e = q[k] - c[k];
    s2 += e * e;
  }
  return s2;
}

/* -1 if q lies behind the surface of Y at its closest point c on triangle t (feature feat),
 * else +1. */
static int feature_side(const prox_mesh *Y, int t, int feat, const double q[3], const double c[3]) {
  double n[3] = {0, 0, 0};
  const double *tn = Y->tri + PROX_TRI * (size_t)t + PROX_TN;
  if (feat == JAW_FEAT_FACE) {
    memcpy(n, tn, sizeof(n));
  } else if (feat >= JAW_FEAT_AB) {
    int other = Y->tadj[3 * (size_t)t + (feat - JAW_FEAT_AB)];
    for (int k = 0; k < 3; ++k)
      n[k] = tn[k] + (other >= 0 ? Y->tri[PROX_TRI * (size_t)other + PROX_TN + k] : 0);
  } else {
    memcpy(n, Y->vpn + 3 * (size_t)Y->tvi[3 * (size_t)t + feat], sizeof(n));
  }
  double s = (q[0] - c[0]) * n[0] + (q[1] - c[1]) * n[1] + (q[2] - c[2]) * n[2];
  return s * Y->orient < 0 ? -1 : 1;
}

/* Nearest triangle of Y to q within sqrt(*best2) (inclusive), by a nearest-first walk: the
 * triangle (-1 if none), with *best2, *feat and c updated. */
static int nearest(const prox_mesh *Y, prox_entry *stack, const double q[3], double *best2,
                   int *feat, double c[3]) {
  int bt = -1, sp = 0;
  stack[sp].node = 0;
  stack[sp++].d2 = box_d2(&Y->tt.nodes[0], q);
  while (sp) {
    prox_entry e = stack[--sp];
    if (e.d2 > *best2) continue;
    const prox_node *n = &Y->tt.nodes[e.node];
    if (n->left < 0) {
      for (int t = n->first; t < n->first + n->count; ++t) {
        int f;
        double x[3], d2 = tri_d2(Y, t, q, &f, x);
        if (d2 < *best2 || (bt < 0 && d2 <= *best2)) {
          *best2 = d2, bt = t, *feat = f;
          memcpy(c, x, sizeof(x));
        }
      }
      continue;
    }
    double dl = box_d2(&Y->tt.nodes[n->left], q), dr = box_d2(&Y->tt.nodes[n->right], q);
    int near = dl <= dr ? n->left : n->right, far = dl <= dr ? n->right : n->left;
    stack[sp].node = far, stack[sp++].d2 = dl <= dr ? dr : dl;
    stack[sp].node = near, stack[sp++].d2 = dl <= dr ? dl : dr;
  }
  return bt;
}

/* Grid cell index of q on axis k (may lie outside [0, n); clamped to +-2^30). */
static inline long grid_coord(const prox_grid *g, const double q[3], int k) {
  double x = (q[k] - g->origin[k]) * g->inv_h;
  x = x > -1073741824.0 ? x : -1073741824.0;
  x = x < 1073741824.0 ? x : 1073741824.0;
  return (long)(x + 1073741824.0) - 1073741824L; /* floor, without a libm call */
}

/* 1 if no non-free cell of Y's grid lies within `radius` (mm) of q's cell in every axis, so
 * that Y's surface is farther than `radius` from q; *side gets q's side (+1 outside the grid). */
static int grid_free(const prox_grid *g, const double q[3], double radius, int *side) {
  long m = (long)(radius * g->inv_h * (1 + 1e-9)) + 1, lo[3], hi[3], c[3];
  int in = 1;
  for (int k = 0; k < 3; ++k) {
    c[k] = grid_coord(g, q, k);
    lo[k] = c[k] - m > 0 ? c[k] - m : 0;
    hi[k] = c[k] + m < g->n[k] - 1 ? c[k] + m : g->n[k] - 1;
    if (lo[k] > hi[k]) {
      *side = 1;
      return 1;
    }
    hi[k]++;
    in &= c[k] >= 0 && c[k] < g->n[k];
  }
  long sy = g->n[0] + 1, sz = (long)(g->n[0] + 1) * (g->n[1] + 1);
  const int *S = g->sum;
#define PROX_S(i, j, k) S[(i) + (j)*sy + (k)*sz]
  long count = (long)PROX_S(hi[0], hi[1], hi[2]) - PROX_S(lo[0], hi[1], hi[2]) -
               PROX_S(hi[0], lo[1], hi[2]) - PROX_S(hi[0], hi[1], lo[2]) +
               PROX_S(lo[0], lo[1], hi[2]) + PROX_S(lo[0], hi[1], lo[2]) +
               PROX_S(hi[0], lo[1], lo[2]) - PROX_S(lo[0], lo[1], lo[2]);
#undef PROX_S
  if (count) return 0;
  *side = in ? g->side[c[0] + g->n[0] * (c[1] + (long)g->n[1] * c[2])] : 1;
  return 1;
}

/* Side of a point farther than the band from Y's surface: -1 inside the closed Y, +1 outside
 * (from its grid cell when that is free, else the nearest surface point). *dist (may be NULL)
 * gets a lower bound of the point's distance to Y's surface, mm. */
static int point_side(const prox_mesh *Y, prox_entry *stack, const double q[3], double *dist) {
  const prox_grid *g = &Y->grid;
  long idx[3];
  for (int k = 0; k < 3; ++k) {
    idx[k] = grid_coord(g, q, k);
    if (idx[k] < 0 || idx[k] >= g->n[k]) {
      if (dist) *dist = 0;
      return 1;
    }
  }
  long cell = idx[0] + g->n[0] * (idx[1] + (long)g->n[1] * idx[2]);
  if (g->side[cell]) {
    if (dist) *dist = 0;
    return g->side[cell];
  }
  double best2 = INFINITY, c[3];
  int feat = JAW_FEAT_FACE, t = nearest(Y, stack, q, &best2, &feat, c);
  if (dist) *dist = sqrt(best2);
  return t < 0 ? 1 : feature_side(Y, t, feat, q, c);
}

/* ---- the query ----------------------------------------------------------- */

static inline void put(prox_mesh *X, int k, double v) {
  X->cur[k] = v;
  if (v < X->min[k]) X->min[k] = v;
}

/* The vertices of leaf `nd` of X's vertex tree, whose ball (centre c in Y's frame, mm) reaches
 * the leaves gathered in p->leaves[0, nl) within `reach` (squared box distances in p->cd2).
 * The leaves are bucketed by their distance from c, so that each vertex visits them roughly
 * nearest first and stops at the first bucket that lies beyond its best distance plus its own
 * distance from c. */
static void query_leaf(jaw_proximity *p, int s, const prox_node *nd, const double c[3],
                       double reach, int nl, const double R[9], const double t[3]) {
  prox_mesh *X = &p->m[s];
  const prox_mesh *Y = &p->m[1 - s];
  const double band = p->def.band_mm, band2 = band * band;
  double q[PROX_LEAF_VERTICES][3], val[PROX_LEAF_VERTICES], free_r[PROX_LEAF_VERTICES];
  int settled[PROX_LEAF_VERTICES], unsettled = 0;
  /* Counting sort into PROX_BUCKETS buckets of width w; boxes copied in that order. */
  int start[PROX_BUCKETS + 1] = {0};
  const double w = reach / PROX_BUCKETS;
  for (int l = 0; l < nl; ++l) {
    int j = (int)(sqrt(p->cd2[l]) / w);
    j = j < PROX_BUCKETS ? j : PROX_BUCKETS - 1;
    p->cand[l] = j;
    start[j + 1]++;
  }
  for (int j = 0; j < PROX_BUCKETS; ++j)
    start[j + 1] += start[j];
  {
    int fill[PROX_BUCKETS];
    memcpy(fill, start, sizeof(fill));
    for (int l = 0; l < nl; ++l) {
      int k = fill[p->cand[l]]++;
      const prox_node *b = &Y->tt.nodes[p->leaves[l]];
      memcpy(p->gbox + 6 * (size_t)k, b->lo, 3 * sizeof(double));
      memcpy(p->gbox + 6 * (size_t)k + 3, b->hi, 3 * sizeof(double));
      p->gleaf[k] = p->leaves[l];
    }
  }
  for (int i = 0; i < nd->count; ++i) {
    xf(R, t, X->pv + 3 * (size_t)(nd->first + i), q[i]);
    /* free_r[i]: radius of a ball about the vertex free of Y's surface, mm. */
    free_r[i] = band;
    int gs;
    if (grid_free(&Y->grid, q[i], band, &gs)) {
      val[i] = p->inside[s] && gs < 0 ? -prox_inf : prox_inf;
      settled[i] = 1;
      continue;
    }
    double best2 = band2, best = band, cp[3] = {0, 0, 0};
    int bt = -1, feat = JAW_FEAT_FACE;
    double dx = q[i][0] - c[0], dy = q[i][1] - c[1], dz = q[i][2] - c[2];
    /* A leaf of bucket j is at least j w - rq from the vertex (slack for rounding). */
    double rq = sqrt(dx * dx + dy * dy + dz * dz) * (1 + 1e-12) + 1e-12 * reach;
    for (int j = 0; j < PROX_BUCKETS && j * w <= best + rq; ++j) {
      for (int k = start[j]; k < start[j + 1]; ++k) {
        const double *gb = p->gbox + 6 * (size_t)k;
        double d2 = 0;
        for (int e = 0; e < 3; ++e) {
          double g0 = gb[e] - q[i][e], g1 = q[i][e] - gb[3 + e];
          double g = g0 > g1 ? g0 : g1;
          g = g > 0 ? g : 0;
          d2 += g * g;
        }
        if (d2 > best2) continue;
        const prox_node *b = &Y->tt.nodes[p->gleaf[k]];
        for (int tr = b->first; tr < b->first + b->count; ++tr) {
          const double *rec = Y->tri + PROX_TRI * (size_t)tr;
          const double *v = rec + PROX_TV, *n = rec + PROX_TN;
          double pd = (q[i][0] - v[0]) * n[0] + (q[i][1] - v[1]) * n[1] + (q[i][2] - v[2]) * n[2];
          if (pd * pd > best2) continue;
          const double *sp3 = rec + PROX_TSPH;
          double ex = q[i][0] - sp3[0], ey = q[i][1] - sp3[1], ez = q[i][2] - sp3[2];
          double lim = best + sp3[3];
          if (ex * ex + ey * ey + ez * ez > lim * lim) continue;
          int f;
          double x[3], dt2 = tri_d2(Y, tr, q[i], &f, x);
          if (dt2 < best2 || (bt < 0 && dt2 <= best2)) {
            best2 = dt2, bt = tr, feat = f, best = sqrt(dt2);
            memcpy(cp, x, sizeof(x));
          }
        }
      }
    }
    settled[i] = bt >= 0;
    if (bt >= 0) {
      double d = sqrt(best2);
      val[i] = (d > 0 && p->is_signed[s] && feature_side(Y, bt, feat, q[i], cp) < 0) ? -d : d;
      free_r[i] = d;
    } else {
      val[i] = prox_inf;
      unsettled++;
    }
  }
  if (unsettled && p->inside[s]) {
    /* Two vertices whose surface-free balls overlap share their side. */
    for (int i = 0; i < nd->count; ++i) {
      if (settled[i]) continue;
      int side = 0;
      for (int j = 0; j < nd->count && !side; ++j) {
        if (!settled[j]) continue;
        double dx = q[i][0] - q[j][0], dy = q[i][1] - q[j][1], dz = q[i][2] - q[j][2];
        double lim = (free_r[j] + band) * (1 - PROX_SIDE_SLACK);
        if (dx * dx + dy * dy + dz * dz < lim * lim) side = val[j] < 0 ? -1 : 1;
      }
      if (!side) {
        side = point_side(Y, p->tstack, q[i], &free_r[i]);
        free_r[i] = fmax(free_r[i], band);
      }
      val[i] = side < 0 ? -prox_inf : prox_inf;
      settled[i] = 1;
    }
  }
  for (int i = 0; i < nd->count; ++i)
    put(X, nd->first + i, val[i]);
}

/* The vertices of side s (mesh X) against the surface of Y, with R, t taking X's frame to Y's. */
static void query_side(jaw_proximity *p, int s, const double R[9], const double t[3]) {
  prox_mesh *X = &p->m[s];
  const prox_mesh *Y = &p->m[1 - s];
  const double band = p->def.band_mm;
  int sp = 0;
  p->front[0] = 0; /* the root of Y's tree: the list the root of X's tree starts from */
  p->vstack[sp++] = (prox_walk){0, 0, 1};
  while (sp) {
    prox_walk w = p->vstack[--sp];
    const prox_node *nd = &X->vt.nodes[w.node];
    const double *sph = X->vs + 4 * (size_t)w.node;
    double c[3];
    xf(R, t, sph, c);
    double reach = sph[3] + band, reach2 = reach * reach;
    int side = 0;
    if (!grid_free(&Y->grid, c, reach, &side)) {
      int leaf = nd->left < 0, own = w.first + w.count, n = 0, nl = 0;
      double r4 = 4 * sph[3] * sph[3];
      /* Narrow the parent's list of Y nodes to those within reach, opening the nodes larger
       * than this one (all of them, down to leaves, at a leaf of X). */
      for (int e = w.first; e < w.first + w.count; ++e) {
        int tp = 0;
        p->tstack[tp++].node = p->front[e];
        while (tp) {
          int yi = p->tstack[--tp].node;
          const prox_node *y = &Y->tt.nodes[yi];
          double d2 = box_d2(y, c);
          if (d2 > reach2) continue;
          if (y->left < 0) {
            if (leaf) {
              p->cd2[nl] = d2, p->leaves[nl++] = yi;
            } else {
              p->front[own + n++] = yi;
            }
            continue;
          }
          double ex = y->hi[0] - y->lo[0], ey = y->hi[1] - y->lo[1], ez = y->hi[2] - y->lo[2];
          if (!leaf && ex * ex + ey * ey + ez * ez <= r4) {
            p->front[own + n++] = yi;
            continue;
          }
          p->tstack[tp++].node = y->right;
          p->tstack[tp++].node = y->left;
        }
      }
      if (!leaf && n > 0) {
        p->vstack[sp++] = (prox_walk){nd->right, own, n};
        p->vstack[sp++] = (prox_walk){nd->left, own, n};
        continue;
      }
      if (nl > 0) {
        query_leaf(p, s, nd, c, reach, nl, R, t);
        continue;
      }
      side = p->inside[s] ? point_side(Y, p->tstack, c, NULL) : 1;
    }
    /* No surface of Y within reach of the ball: one side for all of its vertices. */
    double v = p->inside[s] && side < 0 ? -prox_inf : prox_inf;
    for (int k = nd->first; k < nd->first + nd->count; ++k)
      put(X, k, v);
  }
}

/* R, t of the motion taking frame `from` (pose pf) to frame `to` (pose pt): Rt^T Rf, Rt^T (tf -
 * tt). */
static void relative(const jaw_pose *pf, const jaw_pose *pt, double R[9], double t[3]) {
  double d[3];
  for (int k = 0; k < 3; ++k)
    d[k] = pf->t_mm[k] - pt->t_mm[k];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      R[3 * i + j] =
          pt->R[i] * pf->R[j] + pt->R[3 + i] * pf->R[3 + j] + pt->R[6 + i] * pf->R[6 + j];
    t[i] = pt->R[i] * d[0] + pt->R[3 + i] * d[1] + pt->R[6 + i] * d[2];
  }
}

jaw_status jaw_proximity_pose(jaw_proximity *p, const jaw_pose *pa, const jaw_pose *pb,
                              jaw_error *err) {
  if (!p)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "proximity: NULL proximity map");
  jaw_pose id = jaw_pose_identity();
  if (!pa) pa = &id;
  if (!pb) pb = &id;
  jaw_status st = jaw_pose_check(pa, "proximity: pose a", err);
  if (st == JAW_STATUS_OK) st = jaw_pose_check(pb, "proximity: pose b", err);
  if (st != JAW_STATUS_OK) return st;
  double R[9], t[3];
  relative(pa, pb, R, t);
  query_side(p, JAW_PROXIMITY_SIDE_A, R, t);
  relative(pb, pa, R, t);
  query_side(p, JAW_PROXIMITY_SIDE_B, R, t);
  p->poses++;
  return JAW_STATUS_OK;
}

void jaw_proximity_reset_min(jaw_proximity *p) {
  if (!p) return;
  for (int s = 0; s < 2; ++s)
    for (int k = 0; k < p->m[s].mesh->num_vertices; ++k)
      p->m[s].min[k] = prox_inf;
  p->poses = 0;
}

/* ---- building ------------------------------------------------------------ */

/* Items of a hierarchy: their centroids (3 per item) and boxes (lo, hi: 6 per item), mm. */
typedef struct prox_build {
  const double *cent, *box;
  int *idx; /* item permutation, becomes the tree order */
  prox_tree *tree;
  int leaf_size;
} prox_build;

/* Rearrange idx[lo, hi) so that idx[k] holds the item of rank k - lo by (centroid on axis,
 * item index), smaller before, larger after (quickselect; deterministic). */
static void select_nth(const double *cent, int axis, int *idx, int lo, int hi, int k) {
#define PROX_LESS(x, y)                                                                            \
  (cent[3 * (size_t)(x) + axis] < cent[3 * (size_t)(y) + axis] ||                                  \
   (cent[3 * (size_t)(x) + axis] == cent[3 * (size_t)(y) + axis] && (x) < (y)))
  hi--;
  while (lo < hi) {
    int pivot = idx[lo + (hi - lo) / 2], i = lo, j = hi;
    while (i <= j) {
      while (PROX_LESS(idx[i], pivot))
        i++;
      while (PROX_LESS(pivot, idx[j]))
        j--;
      if (i <= j) {
        int tmp = idx[i];
        idx[i] = idx[j], idx[j] = tmp;
        i++, j--;
      }
    }
    if (k <= j) {
      hi = j;
    } else if (k >= i) {
      lo = i;
    } else {
      break;
    }
  }
#undef PROX_LESS
}

/* Node over items idx[first, first + count) at `depth`; returns its index. */
static int build_node(prox_build *b, int first, int count, int depth) {
  prox_tree *tr = b->tree;
  int ni = tr->num_nodes++;
  prox_node *n = &tr->nodes[ni];
  double clo[3] = {INFINITY, INFINITY, INFINITY}, chi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int k = 0; k < 3; ++k)
    n->lo[k] = INFINITY, n->hi[k] = -INFINITY;
  for (int i = first; i < first + count; ++i) {
    const double *bx = b->box + 6 * (size_t)b->idx[i], *c = b->cent + 3 * (size_t)b->idx[i];
    for (int k = 0; k < 3; ++k) {
      n->lo[k] = bx[k] < n->lo[k] ? bx[k] : n->lo[k];
      n->hi[k] = bx[3 + k] > n->hi[k] ? bx[3 + k] : n->hi[k];
      clo[k] = c[k] < clo[k] ? c[k] : clo[k];
      chi[k] = c[k] > chi[k] ? c[k] : chi[k];
    }
  }
  n->first = first, n->count = count, n->left = n->right = -1;
  if (depth > tr->depth) tr->depth = depth;
  if (count <= b->leaf_size) {
    tr->num_leaves++;
    return ni;
  }
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
  int mid = first + count / 2;
  select_nth(b->cent, axis, b->idx, first, first + count, mid);
  int left = build_node(b, first, mid - first, depth + 1);
  int right = build_node(b, mid, first + count - mid, depth + 1);
  tr->nodes[ni].left = left, tr->nodes[ni].right = right;
  return ni;
}

/* Hierarchy over `count` items (boxes and centroids); idx gets the tree order. */
static jaw_status build_tree(const double *cent, const double *box, int count, int leaf_size,
                             int *idx, prox_tree *tree, jaw_error *err) {
  memset(tree, 0, sizeof(*tree));
  tree->nodes = malloc(sizeof(prox_node) * (2 * (size_t)count));
  if (!tree->nodes)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                         "proximity: out of memory");
  for (int i = 0; i < count; ++i)
    idx[i] = i;
  prox_build b = {cent, box, idx, tree, leaf_size};
  build_node(&b, 0, count, 0);
  prox_node *fit = realloc(tree->nodes, sizeof(prox_node) * (size_t)tree->num_nodes);
  if (fit) tree->nodes = fit;
  return JAW_STATUS_OK;
}

/* A triangle's half-edge for finding neighbours: the edge's vertices (lo < hi), its triangle,
 * its slot (0 ab, 1 bc, 2 ca) and 1 when it runs from hi to lo. */
typedef struct prox_half {
  int lo, hi, tri, slot, rev;
} prox_half;

static int half_cmp(const void *x, const void *y) {
  const prox_half *a = x, *b = y;
  if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
  if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
  if (a->tri != b->tri) return a->tri < b->tri ? -1 : 1;
  return a->slot - b->slot;
}

static void prox_mesh_free(prox_mesh *m) {
  jaw_mesh_destroy(m->mesh);
  free(m->tt.nodes), free(m->vt.nodes);
  free(m->tri), free(m->tadj), free(m->tvi), free(m->vpn);
  free(m->vs), free(m->pv), free(m->vorig), free(m->vpos), free(m->varea);
  free(m->cur), free(m->min);
  free(m->grid.sum), free(m->grid.side);
  memset(m, 0, sizeof(*m));
}

static jaw_status nomem(jaw_error *err) {
  return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                       "proximity: out of memory");
}

/* Check a mesh: triangles, finite vertices, indices in range. */
static jaw_status check_mesh(const jaw_mesh *m, const char *name, jaw_error *err) {
  if (!m)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, name, -1,
                         "proximity: mesh %s is NULL", name);
  if (m->num_triangles <= 0 || m->num_vertices <= 0 || !m->vertices || !m->triangles)
    return jaw_error_set(err, JAW_STATUS_ERR_MESH, NULL, -1, -1, name, -1,
                         "proximity: mesh %s has no triangles", name);
  for (long i = 0; i < 3L * m->num_vertices; ++i)
    if (!isfinite(m->vertices[i]))
      return jaw_error_set(err, JAW_STATUS_ERR_MESH, NULL, -1, -1, name, i / 3,
                           "proximity: mesh %s: vertex %ld is not finite", name, i / 3);
  for (long i = 0; i < 3L * m->num_triangles; ++i)
    if (m->triangles[i] < 0 || m->triangles[i] >= m->num_vertices)
      return jaw_error_set(err, JAW_STATUS_ERR_MESH, NULL, -1, -1, name, i / 3,
                           "proximity: mesh %s: triangle %ld uses vertex %d of %d", name, i / 3,
                           m->triangles[i], m->num_vertices);
  return JAW_STATUS_OK;
}

/* Neighbours (original triangle order) and closedness from the sorted half-edges. */
static jaw_status find_neighbours(const jaw_mesh *src, int *adj, int *closed, jaw_error *err) {
  int nt = src->num_triangles;
  prox_half *h = malloc(sizeof(prox_half) * 3 * (size_t)nt);
  if (!h) return nomem(err);
  for (int t = 0; t < nt; ++t)
    for (int e = 0; e < 3; ++e) {
      int u = src->triangles[3 * t + e], v = src->triangles[3 * t + (e + 1) % 3];
      prox_half x = {u < v ? u : v, u < v ? v : u, t, e, u > v};
      h[3 * t + e] = x;
      adj[3 * t + e] = -1;
    }
  qsort(h, 3 * (size_t)nt, sizeof(prox_half), half_cmp);
  int ok = 1;
  for (size_t i = 0; i < 3 * (size_t)nt;) {
    size_t j = i + 1;
    while (j < 3 * (size_t)nt && h[j].lo == h[i].lo && h[j].hi == h[i].hi)
      j++;
    if (j - i == 2 && h[i].lo != h[i].hi) {
      adj[3 * h[i].tri + h[i].slot] = h[i + 1].tri;
      adj[3 * h[i + 1].tri + h[i + 1].slot] = h[i].tri;
      if (h[i].rev == h[i + 1].rev) ok = 0; /* both run the same way: inconsistent */
    } else {
      ok = 0; /* boundary, non-manifold or degenerate edge */
    }
    i = j;
  }
  free(h);
  *closed = ok;
  return JAW_STATUS_OK;
}

/* Copy mesh `src` and build its hierarchies, normals and vertex areas. */
static jaw_status prox_mesh_init(prox_mesh *m, const jaw_mesh *src, jaw_error *err) {
  memset(m, 0, sizeof(*m));
  jaw_status st = jaw_mesh_clone(src, &m->mesh, err);
  if (st != JAW_STATUS_OK) return st;
  int nv = src->num_vertices, nt = src->num_triangles;
  const double *V = src->vertices;
  int *adj = malloc(sizeof(int) * 3 * (size_t)nt), *tidx = malloc(sizeof(int) * (size_t)nt);
  int *tpos = malloc(sizeof(int) * (size_t)nt);
  double *cent = malloc(sizeof(double) * 3 * (size_t)(nt > nv ? nt : nv));
  double *box = malloc(sizeof(double) * 6 * (size_t)(nt > nv ? nt : nv));
  m->tri = calloc(PROX_TRI * (size_t)nt, sizeof(double));
  m->tadj = malloc(sizeof(int) * 3 * (size_t)nt);
  m->tvi = malloc(sizeof(int) * 3 * (size_t)nt);
  m->vpn = calloc(3 * (size_t)nv, sizeof(double));
  m->pv = malloc(sizeof(double) * 3 * (size_t)nv);
  m->vorig = malloc(sizeof(int) * (size_t)nv);
  m->vpos = malloc(sizeof(int) * (size_t)nv);
  m->varea = calloc((size_t)nv, sizeof(double));
  m->cur = malloc(sizeof(double) * (size_t)nv);
  m->min = malloc(sizeof(double) * (size_t)nv);
  double *area = calloc((size_t)nv, sizeof(double));
  if (!adj || !tidx || !tpos || !cent || !box || !m->tri || !m->tadj || !m->tvi || !m->vpn ||
      !m->pv || !m->vorig || !m->vpos || !m->varea || !m->cur || !m->min || !area) {
    st = nomem(err);
    goto done;
  }
  st = find_neighbours(src, adj, &m->closed, err);
  if (st != JAW_STATUS_OK) goto done;

  /* Triangle tree: boxes and centroids, then the tree-order copies. */
  double volume = 0;
  for (int t = 0; t < nt; ++t) {
    const int *f = src->triangles + 3 * t;
    jaw_v3 a = jaw_v3_load(V + 3 * f[0]), b = jaw_v3_load(V + 3 * f[1]);
    jaw_v3 c = jaw_v3_load(V + 3 * f[2]);
    for (int k = 0; k < 3; ++k) {
      double x0 = V[3 * f[0] + k], x1 = V[3 * f[1] + k], x2 = V[3 * f[2] + k];
      box[6 * t + k] = fmin(x0, fmin(x1, x2));
      box[6 * t + 3 + k] = fmax(x0, fmax(x1, x2));
      cent[3 * t + k] = (x0 + x1 + x2) / 3;
    }
    jaw_v3 cr = jaw_v3_cross(jaw_v3_sub(b, a), jaw_v3_sub(c, a));
    volume += jaw_v3_dot(a, jaw_v3_cross(b, c)) / 6;
    double len = jaw_v3_norm(cr), tri_area = 0.5 * len;
    for (int k = 0; k < 3; ++k)
      area[f[k]] += tri_area / 3;
    if (!(len > 0)) continue;
    /* Angle-weighted pseudo-normals of the corners. */
    double n[3];
    jaw_v3_store(jaw_v3_scale(cr, 1 / len), n);
    jaw_v3 P[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
      jaw_v3 e1 = jaw_v3_sub(P[(k + 1) % 3], P[k]), e2 = jaw_v3_sub(P[(k + 2) % 3], P[k]);
      double ang = atan2(jaw_v3_norm(jaw_v3_cross(e1, e2)), jaw_v3_dot(e1, e2));
      for (int j = 0; j < 3; ++j)
        m->vpn[3 * f[k] + j] += ang * n[j];
    }
  }
  m->orient = volume < 0 ? -1 : 1;
  st = build_tree(cent, box, nt, PROX_LEAF_TRIANGLES, tidx, &m->tt, err);
  if (st != JAW_STATUS_OK) goto done;
  for (int i = 0; i < nt; ++i)
    tpos[tidx[i]] = i;
  for (int i = 0; i < nt; ++i) {
    int t = tidx[i];
    const int *f = src->triangles + 3 * t;
    double *rec = m->tri + PROX_TRI * (size_t)i;
    for (int k = 0; k < 3; ++k) {
      memcpy(rec + PROX_TV + 3 * k, V + 3 * f[k], 3 * sizeof(double));
      m->tvi[3 * i + k] = f[k];
      m->tadj[3 * i + k] = adj[3 * t + k] >= 0 ? tpos[adj[3 * t + k]] : -1;
    }
    jaw_v3 a = jaw_v3_load(V + 3 * f[0]), b = jaw_v3_load(V + 3 * f[1]);
    jaw_v3 c = jaw_v3_load(V + 3 * f[2]);
    jaw_v3 cr = jaw_v3_cross(jaw_v3_sub(b, a), jaw_v3_sub(c, a));
    double len = jaw_v3_norm(cr);
    jaw_v3 n = len > 0 ? jaw_v3_scale(cr, 1 / len) : jaw_v3_make(0, 0, 0);
    jaw_v3_store(n, rec + PROX_TN);
    jaw_v3 ab = jaw_v3_sub(b, a), ac = jaw_v3_sub(c, a);
    rec[PROX_TDOT] = jaw_v3_dot(ab, ab), rec[PROX_TDOT + 1] = jaw_v3_dot(ab, ac);
    rec[PROX_TDOT + 2] = jaw_v3_dot(ac, ac);
    jaw_v3 g = jaw_v3_scale(jaw_v3_add(a, jaw_v3_add(b, c)), 1.0 / 3);
    double rg = fmax(jaw_v3_dist(g, a), fmax(jaw_v3_dist(g, b), jaw_v3_dist(g, c)));
    jaw_v3_store(g, rec + PROX_TSPH);
    /* Rounding of the centroid and of the distances is far below this margin. */
    rec[PROX_TSPH + 3] = rg * (1 + 1e-12) + 1e-12 * (fabs(g.x) + fabs(g.y) + fabs(g.z));
  }

  /* Vertex tree: point boxes, then tree-order copies and bounding spheres. */
  for (int v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k)
      cent[3 * v + k] = box[6 * v + k] = box[6 * v + 3 + k] = V[3 * v + k];
  st = build_tree(cent, box, nv, PROX_LEAF_VERTICES, m->vorig, &m->vt, err);
  if (st != JAW_STATUS_OK) goto done;
  m->vs = malloc(sizeof(double) * 4 * (size_t)m->vt.num_nodes);
  if (!m->vs) {
    st = nomem(err);
    goto done;
  }
  for (int i = 0; i < nv; ++i) {
    m->vpos[m->vorig[i]] = i;
    memcpy(m->pv + 3 * (size_t)i, V + 3 * (size_t)m->vorig[i], 3 * sizeof(double));
    m->varea[i] = area[m->vorig[i]];
    m->cur[i] = m->min[i] = prox_inf;
  }
  for (int ni = 0; ni < m->vt.num_nodes; ++ni) {
    const prox_node *n = &m->vt.nodes[ni];
    double *sph = m->vs + 4 * (size_t)ni, r2 = 0;
    for (int k = 0; k < 3; ++k)
      sph[k] = 0.5 * (n->lo[k] + n->hi[k]);
    for (int i = n->first; i < n->first + n->count; ++i) {
      const double *x = m->pv + 3 * (size_t)i;
      double dx = x[0] - sph[0], dy = x[1] - sph[1], dz = x[2] - sph[2];
      r2 = fmax(r2, dx * dx + dy * dy + dz * dz);
    }
    /* Rounding of the centre's transform is far below this margin. */
    sph[3] = sqrt(r2) * (1 + 1e-12) + 1e-12 * (fabs(sph[0]) + fabs(sph[1]) + fabs(sph[2]));
  }
done:
  free(adj), free(tidx), free(tpos), free(cent), free(box), free(area);
  return st;
}

/* The grid of mesh m (see prox_grid) for a band of `band` mm; with `sides`, the side of every
 * free cell (m closed), else +1. `stack` holds a nearest-point walk. */
static jaw_status grid_build(prox_mesh *m, double band, int sides, prox_entry *stack,
                             jaw_error *err) {
  prox_grid *g = &m->grid;
  const prox_node *root = &m->tt.nodes[0];
  double h = band / 2, cells;
  for (;;) {
    cells = 1;
    for (int k = 0; k < 3; ++k)
      cells *= ceil((root->hi[k] - root->lo[k]) / h + 2);
    if (cells <= PROX_GRID_MAX_CELLS) break;
    h *= cbrt(cells / PROX_GRID_MAX_CELLS) * 1.001;
  }
  g->h = h, g->inv_h = 1 / h;
  for (int k = 0; k < 3; ++k) {
    g->origin[k] = root->lo[k] - h;
    g->n[k] = (int)ceil((root->hi[k] - root->lo[k]) / h + 2);
  }
  long n0 = g->n[0], n1 = g->n[1], n2 = g->n[2], N = n0 * n1 * n2;
  long sy = n0 + 1, sz = (n0 + 1) * (n1 + 1);
  g->side = malloc((size_t)N);
  g->sum = calloc((size_t)(sz * (n2 + 1)), sizeof(int));
  int *queue = sides ? malloc(sizeof(int) * (size_t)N) : NULL;
  if (!g->side || !g->sum || (sides && !queue)) {
    free(queue);
    return nomem(err);
  }
  /* Free cells are 2 (unvisited) until their side is known. */
  memset(g->side, 2, (size_t)N);
  for (int t = 0; t < m->mesh->num_triangles; ++t) {
    const double *v = m->tri + PROX_TRI * (size_t)t + PROX_TV;
    long lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      double a = fmin(v[k], fmin(v[3 + k], v[6 + k])), b = fmax(v[k], fmax(v[3 + k], v[6 + k]));
      lo[k] = (long)fmax(0, floor((a - g->origin[k]) / h - 1e-9));
      hi[k] = (long)fmin(g->n[k] - 1, floor((b - g->origin[k]) / h + 1e-9));
    }
    for (long z = lo[2]; z <= hi[2]; ++z)
      for (long y = lo[1]; y <= hi[1]; ++y)
        for (long x = lo[0]; x <= hi[0]; ++x)
          g->side[x + n0 * (y + n1 * z)] = 0;
  }
  for (long z = 0; z < n2; ++z)
    for (long y = 0; y < n1; ++y)
      for (long x = 0; x < n0; ++x) {
        long i = (x + 1) + sy * (y + 1) + sz * (z + 1);
        g->sum[i] = (g->side[x + n0 * (y + n1 * z)] == 0) + g->sum[i - 1] + g->sum[i - sy] +
                    g->sum[i - sz] - g->sum[i - 1 - sy] - g->sum[i - 1 - sz] - g->sum[i - sy - sz] +
                    g->sum[i - 1 - sy - sz];
      }
  if (!sides) {
    for (long i = 0; i < N; ++i)
      g->side[i] = g->side[i] ? 1 : 0;
    return JAW_STATUS_OK;
  }
  /* Regions of face-adjacent free cells, one nearest-point test each (at a cell centre: a free
   * cell holds no surface point). */
  for (long seed = 0; seed < N; ++seed) {
    if (g->side[seed] != 2) continue;
    long head = 0, tail = 0;
    queue[tail++] = (int)seed;
    g->side[seed] = 3;
    while (head < tail) {
      long c = queue[head++], x = c % n0, y = (c / n0) % n1, z = c / (n0 * n1);
      long nb[6] = {x > 0 ? c - 1 : -1,       x < n0 - 1 ? c + 1 : -1,
                    y > 0 ? c - n0 : -1,      y < n1 - 1 ? c + n0 : -1,
                    z > 0 ? c - n0 * n1 : -1, z < n2 - 1 ? c + n0 * n1 : -1};
      for (int k = 0; k < 6; ++k)
        if (nb[k] >= 0 && g->side[nb[k]] == 2) {
          g->side[nb[k]] = 3;
          queue[tail++] = (int)nb[k];
        }
    }
    double q[3] = {g->origin[0] + (seed % n0 + 0.5) * h,
                   g->origin[1] + ((seed / n0) % n1 + 0.5) * h,
                   g->origin[2] + (seed / (n0 * n1) + 0.5) * h};
    double best2 = INFINITY, c[3];
    int feat = JAW_FEAT_FACE, t = nearest(m, stack, q, &best2, &feat, c);
    signed char side = (signed char)(t < 0 ? 1 : feature_side(m, t, feat, q, c));
    for (long i = 0; i < tail; ++i)
      g->side[queue[i]] = side;
  }
  free(queue);
  return JAW_STATUS_OK;
}

static jaw_status check_def(const jaw_proximity_def *d, jaw_error *err) {
  if (!(d->band_mm > 0 && d->band_mm <= JAW_PROXIMITY_MAX_BAND_MM))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "band_mm", -1,
                         "proximity: band_mm must be in (0, %g] mm, got %g",
                         JAW_PROXIMITY_MAX_BAND_MM, d->band_mm);
  if ((int)d->sign < 0 || d->sign >= JAW_PROXIMITY_SIGN_COUNT)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "sign", -1,
                         "proximity: sign %d is not a jaw_proximity_sign", (int)d->sign);
  if (d->ply_ascii != 0 && d->ply_ascii != 1)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "ply_ascii", -1,
                         "proximity: ply_ascii must be 0 or 1, got %d", d->ply_ascii);
  if (d->ply_alpha != 0 && d->ply_alpha != 1)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "ply_alpha", -1,
                         "proximity: ply_alpha must be 0 or 1, got %d", d->ply_alpha);
  return JAW_STATUS_OK;
}

jaw_proximity_def jaw_proximity_def_default(void) {
  jaw_proximity_def d;
  memset(&d, 0, sizeof(d));
  d.band_mm = 1.0;
  d.sign = JAW_PROXIMITY_SIGN_AUTO;
  return d;
}

jaw_status jaw_proximity_create(const jaw_mesh *a, const jaw_mesh *b, const jaw_proximity_def *def,
                                jaw_proximity **out, jaw_error *err) {
  if (!out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "proximity: NULL output argument");
  *out = NULL;
  jaw_proximity_def d = def ? *def : jaw_proximity_def_default();
  jaw_status st = check_def(&d, err);
  if (st == JAW_STATUS_OK) st = check_mesh(a, "a", err);
  if (st == JAW_STATUS_OK) st = check_mesh(b, "b", err);
  if (st != JAW_STATUS_OK) return st;
  jaw_proximity *p = calloc(1, sizeof(*p));
  if (!p) return nomem(err);
  p->def = d;
  st = prox_mesh_init(&p->m[0], a, err);
  if (st == JAW_STATUS_OK) st = prox_mesh_init(&p->m[1], b, err);
  if (st != JAW_STATUS_OK) {
    jaw_proximity_destroy(p);
    return st;
  }
  int depth = 0, leaves = 0;
  for (int s = 0; s < 2; ++s) {
    const prox_mesh *Y = &p->m[1 - s];
    p->is_signed[s] =
        d.sign == JAW_PROXIMITY_SIGN_SURFACE || (d.sign == JAW_PROXIMITY_SIGN_AUTO && Y->closed);
    p->inside[s] = d.sign != JAW_PROXIMITY_SIGN_NONE && Y->closed;
    depth = p->m[s].tt.depth > depth ? p->m[s].tt.depth : depth;
    depth = p->m[s].vt.depth > depth ? p->m[s].vt.depth : depth;
    leaves = p->m[s].tt.num_leaves > leaves ? p->m[s].tt.num_leaves : leaves;
  }
  /* A depth-first walk that pushes both children holds at most one pending sibling per level
   * and two children. */
  p->leaves = malloc(sizeof(int) * (size_t)leaves);
  p->gbox = malloc(sizeof(double) * 6 * (size_t)leaves);
  p->cd2 = malloc(sizeof(double) * (size_t)leaves);
  p->cand = malloc(sizeof(int) * (size_t)leaves);
  p->gleaf = malloc(sizeof(int) * (size_t)leaves);
  p->vstack = malloc(sizeof(prox_walk) * (size_t)(depth + 3));
  /* A list holds disjoint subtrees of Y (at most its leaves); one list per level of the path. */
  p->front = malloc(sizeof(int) * (size_t)leaves * (size_t)(depth + 3));
  p->tstack = malloc(sizeof(prox_entry) * (size_t)(depth + 3));
  if (!p->leaves || !p->gbox || !p->cd2 || !p->cand || !p->gleaf || !p->vstack || !p->front ||
      !p->tstack) {
    jaw_proximity_destroy(p);
    return nomem(err);
  }
  for (int s = 0; s < 2 && st == JAW_STATUS_OK; ++s)
    st = grid_build(&p->m[s], d.band_mm, p->inside[1 - s], p->tstack, err);
  if (st != JAW_STATUS_OK) {
    jaw_proximity_destroy(p);
    return st;
  }
  *out = p;
  return JAW_STATUS_OK;
}

void jaw_proximity_destroy(jaw_proximity *p) {
  if (!p) return;
  prox_mesh_free(&p->m[0]);
  prox_mesh_free(&p->m[1]);
  free(p->leaves), free(p->gbox), free(p->cd2), free(p->cand), free(p->gleaf);
  free(p->vstack), free(p->front), free(p->tstack);
  free(p);
}

/* ---- getters ------------------------------------------------------------- */

static int side_ok(const jaw_proximity *p, jaw_proximity_side side) {
  return p && (int)side >= 0 && side < JAW_PROXIMITY_SIDE_COUNT;
}

static const double *values(const jaw_proximity *p, jaw_proximity_side side,
                            jaw_proximity_value value) {
  if (!side_ok(p, side) || (int)value < 0 || value >= JAW_PROXIMITY_VALUE_COUNT) return NULL;
  return value == JAW_PROXIMITY_VALUE_MIN ? p->m[side].min : p->m[side].cur;
}

int jaw_proximity_get_vertex_count(const jaw_proximity *p, jaw_proximity_side side) {
  return side_ok(p, side) ? p->m[side].mesh->num_vertices : 0;
}

int jaw_proximity_is_signed(const jaw_proximity *p, jaw_proximity_side side) {
  return side_ok(p, side) ? p->is_signed[side] : 0;
}

long jaw_proximity_get_pose_count(const jaw_proximity *p) { return p ? p->poses : 0; }

int jaw_proximity_get_distances(const jaw_proximity *p, jaw_proximity_side side,
                                jaw_proximity_value value, double *out, int cap) {
  const double *val = values(p, side, value);
  if (!val || cap < 0 || (cap > 0 && !out)) return 0;
  const prox_mesh *m = &p->m[side];
  int n = m->mesh->num_vertices;
  for (int k = 0; k < n; ++k)
    if (m->vorig[k] < cap) out[m->vorig[k]] = val[k];
  return n;
}

jaw_status jaw_proximity_get_summary(const jaw_proximity *p, jaw_proximity_side side,
                                     jaw_proximity_value value, jaw_proximity_summary *out,
                                     jaw_error *err) {
  const double *val = values(p, side, value);
  if (!val || !out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "proximity: summary: NULL or bad argument");
  const prox_mesh *m = &p->m[side];
  memset(out, 0, sizeof(*out));
  out->vertices = m->mesh->num_vertices;
  out->is_signed = p->is_signed[side];
  out->poses = value == JAW_PROXIMITY_VALUE_MIN ? p->poses : (p->poses > 0);
  out->band_mm = p->def.band_mm;
  out->min_distance_mm = prox_inf;
  out->min_vertex = -1;
  for (int k = 0; k < out->vertices; ++k) {
    double v = val[k];
    if (v < out->min_distance_mm)
      out->min_distance_mm = v, out->min_vertex = m->vorig[k];
    else if (v == out->min_distance_mm && v < prox_inf && m->vorig[k] < out->min_vertex)
      out->min_vertex = m->vorig[k];
    if (v <= p->def.band_mm) out->within_band++, out->area_within_mm2 += m->varea[k];
    if (v < 0) out->penetrating++, out->area_penetrating_mm2 += m->varea[k];
  }
  return JAW_STATUS_OK;
}

/* ---- colours and files --------------------------------------------------- */

void jaw_proximity_color(const jaw_proximity_def *def, double d, unsigned char rgb[3]) {
  static const double stops[5][3] = {
      {255, 0, 0}, {255, 255, 0}, {0, 255, 0}, {0, 255, 255}, {0, 0, 255}};
  double band = def ? def->band_mm : 1.0;
  if (d < 0) {
    rgb[0] = 160, rgb[1] = 0, rgb[2] = 0;
    return;
  }
  if (!(d <= band) || !(band > 0)) {
    rgb[0] = rgb[1] = rgb[2] = 200;
    return;
  }
  double f = 4 * d / band;
  int seg = f >= 4 ? 3 : (int)f;
  double u = f - seg;
  for (int k = 0; k < 3; ++k) {
    double x = stops[seg][k] + (stops[seg + 1][k] - stops[seg][k]) * u;
    rgb[k] = (unsigned char)floor(x + 0.5);
  }
}

static void put_u32le(unsigned char *b, uint32_t x) {
  for (int i = 0; i < 4; ++i)
    b[i] = (unsigned char)(x >> (8 * i));
}

static void put_f32le(unsigned char *b, double x) {
  float f = (float)x;
  uint32_t u;
  memcpy(&u, &f, sizeof(u));
  put_u32le(b, u);
}

jaw_status jaw_proximity_write_ply(const jaw_proximity *p, jaw_proximity_side side,
                                   jaw_proximity_value value, const jaw_pose *pose,
                                   const char *path, jaw_error *err) {
  const double *val = values(p, side, value);
  if (!val || !path)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, NULL, -1,
                         "proximity: write PLY: NULL or bad argument");
  jaw_pose id = jaw_pose_identity();
  if (!pose) pose = &id;
  jaw_status st = jaw_pose_check(pose, "proximity: write PLY: pose", err);
  if (st != JAW_STATUS_OK) return st;
  const prox_mesh *m = &p->m[side];
  const jaw_mesh *mesh = m->mesh;
  const jaw_proximity_def *d = &p->def;
  jaw_atomic_file af;
  st = jaw_atomic_open(&af, path, err);
  if (st != JAW_STATUS_OK) return st;
  FILE *f = af.f;
  fprintf(f, "ply\nformat %s 1.0\n", d->ply_ascii ? "ascii" : "binary_little_endian");
  fprintf(f, "comment jawsim proximity map of mesh %s against mesh %s: %s\n", side ? "b" : "a",
          side ? "a" : "b",
          value == JAW_PROXIMITY_VALUE_MIN ? "minimum over the poses" : "at the last pose");
  fprintf(f, "comment band_mm %.17g poses %ld signed %d\n", d->band_mm,
          value == JAW_PROXIMITY_VALUE_MIN ? p->poses : (long)(p->poses > 0), p->is_signed[side]);
  fprintf(f, "comment distance_mm: signed distance to the antagonist, mm; inf beyond the band "
             "(-inf inside, deeper); quality: the same clamped to the band\n");
  fprintf(f, "element vertex %d\n", mesh->num_vertices);
  fprintf(f, "property float x\nproperty float y\nproperty float z\n");
  fprintf(f, "property uchar red\nproperty uchar green\nproperty uchar blue\n");
  if (d->ply_alpha) fprintf(f, "property uchar alpha\n");
  fprintf(f, "property float distance_mm\nproperty float quality\n");
  fprintf(f, "element face %d\nproperty list uchar int vertex_indices\n", mesh->num_triangles);
  if (mesh->labels) fprintf(f, "property int label\n");
  fprintf(f, "end_header\n");
  for (int v = 0; v < mesh->num_vertices; ++v) {
    double x[3], dist = val[m->vpos[v]];
    xf(pose->R, pose->t_mm, mesh->vertices + 3 * (size_t)v, x);
    double q = fmax(-d->band_mm, fmin(d->band_mm, dist));
    unsigned char c[4];
    jaw_proximity_color(d, dist, c);
    c[3] = dist <= d->band_mm ? 255 : PROX_ALPHA_BEYOND;
    if (d->ply_ascii) {
      fprintf(f, "%.9g %.9g %.9g %d %d %d ", (float)x[0], (float)x[1], (float)x[2], c[0], c[1],
              c[2]);
      if (d->ply_alpha) fprintf(f, "%d ", c[3]);
      fprintf(f, "%.9g %.9g\n", (float)dist, (float)q);
    } else {
      unsigned char buf[24];
      int n = 0;
      for (int k = 0; k < 3; ++k, n += 4)
        put_f32le(buf + n, x[k]);
      for (int k = 0; k < 3 + d->ply_alpha; ++k)
        buf[n++] = c[k];
      put_f32le(buf + n, dist), n += 4;
      put_f32le(buf + n, q), n += 4;
      fwrite(buf, 1, (size_t)n, f);
    }
  }
  for (int t = 0; t < mesh->num_triangles; ++t) {
    const int *tri = mesh->triangles + 3 * (size_t)t;
    if (d->ply_ascii) {
      fprintf(f, "3 %d %d %d", tri[0], tri[1], tri[2]);
      if (mesh->labels) fprintf(f, " %d", mesh->labels[t]);
      fputc('\n', f);
    } else {
      unsigned char buf[17];
      buf[0] = 3;
      for (int k = 0; k < 3; ++k)
        put_u32le(buf + 1 + 4 * k, (uint32_t)tri[k]);
      if (mesh->labels) put_u32le(buf + 13, (uint32_t)mesh->labels[t]);
      fwrite(buf, 1, mesh->labels ? 17 : 13, f);
    }
  }
  return jaw_atomic_commit(&af, err);
}

jaw_status jaw_proximity_write_legend_svg(const jaw_proximity_def *def, const char *path,
                                          jaw_error *err) {
  jaw_proximity_def d = def ? *def : jaw_proximity_def_default();
  jaw_status st = check_def(&d, err);
  if (st != JAW_STATUS_OK) return st;
  if (!path)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "proximity: write legend: NULL path");
  jaw_atomic_file af;
  st = jaw_atomic_open(&af, path, err);
  if (st != JAW_STATUS_OK) return st;
  FILE *f = af.f;
  /* Layout, px: penetrating swatch, the bar from 0 to the band, beyond-band swatch. */
  const int bar_x = 80, bar_w = 240, bar_y = 30, bar_h = 20;
  fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"420\" height=\"100\" "
             "viewBox=\"0 0 420 100\" font-family=\"sans-serif\" font-size=\"11\">\n");
  fprintf(f, "<title>jawsim proximity colour scale, band %g mm</title>\n", d.band_mm);
  fprintf(f, "<defs><linearGradient id=\"scale\" x1=\"0\" x2=\"1\" y1=\"0\" y2=\"0\">\n");
  for (int i = 0; i <= 4; ++i) {
    unsigned char c[3];
    jaw_proximity_color(&d, d.band_mm * i / 4, c);
    fprintf(f, "<stop offset=\"%d%%\" stop-color=\"rgb(%d,%d,%d)\"/>\n", 25 * i, c[0], c[1], c[2]);
  }
  fprintf(f, "</linearGradient></defs>\n");
  fprintf(f, "<rect width=\"420\" height=\"100\" fill=\"white\"/>\n");
  fprintf(f, "<text x=\"10\" y=\"18\" font-size=\"12\">Distance to the antagonist (mm)</text>\n");
  unsigned char pen[3], beyond[3];
  jaw_proximity_color(&d, -1, pen);
  jaw_proximity_color(&d, INFINITY, beyond);
  fprintf(f,
          "<rect x=\"10\" y=\"%d\" width=\"50\" height=\"%d\" fill=\"rgb(%d,%d,%d)\" "
          "stroke=\"black\" stroke-width=\"0.5\"/>\n",
          bar_y, bar_h, pen[0], pen[1], pen[2]);
  fprintf(f, "<text x=\"35\" y=\"%d\" text-anchor=\"middle\">&lt; 0</text>\n", bar_y + bar_h + 16);
  fprintf(f, "<text x=\"35\" y=\"%d\" text-anchor=\"middle\">penetrating</text>\n",
          bar_y + bar_h + 30);
  fprintf(f,
          "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"url(#scale)\" "
          "stroke=\"black\" stroke-width=\"0.5\"/>\n",
          bar_x, bar_y, bar_w, bar_h);
  for (int i = 0; i <= 4; ++i) {
    int x = bar_x + bar_w * i / 4;
    fprintf(f, "<line x1=\"%d\" y1=\"%d\" x2=\"%d\" y2=\"%d\" stroke=\"black\"/>\n", x,
            bar_y + bar_h, x, bar_y + bar_h + 5);
    fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">%.4g</text>\n", x,
            bar_y + bar_h + 16, d.band_mm * i / 4);
  }
  fprintf(f,
          "<rect x=\"%d\" y=\"%d\" width=\"50\" height=\"%d\" fill=\"rgb(%d,%d,%d)\" "
          "stroke=\"black\" stroke-width=\"0.5\"/>\n",
          bar_x + bar_w + 20, bar_y, bar_h, beyond[0], beyond[1], beyond[2]);
  fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">&gt; %.4g</text>\n",
          bar_x + bar_w + 45, bar_y + bar_h + 16, d.band_mm);
  fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">beyond</text>\n", bar_x + bar_w + 45,
          bar_y + bar_h + 30);
  fprintf(f, "</svg>\n");
  return jaw_atomic_commit(&af, err);
}
