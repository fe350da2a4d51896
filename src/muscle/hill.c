/* Peck / ArtiSynth-type Hill muscle: force from activation, length and speed.
 *
 * Formulation (follows artisynth_core PeckAxialMuscle.computeF and the
 * constants minStretch = 0.5, maxStretch = 1.5 of AxialMuscleMaterial,
 * src/artisynth/core/materials/{PeckAxialMuscle,AxialMuscleMaterial}.java;
 * Peck, Langenbach, Hannam 2000, J. Biomech. 33:1209):
 *
 *   l     muscle-tendon length (mm), v = dl/dt (mm/s, lengthening > 0)
 *   lt  = tendon_ratio * opt_length                 tendon length (mm)
 *   lf0 = (1 - tendon_ratio) * opt_length           optimal fibre length (mm)
 *   x   = (l - lt) / lf0                            normalised fibre length
 *   fl  = 0.5 (1 + cos(2 pi x))   for 0.5 < x < 1.5, else 0      (1 at x = 1)
 *   fp  = 0                                for l <= opt_length
 *       = (l - opt_length) / (max_length - opt_length)   between
 *       = 1                                for l >= max_length
 *   F   = Fmax (a fl + passive_fraction fp) + damping v          (N)
 *
 * Notes: max_length only shapes the passive ramp (it is where the passive
 * force reaches passive_fraction * Fmax); the active window is fixed at
 * 0.5 .. 1.5 optimal fibre lengths. ArtiSynth works in mm/kg/s, i.e. mN,
 * and multiplies by forceScaling = 1000; here Fmax is in N and the damping
 * in N/(mm/s), so the scaling is 1. fl and fp are continuous in l. */
#include <math.h>

#include "jawsim/muscle.h"

/* Normalised active window of the Peck curve (ArtiSynth minStretch/maxStretch). */
#define JAW_PECK_MIN_STRETCH 0.5
#define JAW_PECK_MAX_STRETCH 1.5
#define JAW_PECK_PI 3.14159265358979323846

/* Defaults: ArtiSynth jaw model passive fraction and damping. */
jaw_hill_params jaw_hill_params_default(void) {
  jaw_hill_params p;
  p.kind = JAW_HILL_PECK;
  p.max_force_N = 0.0;
  p.opt_length_mm = 0.0;
  p.max_length_mm = 0.0;
  p.tendon_ratio = 0.0;
  p.passive_fraction = 0.015;
  p.damping_N_s_mm = 1e-5;
  return p;
}

/* Active force-length factor fl in [0,1]; 0 for unusable lengths or parameters. */
double jaw_hill_active_fl(const jaw_hill_params *p, double length_mm) {
  if (!p || !isfinite(length_mm) || length_mm <= 0.0) return 0.0;
  double lf0 = (1.0 - p->tendon_ratio) * p->opt_length_mm;
  if (!(lf0 > 0.0)) return 0.0;
  double x = (length_mm - p->tendon_ratio * p->opt_length_mm) / lf0;
  if (!(x > JAW_PECK_MIN_STRETCH && x < JAW_PECK_MAX_STRETCH)) return 0.0;
  return 0.5 * (1.0 + cos(2.0 * JAW_PECK_PI * x));
}

/* Passive force (N): linear ramp from opt_length to max_length, constant beyond. */
double jaw_hill_passive_force(const jaw_hill_params *p, double length_mm) {
  if (!p || !isfinite(length_mm) || length_mm <= 0.0) return 0.0;
  double span = p->max_length_mm - p->opt_length_mm;
  if (!(span > 0.0)) return 0.0; /* invalid parameters: validation rejects them */
  double fp;
  if (length_mm <= p->opt_length_mm)
    fp = 0.0;
  else if (length_mm >= p->max_length_mm)
    fp = 1.0;
  else
    fp = (length_mm - p->opt_length_mm) / span;
  return p->max_force_N * p->passive_fraction * fp;
}

/* Total force (N): active + passive + damping; 0 for unusable inputs. */
double jaw_hill_force(const jaw_hill_params *p, double activation, double length_mm,
                      double speed_mm_s) {
  if (!p || !isfinite(length_mm) || length_mm <= 0.0) return 0.0;
  if (!isfinite(activation) || !isfinite(speed_mm_s)) return 0.0;
  double active = p->max_force_N * activation * jaw_hill_active_fl(p, length_mm);
  return active + jaw_hill_passive_force(p, length_mm) + p->damping_N_s_mm * speed_mm_s;
}
