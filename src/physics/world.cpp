// Bullet adapter: the only code here that includes Bullet headers. A
// btDiscreteDynamicsWorld whose collision phase is replaced by sampling the
// fixed meshes' distance grids at the moving mesh's points; the contacts go
// to Bullet's sequential-impulse solver through persistent manifolds.
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <exception>
#include <new>
#include <vector>

extern "C" {
#include "physics/csolve.h"
#include "physics/world.h"
}
#include "physics/tmj_analytic.h"

static_assert(sizeof(btScalar) == sizeof(double),
              "jawsim needs the double-precision Bullet build (pkg-config bullet-float64)");

namespace {

double now_s() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

// Bullet keeps at most 4 points per manifold; a pair gets as many manifolds as it needs.
constexpr int kPointsPerManifold = 4;

// Narrowest speculative contact margin, mm (resting contacts sit within it).
constexpr double kMarginFloorMm = 0.02;

// Newton iterations of the implicit solve before it gives up (typically 1-6 are used).
constexpr int kNewtonMaxIter = 100;

struct PairState {
  const jaw_contact_pair_data *data = nullptr;
  const double *local = nullptr; // body-frame sample points
  std::vector<double> centres;   // body-frame patch centres
  std::vector<btPersistentManifold *> manifolds;
  std::vector<double> prev_impulse; // warm start per sample point
  int used = 0;                     // slots filled this substep
  // Temporal culling: no point of the pair moves more than `travel` (mm, summed over
  // substeps) and the trilinear distance is sqrt(3)-Lipschitz, so a patch whose distance
  // test failed with slack s cannot pass again before travel grows by s / sqrt(3).
  double rmax = 0;             // largest distance of a pair point from the body origin, mm
  double travel = 0;           // bound on every point's summed displacement so far, mm
  std::vector<double> recheck; // per patch: re-examine once travel reaches this, mm
  double stiffness = 0;        // implicit solver: spring per patch area, kg/(s^2 mm^2)
};

class JawWorld;

} // namespace

struct jaw_world {
  btDefaultCollisionConfiguration *config = nullptr;
  btCollisionDispatcher *dispatcher = nullptr;
  btBroadphaseInterface *broadphase = nullptr;
  btSequentialImpulseConstraintSolver *solver = nullptr;
  JawWorld *world = nullptr;
  btEmptyShape *shape = nullptr;
  btRigidBody *body = nullptr;
  btRigidBody *ground = nullptr;
  btDefaultMotionState *motion = nullptr;
  std::vector<PairState> pairs;
  std::vector<btPersistentManifold *> active; // manifolds handed to the solver
  jaw_world_pair_result results[JAW_MAX_CONTACTS];
  double probe_force[JAW_MAX_PROBES][3];
  double region_force[JAW_MAX_REGIONS][3];
  jaw_world_pretick_fn pretick = nullptr;
  void *pretick_user = nullptr;
  double detect_s = 0, solve_s = 0, pretick_s = 0;
  double dt = 0;
  double applied[3] = {0, 0, 0}; // forces applied in the last pre-tick, kg mm/s^2
  // Implicit solver (contact.solver: implicit): this substep's contacts of every pair.
  bool implicit = false;
  std::vector<jaw_csolve_contact> all;
  std::vector<int> all_pair, all_patch;
  int n_all = 0;
  jaw_csolve_stats stats = {0, 0, 0};
  double last_dv[6] = {0, 0, 0, 0, 0, 0}; // last velocity change (warm start)
  long unconverged = 0;                   // implicit solves that hit the iteration limit
  btTransform prev_T;                     // body pose at the last contact generation
  bool have_prev = false;                 // prev_T is set
  JawTmjAnalytic *tmj = nullptr;          // analytic TMJs, or null (issue 4)
};

