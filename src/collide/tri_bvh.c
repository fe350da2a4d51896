/* Oriented-box hierarchy over triangles: top-down build (principal axes, median split along
 * the longest axis) and the exact distance between a posed and a fixed hierarchy. */
#include "collide/tri_bvh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/geom.h"
#include "core/mat3.h"
#include "core/vec.h"

/* Rounding headroom of box extents, relative and absolute (mm). */
#define BOX_SLACK_REL 1e-12
#define BOX_SLACK_ABS 1e-9

typedef struct build_item {
  int tri;
  double key; /* centroid along the split axis */
  double cen[3];
} build_item;

typedef struct builder {
  const jaw_mesh *m;
  build_item *items;
  jaw_tri_bvh *h;
  int depth;
} builder;

static const double *vert(const jaw_mesh *m, int t, int k) {
  return &m->vertices[3 * m->triangles[3 * t + k]];
}

/* The box of items [lo, hi): principal axes of their vertices, extents of their projections. */
static void fit_box(const builder *b, int lo, int hi, jaw_obb *box) {
  double mean[3] = {0, 0, 0};
  int nv = 3 * (hi - lo);
  for (int i = lo; i < hi; ++i)
    for (int k = 0; k < 3; ++k) {
      const double *p = vert(b->m, b->items[i].tri, k);
      for (int a = 0; a < 3; ++a)
        mean[a] += p[a];
    }
  for (int a = 0; a < 3; ++a)
    mean[a] /= nv;
  double C[9] = {0};
  for (int i = lo; i < hi; ++i)
    for (int k = 0; k < 3; ++k) {
      const double *p = vert(b->m, b->items[i].tri, k);
      double d[3] = {p[0] - mean[0], p[1] - mean[1], p[2] - mean[2]};
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          C[3 * r + c] += d[r] * d[c];
    }
  double w[3], V[9], u[9];
  jaw_mat3_sym_eigen(C, w, V);
  for (int i = 0; i < 3; ++i) /* eigenvectors are V's columns */
    for (int a = 0; a < 3; ++a)
      u[3 * i + a] = V[3 * a + i];
  double mn[3] = {INFINITY, INFINITY, INFINITY}, mx[3] = {-INFINITY, -INFINITY, -INFINITY};
  double scale = 0;
  for (int i = lo; i < hi; ++i)
    for (int k = 0; k < 3; ++k) {
      const double *p = vert(b->m, b->items[i].tri, k);
      double d[3] = {p[0] - mean[0], p[1] - mean[1], p[2] - mean[2]};
      for (int a = 0; a < 3; ++a) {
        double s = u[3 * a] * d[0] + u[3 * a + 1] * d[1] + u[3 * a + 2] * d[2];
        mn[a] = fmin(mn[a], s);
        mx[a] = fmax(mx[a], s);
      }
      scale = fmax(scale, fabs(p[0]) + fabs(p[1]) + fabs(p[2]));
    }
  double c[3];
  for (int a = 0; a < 3; ++a) {
    c[a] = mean[a];
    for (int i = 0; i < 3; ++i)
      c[a] += u[3 * i + a] * 0.5 * (mn[i] + mx[i]);
  }
  /* stored as floats: the extents are those of the vertices about the float centre along
   * the float axes, rounded up */
  for (int i = 0; i < 9; ++i)
    box->u[i] = (float)u[i];
  for (int a = 0; a < 3; ++a)
    box->c[a] = (float)c[a];
  double e[3] = {0, 0, 0};
  for (int i = lo; i < hi; ++i)
    for (int k = 0; k < 3; ++k) {
      const double *p = vert(b->m, b->items[i].tri, k);
      double d[3] = {p[0] - box->c[0], p[1] - box->c[1], p[2] - box->c[2]};
      for (int a = 0; a < 3; ++a) {
        double s = fabs((double)box->u[3 * a] * d[0] + (double)box->u[3 * a + 1] * d[1] +
                        (double)box->u[3 * a + 2] * d[2]);
        if (s > e[a]) e[a] = s;
      }
    }
  /* the float axes are orthonormal to ~1e-7: a vertex is its coordinates along them times
   * the axes to within 1e-6 of the extents' sum, which each extent takes on */
  double sum = e[0] + e[1] + e[2];
  for (int i = 0; i < 3; ++i)
    box->e[i] = jaw_float_up(e[i] * (1 + BOX_SLACK_REL) + 1e-6 * sum + BOX_SLACK_REL * scale +
                             BOX_SLACK_ABS);
}

