// Private C++ interface of the analytic TMJ constraints (tmj_analytic.cpp),
// used by the Bullet adapter (world.cpp). Engine units: mm, kg, s.
#ifndef JAW_PHYSICS_TMJ_ANALYTIC_H
#define JAW_PHYSICS_TMJ_ANALYTIC_H

#include <btBulletDynamicsCommon.h>

extern "C" {
#include "physics/world.h"
}

// The two joints' constraints: each substep, one contact against the tangent
// of the path at the point nearest the condyle centre (two where a mirrored
// posterior wall meets the slope in a ridge, and one against the medial
// wall), in one persistent manifold per joint that goes to Bullet's
// sequential-impulse solver with the mesh contacts. Contacts only push, so
// the condyle can lift off the path.
class JawTmjAnalytic {
public:
  // Manifolds the joints can hand to the solver at most.
  static constexpr int kManifolds = 2;

  JawTmjAnalytic(const jaw_world_tmj_def defs[2], btRigidBody *body, btRigidBody *ground);
  ~JawTmjAnalytic();
  JawTmjAnalytic(const JawTmjAnalytic &) = delete;
  JawTmjAnalytic &operator=(const JawTmjAnalytic &) = delete;

  // Any joint enabled?
  static bool any(const jaw_world_tmj_def defs[2]);
  // Contacts of the body's current pose (call after the mesh contacts).
  void generate();
  // Writes the manifolds holding contacts to out; returns how many.
  int manifolds(btPersistentManifold **out) const;
  // Joint forces from the solver's impulses of the substep of dt seconds.
  void readback(double dt, const btVector3 &com);
  const jaw_world_tmj_result *results() const { return results_; }

private:
  jaw_world_tmj_def defs_[2];
  btRigidBody *body_;
  btPersistentManifold *manifold_[2];
  double prev_impulse_[2][3]; // warm start: [joint][path, path at a ridge, wall]
  jaw_world_tmj_result results_[2];
};

#endif
