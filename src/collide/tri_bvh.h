/* A bounding-volume hierarchy of oriented boxes over (a subset of) a mesh's triangles, and the
 * exact minimum distance between a posed one and a fixed one by a depth-first traversal with
 * a best-so-far bound. Private to the pose query. Lengths in mm.
 *
 * The boxes' axes are the principal axes of their triangles' vertices, so a node of a surface
 * patch is thin along the patch's normal and two nearly parallel patches are told apart by
 * their separation along it. The lower bound between two nodes is their largest separation
 * along the six box axes (a separating-axis bound, never above the true distance); two leaves
 * compare their triangles, each pair first against the other's plane. */
#ifndef JAW_COLLIDE_TRI_BVH_H
#define JAW_COLLIDE_TRI_BVH_H

#include <math.h>

#include "jawsim/collide.h"
#include "jawsim/error.h"
#include "jawsim/mesh.h"

/* The float at or above x, and at or below it: bounds stored in floats stay bounds. */
static inline float jaw_float_up(double x) {
  float f = (float)x;
  return (double)f < x ? nextafterf(f, INFINITY) : f;
}
static inline float jaw_float_down(double x) {
  float f = (float)x;
  return (double)f > x ? nextafterf(f, -INFINITY) : f;
}

/* Most triangles of a leaf. */
#define JAW_TRI_BVH_LEAF 1

/* An oriented box, in floats (compact for the traversal): centre, axes (rows, unit to float
 * rounding), half extents along them (the node's vertices' largest offsets from the centre
 * along the stored axes, rounded up); mm. */
typedef struct jaw_obb {
  float c[3];
  float u[9]; /* axis i = u[3 i .. 3 i + 2] */
  float e[3];
} jaw_obb;

typedef struct jaw_tri_bvh_node {
  jaw_obb box;
  int right; /* inner node: index of the second child (the first is the next node); leaf: -1 */
  int first, count; /* leaf: its triangles are tris[first .. first + count) */
} jaw_tri_bvh_node;

typedef struct jaw_tri_bvh {
  const jaw_mesh *mesh;    /* the mesh (borrowed; must outlive the hierarchy) */
  int num_nodes;           /* node 0 is the root; 0 when no triangle is listed */
  jaw_tri_bvh_node *nodes; /* depth first: a node's first child follows it */
  /* per node, a spherical shell holding its triangles: centre (a least-squares sphere fit of
   * its vertices, 3) and the radii between which they lie (2), mm; the outer radius is
   * +INFINITY when they are too flat for a fit */
  float *shell;
  int num_tris;  /* listed triangles */
  int *tris;     /* mesh triangle indices in leaf order */
  double *plane; /* per listed triangle (leaf order): unit normal (3), offset n . a, mm */
  int depth;     /* levels below the root */
} jaw_tri_bvh;

/* Hierarchy over the triangles of `m` selected by `use` (NULL: all; else 1 per triangle to list).
 * JAW_STATUS_ERR_NOMEM when out of memory. */
jaw_status jaw_tri_bvh_build(const jaw_mesh *m, const unsigned char *use, jaw_tri_bvh *h,
                             jaw_error *err);
void jaw_tri_bvh_free(jaw_tri_bvh *h);

/* Scratch of distance queries of one posed hierarchy (allocated once, reused per pose): the
 * posed boxes and vertices of the current pose and the traversal stack. */
typedef struct jaw_tri_bvh_work {
  const jaw_tri_bvh *a;
  int stamp;           /* current pose's mark */
  int *node_stamp;     /* per node of a: posed box valid when equal to stamp */
  double *node_posed;  /* per node of a: posed centre (3), axes (9), shell centre (3) */
  int *vert_stamp;     /* per vertex of a's mesh */
  double *vert_posed;  /* per vertex of a's mesh: posed position (3) */
  int *stack;          /* node pairs of the traversal (2 per entry) */
  double *stack_lb;    /* their lower bounds, mm */
  int stack_cap;       /* entries it holds */
  jaw_pose pose;       /* current pose of a */
  long bounds, leaves; /* node-pair bounds and leaf pairs examined (statistics) */
} jaw_tri_bvh_work;

/* Scratch for the moving hierarchy `a` against fixed hierarchies of at most `max_depth_b`
 * levels. JAW_STATUS_ERR_NOMEM when out of memory. */