/* Solve the 4 x 4 system M x = r in place (partial pivoting); 0 when singular. */
static int solve4(double M[16], double r[4], double x[4]) {
  for (int c = 0; c < 4; ++c) {
    int p = c;
    for (int i = c + 1; i < 4; ++i)
      if (fabs(M[4 * i + c]) > fabs(M[4 * p + c])) p = i;
    if (!(fabs(M[4 * p + c]) > 1e-300)) return 0;
    if (p != c) {
      for (int j = 0; j < 4; ++j) {
        double t = M[4 * c + j];
        M[4 * c + j] = M[4 * p + j];
        M[4 * p + j] = t;
      }
      double t = r[c];
      r[c] = r[p];
      r[p] = t;
    }
    for (int i = c + 1; i < 4; ++i) {
      double f = M[4 * i + c] / M[4 * c + c];
      for (int j = c; j < 4; ++j)
        M[4 * i + j] -= f * M[4 * c + j];
      r[i] -= f * r[c];
    }
  }
  for (int c = 3; c >= 0; --c) {
    double s = r[c];
    for (int j = c + 1; j < 4; ++j)
      s -= M[4 * c + j] * x[j];
    x[c] = s / M[4 * c + c];
  }
  return 1;
}

/* Largest fitted shell radius kept, relative to the node's size: flatter nodes are bounded by
 * their box alone. */
#define SHELL_MAX_RATIO 200.0

/* The shell of items [lo, hi): an algebraic sphere fit (|y|^2 = 2 c . y + k about the
 * vertices' mean), then the nearest triangle point and the farthest vertex from its centre. */
static void fit_shell(const builder *b, int lo, int hi, const jaw_tri_bvh_node *n, float *sh) {
  sh[0] = sh[1] = sh[2] = sh[3] = 0;
  sh[4] = INFINITY;
  double mean[3] = {0, 0, 0};
  int nv = 3 * (hi - lo);
  for (int i = lo; i < hi; ++i)
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a)
        mean[a] += vert(b->m, b->items[i].tri, k)[a];
  for (int a = 0; a < 3; ++a)
    mean[a] /= nv;
  double M[16] = {0}, r[4] = {0}, x[4];
  for (int i = lo; i < hi; ++i)
    for (int k = 0; k < 3; ++k) {
      const double *p = vert(b->m, b->items[i].tri, k);
      double row[4] = {2 * (p[0] - mean[0]), 2 * (p[1] - mean[1]), 2 * (p[2] - mean[2]), 1};
      double rhs = 0.25 * (row[0] * row[0] + row[1] * row[1] + row[2] * row[2]);
      for (int u = 0; u < 4; ++u) {
        for (int v = 0; v < 4; ++v)
          M[4 * u + v] += row[u] * row[v];
        r[u] += row[u] * rhs;
      }
    }
  if (!solve4(M, r, x)) return;
  double rad2 = x[3] + x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
  double size = n->box.e[0] + n->box.e[1] + n->box.e[2];
  if (!(rad2 > 0) || !(sqrt(rad2) <= SHELL_MAX_RATIO * size)) return;
  /* the radii are about the centre as stored (floats) */
  for (int a = 0; a < 3; ++a)
    sh[a] = (float)(mean[a] + x[a]);
  jaw_v3 c = jaw_v3_make(sh[0], sh[1], sh[2]);
  double in = INFINITY, out = 0;
  for (int i = lo; i < hi; ++i) {
    jaw_v3 A = jaw_v3_load(vert(b->m, b->items[i].tri, 0)),
           B = jaw_v3_load(vert(b->m, b->items[i].tri, 1)),
           C = jaw_v3_load(vert(b->m, b->items[i].tri, 2));
    in = fmin(in, jaw_v3_dist(c, jaw_closest_on_triangle(c, A, B, C, NULL)));
    out = fmax(out, fmax(jaw_v3_dist(c, A), fmax(jaw_v3_dist(c, B), jaw_v3_dist(c, C))));
  }
  double slack = 1e-9 + 1e-12 * (fabs(c.x) + fabs(c.y) + fabs(c.z) + out);
  sh[3] = jaw_float_down(fmax(0, in - slack));
  sh[4] = jaw_float_up(out + slack);
}

