/* First-order excitation -> activation dynamics (all muscle models):
 *   da/dt = (e - a) / tau,  tau = activation_time_s if e > a, else deactivation_time_s
 * integrated exactly over a step with e held constant:
 *   a(t + dt) = e + (a(t) - e) exp(-dt / tau)
 * so a moves monotonically toward e and never overshoots it; tau <= 0 is
 * instantaneous (a = e). Defaults 10 ms / 40 ms (see jaw_hill_params_default). */
#include <math.h>

#include "forces/activation.h"
#include "jawsim/muscle.h"

double jaw_activation_decay(double dt_s, double tau_s) {
  if (!(tau_s > 0.0) || !isfinite(tau_s)) return 0.0;
  return exp(-dt_s / tau_s);
}

/* Exact exponential update toward the excitation; no step (dt <= 0) keeps the activation,
 * clamped, unless the time constant is instantaneous. */
double jaw_activation_step(double a, double e, double dt_s, double tau_act_s, double tau_deact_s) {
  if (!(dt_s > 0.0)) {
    double ac = jaw_activation_clamp(a), ec = jaw_activation_clamp(e);
    double tau = ec > ac ? tau_act_s : tau_deact_s;
    return !(tau > 0.0) || !isfinite(tau) ? ec : ac;
  }
  return jaw_activation_advance(a, e, jaw_activation_decay(dt_s, tau_act_s),
                                jaw_activation_decay(dt_s, tau_deact_s));
}
