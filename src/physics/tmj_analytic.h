// Private C++ interface of the analytic TMJ constraints (tmj_analytic.cpp),
// used by the Bullet adapter (world.cpp). Engine units: mm, kg, s.
#ifndef JAW_PHYSICS_TMJ_ANALYTIC_H
#define JAW_PHYSICS_TMJ_ANALYTIC_H

#include <btBulletDynamicsCommon.h>

extern "C" {
#include "physics/csolve.h"
#include "physics/world.h"
}

// The two joints' constraints: each substep, one contact against the tangent
// of the path at the point nearest the condyle centre (two where a mirrored
// posterior wall meets the slope in a ridge, and one against the medial
// wall). With Bullet's solver they go, in one persistent manifold per joint,
// to the sequential-impulse solver with the mesh contacts; with the implicit
// solver each is a one-sided spring row (csolve.h) of the same solve as the
// mesh contacts. Contacts only push, so the condyle can lift off the path.
class JawTmjAnalytic {
public:
  // Manifolds the joints can hand to Bullet's solver at most.
  static constexpr int kManifolds = 2;
  // Rows the joints can add to the implicit solve at most (2 joints x path, ridge, wall).
  static constexpr int kRows = 6;
  // Pair index of joint j's rows in the implicit solve's contact list: negative, so it
  // never names a mesh pair; rowJoint() maps it back.
  static constexpr int rowPair(int j) { return -1 - j; }
  static constexpr int rowJoint(int pair) { return -1 - pair; }

  JawTmjAnalytic(const jaw_world_tmj_def defs[2], btRigidBody *body, btRigidBody *ground);
  ~JawTmjAnalytic();
  JawTmjAnalytic(const JawTmjAnalytic &) = delete;
  JawTmjAnalytic &operator=(const JawTmjAnalytic &) = delete;

  // Any joint enabled?
  static bool any(const jaw_world_tmj_def defs[2]);
  // Contacts of the body's current pose (call after the mesh contacts). rows null: into the
  // manifolds (Bullet's solver). Otherwise appended to rows[*n...] (room for kRows) as
  // springs, with row_pair = rowPair(joint) and row_slot = the constraint's slot.
  void generate(jaw_csolve_contact *rows, int *row_pair, int *row_slot, int *n);
  // Writes the manifolds holding contacts to out; returns how many.
  int manifolds(btPersistentManifold **out) const;
  // Joint forces from Bullet's impulses of the substep of dt seconds.
  void readback(double dt, const btVector3 &com);
  // Joint forces from the implicit solve's rows (those with a negative pair index).
  void readback(const jaw_csolve_contact *rows, const int *row_pair, int n);
  const jaw_world_tmj_result *results() const { return results_; }

private:
  jaw_world_tmj_def defs_[2];
  btRigidBody *body_;
  btPersistentManifold *manifold_[2];
  double prev_impulse_[2][3]; // warm start: [joint][path, path at a ridge, wall]
  jaw_world_tmj_result results_[2];
};

#endif