static int item_before(const build_item *x, const build_item *y) {
  return x->key < y->key || (x->key == y->key && x->tri < y->tri);
}

static void swap_items(build_item *a, build_item *b) {
  build_item t = *a;
  *a = *b;
  *b = t;
}

/* Reorder items [lo, hi) so that the k-th (by key, then triangle) is in place, smaller ones
 * before it, larger after (quickselect, median-of-three pivot: deterministic). */
static void select_kth(build_item *it, int lo, int hi, int k) {
  while (hi - lo > 1) {
    int mid = lo + (hi - lo) / 2;
    if (item_before(&it[mid], &it[lo])) swap_items(&it[mid], &it[lo]);
    if (item_before(&it[hi - 1], &it[lo])) swap_items(&it[hi - 1], &it[lo]);
    if (item_before(&it[hi - 1], &it[mid])) swap_items(&it[hi - 1], &it[mid]);
    build_item pivot = it[mid];
    int i = lo, j = hi - 1;
    while (i <= j) {
      while (item_before(&it[i], &pivot))
        ++i;
      while (item_before(&pivot, &it[j]))
        --j;
      if (i <= j) {
        swap_items(&it[i], &it[j]);
        ++i;
        --j;
      }
    }
    if (k <= j)
      hi = j + 1;
    else if (k >= i)
      lo = i;
    else
      return;
  }
}

static int build_node(builder *b, int lo, int hi, int depth) {
  jaw_tri_bvh *h = b->h;
  int id = h->num_nodes++;
  jaw_tri_bvh_node *n = &h->nodes[id];
  fit_box(b, lo, hi, &n->box);
  fit_shell(b, lo, hi, n, &h->shell[5 * id]);
  if (depth > b->depth) b->depth = depth;
  if (hi - lo <= JAW_TRI_BVH_LEAF) {
    n->right = -1;
    n->first = lo;
    n->count = hi - lo;
    return id;
  }
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (n->box.e[a] > n->box.e[axis]) axis = a;
  const float *u = &n->box.u[3 * axis];
  for (int i = lo; i < hi; ++i) {
    const double *c = b->items[i].cen;
    b->items[i].key = u[0] * c[0] + u[1] * c[1] + u[2] * c[2];
  }
  int mid = lo + (hi - lo) / 2;
  select_kth(b->items, lo, hi, mid);
  n->first = lo;
  n->count = hi - lo;
  build_node(b, lo, mid, depth + 1);
  int right = build_node(b, mid, hi, depth + 1);
  h->nodes[id].right = right; /* nodes is not reallocated: sized for the worst case */
  return id;
}

