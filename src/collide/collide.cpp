// FCL adapter behind include/jawsim/collide.h: OBBRSS hierarchies of meshes,
// exact mesh-mesh distance with nearest points, and intersecting triangle
// pairs. Every extern "C" entry point catches all exceptions.
#include <cmath>
#include <cstdio>
#include <exception>
#include <new>
#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "jawsim/collide.h"
extern "C" {
#include "collide/pose.h"
}

// The opaque collide mesh: FCL's hierarchy (own copy of the geometry).
struct jaw_collide_mesh {
  fcl::BVHModel<fcl::OBBRSSd> model;
  int num_triangles = 0;
};

namespace {

// Turn the exception in flight into a status (call only inside a catch block).
jaw_status status_from_exception(jaw_error *err, const char *what) {
  try {
    throw;
  } catch (const std::bad_alloc &) {
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, nullptr, -1, -1, nullptr, -1,
                         "collide: %s: out of memory", what);
  } catch (const std::exception &e) {
    return jaw_error_set(err, JAW_STATUS_ERR_INTERNAL, nullptr, -1, -1, nullptr, -1,
                         "collide: %s: FCL threw: %s", what, e.what());
  } catch (...) {
    return jaw_error_set(err, JAW_STATUS_ERR_INTERNAL, nullptr, -1, -1, nullptr, -1,
                         "collide: %s: FCL threw an unknown exception", what);
  }
}

// Check a pose (finite, R orthonormal with det +1) and convert it to FCL.
jaw_status pose_to_transform(const jaw_pose *p, const char *name, fcl::Transform3d *tf,
                             jaw_error *err) {
  char what[64];
  std::snprintf(what, sizeof(what), "collide: pose %s", name);
  jaw_status st = jaw_pose_check(p, what, err);
  if (st != JAW_STATUS_OK) return st;
  fcl::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      R(i, j) = p->R[3 * i + j];
  tf->setIdentity();
  tf->linear() = R;
  tf->translation() = fcl::Vector3d(p->t_mm[0], p->t_mm[1], p->t_mm[2]);
  return JAW_STATUS_OK;
}

// Check the arguments shared by both queries and build the two transforms.
jaw_status query_setup(const jaw_collide_mesh *a, const jaw_pose *pa, const jaw_collide_mesh *b,
                       const jaw_pose *pb, fcl::Transform3d *tfa, fcl::Transform3d *tfb,
                       jaw_error *err) {
  if (!a || !b || !pa || !pb)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, nullptr, -1, -1, nullptr, -1,
                         "collide: NULL mesh or pose argument");
  jaw_status s = pose_to_transform(pa, "a", tfa, err);
  if (s != JAW_STATUS_OK) return s;
  return pose_to_transform(pb, "b", tfb, err);
}

// First intersecting triangle pair (FCL collide, one contact); 1 if found.
int first_intersection(const jaw_collide_mesh *a, const fcl::Transform3d &tfa,
                       const jaw_collide_mesh *b, const fcl::Transform3d &tfb, int *ta, int *tb) {
  fcl::CollisionRequestd req(1, false);
  fcl::CollisionResultd res;
  fcl::collide(&a->model, tfa, &b->model, tfb, req, res);
  if (res.numContacts() == 0) return 0;
  const fcl::Contactd &c = res.getContact(0);
  *ta = static_cast<int>(c.b1);
  *tb = static_cast<int>(c.b2);
  return 1;
}

// World corners of triangle t of a collide mesh at pose tf.
void posed_triangle(const jaw_collide_mesh *c, const fcl::Transform3d &tf, int t,
                    fcl::Vector3d v[3]) {
  const fcl::Triangle &tri = c->model.tri_indices[t];
  for (int i = 0; i < 3; ++i)
    v[i] = tf * c->model.vertices[tri[i]];
}

// Where segment [p, q] crosses triangle v (Moller-Trumbore); false if it does not.
bool segment_triangle_point(const fcl::Vector3d &p, const fcl::Vector3d &q,
                            const fcl::Vector3d v[3], fcl::Vector3d *x) {
  const fcl::Vector3d d = q - p, e1 = v[1] - v[0], e2 = v[2] - v[0];
  const fcl::Vector3d h = d.cross(e2);
  const double a = e1.dot(h);
  if (!(std::fabs(a) > 1e-300)) return false;
  const fcl::Vector3d s = p - v[0];
  const double u = s.dot(h) / a;
  if (u < 0 || u > 1) return false;
  const fcl::Vector3d r = s.cross(e1);
  const double w = d.dot(r) / a;
  if (w < 0 || u + w > 1) return false;
  const double t = e2.dot(r) / a;
  if (t < 0 || t > 1) return false;
  *x = p + t * d;
  return true;
}