namespace {

// Stand-in distance of a point outside the grid, for the culling bound only. The grid pads
// the mesh box by more than band + cell, so its two outer node layers hold +band; a point
// at distance e outside the grid box must travel e before it sees values below band, and
// band + sqrt(3) e decays at the sqrt(3)-Lipschitz rate exactly to band there.
double outside_value(const jaw_sdf *s, const double p[3]) {
  double e2 = 0;
  for (int k = 0; k < 3; ++k) {
    double lo = s->origin[k], hi = s->origin[k] + s->cell * (k == 0   ? s->nx - 1
                                                             : k == 1 ? s->ny - 1
                                                                      : s->nz - 1);
    double e = p[k] < lo ? lo - p[k] : (p[k] > hi ? p[k] - hi : 0.0);
    e2 += e * e;
  }
  return s->band + std::sqrt(3.0) * std::sqrt(e2) * (1.0 - 1e-9);
}

// Speculative margin for points that can close `reach` mm in a substep: twice that plus the
// floor, capped by the pair's margin_mm at slow speeds, but never below twice the reach (fast
// closing cannot skip a substep's worth of approach).
double speculative_margin(double margin_mm, double reach) {
  return std::max(std::min(margin_mm, kMarginFloorMm + 2.0 * reach), 2.0 * reach);
}

class JawWorld : public btDiscreteDynamicsWorld {
public:
  JawWorld(jaw_world *owner, btDispatcher *d, btBroadphaseInterface *b, btConstraintSolver *s,
           btCollisionConfiguration *c)
      : btDiscreteDynamicsWorld(d, b, s, c), owner_(owner) {}

  void performDiscreteCollisionDetection() override {
    double t0 = now_s();
    btDiscreteDynamicsWorld::performDiscreteCollisionDetection();
    generateContacts();
    jaw_world *w = owner_;
    if (w->tmj) // analytic joints: manifolds for Bullet's solver, or rows of the implicit solve
      w->tmj->generate(w->implicit ? w->all.data() : nullptr, w->all_pair.data(),
                       w->all_patch.data(), &w->n_all);
    owner_->detect_s = now_s() - t0;
  }

protected:
  // Only our contact manifolds and the one dynamic body take part: hand the
  // used manifolds straight to the sequential-impulse solver.
  void solveConstraints(btContactSolverInfo &info) override {
    double t0 = now_s();
    jaw_world *w = owner_;
    if (w->implicit) {
      solveImplicit(info.m_timeStep);
      owner_->solve_s = now_s() - t0;
      return;
    }
    // Interleave the pairs' manifolds (left TMJ, right TMJ, teeth, ...) so the
    // sequential solver does not favour the pair that comes first.
    int n = 0;
    for (int k = 0;; ++k) {
      bool any = false;
      for (auto &ps : w->pairs) {
        int nm = (ps.used + kPointsPerManifold - 1) / kPointsPerManifold;
        if (k < nm) {
          w->active[(size_t)n++] = ps.manifolds[(size_t)k];
          any = true;
        }
      }
      if (!any) break;
    }
    if (w->tmj) n += w->tmj->manifolds(&w->active[(size_t)n]);
    btCollisionObject *bodies[1] = {w->body};
    m_constraintSolver->prepareSolve(1, n);
    m_constraintSolver->solveGroup(bodies, 1, n ? w->active.data() : nullptr, n, nullptr, 0, info,
                                   m_debugDrawer, m_dispatcher1);
    m_constraintSolver->allSolved(info, m_debugDrawer);
    owner_->solve_s = now_s() - t0;
  }

private:
  // The implicit elastic-foundation solve (csolve.h) in place of Bullet's solver: the
  // external forces and the gyroscopic term are applied as Bullet's solver would, then
  // the contact impulses, and Bullet integrates the pose from the new velocity.
  void solveImplicit(double h) {
    jaw_world *w = owner_;
    btRigidBody *b = w->body;
    btVector3 v = b->getLinearVelocity() + b->getTotalForce() * (b->getInvMass() * h);
    btVector3 om =
        b->getAngularVelocity() + b->getInvInertiaTensorWorld() * b->getTotalTorque() * h;
    if (b->getFlags() & BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY)
      om += b->computeGyroscopicImpulseImplicit_Body(h);
    jaw_csolve_body cb;
    cb.mass = 1.0 / b->getInvMass();
    btMatrix3x3 R = b->getWorldTransform().getBasis();
    btVector3 il = b->getInvInertiaDiagLocal();
    btMatrix3x3 I = R.scaled(btVector3(1.0 / il.x(), 1.0 / il.y(), 1.0 / il.z())) * R.transpose();
    for (int r = 0; r < 3; ++r) {
      cb.v[r] = v[r];
      cb.w[r] = om[r];
      for (int c = 0; c < 3; ++c)
        cb.inertia[3 * r + c] = I[r][c];
    }
    // warm start: the last substep's velocity change (a held clench repeats it)
    double dv[3] = {w->last_dv[0], w->last_dv[1], w->last_dv[2]};
    double dw[3] = {w->last_dv[3], w->last_dv[4], w->last_dv[5]};
    if (w->n_all > 0) {
      if (jaw_csolve(&cb, w->all.data(), w->n_all, h, kNewtonMaxIter, dv, dw, &w->stats) != 0)
        w->unconverged++;
    } else {
      dv[0] = dv[1] = dv[2] = dw[0] = dw[1] = dw[2] = 0;
    }
    for (int k = 0; k < 3; ++k) {
      w->last_dv[k] = dv[k];
      w->last_dv[3 + k] = dw[k];
    }
    b->setLinearVelocity(v + btVector3(dv[0], dv[1], dv[2]));
    b->setAngularVelocity(om + btVector3(dw[0], dw[1], dw[2]));
  }