jaw_status jaw_tri_bvh_build(const jaw_mesh *m, const unsigned char *use, jaw_tri_bvh *h,
                             jaw_error *err) {
  memset(h, 0, sizeof(*h));
  h->mesh = m;
  int n = 0;
  for (int t = 0; t < m->num_triangles; ++t)
    n += !use || use[t];
  if (n == 0) return JAW_STATUS_OK;
  builder b = {m, malloc(sizeof(build_item) * (size_t)n), h, 0};
  h->nodes = malloc(sizeof(jaw_tri_bvh_node) * (size_t)(2 * n));
  h->shell = malloc(sizeof(float) * 5 * (size_t)(2 * n));
  h->tris = malloc(sizeof(int) * (size_t)n);
  h->plane = malloc(sizeof(double) * 4 * (size_t)n);
  if (!b.items || !h->nodes || !h->shell || !h->tris || !h->plane) {
    free(b.items);
    jaw_tri_bvh_free(h);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "query: out of memory");
  }
  int k = 0;
  for (int t = 0; t < m->num_triangles; ++t) {
    if (use && !use[t]) continue;
    build_item *it = &b.items[k++];
    it->tri = t;
    for (int a = 0; a < 3; ++a)
      it->cen[a] = (vert(m, t, 0)[a] + vert(m, t, 1)[a] + vert(m, t, 2)[a]) / 3.0;
  }
  h->num_tris = n;
  build_node(&b, 0, n, 0);
  h->depth = b.depth;
  for (int i = 0; i < n; ++i) {
    int t = b.items[i].tri;
    h->tris[i] = t;
    jaw_v3 A = jaw_v3_load(vert(m, t, 0)), B = jaw_v3_load(vert(m, t, 1)),
           C = jaw_v3_load(vert(m, t, 2));
    jaw_v3 nn = jaw_v3_cross(jaw_v3_sub(B, A), jaw_v3_sub(C, A));
    double len = jaw_v3_norm(nn);
    /* a degenerate triangle gets no plane (its heights are 0: it is never skipped by one) */
    nn = len > 0 ? jaw_v3_scale(nn, 1.0 / len) : jaw_v3_make(0, 0, 0);
    jaw_v3_store(nn, &h->plane[4 * i]);
    h->plane[4 * i + 3] = jaw_v3_dot(nn, A);
  }
  free(b.items);
  return JAW_STATUS_OK;
}

void jaw_tri_bvh_free(jaw_tri_bvh *h) {
  if (!h) return;
  free(h->nodes);
  free(h->shell);
  free(h->tris);
  free(h->plane);
  memset(h, 0, sizeof(*h));
}

jaw_status jaw_tri_bvh_work_init(jaw_tri_bvh_work *w, const jaw_tri_bvh *a, int max_depth_b,
                                 jaw_error *err) {
  memset(w, 0, sizeof(*w));
  w->a = a;
  int nn = a->num_nodes > 0 ? a->num_nodes : 1;
  int nv = a->mesh && a->mesh->num_vertices > 0 ? a->mesh->num_vertices : 1;
  w->stack_cap = 2 * (a->depth + max_depth_b) + 16;
  w->node_stamp = calloc((size_t)nn, sizeof(int));
  w->node_posed = malloc(sizeof(double) * 15 * (size_t)nn);
  w->vert_stamp = calloc((size_t)nv, sizeof(int));
  w->vert_posed = malloc(sizeof(double) * 3 * (size_t)nv);
  w->stack = malloc(sizeof(int) * 2 * (size_t)w->stack_cap);
  w->stack_lb = malloc(sizeof(double) * (size_t)w->stack_cap);
  if (!w->node_stamp || !w->node_posed || !w->vert_stamp || !w->vert_posed || !w->stack ||
      !w->stack_lb) {
    jaw_tri_bvh_work_free(w);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "query: out of memory");
  }
  w->pose = jaw_pose_identity();
  return JAW_STATUS_OK;
}

void jaw_tri_bvh_work_free(jaw_tri_bvh_work *w) {
  if (!w) return;
  free(w->node_stamp);
  free(w->node_posed);
  free(w->vert_stamp);
  free(w->vert_posed);
  free(w->stack);
  free(w->stack_lb);
  memset(w, 0, sizeof(*w));
}

