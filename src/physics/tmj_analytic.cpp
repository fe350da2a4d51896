// Analytic TMJ: the condyle centre kept on or below a condylar path by
// unilateral contact constraints solved with the mesh contacts (by Bullet's
// solver, or as one-sided springs of the implicit solve).
#include "physics/tmj_analytic.h"

extern "C" {
#include "core/condylar_path.h"
}

#include <cmath>
#include <cstring>

namespace {

// Contact slots of a joint's manifold: the path (two at a ridge), the wall.
constexpr int kPath = 0;
constexpr int kWall = 2;

// One frictionless speculative contact: the body's point `local` (principal
// frame) at world `onA`, the fixed side at `onB`, normal out of the fixed side.
void add_contact(btPersistentManifold *m, const btVector3 &local, const btVector3 &onA,
                 const btVector3 &onB, const btVector3 &normal, double gap, double warm, int slot) {
  btManifoldPoint cp(local, onB, normal, gap);
  cp.m_positionWorldOnA = onA;
  cp.m_positionWorldOnB = onB;
  cp.m_combinedFriction = 0;
  cp.m_combinedRestitution = 0;
  cp.m_appliedImpulse = warm;
  cp.m_index0 = slot;
  m->addManifoldPoint(cp, false);
}

// One row of the implicit solve: a one-sided spring at the lever r (from the centre of
// mass) along normal, gap > 0 free, with the joint's law (linear and/or exponential).
void add_row(jaw_csolve_contact &cc, const btVector3 &r, const btVector3 &normal, double gap,
             const jaw_world_tmj_def &d) {
  for (int k = 0; k < 3; ++k) {
    cc.r[k] = r[k];
    cc.n[k] = normal[k];
  }
  cc.depth = -gap;
  cc.k = d.k_mN_mm;
  cc.e_amp = d.e_amp_mN;
  cc.e_len = d.e_len_mm;
  cc.c = 0;
  cc.force = 0;
}

} // namespace

bool JawTmjAnalytic::any(const jaw_world_tmj_def defs[2]) {
  return defs[0].enabled || defs[1].enabled;
}

JawTmjAnalytic::JawTmjAnalytic(const jaw_world_tmj_def defs[2], btRigidBody *body,
                               btRigidBody *ground)
    : body_(body), manifold_{nullptr, nullptr} {
  std::memcpy(defs_, defs, sizeof(defs_));
  std::memset(prev_impulse_, 0, sizeof(prev_impulse_));
  std::memset(results_, 0, sizeof(results_));
  for (int j = 0; j < 2; ++j)
    manifold_[j] = new btPersistentManifold(body, ground, 0, BT_LARGE_FLOAT, BT_LARGE_FLOAT);
}

JawTmjAnalytic::~JawTmjAnalytic() {
  for (btPersistentManifold *m : manifold_)
    delete m;
}

