/* Private: the activation update of activation.c split for a fixed step. The simulation's
 * substep is fixed, so each muscle's decay factor over it is computed once; the update is
 * then jaw_activation_step's result without an exp per muscle and substep
 * (jaw_activation_step is built from these). */
#ifndef JAW_FORCES_ACTIVATION_H
#define JAW_FORCES_ACTIVATION_H

/* exp(-dt / tau) for a step dt_s > 0 s with time constant tau_s; 0 when tau_s is not a
 * positive finite time (instantaneous). */
double jaw_activation_decay(double dt_s, double tau_s);

/* Clamp to [0, 1]; NaN -> 0. */
static inline double jaw_activation_clamp(double x) { return x > 0.0 ? (x < 1.0 ? x : 1.0) : 0.0; }

/* Activation after the step toward excitation e from a (both clamped to [0, 1], NaN -> 0),
 * with the decays toward a higher (decay_act) and a lower (decay_deact) excitation:
 * e + (a - e) decay, the value jaw_activation_step gives for the same step. */
static inline double jaw_activation_advance(double a, double e, double decay_act,
                                            double decay_deact) {
  a = jaw_activation_clamp(a);
  e = jaw_activation_clamp(e);
  double d = e > a ? decay_act : decay_deact;
  return d == 0.0 ? e : e + (a - e) * d;
}

#endif
