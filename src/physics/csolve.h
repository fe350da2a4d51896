/* Implicit contact solve of one rigid body against fixed geometry (private).
 *
 * Every contact is a one-sided spring-damper along its normal (an elastic foundation: the
 * force of a patch is its stiffness times its penetration), integrated by backward Euler
 * over the substep together with the body's velocity. With n the unit normal pushing the
 * body, r the lever from the centre of mass, u = n . (v + w x r) the separating speed at
 * the end of the substep, d the penetration at its start, k the stiffness and c the damping:
 *   F = max(0, k (d - h u) - c u)      (force at the end of the substep)
 *   M (V - V0) = h sum J^T F,          J = [n, r x n],  V = (v, w)
 * The velocity change is the unique minimiser of the convex function
 *   Phi(dV) = 1/2 dV^T M dV + sum h / (2 a) max(0, k d - a J (V0 + dV))^2,  a = h k + c,
 * found by Newton's method (6 x 6 systems, exact line search on the piecewise quadratic).
 * Cost: O(contacts) per iteration, a few iterations per substep; no allocation.
 * Units: the caller's (here kg, mm, s; forces kg mm/s^2). */
#ifndef JAW_PHYSICS_CSOLVE_H
#define JAW_PHYSICS_CSOLVE_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct jaw_csolve_contact {
  double r[3];  /* contact point minus the centre of mass, world */
  double n[3];  /* unit normal, pushing the body out of the fixed solid, world */
  double depth; /* penetration at the start of the substep (negative: a gap) */
  double k;     /* stiffness (force per length) */
  double c;     /* damping (force per speed), acts only while the force is positive */
  double force; /* out: normal force at the end of the substep (>= 0) */
} jaw_csolve_contact;

typedef struct jaw_csolve_body {
  double mass;       /* > 0 */
  double inertia[9]; /* world inertia tensor about the centre of mass, row-major, SPD */
  double v[3], w[3]; /* velocity before contact (external forces already applied) */
} jaw_csolve_body;

typedef struct jaw_csolve_stats {
  int iterations; /* Newton iterations used */
  int active;     /* contacts with a positive force */
  double grad;    /* final gradient norm relative to the largest contact impulse */
} jaw_csolve_stats;

/* Solve for the velocity change (dv, dw) of the substep h; fills each contact's force.
 * Returns 0, or -1 if the iteration did not converge in max_iter (the last iterate is
 * still returned and is a descent from the start). */
int jaw_csolve(const jaw_csolve_body *b, jaw_csolve_contact *c, int n, double h, int max_iter,
               double dv[3], double dw[3], jaw_csolve_stats *stats);

#ifdef __cplusplus
}
#endif
#endif