void JawTmjAnalytic::generate(jaw_csolve_contact *rows, int *row_pair, int *row_slot, int *n) {
  const btTransform &T = body_->getWorldTransform();
  for (int j = 0; j < 2; ++j) {
    btPersistentManifold *m = manifold_[j];
    m->clearManifold();
    const jaw_world_tmj_def &d = defs_[j];
    jaw_world_tmj_result &res = results_[j];
    if (!d.enabled) continue;
    const btVector3 local(d.local_mm[0], d.local_mm[1], d.local_mm[2]);
    const btVector3 rest(d.rest_mm[0], d.rest_mm[1], d.rest_mm[2]);
    const btVector3 c = T * local;
    // one constraint: a manifold point, or a spring row of the implicit solve
    auto add = [&](const btVector3 &onB, const btVector3 &normal, double gap, int slot) {
      if (!rows) {
        add_contact(m, local, c, onB, normal, gap, prev_impulse_[j][slot], slot);
        return;
      }
      add_row(rows[*n], c - T.getOrigin(), normal, gap, d);
      row_pair[*n] = rowPair(j);
      row_slot[*n] = slot;
      ++*n;
    };
    // the path surface: tangent planes at the nearest path points in the joint's sagittal plane
    const double X = c.x() - rest.x(), Z = c.z() - rest.z();
    double gaps[2], foot[2][2], n2[2][2];
    int nc = jaw_path_constraints(&d.path, X, Z, gaps, foot, n2);
    res.gap_mm = jaw_condylar_path_distance(&d.path, X, Z, nullptr, nullptr);
    res.penetration_mm = res.gap_mm < 0 ? -res.gap_mm : 0;
    for (int i = 0; i < nc; ++i) {
      const btVector3 normal(n2[i][0], 0, n2[i][1]);
      if (i == 0 || gaps[i] < gaps[0])
        for (int k = 0; k < 3; ++k)
          res.normal[k] = normal[k];
      if (gaps[i] >= d.margin_mm) continue;
      add(btVector3(rest.x() + foot[i][0], c.y(), rest.z() + foot[i][1]), normal, gaps[i],
          kPath + i);
    }
    // the medial wall: a plane through the rest centre moved medially by the clearance
    if (d.medial_wall) {
      double lateral = rest.y() > 0 ? 1.0 : -1.0;
      double gw = lateral * (c.y() - rest.y()) + d.medial_clearance_mm;
      if (gw < 0 && -gw > res.penetration_mm) res.penetration_mm = -gw;
      if (gw < d.margin_mm) {
        btVector3 nw(0, lateral, 0);
        add(c - nw * gw, nw, gw, kWall);
      }
    }
  }
}

int JawTmjAnalytic::manifolds(btPersistentManifold **out) const {
  int n = 0;
  for (btPersistentManifold *m : manifold_)
    if (m->getNumContacts() > 0) out[n++] = m;
  return n;
}

void JawTmjAnalytic::readback(double dt, const btVector3 &com) {
  for (int j = 0; j < 2; ++j) {
    jaw_world_tmj_result &res = results_[j];
    btVector3 F(0, 0, 0), M(0, 0, 0);
    int active = 0;
    for (double &p : prev_impulse_[j])
      p = 0;
    const btPersistentManifold *m = manifold_[j];
    for (int k = 0; k < m->getNumContacts(); ++k) {
      const btManifoldPoint &cp = m->getContactPoint(k);
      double imp = cp.getAppliedImpulse();
      btVector3 f = cp.m_normalWorldOnB * imp;
      F += f;
      M += (cp.m_positionWorldOnA - com).cross(f);
      if (imp > 0) active++;
      prev_impulse_[j][cp.m_index0] = imp;
    }
    for (int k = 0; k < 3; ++k) {
      res.force_mN[k] = F[k] / dt;
      res.torque_mN_mm[k] = M[k] / dt;
    }
    res.active = active;
  }
}

void JawTmjAnalytic::readback(const jaw_csolve_contact *rows, const int *row_pair, int n) {
  btVector3 F[2] = {btVector3(0, 0, 0), btVector3(0, 0, 0)};
  btVector3 M[2] = {btVector3(0, 0, 0), btVector3(0, 0, 0)};
  int active[2] = {0, 0};
  for (int i = 0; i < n; ++i) {
    if (row_pair[i] >= 0 || !(rows[i].force > 0)) continue;
    int j = rowJoint(row_pair[i]);
    const jaw_csolve_contact &cc = rows[i];
    btVector3 f = btVector3(cc.n[0], cc.n[1], cc.n[2]) * cc.force;
    F[j] += f;
    M[j] += btVector3(cc.r[0], cc.r[1], cc.r[2]).cross(f);
    active[j]++;
  }
  for (int j = 0; j < 2; ++j) {
    jaw_world_tmj_result &res = results_[j];
    for (int k = 0; k < 3; ++k) {
      res.force_mN[k] = F[j][k];
      res.torque_mN_mm[k] = M[j][k];
    }
    res.active = active[j];
  }
}