  void generateContacts() {
    jaw_world *w = owner_;
    const btTransform &T = w->body->getWorldTransform();
    const btMatrix3x3 &R = T.getBasis();
    const btVector3 &o = T.getOrigin();
    // displacement bound since the last substep: |do| + |R_prev^T R - I|_F r (>= chord)
    double move_o = 0, move_r = 0;
    if (w->have_prev) {
      move_o = (o - w->prev_T.getOrigin()).length();
      btMatrix3x3 Rr = w->prev_T.getBasis().transposeTimes(R);
      double tr = Rr[0][0] + Rr[1][1] + Rr[2][2];
      move_r = std::sqrt(std::max(0.0, 2.0 * (3.0 - tr)));
    }
    w->prev_T = T;
    w->have_prev = true;
    w->n_all = 0;
    const double inv_lip = 1.0 / std::sqrt(3.0) * (1.0 - 1e-9); // rounding headroom
    const btVector3 v_lin = w->body->getLinearVelocity(), w_ang = w->body->getAngularVelocity();
    const double w_len = w_ang.length();
    for (size_t pi = 0; pi < w->pairs.size(); ++pi) {
      PairState &ps = w->pairs[pi];
      if (ps.data->num_patches == 0) { // an empty pair (an analytic TMJ's): nothing to detect
        w->results[pi].points = 0;
        w->results[pi].max_penetration_mm = 0;
        continue;
      }
      ps.travel += (move_o + move_r * ps.rmax) * (1.0 + 1e-9) + 1e-12;
      // Pair margin of this substep, from the fastest point at the current (unconstrained)
      // velocity, bounded by the grid's band; each patch narrows it to its own approach below
      const double margin = std::min(
          speculative_margin(ps.data->margin_mm, (v_lin.length() + w_len * ps.rmax) * w->dt),
          ps.data->sdf->band - 2.0 * ps.data->sdf->cell);
      // a patch is skipped while travel + margin / sqrt(3) stays below its recheck key
      const double gate = ps.travel + margin * inv_lip;
      jaw_world_pair_result &res = w->results[pi];
      res.points = 0;
      res.max_penetration_mm = 0;
      int nm = (ps.used + kPointsPerManifold - 1) / kPointsPerManifold;
      for (int k = 0; k < nm; ++k)
        ps.manifolds[(size_t)k]->clearManifold();
      ps.used = 0;
      const jaw_contact_pair_data *pd = ps.data;
      const jaw_sdf *sdf = pd->sdf;
      const int capacity = (int)ps.manifolds.size() * kPointsPerManifold;
      for (int b = 0; b < pd->num_patches; ++b) {
        if (gate < ps.recheck[(size_t)b]) continue; // still provably clear
        // cull the whole patch when its bounding sphere is clear of the margin
        // (outside the grid counts as the band: the grid pads the mesh by more)
        const double *cl = &ps.centres[3 * (size_t)b];
        btVector3 cw = R * btVector3(cl[0], cl[1], cl[2]) + o;
        double cpw[3] = {cw.x(), cw.y(), cw.z()};
        double dc, gc[3];
        bool inside = jaw_sdf_sample(sdf, cpw, &dc, gc);
        if (!inside) dc = outside_value(sdf, cpw);
        double reach_b = pd->patch_radius_mm[b] + sdf->cell; // patch points within this of dc
        // This patch's own margin: its approach speed along the surface normal at its centre
        // (plus the patch's spin and a quarter of its speed for normals that turn within it),
        // so separating or sliding patches get only the floor; never above the pair's margin
        double margin_b = margin;
        if (inside) {
          btVector3 vb = v_lin + w_ang.cross(cw - o);
          double gn = std::sqrt(gc[0] * gc[0] + gc[1] * gc[1] + gc[2] * gc[2]);
          double approach =
              gn > 1e-9 ? -(vb.x() * gc[0] + vb.y() * gc[1] + vb.z() * gc[2]) / gn : 0;
          double a_b =
              std::max(0.0, approach) + w_len * pd->patch_radius_mm[b] + 0.25 * vb.length();
          margin_b = std::min(margin, speculative_margin(ps.data->margin_mm, a_b * w->dt));
        }
        if (dc > margin_b + reach_b) {
          ps.recheck[(size_t)b] = ps.travel + (dc - reach_b) * inv_lip;
          continue;
        }
        // the deepest point of the patch carries its contact
        int best = -1;
        double best_d = margin_b, dmin = sdf->band;
        btVector3 best_p, best_local;
        for (int i = pd->patch_start[b]; i < pd->patch_start[b + 1]; ++i) {
          const double *l = &ps.local[3 * (size_t)i];
          btVector3 local(l[0], l[1], l[2]);
          btVector3 p = R * local + o;
          double pw[3] = {p.x(), p.y(), p.z()};
          double d; // outside the grid: >= band > any margin, so it bounds dmin only
          if (!jaw_sdf_sample(sdf, pw, &d, nullptr)) d = outside_value(sdf, pw);
          if (d < dmin) dmin = d;
          if (d < best_d) {
            best_d = d;
            best = i;
            best_p = p;
            best_local = local;
          }
        }
        if (best < 0) { // every point clear of the margin
          ps.recheck[(size_t)b] = ps.travel + dmin * inv_lip;
          continue;
        }
        double best_g[3] = {0, 0, 0}, pw[3] = {best_p.x(), best_p.y(), best_p.z()};
        jaw_sdf_sample(sdf, pw, &best_d, best_g);
        double gn =
            std::sqrt(best_g[0] * best_g[0] + best_g[1] * best_g[1] + best_g[2] * best_g[2]);
        if (!(gn > 1e-9)) continue;
        btVector3 normal(best_g[0] / gn, best_g[1] / gn, best_g[2] / gn); // out of the fixed solid
        if (-best_d > res.max_penetration_mm) res.max_penetration_mm = -best_d;
        if (w->implicit) { // one elastic-foundation spring per patch
          jaw_csolve_contact &cc = w->all[(size_t)w->n_all];
          btVector3 r = best_p - o;
          for (int k = 0; k < 3; ++k) {
            cc.r[k] = r[k];
            cc.n[k] = normal[k];
          }
          cc.depth = -best_d;
          cc.k = ps.stiffness * pd->patch_area_mm2[b];
          cc.e_amp = 1e3 * pd->exp_amp_N_mm2 * pd->patch_area_mm2[b]; // N -> kg mm/s^2
          cc.e_len = pd->exp_len_mm;
          // damping: damping_s x the stiffness (exponential: its slope at the depth scale)
          cc.c = (cc.k + (cc.e_amp > 0 ? cc.e_amp / cc.e_len : 0.0)) * pd->damping_s;
          cc.force = 0;
          w->all_pair[(size_t)w->n_all] = (int)pi;
          w->all_patch[(size_t)w->n_all] = b;
          w->n_all++;
          res.points++;
          continue;
        }
        if (ps.used >= capacity) continue;
        btVector3 onB = best_p - normal * best_d;
        btManifoldPoint cp(best_local, onB, normal, best_d);
        cp.m_positionWorldOnA = best_p;
        cp.m_positionWorldOnB = onB;
        cp.m_combinedFriction = pd->friction;
        cp.m_combinedRestitution = 0;
        cp.m_appliedImpulse = ps.prev_impulse[(size_t)b];
        cp.m_index0 = b;
        btPersistentManifold *m = ps.manifolds[(size_t)(ps.used / kPointsPerManifold)];
        m->addManifoldPoint(cp, false);
        ps.used++;
        res.points++;
      }
    }
  }