// A point common to two crossing triangles: where an edge of one pierces the
// other. False when none is found (e.g. coplanar overlap).
bool crossing_point(const jaw_collide_mesh *a, const fcl::Transform3d &tfa, int ta,
                    const jaw_collide_mesh *b, const fcl::Transform3d &tfb, int tb,
                    fcl::Vector3d *x) {
  fcl::Vector3d va[3], vb[3];
  posed_triangle(a, tfa, ta, va);
  posed_triangle(b, tfb, tb, vb);
  for (int i = 0; i < 3; ++i) {
    if (segment_triangle_point(va[i], va[(i + 1) % 3], vb, x)) return true;
    if (segment_triangle_point(vb[i], vb[(i + 1) % 3], va, x)) return true;
  }
  return false;
}

} // namespace

// Copy and check the mesh, then let FCL build the OBBRSS tree.
extern "C" jaw_status jaw_collide_mesh_create(const jaw_mesh *m, jaw_collide_mesh **out,
                                              jaw_error *err) {
  if (!out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, nullptr, -1, -1, nullptr, -1,
                         "collide: NULL output argument");
  *out = nullptr;
  if (!m)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, nullptr, -1, -1, nullptr, -1,
                         "collide: NULL mesh");
  if (m->num_triangles <= 0 || m->num_vertices <= 0 || !m->vertices || !m->triangles)
    return jaw_error_set(err, JAW_STATUS_ERR_MESH, nullptr, -1, -1, nullptr, -1,
                         "collide: mesh has no triangles");
  for (int i = 0; i < 3 * m->num_vertices; ++i) {
    if (!std::isfinite(m->vertices[i])) {
      jaw_error_set(err, JAW_STATUS_ERR_MESH, nullptr, -1, -1, nullptr, i / 3,
                    "collide: vertex %d is not finite", i / 3);
      return JAW_STATUS_ERR_MESH;
    }
  }
  for (int i = 0; i < 3 * m->num_triangles; ++i) {
    if (m->triangles[i] < 0 || m->triangles[i] >= m->num_vertices) {
      jaw_error_set(err, JAW_STATUS_ERR_MESH, nullptr, -1, -1, nullptr, i / 3,
                    "collide: triangle %d refers to vertex %d, but there are %d vertices", i / 3,
                    m->triangles[i], m->num_vertices);
      return JAW_STATUS_ERR_MESH;
    }
  }
  jaw_collide_mesh *c = nullptr;
  try {
    // Geometry in FCL's types.
    std::vector<fcl::Vector3d> ps(static_cast<size_t>(m->num_vertices));
    for (int i = 0; i < m->num_vertices; ++i)
      ps[static_cast<size_t>(i)] =
          fcl::Vector3d(m->vertices[3 * i], m->vertices[3 * i + 1], m->vertices[3 * i + 2]);
    std::vector<fcl::Triangle> ts(static_cast<size_t>(m->num_triangles));
    for (int i = 0; i < m->num_triangles; ++i)
      ts[static_cast<size_t>(i)] = fcl::Triangle(static_cast<size_t>(m->triangles[3 * i]),
                                                 static_cast<size_t>(m->triangles[3 * i + 1]),
                                                 static_cast<size_t>(m->triangles[3 * i + 2]));
    // Build the tree.
    c = new jaw_collide_mesh;
    c->num_triangles = m->num_triangles;
    int rc = c->model.beginModel(m->num_triangles, m->num_vertices);
    if (rc == fcl::BVH_OK) rc = c->model.addSubModel(ps, ts);
    if (rc == fcl::BVH_OK) rc = c->model.endModel();
    if (rc != fcl::BVH_OK) {
      delete c;
      return jaw_error_set(
          err,
          rc == fcl::BVH_ERR_MODEL_OUT_OF_MEMORY ? JAW_STATUS_ERR_NOMEM : JAW_STATUS_ERR_INTERNAL,
          nullptr, -1, -1, nullptr, -1, "collide: FCL could not build the BVH (code %d)", rc);
    }
    c->model.computeLocalAABB();
  } catch (...) {
    delete c;
    return status_from_exception(err, "building the BVH");
  }
  *out = c;
  return JAW_STATUS_OK;
}