jaw_status jaw_tri_bvh_work_init(jaw_tri_bvh_work *w, const jaw_tri_bvh *a, int max_depth_b,
                                 jaw_error *err);
void jaw_tri_bvh_work_free(jaw_tri_bvh_work *w);
/* Start a new pose of the moving hierarchy (x_world = R x + t). */
void jaw_tri_bvh_work_pose(jaw_tri_bvh_work *w, const jaw_pose *pose);

/* The nearest triangle pair found so far. */
typedef struct jaw_tri_bvh_hit {
  double gap;   /* mm: the distance of (ta, tb), or the caller's initial upper bound */
  int ta, tb;   /* mesh triangle indices of a and b; -1 before any pair was found */
  double pa[3]; /* nearest point on a's triangle, world, mm */
  double pb[3]; /* nearest point on b's triangle, world, mm */
  long tested;  /* triangle pairs compared exactly (statistics) */
} jaw_tri_bvh_hit;

/* The frontier of a coherent sequence of distance queries: node pairs (subtree pairs of the
 * moving and the fixed hierarchy) that together cover every triangle pair, each with a key:
 * its lower bound at the pose it was last examined plus the moving points' travel bound then
 * (so key - travel now is still a lower bound). Kept as a min-heap. */
typedef struct jaw_tri_bvh_front_entry {
  double key;
  int na, nb;
  int stamp; /* pose mark of the work when set */
} jaw_tri_bvh_front_entry;

typedef struct jaw_tri_bvh_front {
  int cap, n;
  jaw_tri_bvh_front_entry *e;
  int overflow;        /* 1: more entries than cap were needed: the front is incomplete */
  double built_travel; /* travel when it was built from the roots, mm */
} jaw_tri_bvh_front;

/* A front of at most `cap` entries. JAW_STATUS_ERR_NOMEM. */
jaw_status jaw_tri_bvh_front_init(jaw_tri_bvh_front *f, int cap, jaw_error *err);
void jaw_tri_bvh_front_free(jaw_tri_bvh_front *f);
void jaw_tri_bvh_front_clear(jaw_tri_bvh_front *f);

/* Lower bound on the distance between node na of the posed hierarchy (w's pose) and node nb
 * of the fixed hierarchy b (world), mm (0 when the boxes overlap on every axis); it returns as
 * soon as one of its bounds is above `enough`. */
double jaw_tri_bvh_node_bound(jaw_tri_bvh_work *w, int na, const jaw_tri_bvh *b, int nb,
                              double enough);

/* Refine `hit` with every triangle pair of the subtrees na (posed, of w) and nb (fixed, of b)
 * that is nearer than hit->gap, or as near with smaller (ta, tb): the lexicographic minimum
 * of (distance, ta, tb), whatever order the pairs are visited in. Subtree pairs whose bound
 * is above hit->gap are skipped; with `rec` they, and the leaf pairs compared, are added to
 * it keyed by their bound plus `travel` (mm). */
void jaw_tri_bvh_distance(jaw_tri_bvh_work *w, int na, const jaw_tri_bvh *b, int nb,
                          jaw_tri_bvh_hit *hit, jaw_tri_bvh_front *rec, double travel);

/* The front of a full search from the roots at the current pose (refining `hit`). */
void jaw_tri_bvh_front_build(jaw_tri_bvh_work *w, const jaw_tri_bvh *b, jaw_tri_bvh_front *f,
                             double travel, jaw_tri_bvh_hit *hit);
/* Refine `hit` from a front: the entries whose decayed bound (key - travel) is not above
 * hit->gap are searched again (their sub-pairs replace them), nearest first. The result is
 * the one a search from the roots gives, when the front is complete (no overflow) and
 * `travel` bounds the moving points' displacement since each key was set. */
void jaw_tri_bvh_front_refine(jaw_tri_bvh_work *w, const jaw_tri_bvh *b, jaw_tri_bvh_front *f,
                              double travel, jaw_tri_bvh_hit *hit);

/* The exact distance between triangles ta of a (posed) and tb of b, mm, and its points; the
 * hit is replaced when it is nearer (as above). */
void jaw_tri_bvh_pair(jaw_tri_bvh_work *w, int ta, const jaw_tri_bvh *b, int tb,
                      jaw_tri_bvh_hit *hit);

#endif