  jaw_world *owner_;
};

void pretick_cb(btDynamicsWorld *world, btScalar dt) {
  jaw_world *w = static_cast<jaw_world *>(world->getWorldUserInfo());
  if (!w || !w->pretick) return;
  double t0 = now_s();
  w->applied[0] = w->applied[1] = w->applied[2] = 0;
  w->pretick(w->pretick_user, dt);
  w->pretick_s = now_s() - t0;
}

void destroy_all(jaw_world *w) {
  if (!w) return;
  if (w->world) {
    if (w->body) w->world->removeRigidBody(w->body);
    if (w->ground) w->world->removeRigidBody(w->ground);
  }
  for (auto &ps : w->pairs)
    for (btPersistentManifold *m : ps.manifolds)
      delete m;
  delete w->tmj;
  delete w->body;
  delete w->ground;
  delete w->motion;
  delete w->shape;
  delete w->world;
  delete w->solver;
  delete w->broadphase;
  delete w->dispatcher;
  delete w->config;
  delete w;
}

} // namespace

extern "C" jaw_status jaw_world_create(const jaw_world_def *def, jaw_world **out, jaw_error *err) {
  *out = nullptr;
  jaw_world *w = nullptr;
  try {
    w = new jaw_world();
    std::memset(w->results, 0, sizeof(w->results));
    w->config = new btDefaultCollisionConfiguration();
    w->dispatcher = new btCollisionDispatcher(w->config);
    w->broadphase = new btDbvtBroadphase();
    w->solver = new btSequentialImpulseConstraintSolver();
    w->world = new JawWorld(w, w->dispatcher, w->broadphase, w->solver, w->config);
    w->world->setGravity(
        btVector3(def->gravity_mm_s2[0], def->gravity_mm_s2[1], def->gravity_mm_s2[2]));
    w->world->setWorldUserInfo(w);
    w->world->setInternalTickCallback(pretick_cb, w, true);
    btContactSolverInfo &si = w->world->getSolverInfo();
    si.m_numIterations = def->solver_iterations;
    si.m_erp = def->erp;
    si.m_erp2 = def->erp;
    si.m_splitImpulse = 1;
    si.m_splitImpulsePenetrationThreshold =
        -0.02; // mm: deeper is corrected without adding velocity
    si.m_restitution = 0;
    si.m_solverMode |= SOLVER_USE_WARMSTARTING | SOLVER_RANDMIZE_ORDER;

    w->shape = new btEmptyShape();
    btTransform T;
    T.setIdentity();
    T.setOrigin(btVector3(def->com_pos_mm[0], def->com_pos_mm[1], def->com_pos_mm[2]));
    T.setRotation(
        btQuaternion(def->com_quat[1], def->com_quat[2], def->com_quat[3], def->com_quat[0]));
    w->motion = new btDefaultMotionState(T);
    btVector3 I(def->inertia_kg_mm2[0], def->inertia_kg_mm2[1], def->inertia_kg_mm2[2]);
    btRigidBody::btRigidBodyConstructionInfo ci(def->mass_kg, w->motion, w->shape, I);
    ci.m_linearDamping = def->linear_damping;
    ci.m_angularDamping = def->angular_damping;
    ci.m_friction = 0;
    ci.m_restitution = 0;
    w->body = new btRigidBody(ci);
    w->body->setActivationState(DISABLE_DEACTIVATION);
    w->body->setSleepingThresholds(0, 0);
    // No broadphase pairs: contacts come only from the distance grids.
    w->world->addRigidBody(w->body, 1, 0);

    btRigidBody::btRigidBodyConstructionInfo gi(0, nullptr, w->shape, btVector3(0, 0, 0));
    w->ground = new btRigidBody(gi);
    w->world->addRigidBody(w->ground, 2, 0);

    const jaw_contact_data *cd = def->contacts;
    int npairs = cd ? cd->num_pairs : 0;
    size_t total_manifolds = 0;
    w->pairs.resize((size_t)npairs);
    for (int i = 0; i < npairs; ++i) {
      PairState &ps = w->pairs[(size_t)i];
      ps.data = &cd->pairs[i];
      ps.local = def->local_points[i];
      int n = ps.data->num_patches;
      int nman = (n + kPointsPerManifold - 1) / kPointsPerManifold;
      // patch centres in the body frame: the centroid of their body-frame points
      ps.centres.assign(3 * (size_t)n, 0.0);
      for (int b = 0; b < n; ++b) {
        int i0 = ps.data->patch_start[b], i1 = ps.data->patch_start[b + 1];
        for (int i = i0; i < i1; ++i)
          for (int k = 0; k < 3; ++k)
            ps.centres[3 * (size_t)b + k] += ps.local[3 * (size_t)i + k];
        for (int k = 0; k < 3; ++k)
          ps.centres[3 * (size_t)b + k] /= (i1 - i0);
      }
      ps.manifolds.reserve((size_t)nman);
      for (int k = 0; k < nman; ++k)
        ps.manifolds.push_back(
            new btPersistentManifold(w->body, w->ground, 0, BT_LARGE_FLOAT, BT_LARGE_FLOAT));
      total_manifolds += nman;
      ps.prev_impulse.assign((size_t)n, 0.0);
      ps.recheck.assign((size_t)n, 0.0);
      for (int i = 0; i < (n ? ps.data->patch_start[n] : 0); ++i) {
        const double *l = &ps.local[3 * (size_t)i];
        ps.rmax = std::max(ps.rmax, std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]));
      }
    }
    w->active.assign(total_manifolds + JawTmjAnalytic::kManifolds, nullptr);
    if (JawTmjAnalytic::any(def->tmj)) w->tmj = new JawTmjAnalytic(def->tmj, w->body, w->ground);
    w->implicit = def->implicit_solver != 0;
    size_t total_patches = 0;
    for (auto &ps : w->pairs) {
      total_patches += (size_t)ps.data->num_patches;
      ps.stiffness = 1e3 * ps.data->stiffness_N_mm3; // N/mm^3 -> kg/(s^2 mm^2)
    }
    total_patches += JawTmjAnalytic::kRows; // room for the analytic joints' rows
    w->all.resize(total_patches);
    w->all_pair.resize(total_patches);
    w->all_patch.resize(total_patches);
    *out = w;
    return JAW_OK;
  } catch (const std::bad_alloc &) {
    destroy_all(w);
    return jaw_error_set(err, JAW_ERR_NOMEM, nullptr, -1, -1, "physics: out of memory");
  } catch (const std::exception &e) {
    destroy_all(w);
    return jaw_error_set(err, JAW_ERR_INTERNAL, nullptr, -1, -1, "physics: %s", e.what());
  } catch (...) {
    destroy_all(w);
    return jaw_error_set(err, JAW_ERR_INTERNAL, nullptr, -1, -1, "physics: unknown exception");
  }
}