// Free the tree.
extern "C" void jaw_collide_mesh_destroy(jaw_collide_mesh *c) { delete c; }

// Triangle count.
extern "C" int jaw_collide_mesh_get_triangle_count(const jaw_collide_mesh *c) {
  return c ? c->num_triangles : 0;
}

// Distance query; an overlap (distance 0) is confirmed by a collision query.
extern "C" jaw_status jaw_collide_distance(const jaw_collide_mesh *a, const jaw_pose *pa,
                                           const jaw_collide_mesh *b, const jaw_pose *pb,
                                           jaw_collide_distance_result *out, jaw_error *err) {
  if (!out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, nullptr, -1, -1, nullptr, -1,
                         "collide: NULL result argument");
  *out = jaw_collide_distance_result{};
  out->triangle_a = out->triangle_b = -1;
  try {
    fcl::Transform3d tfa, tfb;
    jaw_status s = query_setup(a, pa, b, pb, &tfa, &tfb, err);
    if (s != JAW_STATUS_OK) return s;
    // Exact distance (no error tolerance), nearest points in world coordinates.
    fcl::DistanceRequestd req(true, false, 0.0, 0.0);
    fcl::DistanceResultd res;
    fcl::distance(&a->model, tfa, &b->model, tfb, req, res);
    if (!std::isfinite(res.min_distance) || res.b1 < 0 || res.b2 < 0)
      return jaw_error_set(err, JAW_STATUS_ERR_INTERNAL, nullptr, -1, -1, nullptr, -1,
                           "collide: FCL distance returned no result (distance %g)",
                           res.min_distance);
    out->distance_mm = res.min_distance > 0 ? res.min_distance : 0.0;
    for (int k = 0; k < 3; ++k) {
      out->point_a_mm[k] = res.nearest_points[0][k];
      out->point_b_mm[k] = res.nearest_points[1][k];
    }
    out->triangle_a = static_cast<int>(res.b1);
    out->triangle_b = static_cast<int>(res.b2);
    // Touching or crossing: report a crossing pair if the triangle test finds one.
    if (out->distance_mm == 0.0) {
      int ta = -1, tb = -1;
      if (first_intersection(a, tfa, b, tfb, &ta, &tb)) {
        out->intersecting = 1;
        out->triangle_a = ta;
        out->triangle_b = tb;
        fcl::Vector3d x;
        if (crossing_point(a, tfa, ta, b, tfb, tb, &x)) {
          for (int k = 0; k < 3; ++k)
            out->point_a_mm[k] = out->point_b_mm[k] = x[k];
        }
      }
    }
  } catch (...) {
    return status_from_exception(err, "distance query");
  }
  return JAW_STATUS_OK;
}

// Collision query collecting up to max_pairs triangle pairs.
extern "C" jaw_status jaw_collide_intersections(const jaw_collide_mesh *a, const jaw_pose *pa,
                                                const jaw_collide_mesh *b, const jaw_pose *pb,
                                                int max_pairs, int *num_pairs, int *pairs,
                                                jaw_error *err) {
  if (!num_pairs)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, nullptr, -1, -1, nullptr, -1,
                         "collide: NULL num_pairs");
  *num_pairs = 0;
  if (max_pairs < 0 || (max_pairs > 0 && !pairs))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, nullptr, -1, -1, nullptr, -1,
                         "collide: max_pairs %d must be >= 0 with a pairs array", max_pairs);
  try {
    fcl::Transform3d tfa, tfb;
    jaw_status s = query_setup(a, pa, b, pb, &tfa, &tfb, err);
    if (s != JAW_STATUS_OK) return s;
    // FCL warns on stderr when asked for zero contacts: answer that here.
    if (max_pairs == 0) return JAW_STATUS_OK;
    fcl::CollisionRequestd req(static_cast<size_t>(max_pairs), false);
    fcl::CollisionResultd res;
    fcl::collide(&a->model, tfa, &b->model, tfb, req, res);
    size_t n = res.numContacts();
    if (n > static_cast<size_t>(max_pairs)) n = static_cast<size_t>(max_pairs);
    for (size_t i = 0; i < n; ++i) {
      const fcl::Contactd &c = res.getContact(i);
      pairs[2 * i] = static_cast<int>(c.b1);
      pairs[2 * i + 1] = static_cast<int>(c.b2);
    }
    *num_pairs = static_cast<int>(n);
  } catch (...) {
    return status_from_exception(err, "intersection query");
  }
  return JAW_STATUS_OK;
}
