/* Private: the PECK Hill model (ArtiSynth-type; stateless) as inline functions, so the
 * simulation's per-fibre loop evaluates it without calls; hill.c uses the same definitions.
 *   active  = max_force_N a fl(x), x = (L - tendon_ratio Lopt) / ((1 - tendon_ratio) Lopt)
 *   fl      = 0.5 (1 + cos(2 pi x)) for 0.5 < x < 1.5, else 0 (jaw_peck_window)
 *   passive = max_force_N passive_fraction clamp((L - Lopt) / (Lmax - Lopt), 0, 1)
 *   damping = damping_N_s_mm v
 * The two quotients are products with the reciprocal of the divisor, which depends on the
 * fibre alone, so a loop over fibres can store it (fibre_batch.h) and give the same bits.
 * Lengths mm, speeds mm/s, forces N. */
#ifndef JAW_FORCES_HILL_PECK_H
#define JAW_FORCES_HILL_PECK_H

#include <math.h>

#include "jawsim/muscle.h"

/* Normalised active window of the Peck curve (ArtiSynth minStretch/maxStretch). */
#define JAW_PECK_MIN_STRETCH 0.5
#define JAW_PECK_MAX_STRETCH 1.5
#define JAW_PECK_PI 3.14159265358979323846

/* Usable inputs: finite activation and speed, positive finite length. */
static inline int jaw_hill_usable(double activation, double length_mm, double speed_mm_s) {
  return isfinite(activation) && isfinite(length_mm) && length_mm > 0.0 && isfinite(speed_mm_s);
}

/* cos(t) for |t| < pi/2 from u = t^2 and its powers u2 = u^2, u4 = u^4, u8 = u^8: the Taylor
 * series to the 22nd power of t (truncation below 1e-19, within a few 1e-16 of libm's cos),
 * summed by Estrin's scheme (pairs of terms, then pairs of pairs) so that a loop over fibres
 * stays free of calls and of one long chain of roundings. The coefficients are (-1)^k / (2k)!
 * of u^k. A macro, so that the fibre lanes (fibre_lane.h) evaluate it on vectors too. */
#define JAW_PECK_COS_SERIES(u, u2, u4, u8)                                                         \
  (((1.0 + (-1.0 / 2.0) * (u)) + (1.0 / 24.0 + (-1.0 / 720.0) * (u)) * (u2)) +                     \
   ((1.0 / 40320.0 + (-1.0 / 3628800.0) * (u)) +                                                   \
    (1.0 / 479001600.0 + (-1.0 / 87178291200.0) * (u)) * (u2)) *                                   \
       (u4) +                                                                                      \
   ((1.0 / 20922789888000.0 + (-1.0 / 6402373705728000.0) * (u)) +                                 \
    (1.0 / 2432902008176640000.0 + (-1.0 / 1124000727777607680000.0) * (u)) * (u2)) *              \
       (u8))

/* The Peck window 0.5 (1 + cos(2 pi x)) = cos^2(pi (x - 1)) for 0.5 < x < 1.5, else 0. */
static inline double jaw_peck_window(double x) {
  double y = x - 1.0; /* exact for 0.5 <= x <= 2 */
  double t = JAW_PECK_PI * y, u = t * t, u2 = u * u, u4 = u2 * u2, u8 = u4 * u4;
  double c = JAW_PECK_COS_SERIES(u, u2, u4, u8);
  return ((y > JAW_PECK_MIN_STRETCH - 1.0) & (y < JAW_PECK_MAX_STRETCH - 1.0)) ? c * c : 0.0;
}

/* Active force-length factor fl in [0, 1]. */
static inline double jaw_peck_active_fl(const jaw_hill_params *p, double length_mm) {
  double lf0 = (1.0 - p->tendon_ratio) * p->opt_length_mm;
  if (!(lf0 > 0.0)) return 0.0;
  return jaw_peck_window((length_mm - p->tendon_ratio * p->opt_length_mm) * (1.0 / lf0));
}

/* Passive force, N: a linear ramp from opt_length to max_length, constant beyond. */
static inline double jaw_peck_passive_force(const jaw_hill_params *p, double length_mm) {
  double span = p->max_length_mm - p->opt_length_mm;
  if (!(span > 0.0)) return 0.0; /* invalid parameters: validation rejects them */
  double fp;
  if (length_mm <= p->opt_length_mm)
    fp = 0.0;
  else if (length_mm >= p->max_length_mm)
    fp = 1.0;
  else
    fp = (length_mm - p->opt_length_mm) * (1.0 / span);
  return p->max_force_N * p->passive_fraction * fp;
}

/* Total force, N (inputs already checked). */
static inline double jaw_peck_force(const jaw_hill_params *p, double activation, double length_mm,
                                    double speed_mm_s) {
  double active = p->max_force_N * activation * jaw_peck_active_fl(p, length_mm);
  return active + jaw_peck_passive_force(p, length_mm) + p->damping_N_s_mm * speed_mm_s;
}

/* jaw_hill_step, with PECK fibres evaluated inline (the same values and state updates). */
static inline double jaw_hill_step_inline(const jaw_hill_params *p, jaw_hill_state *s,
                                          double activation, double length_mm, double speed_mm_s,
                                          double dt_s) {
  if (p->kind != JAW_HILL_KIND_PECK || !s->initialised || !isfinite(dt_s) || dt_s < 0.0)
    return jaw_hill_step(p, s, activation, length_mm, speed_mm_s, dt_s);
  if (!jaw_hill_usable(activation, length_mm, speed_mm_s)) return 0.0;
  double end = length_mm + speed_mm_s * dt_s;
  if (!(end > 0.0)) end = 1e-9 * length_mm;
  double F = jaw_peck_force(p, activation, length_mm, speed_mm_s);
  s->tension_N = F;
  s->prev_length_mm = end;
  return F;
}

#endif