extern "C" void jaw_world_destroy(jaw_world *w) { destroy_all(w); }

extern "C" void jaw_world_set_pretick(jaw_world *w, jaw_world_pretick_fn fn, void *user) {
  w->pretick = fn;
  w->pretick_user = user;
}

extern "C" jaw_status jaw_world_substep(jaw_world *w, double dt, jaw_error *err) {
  try {
    w->dt = dt;
    w->world->stepSimulation(dt, 0);
    // Read the contact forces back: per pair, per probe, per region (kg mm/s^2).
    const btVector3 com = w->body->getCenterOfMassPosition();
    std::memset(w->probe_force, 0, sizeof(w->probe_force));
    std::memset(w->region_force, 0, sizeof(w->region_force));
    btVector3 F[JAW_MAX_CONTACTS], M[JAW_MAX_CONTACTS];
    int active[JAW_MAX_CONTACTS];
    for (size_t pi = 0; pi < w->pairs.size(); ++pi) {
      F[pi] = M[pi] = btVector3(0, 0, 0);
      active[pi] = 0;
    }
    auto add = [&](int pi, int patch, const btVector3 &f, const btVector3 &at) {
      const jaw_contact_pair_data *pd = w->pairs[(size_t)pi].data;
      F[pi] += f;
      M[pi] += (at - com).cross(f);
      int probe = pd->patch_probe ? pd->patch_probe[patch] : -1;
      if (probe >= 0)
        for (int k = 0; k < 3; ++k)
          w->probe_force[probe][k] += f[k];
      int region = pd->patch_region ? pd->patch_region[patch] : -1;
      if (region >= 0)
        for (int k = 0; k < 3; ++k)
          w->region_force[region][k] += f[k];
    };
    if (w->implicit) {
      const btVector3 o = w->prev_T.getOrigin(); // the levers were taken at detection
      for (int i = 0; i < w->n_all; ++i) {
        const jaw_csolve_contact &cc = w->all[(size_t)i];
        if (!(cc.force > 0) || w->all_pair[(size_t)i] < 0) continue; // < 0: analytic TMJ rows
        btVector3 n(cc.n[0], cc.n[1], cc.n[2]);
        add(w->all_pair[(size_t)i], w->all_patch[(size_t)i], n * cc.force,
            o + btVector3(cc.r[0], cc.r[1], cc.r[2]));
        active[w->all_pair[(size_t)i]]++;
      }
    } else {
      for (size_t pi = 0; pi < w->pairs.size(); ++pi) {
        PairState &ps = w->pairs[pi];
        std::fill(ps.prev_impulse.begin(), ps.prev_impulse.end(), 0.0);
        int nm = (ps.used + kPointsPerManifold - 1) / kPointsPerManifold;
        for (int mi = 0; mi < nm; ++mi) {
          const btPersistentManifold *m = ps.manifolds[(size_t)mi];
          int np = m->getNumContacts();
          for (int k = 0; k < np; ++k) {
            const btManifoldPoint &cp = m->getContactPoint(k);
            double j = cp.getAppliedImpulse();
            btVector3 f = cp.m_normalWorldOnB * j +
                          cp.m_lateralFrictionDir1 * cp.m_appliedImpulseLateral1 +
                          cp.m_lateralFrictionDir2 * cp.m_appliedImpulseLateral2;
            if (j > 0) active[pi]++;
            ps.prev_impulse[(size_t)cp.m_index0] = j;
            add((int)pi, cp.m_index0, f / dt, cp.m_positionWorldOnA);
          }
        }
      }
    }
    for (size_t pi = 0; pi < w->pairs.size(); ++pi) {
      jaw_world_pair_result &res = w->results[pi];
      for (int k = 0; k < 3; ++k) {
        res.force_mN[k] = F[pi][k];
        res.torque_mN_mm[k] = M[pi][k];
      }
      res.active = active[pi];
    }
    if (w->tmj && w->implicit)
      w->tmj->readback(w->all.data(), w->all_pair.data(), w->n_all);
    else if (w->tmj)
      w->tmj->readback(dt, com);
    return JAW_OK;
  } catch (const std::exception &e) {
    return jaw_error_set(err, JAW_ERR_INTERNAL, nullptr, -1, -1, "physics: %s", e.what());
  } catch (...) {
    return jaw_error_set(err, JAW_ERR_INTERNAL, nullptr, -1, -1, "physics: unknown exception");
  }
}