void jaw_tri_bvh_work_pose(jaw_tri_bvh_work *w, const jaw_pose *pose) {
  w->pose = *pose;
  if (++w->stamp == 0x7fffffff) {
    int nn = w->a->num_nodes > 0 ? w->a->num_nodes : 1;
    int nv = w->a->mesh && w->a->mesh->num_vertices > 0 ? w->a->mesh->num_vertices : 1;
    memset(w->node_stamp, 0, sizeof(int) * (size_t)nn);
    memset(w->vert_stamp, 0, sizeof(int) * (size_t)nv);
    w->stamp = 1;
  }
}

/* Posed centre (3) and axes (9) of node n of the moving hierarchy. */
static const double *posed_node(jaw_tri_bvh_work *w, int n) {
  double *p = &w->node_posed[15 * n];
  if (w->node_stamp[n] != w->stamp) {
    const jaw_obb *b = &w->a->nodes[n].box;
    const double *R = w->pose.R;
    for (int r = 0; r < 3; ++r)
      p[r] = R[3 * r] * b->c[0] + R[3 * r + 1] * b->c[1] + R[3 * r + 2] * b->c[2] + w->pose.t_mm[r];
    for (int i = 0; i < 3; ++i)
      for (int r = 0; r < 3; ++r)
        p[3 + 3 * i + r] = R[3 * r] * b->u[3 * i] + R[3 * r + 1] * b->u[3 * i + 1] +
                           R[3 * r + 2] * b->u[3 * i + 2];
    const float *sc = &w->a->shell[5 * n];
    for (int r = 0; r < 3; ++r)
      p[12 + r] = R[3 * r] * sc[0] + R[3 * r + 1] * sc[1] + R[3 * r + 2] * sc[2] + w->pose.t_mm[r];
    w->node_stamp[n] = w->stamp;
  }
  return p;
}

/* Posed vertex v of the moving mesh. */
static jaw_v3 posed_vertex(jaw_tri_bvh_work *w, int v) {
  double *p = &w->vert_posed[3 * v];
  if (w->vert_stamp[v] != w->stamp) {
    jaw_v3 x = jaw_v3_add(jaw_mat3_apply(w->pose.R, jaw_v3_load(&w->a->mesh->vertices[3 * v])),
                          jaw_v3_load(w->pose.t_mm));
    jaw_v3_store(x, p);
    w->vert_stamp[v] = w->stamp;
  }
  return jaw_v3_load(p);
}

double jaw_tri_bvh_node_bound(jaw_tri_bvh_work *w, int na, const jaw_tri_bvh *b, int nb,
                              double enough) {
  w->bounds++;
  const double *pa = posed_node(w, na);
  const double *ua = pa + 3;
  const float *fe = w->a->nodes[na].box.e;
  const double ea[3] = {fe[0], fe[1], fe[2]};
  const jaw_obb *B = &b->nodes[nb].box;
  double d[3] = {pa[0] - B->c[0], pa[1] - B->c[1], pa[2] - B->c[2]};
  double C[9]; /* |b axis i . a axis j| */
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      C[3 * i + j] = fabs(B->u[3 * i] * ua[3 * j] + B->u[3 * i + 1] * ua[3 * j + 1] +
                          B->u[3 * i + 2] * ua[3 * j + 2]);
  /* separations along the three orthogonal axes of one box combine: the distance is at least
   * the root of their squares' sum */
  double lb_b = 0, lb_a = 0;
  for (int i = 0; i < 3; ++i) {
    double s = fabs(B->u[3 * i] * d[0] + B->u[3 * i + 1] * d[1] + B->u[3 * i + 2] * d[2]);
    double g = s - B->e[i] - (ea[0] * C[3 * i] + ea[1] * C[3 * i + 1] + ea[2] * C[3 * i + 2]);
    if (g > 0) lb_b += g * g;
  }
  /* headroom: rounding, and float axes that are orthonormal only to about 1e-7 */
  double lb = sqrt(lb_b) * (1 - 1e-5) - 1e-9;
  if (lb > enough) return lb;
  for (int j = 0; j < 3; ++j) {
    double s = fabs(ua[3 * j] * d[0] + ua[3 * j + 1] * d[1] + ua[3 * j + 2] * d[2]);
    double g = s - ea[j] - (B->e[0] * C[j] + B->e[1] * C[3 + j] + B->e[2] * C[6 + j]);
    if (g > 0) lb_a += g * g;
  }
  if (lb_a > lb_b) {
    lb = sqrt(lb_a) * (1 - 1e-5) - 1e-9;
    if (lb > enough) return lb;
  }
  /* the shells: apart, or one inside the other's hollow */
  const float *SA = &w->a->shell[5 * na], *SB = &b->shell[5 * nb];
  if (SA[4] < INFINITY && SB[4] < INFINITY) {
    double dx = pa[12] - SB[0], dy = pa[13] - SB[1], dz = pa[14] - SB[2];
    double D = sqrt(dx * dx + dy * dy + dz * dz);
    double s = D - SA[4] - SB[4], s2 = SB[3] - D - SA[4], s3 = SA[3] - D - SB[4];
    if (s2 > s) s = s2;
    if (s3 > s) s = s3;
    s = s * (1 - 1e-12) - 1e-12 * (1 + D);
    if (s > lb) lb = s;
  }
  return lb;
}

