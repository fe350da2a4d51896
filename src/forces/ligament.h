/* Private: the tension-only ligament force law: slack length, linear stiffness with an
 * optional quadratic toe region (Blankevoort et al. 1991 form), and damping that acts only
 * while the ligament is taut. Pure inline functions: the simulation evaluates them for every
 * ligament every substep. */
#ifndef JAW_FORCES_LIGAMENT_H
#define JAW_FORCES_LIGAMENT_H

#include <math.h>

/* Resolved parameters of one ligament (see jaw_ligament_def in model.h). */
typedef struct jaw_ligament_params {
  double slack_mm;       /* slack length L0, mm (> 0) */
  double stiffness_N_mm; /* slope k of the linear region, N/mm (>= 0) */
  double toe_mm;         /* stretch where the quadratic toe region ends, mm (>= 0) */
  double damping_N_s_mm; /* damping c while taut, N s/mm (>= 0) */
} jaw_ligament_params;

/* Elastic tension (N) at stretch e = L - L0 (mm): 0 for e <= 0,
 * k e^2 / (2 toe) in the toe region, k (e - toe / 2) beyond (C1 at the joint). */
static inline double jaw_ligament_elastic_N(const jaw_ligament_params *p, double stretch_mm) {
  if (!(stretch_mm > 0.0)) return 0.0;
  double k = p->stiffness_N_mm, toe = p->toe_mm;
  /* toe region: stiffness rises linearly from 0 to k over [0, toe] */
  if (toe > 0.0 && stretch_mm < toe) return k * stretch_mm * stretch_mm / (2.0 * toe);
  return k * (stretch_mm - 0.5 * toe);
}

/* Total tension (N) at path length L (mm) and lengthening speed v (mm/s):
 * 0 while slack (L <= L0); otherwise elastic + c v, clamped at >= 0.
 * Non-finite inputs give 0. */
static inline double jaw_ligament_tension_N(const jaw_ligament_params *p, double length_mm,
                                            double speed_mm_s) {
  if (!isfinite(length_mm) || !isfinite(speed_mm_s)) return 0.0;
  double e = length_mm - p->slack_mm;
  if (!(e > 0.0)) return 0.0;
  /* damping only while taut; a ligament never pushes */
  double f = jaw_ligament_elastic_N(p, e) + p->damping_N_s_mm * speed_mm_s;
  return f > 0.0 ? f : 0.0;
}

/* Strain (L - L0) / L0 (dimensionless, negative while slack). */
static inline double jaw_ligament_strain(const jaw_ligament_params *p, double length_mm) {
  return p->slack_mm > 0.0 ? (length_mm - p->slack_mm) / p->slack_mm : 0.0;
}

#endif