extern "C" void jaw_world_get_state(const jaw_world *w, double pos[3], double quat[4],
                                    double vel[3], double omega[3]) {
  const btTransform &T = w->body->getWorldTransform();
  btQuaternion q = T.getRotation();
  for (int k = 0; k < 3; ++k) {
    pos[k] = T.getOrigin()[k];
    vel[k] = w->body->getLinearVelocity()[k];
    omega[k] = w->body->getAngularVelocity()[k];
  }
  quat[0] = q.w();
  quat[1] = q.x();
  quat[2] = q.y();
  quat[3] = q.z();
}

extern "C" void jaw_world_apply_force(jaw_world *w, const double force[3], const double rel[3]) {
  w->body->applyForce(btVector3(force[0], force[1], force[2]), btVector3(rel[0], rel[1], rel[2]));
  for (int k = 0; k < 3; ++k)
    w->applied[k] += force[k];
}

extern "C" void jaw_world_region_force(const jaw_world *w, int k, double force[3]) {
  for (int i = 0; i < 3; ++i)
    force[i] = w->region_force[k][i];
}

extern "C" void jaw_world_solver_stats(const jaw_world *w, int *iterations, int *active,
                                       long *unconverged) {
  *iterations = w->implicit ? w->stats.iterations : 0;
  *active = w->implicit ? w->stats.active : 0;
  *unconverged = w->unconverged;
}