/* (g, ta, tb) before the hit's pair? */
static int nearer(double g, int ta, int tb, const jaw_tri_bvh_hit *hit) {
  if (g != hit->gap) return g < hit->gap;
  return hit->ta < 0 || ta < hit->ta || (ta == hit->ta && tb < hit->tb);
}

/* Exact distance of two triangles; the hit takes it when nearer. Returns the distance. */
static double compare(jaw_tri_bvh_hit *hit, const jaw_v3 A[3], int ta, const jaw_v3 B[3], int tb) {
  jaw_v3 ca, cb;
  double g = jaw_triangle_distance(A, B, &ca, &cb);
  hit->tested++;
  if (nearer(g, ta, tb, hit)) {
    hit->gap = g;
    hit->ta = ta;
    hit->tb = tb;
    jaw_v3_store(ca, hit->pa);
    jaw_v3_store(cb, hit->pb);
  }
  return g;
}

void jaw_tri_bvh_pair(jaw_tri_bvh_work *w, int ta, const jaw_tri_bvh *b, int tb,
                      jaw_tri_bvh_hit *hit) {
  const jaw_mesh *ma = w->a->mesh, *mb = b->mesh;
  jaw_v3 A[3], B[3];
  for (int k = 0; k < 3; ++k) {
    A[k] = posed_vertex(w, ma->triangles[3 * ta + k]);
    B[k] = jaw_v3_load(&mb->vertices[3 * mb->triangles[3 * tb + k]]);
  }
  compare(hit, A, ta, B, tb);
}

/* Heights h of three points over a plane: the distance of their triangle from the plane's
 * triangle is at least min |h| when all lie beyond `gap` on one side (returned), else -1. */
static inline double plane_bound(double h0, double h1, double h2, double gap) {
  if (h0 > gap && h1 > gap && h2 > gap) return fmin(h0, fmin(h1, h2));
  if (h0 < -gap && h1 < -gap && h2 < -gap) return -fmax(h0, fmax(h1, h2));
  return -1;
}

/* Every triangle pair of two leaves, each first against the other's plane: a triangle wholly
 * farther than the best gap on one side of the other's plane is at least that far from it.
 * Returns a lower bound on the leaves' distance (the smallest over their pairs of the exact
 * distance or the plane bound). */
