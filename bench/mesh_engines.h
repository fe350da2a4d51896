/* Bench-only C interface to two mesh-mesh contact engines, for comparison
 * with the shipped method on the same poses: Bullet GImpact
 * (bench_gimpact.cpp) and FCL OBBRSS hierarchies (bench_fcl.cpp). Each holds
 * a list of pairs: a moving mesh posed per query and a fixed mesh at the
 * identity; meshes are in mm (copied at create). Every entry point catches
 * C++ exceptions and returns a status. */
#ifndef JAW_BENCH_MESH_ENGINES_H
#define JAW_BENCH_MESH_ENGINES_H

#include "jawsim/error.h"
#include "jawsim/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Contacts produced by one pair query. */
typedef struct bench_contacts {
  int generated;       /* contact points the engine generated (gap below the margin) */
  int kept;            /* points kept: GImpact's manifold (at most 4); FCL: = generated */
  double max_depth_mm; /* deepest penetration among them, mm (>= 0) */
} bench_contacts;

/* Bullet GImpact: the moving mesh as btGImpactMeshShape; the fixed mesh as a
 * static btBvhTriangleMeshShape (fixed_gimpact = 0) or btGImpactMeshShape
 * (1); btGImpactCollisionAlgorithm registered on the dispatcher. Each shape
 * of pair i has margin margin_mm[i] / 2, so triangles closer than
 * margin_mm[i] touch. */
typedef struct bench_gimpact bench_gimpact;
jaw_status bench_gimpact_create(int num_pairs, const jaw_mesh *const *moving,
                                const jaw_mesh *const *fixed, int fixed_gimpact,
                                const double *margin_mm, bench_gimpact **out, jaw_error *err);
/* Contact generation (the collision algorithm's processCollision) of pair
 * `pair` with the moving mesh at x_world = R x + t. */
jaw_status bench_gimpact_collide(bench_gimpact *g, int pair, const double R[9],
                                 const double t_mm[3], bench_contacts *out, jaw_error *err);
void bench_gimpact_destroy(bench_gimpact *g);

/* FCL: both meshes as BVHModel<OBBRSS>; fcl::collide with enable_contact and
 * at most max_contacts contacts (intersecting triangle pairs). */
typedef struct bench_fcl bench_fcl;
jaw_status bench_fcl_create(int num_pairs, const jaw_mesh *const *moving,
                            const jaw_mesh *const *fixed, int max_contacts, bench_fcl **out,
                            jaw_error *err);
jaw_status bench_fcl_collide(bench_fcl *f, int pair, const double R[9], const double t_mm[3],
                             bench_contacts *out, jaw_error *err);
void bench_fcl_destroy(bench_fcl *f);

#ifdef __cplusplus
}
#endif
#endif
