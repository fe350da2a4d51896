/* jawsim: Hill-type muscle models (pure functions, no physics engine),
 * fibre placement along curves, activation programs.
 * Units: lengths mm, speeds mm/s, forces N, times s. Tension is positive. */
#ifndef JAWSIM_MUSCLE_H
#define JAWSIM_MUSCLE_H

#ifdef __cplusplus
extern "C" {
#endif

/* Muscle model family. Issue-2 scope ships PECK; others come later. */
typedef enum jaw_hill_kind { JAW_HILL_PECK = 0 } jaw_hill_kind;

/* Parameters of a Hill-type muscle (whole muscle; fibres share them). */
typedef struct jaw_hill_params {
  jaw_hill_kind kind;
  double max_force_N;   /* maximum isometric force */
  double opt_length_mm; /* optimal (whole muscle-tendon) length */
  double max_length_mm; /* length where the passive force reaches passive_fraction x max force */
  double tendon_ratio;  /* tendon length / total length at rest (0..1) */
  double
      passive_fraction; /* passive force at max_length as a fraction of max force (default 0.015) */
  double damping_N_s_mm; /* damping force per lengthening speed, N/(mm/s) (default 0.00001) */
} jaw_hill_params;

jaw_hill_params jaw_hill_params_default(void);

/* Peck/ArtiSynth-type muscle force (N, >= 0 except damping may be negative),
 * as in ArtiSynth's PeckAxialMuscle.computeF (see src/muscle/hill.c):
 *   F  = Fmax (a fl(l) + passive_fraction fp(l)) + damping_N_s_mm v
 *   x  = (l - lt) / lf0, lt = tendon_ratio opt_length (mm),
 *        lf0 = (1 - tendon_ratio) opt_length (optimal fibre length, mm)
 *   fl = 0.5 (1 + cos(2 pi x)) for 0.5 < x < 1.5, else 0 (fl = 1 at l = opt_length)
 *   fp = clamp((l - opt_length) / (max_length - opt_length), 0, 1)
 * (so max_length shapes only the passive ramp; the active window is fixed).
 * `activation` a is used as given (0..1 expected), `length_mm` l is the
 * muscle-tendon length, `speed_mm_s` v its rate (lengthening > 0). Returns 0
 * when the length is <= 0 or any input is not finite. Continuous in l. */
double jaw_hill_force(const jaw_hill_params *p, double activation, double length_mm,
                      double speed_mm_s);
/* The parts, for probes and tests: active force-length factor (0..1) and passive force (N). */
double jaw_hill_active_fl(const jaw_hill_params *p, double length_mm);
double jaw_hill_passive_force(const jaw_hill_params *p, double length_mm);

/* Place `n` fibres along two curves by arc length. The i-th fibre pairs the
 * point at arc-length fraction (i + 0.5)/n of the origin curve with the point
 * at the same fraction of the insertion curve. A one-point curve gives that
 * point for every fibre. `kind` 0 = polyline, 1 = Catmull-Rom through the points.
 * Outputs 3*n doubles each. */
void jaw_curve_sample_by_arclength(int kind, int num_points, const double (*points)[3], int n,
                                   double *out);

/* Evaluate a clamped uniform B-spline of degree `degree` with `n` scalar
 * control values over parameter u in [0,1]. */
double jaw_bspline_eval(int degree, int n, const double *control, double u);

#ifdef __cplusplus
}
#endif
#endif
