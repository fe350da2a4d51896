/* First-order excitation -> activation dynamics (all muscle models):
 *   da/dt = (e - a) / tau,  tau = activation_time_s if e > a, else deactivation_time_s
 * integrated exactly over a step with e held constant:
 *   a(t + dt) = e + (a(t) - e) exp(-dt / tau)
 * so a moves monotonically toward e and never overshoots it; tau <= 0 is
 * instantaneous (a = e). Defaults 10 ms / 40 ms (see jaw_hill_params_default). */
#include <math.h>

#include "forces/activation.h"
#include "jawsim/muscle.h"

/* Clamp to [0, 1]; NaN -> 0. */
static double unit_clamp(double x) { return x > 0.0 ? (x < 1.0 ? x : 1.0) : 0.0; }

/* Exact exponential update toward the excitation. */
double jaw_activation_step(double a, double e, double dt_s, double tau_act_s, double tau_deact_s) {
  a = unit_clamp(a);
  e = unit_clamp(e);
  double tau = e > a ? tau_act_s : tau_deact_s;
  if (!(tau > 0.0) || !isfinite(tau)) return e;
  if (!(dt_s > 0.0)) return a;
  return e + (a - e) * exp(-dt_s / tau);
}

double jaw_activation_decay(double dt_s, double tau_s) {
  if (!(tau_s > 0.0) || !isfinite(tau_s)) return 0.0;
  return exp(-dt_s / tau_s);
}