static double leaf_pairs(jaw_tri_bvh_work *w, const jaw_tri_bvh_node *x, const jaw_tri_bvh *b,
                         const jaw_tri_bvh_node *y, jaw_tri_bvh_hit *hit) {
  const jaw_tri_bvh *a = w->a;
  const jaw_mesh *ma = a->mesh, *mb = b->mesh;
  jaw_v3 B[JAW_TRI_BVH_LEAF][3];
  double lb = INFINITY;
  for (int j = 0; j < y->count; ++j)
    for (int k = 0; k < 3; ++k)
      B[j][k] = jaw_v3_load(&mb->vertices[3 * mb->triangles[3 * b->tris[y->first + j] + k]]);
  for (int i = 0; i < x->count; ++i) {
    int li = x->first + i, ta = a->tris[li];
    jaw_v3 A[3];
    for (int k = 0; k < 3; ++k)
      A[k] = posed_vertex(w, ma->triangles[3 * ta + k]);
    jaw_v3 na = jaw_mat3_apply(w->pose.R, jaw_v3_load(&a->plane[4 * li]));
    double oa = jaw_v3_dot(na, A[0]);
    for (int j = 0; j < y->count; ++j) {
      double gap = hit->gap;
      int lj = y->first + j;
      const double *pb = &b->plane[4 * lj];
      jaw_v3 nb = jaw_v3_load(pb);
      double pl = plane_bound(jaw_v3_dot(nb, A[0]) - pb[3], jaw_v3_dot(nb, A[1]) - pb[3],
                              jaw_v3_dot(nb, A[2]) - pb[3], gap);
      if (pl < 0)
        pl = plane_bound(jaw_v3_dot(na, B[j][0]) - oa, jaw_v3_dot(na, B[j][1]) - oa,
                         jaw_v3_dot(na, B[j][2]) - oa, gap);
      if (pl < 0) pl = compare(hit, A, ta, B[j], b->tris[lj]);
      if (pl < lb) lb = pl;
    }
  }
  return lb;
}

/* Size of a node for choosing which of two to open: its largest half extent. */
static double node_size(const jaw_tri_bvh_node *n) {
  const float *e = n->box.e;
  return e[0] > e[1] ? (e[0] > e[2] ? e[0] : e[2]) : (e[1] > e[2] ? e[1] : e[2]);
}

static void front_push(jaw_tri_bvh_front *f, int na, int nb, double key, int stamp);

void jaw_tri_bvh_distance(jaw_tri_bvh_work *w, int na, const jaw_tri_bvh *b, int nb,
                          jaw_tri_bvh_hit *hit, jaw_tri_bvh_front *rec, double travel) {
  const jaw_tri_bvh *a = w->a;
  if (a->num_nodes == 0 || b->num_nodes == 0) return;
  double l0 = jaw_tri_bvh_node_bound(w, na, b, nb, hit->gap);
  if (l0 > hit->gap) {
    if (rec) front_push(rec, na, nb, l0 + travel, w->stamp);
    return;
  }
  w->stack[0] = na;
  w->stack[1] = nb;
  w->stack_lb[0] = l0;
  int top = 1;
  while (top > 0) {
    --top;
    int x = w->stack[2 * top], y = w->stack[2 * top + 1];
    double lx = w->stack_lb[top];
    if (lx > hit->gap) {
      if (rec) front_push(rec, x, y, lx + travel, w->stamp);
      continue;
    }
    const jaw_tri_bvh_node *X = &a->nodes[x], *Y = &b->nodes[y];
    int xl = X->right < 0, yl = Y->right < 0;
    if (xl && yl) {
      w->leaves++;
      double l = leaf_pairs(w, X, b, Y, hit);
      if (rec) front_push(rec, x, y, l + travel, w->stamp);
      continue;
    }
    int open_x = !xl && (yl || node_size(X) >= node_size(Y));
    int c1x = open_x ? x + 1 : x, c1y = open_x ? y : y + 1;
    int c2x = open_x ? X->right : x, c2y = open_x ? y : Y->right;
    double l1 = jaw_tri_bvh_node_bound(w, c1x, b, c1y, hit->gap),
           l2 = jaw_tri_bvh_node_bound(w, c2x, b, c2y, hit->gap);
    /* the nearer pair is pushed last (visited first) */
    if (l1 < l2) {
      double tl = l1;
      l1 = l2;
      l2 = tl;
      int t = c1x;
      c1x = c2x;
      c2x = t;
      t = c1y;
      c1y = c2y;
      c2y = t;
    }
    if (!(l1 > hit->gap)) {
      w->stack[2 * top] = c1x;
      w->stack[2 * top + 1] = c1y;
      w->stack_lb[top++] = l1;
    } else if (rec) {
      front_push(rec, c1x, c1y, l1 + travel, w->stamp);
    }
    if (!(l2 > hit->gap)) {
      w->stack[2 * top] = c2x;
      w->stack[2 * top + 1] = c2y;
      w->stack_lb[top++] = l2;
    } else if (rec) {
      front_push(rec, c2x, c2y, l2 + travel, w->stamp);
    }
  }
}

