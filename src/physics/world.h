/* Private C interface to the Bullet adapter (world.cpp). Engine units:
 * mm, kg, s; forces in kg mm/s^2 (= mN); impulses in kg mm/s. */
#ifndef JAW_PHYSICS_WORLD_H
#define JAW_PHYSICS_WORLD_H

#include "jawsim/error.h"
#include "jawsim/tmj.h"
#include "model/contact_data.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct jaw_world jaw_world;

/* ---- Added (issue 4): analytic TMJ (tmj_analytic.cpp) ----
 * One joint: the condyle centre kept on or below `path` (path frame origin
 * at the rest centre, X along world +x, Z along world +z) by one unilateral
 * frictionless contact per substep, plus an optional medial wall. */
typedef struct jaw_world_tmj_def {
  int enabled;
  jaw_condylar_path_def path;
  double rest_mm[3];  /* condyle centre at rest, world (the path origin) */
  double local_mm[3]; /* condyle centre in the body's principal frame */
  int medial_wall;
  double medial_clearance_mm;
  double margin_mm; /* constraints are created below this gap */
  /* Implicit solver: each constraint is a one-sided spring, force k d + e_amp (e^(d / e_len)
   * - 1) at penetration d (csolve.h); Bullet's solver treats it as rigid. */
  double k_mN_mm;  /* linear stiffness, kg/s^2 (= mN/mm) */
  double e_amp_mN; /* exponential force scale, kg mm/s^2 (0: none) */
  double e_len_mm; /* exponential length, mm (> 0 when e_amp_mN > 0) */
} jaw_world_tmj_def;

typedef struct jaw_world_def {
  double mass_kg;
  double inertia_kg_mm2[3]; /* principal moments */
  double com_pos_mm[3];     /* initial centre-of-mass position, world */
  double com_quat[4];       /* initial principal-frame orientation (w, x, y, z) */
  double linear_damping, angular_damping;
  double gravity_mm_s2[3];
  int solver_iterations;
  double erp;
  int implicit_solver; /* 1: implicit elastic-foundation solve (csolve.h); 0: Bullet's SI solver */
  const jaw_contact_data *contacts;
  /* Sample points of each pair in the principal (body) frame, 3 per point. */
  const double *local_points[JAW_MAX_CONTACTS];
  jaw_world_tmj_def tmj[2]; /* Added (issue 4): analytic joints, [0] left, [1] right */
} jaw_world_def;

/* Contact totals of one pair after the last substep. */
typedef struct jaw_world_pair_result {
  double force_mN[3];        /* total on the moving body, world */
  double torque_mN_mm[3];    /* about the centre of mass, world */
  int points;                /* contact points created (gap below margin) */
  int active;                /* points with positive normal impulse */
  double max_penetration_mm; /* deepest sample point (>= 0) */
} jaw_world_pair_result;

typedef void (*jaw_world_pretick_fn)(void *user, double dt);

jaw_status jaw_world_create(const jaw_world_def *def, jaw_world **out, jaw_error *err);
void jaw_world_destroy(jaw_world *w);
/* Called inside each substep before contact detection (Bullet pre-tick). */
void jaw_world_set_pretick(jaw_world *w, jaw_world_pretick_fn fn, void *user);
/* One substep of dt seconds. */
jaw_status jaw_world_substep(jaw_world *w, double dt, jaw_error *err);
/* Centre-of-mass frame state (world): position mm, quaternion (w,x,y,z),
 * linear velocity mm/s, angular velocity rad/s. */
void jaw_world_get_state(const jaw_world *w, double pos[3], double quat[4], double vel[3],
                         double omega[3]);
/* Add a force (kg mm/s^2) at a point given relative to the centre of mass (mm, world axes). */
void jaw_world_apply_force(jaw_world *w, const double force[3], const double rel_point[3]);
const jaw_world_pair_result *jaw_world_pair_results(const jaw_world *w);
/* Force (kg mm/s^2, on the moving body, world) of force probe k after the last substep. */
void jaw_world_probe_force(const jaw_world *w, int k, double force[3]);
/* Seconds spent in contact detection and in the solver during the last substep. */
void jaw_world_last_timing(const jaw_world *w, double *detect_s, double *solve_s);
/* Seconds spent in the pre-tick callback (muscles) during the last substep. */
double jaw_world_last_pretick_seconds(const jaw_world *w);
/* Force (kg mm/s^2, on the moving body, world) of contact region k after the last substep. */
void jaw_world_region_force(const jaw_world *w, int k, double force[3]);
/* Newton iterations and loaded contacts of the last implicit solve (0 with Bullet's), and how
 * many implicit solves so far stopped at the iteration limit (their answer is still a
 * descent of the convex problem, but not exact). */
void jaw_world_solver_stats(const jaw_world *w, int *iterations, int *active, long *unconverged);
/* One contact point of the last substep (engine units). */
typedef struct jaw_world_contact {
  int pair, patch;  /* contact pair index, patch index in the pair's data */
  double point[3];  /* on the moving body at the start of the substep, world, mm */
  double normal[3]; /* unit, pushing the moving body, world */
  double depth;     /* penetration at the start of the substep (negative: a gap), mm */
  double force;     /* normal force, kg mm/s^2 (>= 0) */
} jaw_world_contact;
/* Copy up to `cap` contact points of the last substep (those with a positive force when
 * `loaded_only`); returns how many there were in all. Mesh pairs only: an analytic TMJ's
 * constraints are not listed (their force is in jaw_world_tmj_results). */
int jaw_world_contacts(const jaw_world *w, jaw_world_contact *out, int cap, int loaded_only);
/* Sum of the forces applied with jaw_world_apply_force in the last pre-tick (kg mm/s^2, world). */
void jaw_world_applied_force(const jaw_world *w, double force[3]);

/* ---- Added (issue 4): analytic TMJ results after the last substep ---- */
typedef struct jaw_world_tmj_result {
  double force_mN[3];     /* joint force on the mandible (path and wall), world */
  double torque_mN_mm[3]; /* about the centre of mass, world */
  int active;             /* constraints with positive normal impulse */
  double gap_mm;          /* signed path distance of the centre at detection (> 0: free) */
  double penetration_mm;  /* max(0, -gap) over the path and the wall */
  double normal[3];       /* path constraint normal at detection (into the free side), world */
} jaw_world_tmj_result;

/* Results of the two joints ([0] left, [1] right; zero when not analytic). */
const jaw_world_tmj_result *jaw_world_tmj_results(const jaw_world *w);

#ifdef __cplusplus
}
#endif
#endif