extern "C" int jaw_world_contacts(const jaw_world *w, jaw_world_contact *out, int cap,
                                  int loaded_only) {
  int n = 0;
  auto put = [&](int pair, int patch, const btVector3 &p, const btVector3 &nrm, double depth,
                 double f) {
    if (loaded_only && !(f > 0)) return;
    if (n < cap) {
      jaw_world_contact &c = out[n];
      c.pair = pair;
      c.patch = patch;
      for (int k = 0; k < 3; ++k) {
        c.point[k] = p[k];
        c.normal[k] = nrm[k];
      }
      c.depth = depth;
      c.force = f;
    }
    n++;
  };
  if (w->implicit) {
    for (int i = 0; i < w->n_all; ++i) {
      const jaw_csolve_contact &cc = w->all[(size_t)i];
      if (w->all_pair[(size_t)i] < 0) continue; // an analytic TMJ's row: no mesh pair
      put(w->all_pair[(size_t)i], w->all_patch[(size_t)i],
          w->prev_T.getOrigin() + btVector3(cc.r[0], cc.r[1], cc.r[2]),
          btVector3(cc.n[0], cc.n[1], cc.n[2]), cc.depth, cc.force);
    }
  } else {
    for (size_t pi = 0; pi < w->pairs.size(); ++pi) {
      const PairState &ps = w->pairs[pi];
      int nm = (ps.used + kPointsPerManifold - 1) / kPointsPerManifold;
      for (int mi = 0; mi < nm; ++mi) {
        const btPersistentManifold *m = ps.manifolds[(size_t)mi];
        for (int k = 0; k < m->getNumContacts(); ++k) {
          const btManifoldPoint &cp = m->getContactPoint(k);
          put((int)pi, cp.m_index0, cp.m_positionWorldOnA, cp.m_normalWorldOnB, -cp.getDistance(),
              cp.getAppliedImpulse() / w->dt);
        }
      }
    }
  }
  return n;
}

extern "C" void jaw_world_applied_force(const jaw_world *w, double force[3]) {
  for (int k = 0; k < 3; ++k)
    force[k] = w->applied[k];
}

extern "C" const jaw_world_pair_result *jaw_world_pair_results(const jaw_world *w) {
  return w->results;
}

extern "C" void jaw_world_probe_force(const jaw_world *w, int k, double force[3]) {
  for (int i = 0; i < 3; ++i)
    force[i] = (k >= 0 && k < JAW_MAX_PROBES) ? w->probe_force[k][i] : 0.0;
}

extern "C" void jaw_world_last_timing(const jaw_world *w, double *detect_s, double *solve_s) {
  *detect_s = w->detect_s;
  *solve_s = w->solve_s;
}

extern "C" double jaw_world_last_pretick_seconds(const jaw_world *w) { return w->pretick_s; }

extern "C" const jaw_world_tmj_result *jaw_world_tmj_results(const jaw_world *w) {
  static const jaw_world_tmj_result none[2] = {};
  return w->tmj ? w->tmj->results() : none;
}