/* ---- the front: a min-heap of node pairs by (key, stamp) ---- */

jaw_status jaw_tri_bvh_front_init(jaw_tri_bvh_front *f, int cap, jaw_error *err) {
  memset(f, 0, sizeof(*f));
  f->e = malloc(sizeof(*f->e) * (size_t)(cap > 0 ? cap : 1));
  if (!f->e)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "query: out of memory");
  f->cap = cap;
  return JAW_STATUS_OK;
}

void jaw_tri_bvh_front_free(jaw_tri_bvh_front *f) {
  if (!f) return;
  free(f->e);
  memset(f, 0, sizeof(*f));
}

void jaw_tri_bvh_front_clear(jaw_tri_bvh_front *f) {
  f->n = 0;
  f->overflow = 0;
}

static int entry_before(const jaw_tri_bvh_front_entry *x, const jaw_tri_bvh_front_entry *y) {
  return x->key < y->key || (x->key == y->key && x->stamp < y->stamp);
}

static void front_push(jaw_tri_bvh_front *f, int na, int nb, double key, int stamp) {
  if (f->n >= f->cap) {
    f->overflow = 1;
    return;
  }
  jaw_tri_bvh_front_entry e = {key, na, nb, stamp};
  int i = f->n++;
  while (i > 0) {
    int p = (i - 1) / 2;
    if (!entry_before(&e, &f->e[p])) break;
    f->e[i] = f->e[p];
    i = p;
  }
  f->e[i] = e;
}

static jaw_tri_bvh_front_entry front_pop(jaw_tri_bvh_front *f) {
  jaw_tri_bvh_front_entry top = f->e[0], last = f->e[--f->n];
  int i = 0;
  for (;;) {
    int c = 2 * i + 1;
    if (c >= f->n) break;
    if (c + 1 < f->n && entry_before(&f->e[c + 1], &f->e[c])) ++c;
    if (!entry_before(&f->e[c], &last)) break;
    f->e[i] = f->e[c];
    i = c;
  }
  if (f->n > 0) f->e[i] = last;
  return top;
}

void jaw_tri_bvh_front_build(jaw_tri_bvh_work *w, const jaw_tri_bvh *b, jaw_tri_bvh_front *f,
                             double travel, jaw_tri_bvh_hit *hit) {
  jaw_tri_bvh_front_clear(f);
  f->built_travel = travel;
  jaw_tri_bvh_distance(w, 0, b, 0, hit, f, travel);
}

void jaw_tri_bvh_front_refine(jaw_tri_bvh_work *w, const jaw_tri_bvh *b, jaw_tri_bvh_front *f,
                              double travel, jaw_tri_bvh_hit *hit) {
  /* keys decay by the travel since they were set; the headroom covers the subtraction */
  double slack = 1e-12 * (1 + travel);
  while (f->n > 0 && !f->overflow) {
    const jaw_tri_bvh_front_entry *t = &f->e[0];
    if (t->stamp == w->stamp || t->key - travel - slack > hit->gap) break;
    jaw_tri_bvh_front_entry e = front_pop(f);
    jaw_tri_bvh_distance(w, e.na, b, e.nb, hit, f, travel);
  }
}
