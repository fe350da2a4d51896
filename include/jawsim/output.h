/* jawsim: running a model to result files (CSV, JSON summary), strength sweeps, contact
 * pressure maps and plots.
 *
 * Contents: progress reports; runs and their summary; strength sweeps; articulation runs;
 * pressure maps; plots. */
#ifndef JAWSIM_OUTPUT_H
#define JAWSIM_OUTPUT_H

#include <signal.h>

#include "articulate.h"
#include "error.h"
#include "export.h"
#include "model.h"
#include "proximity.h"
#include "sim.h"

JAW_API_BEGIN
#ifdef __cplusplus
extern "C" {
#endif

/* ---- progress reports ---- */

/* What a progress report counts. */
typedef enum jaw_progress_unit {
  JAW_PROGRESS_UNIT_SECONDS = 0, /* simulated time of one run, s (jaw_run) */
  JAW_PROGRESS_UNIT_RUNS,        /* finished runs of a sweep (jaw_sweep_strength) */
  JAW_PROGRESS_UNIT_POSES,       /* poses checked of a motion (jaw_articulate_run) */
  JAW_PROGRESS_UNIT_COUNT
} jaw_progress_unit;

/* Progress report: `done` of `total`, both in `unit`, after `wall_s` seconds of wall time since
 * the start. jaw_run reports about every 1 % of its simulated time and at the end; a sweep
 * after each run. */
typedef void (*jaw_progress_fn)(void *user, double done, double total, jaw_progress_unit unit,
                                double wall_s);

/* ---- runs ---- */

/* How jaw_run runs a model. */
typedef struct jaw_run_def {
  const char *out_dir;      /* results directory (created if missing) */
  jaw_progress_fn progress; /* simulated seconds (JAW_PROGRESS_UNIT_SECONDS), may be NULL */
  void *progress_user;
  int write_files; /* 1 (default): write trace/muscles/contacts/summary */
  /* 1: the plots of jaw_plot_results (incisal_path.svg, forces.svg) and report.html
   * (jaw_report_write) are part of the result
   * set (default 0). The set is committed as a whole: out_dir holds either its previous
   * content or the complete new result, plots included, never a mix (README "Output") */
  int plots;
  /* may be NULL; when *cancel becomes non-zero (a signal handler may set it) the run stops
   * after its current step with JAW_STATUS_ERR_CANCELLED and writes nothing */
  const volatile sig_atomic_t *cancel;
  /* 1: contact_points.csv holds every contact point of every output step (time, pair,
   * region, point in mm, normal, depth in mm, force in N; what jawsim view shows); 0
   * (default): only at the model's contact.pressure_maps_s times */
  int points;
  /* 1: model.yaml, the model as run (every setting, included files merged, file paths
   * relative to out_dir), so that the result directory says what made it and jawsim view and
   * jawsim gltf can load it again; default 0 */
  int write_model;
} jaw_run_def;

/* No output directory, no progress report, files written, no per-step contact points, no
 * model.yaml. */
jaw_run_def jaw_run_def_default(void);

/* What a run measured (also written as summary.json). */
typedef struct jaw_run_summary {
  /* Largest inter-incisal opening, mm: the distance from the lower incisal point to the upper
   * one (landmark upper_incisal_point on a static body) in the sagittal (x-z) plane, as a
   * ruler between the incisal edges measures a mouth opening; a sideways shift does not count
   * (max_lateral_mm). NaN (null in summary.json) when the model has no upper incisal point. */
  double max_opening_mm;
  /* Largest distance of the lower incisal point from its start, mm (any direction). */
  double max_incisal_displacement_mm;
  double max_lateral_mm;             /* maximum |y| displacement of the incisal point, mm */
  double max_condyle_translation_mm; /* max displacement of either condyle landmark */
  double max_condyle_forward_mm;     /* max forward (x) translation of either condyle */
  double peak_tmj_force_left_N;
  double peak_tmj_force_right_N;
  double peak_occlusal_force_N;
  double peak_other_force_N; /* pairs of kind "other" (e.g. a bite-force probe) */
  int num_probes;
  double peak_probe_force_N[JAW_MAX_PROBES]; /* peak force magnitude of each force probe, N */
  double max_penetration_mm;                 /* deepest anywhere, any time */
  double final_incisal_offset_mm;            /* |incisal(end) - incisal(start)| */
  double final_occlusal_force_N;
  int final_occlusal_contacts;
  double sim_time_s;
  double wall_time_s;
  double real_time_factor; /* sim_time_s / wall_time_s */
  long substeps;
  jaw_warnings warnings;
  /* Force balance at the end of the run (jaw_sim_state.force_residual_N): |residual|, N, the
   * largest single reported force, N, and their ratio (at static equilibrium: ~0). */
  double final_force_residual_N;
  double final_largest_force_N;
  double final_force_balance;
  /* Contact regions (e.g. per tooth): peak and final force magnitude, N. */
  int num_regions;
  double peak_region_force_N[JAW_MAX_REGIONS];
  double final_region_force_N[JAW_MAX_REGIONS];
  /* Food boluses (model->def.boluses order). */
  int num_boluses;
  double peak_bolus_force_N[JAW_MAX_BOLUSES];       /* peak |force| on the mandible, N */
  double max_bolus_compression_mm[JAW_MAX_BOLUSES]; /* largest compression, mm */
  int bolus_collapses[JAW_MAX_BOLUSES];             /* times a collapsing bolus collapsed */
  int bolus_hits[JAW_MAX_BOLUSES];                  /* times the bolus went from off to on */
  /* The other dynamic bodies (jaw_model.dynamic[1 ..], e.g. a hyoid), in that order. */
  int num_other_bodies;
  double max_other_travel_mm[JAW_MAX_BODIES - 1];    /* largest move of its centre of mass, mm */
  double final_other_residual_N[JAW_MAX_BODIES - 1]; /* |its force balance| at the end, N */
  /* External loads (model->def.loads order). */
  int num_loads;
  double peak_load_force_N[JAW_MAX_LOADS];  /* peak |force| on the mandible, N */
  double final_load_force_N[JAW_MAX_LOADS]; /* |force| at the last substep, N */
} jaw_run_summary;

/* Run a model for its duration. Files are written to temporary names and
 * renamed only when the run completes; a failed run leaves none. */
jaw_status jaw_run(const jaw_model *model, const jaw_run_def *def, jaw_run_summary *summary,
                   jaw_error *err);

/* ---- strength sweeps ---- */

#define JAW_SWEEP_MAX_VALUES 64

/* Run a model once per strength factor of one muscle or group (its members'
 * max_force_N multiplied by the factor), as in the TMD studies of Jehn 2021 (Sec. 4.3).
 * Each run's files go to OUT_DIR/run_<k>/, one row per run to OUT_DIR/sweep.csv (factor,
 * the summary's key outcomes) and the outcomes against the factor to OUT_DIR/sweep.svg
 * (jaw_plot_sweep). */
typedef struct jaw_sweep_def {
  const char *target; /* muscle or group name */
  int num_factors;
  double factors[JAW_SWEEP_MAX_VALUES]; /* dimensionless, >= 0 (1 = as in the model) */
  const char *out_dir;
  jaw_progress_fn progress; /* after each run (JAW_PROGRESS_UNIT_RUNS), may be NULL */
  void *progress_user;
  const volatile sig_atomic_t *cancel; /* as jaw_run_def.cancel, for every run; may be NULL */
} jaw_sweep_def;

/* No target, no factors, no output directory, no progress report. */
jaw_sweep_def jaw_sweep_def_default(void);

/* `summaries` (may be NULL) gets num_factors entries. */
jaw_status jaw_sweep_strength(const jaw_model_def *def, const jaw_sweep_def *sweep,
                              jaw_run_summary *summaries, jaw_error *err);

/* ---- articulation runs ---- */

#define JAW_ARTIC_MAX_MAP_TIMES 8

/* How jaw_articulate_run checks a motion. */
typedef struct jaw_articulate_run_def {
  const char *out_dir;           /* results directory (created if missing; required) */
  jaw_articulate_def articulate; /* contact threshold, band, exact per-tooth gaps */
  int every;                     /* check every every-th pose (>= 1; default 1) */
  int points; /* 1: also contact_points.csv, every contact point of every checked pose */
  /* 1: proximity maps of the occlusion pair's two meshes (jawsim/proximity.h): each vertex's
   * distance to the antagonist within map_band_mm (default 1), its minimum over the motion
   * taken at every map_every-th checked pose (>= 1; default 10) and the maps at the first
   * checked pose at or after each of map_times_s */
  int maps;
  double map_band_mm;
  int map_every;
  int num_map_times; /* 0..JAW_ARTIC_MAX_MAP_TIMES */
  double map_times_s[JAW_ARTIC_MAX_MAP_TIMES];
  /* the program the motion was made from, written into articulator.json; may be NULL */
  const jaw_articulator_program *program;
  jaw_progress_fn progress; /* poses checked (JAW_PROGRESS_UNIT_POSES), about every 1 %; may
                               be NULL */
  void *progress_user;
  const volatile sig_atomic_t *cancel; /* as jaw_run_def.cancel; may be NULL */
} jaw_articulate_run_def;

/* No output directory, the default articulation, every pose, no program, no contact points,
 * no maps (band 1 mm, every 10th pose, no map times), no progress. */
jaw_articulate_run_def jaw_articulate_run_def_default(void);

/* What an articulation run found (also in its summary.json). */
typedef struct jaw_articulate_summary {
  int poses_checked;
  double duration_s;                   /* the motion's time span, s */
  double wall_s;                       /* time spent checking, s */
  double realtime_factor;              /* duration_s / wall_s */
  int events;                          /* contact events (interferences.csv rows) */
  int events_by_role[4];               /* indexed by jaw_artic_role */
  double first_contact_s;              /* jaw_articulate_get_first_contact, s (NAN: none) */
  int first_contact_region;            /* its region, or -1 */
  double min_gap_mm[JAW_MAX_CONTACTS]; /* each pair's smallest gap over the motion, mm */
  double min_gap_time_s[JAW_MAX_CONTACTS];
  int excursions;               /* excursions measured in articulator.json */
  jaw_proximity_summary map[2]; /* def.maps: the lower [0] and upper [1] minimum maps */
} jaw_articulate_summary;

/* Move the mandible of `model` along `motion` (no dynamics) and write, committed as one set
 * (jaw_run's result directory rules):
 *   poses.csv          the poses and the incisal and condyle points (trace.csv's columns:
 *                      jaw_motion_read_csv reads it back)
 *   gaps.csv           per checked pose: the phase, each pair's gap and penetration, each
 *                      tooth's gap, mm ("inf" beyond the query's reach)
 *   contact_points.csv (def.points) per checked pose every contact point: pair, tooth,
 *                      point on the mandible, normal, gap, area
 *   proximity_lower_min.ply, proximity_upper_min.ply (def.maps) each dentition at rest
 *                      coloured by its vertices' smallest distance to the other over the
 *                      motion; proximity_lower_<t>s.ply, proximity_upper_<t>s.ply posed at
 *                      each map time t; proximity_legend.svg, the colour scale
 *   interferences.csv  one contact event per row: times, lower and upper tooth, side,
 *                      working or balancing, phase, role (guiding, interfering, ...), depth
 *   articulator.json   the articulator values of each excursion (jaw_articulator_values)
 *                      and the program's settings when there is one
 *   summary.json       this summary, the model and the motion
 * JAW_STATUS_ERR_INVALID for a bad def, the articulation's and the query's errors,
 * JAW_STATUS_ERR_IO naming a file, JAW_STATUS_ERR_CANCELLED. On failure nothing is written. */
jaw_status jaw_articulate_run(const jaw_model *model, const jaw_motion *motion,
                              const jaw_articulate_run_def *def, jaw_articulate_summary *summary,
                              jaw_error *err);

/* ---- contact pressure maps ---- */

/* Write the moving mesh of contact pair `pair` (model def index), posed as in `sim` now
 * (world frame, mm), as a binary PLY with a per-vertex pressure_MPa property (N/mm^2,
 * from the pair's contact law at each vertex's penetration of the fixed mesh's distance
 * grid) and vertex colours on a scale from 0 (grey) through blue, cyan, green and yellow
 * to red at the map's largest pressure, written to *max_MPa (may be NULL). */
jaw_status jaw_pressure_map_write(const jaw_model *model, const jaw_sim *sim, int pair,
                                  const char *path, double *max_MPa, jaw_error *err);

/* ---- plots ---- */

/* Read DIR/trace.csv and DIR/contacts.csv (as written by jaw_run) and write
 * DIR/incisal_path.svg (sagittal x-z and frontal y-z paths of the incisal
 * point and both condyles, mm, equal axis scales, start marked) and
 * DIR/forces.svg (TMJ left/right and occlusal force magnitude vs time, N;
 * incisal opening vs time, mm). Written atomically (temp name + rename). */
jaw_status jaw_plot_results(const char *dir, jaw_error *err);

/* Write `svg_path`: the outcomes of a strength sweep against the swept factor (n runs,
 * factors[k] and summaries s[k]): the opening and incisal displacement (mm), the forward
 * condyle travel and lateral excursion (mm) and the peak TMJ, occlusal and other forces (N),
 * a dot per run. jaw_sweep_strength writes it as OUT_DIR/sweep.svg. Atomic. */
jaw_status jaw_plot_sweep(const char *svg_path, const char *target, int n, const double *factors,
                          const jaw_run_summary *s, jaw_error *err);

/* Write `svg_path`: an optimisation's history, the objective of each of n evaluations f[i]
 * (log10; values of 1e29 and more, failed runs, left out) and the best so far. jawsim
 * optimize writes it as DIR/history.svg. Atomic. */
jaw_status jaw_plot_history(const char *svg_path, const char *title, int n, const double *f,
                            jaw_error *err);

/* Write `svg_path`: a sweep's runs as scatter plots, each metric (rows, the first 4) against
 * each parameter (columns, the first 4), a dot per run: values[k * np + i] is parameter i of
 * run k, results[k * nm + j] metric j (NAN: a failed run, not drawn). jawsim sweep writes it
 * as DIR/sweep.svg. Atomic. */
jaw_status jaw_plot_study(const char *svg_path, const char *title, int np,
                          const char *const *params, int nm, const char *const *metrics, int n,
                          const double *values, const double *results, jaw_error *err);

/* Write DIR/report.html, one page a person reads in a browser: the warnings, the summary
 * (DIR/summary.json, every entry with its unit), the model's facts (bodies with their mass
 * and meshes with their triangle counts, muscles with their largest force, counts of
 * ligaments, contact pairs and regions), the plots of jaw_plot_results inlined, and links to
 * the viewer (view.html, jawsim view) and the result files. jaw_run writes it with the plots.
 * Atomic; JAW_STATUS_ERR_FORMAT naming summary.json when it cannot be read. */
jaw_status jaw_report_write(const jaw_model *model, const char *dir, jaw_error *err);

/* Read DIR/trace.csv of n (1..JAW_PLOT_MAX_COMPARE) results directories and
 * write `svg_path`: the sagittal (x-z) paths of the incisal point and of the
 * left condyle of every run, one colour per run, labelled labels[i] (NULL:
 * the directory), equal axis scales, mm; `title` on top (NULL: a default).
 * Written atomically. */
#define JAW_PLOT_MAX_COMPARE 4
jaw_status jaw_plot_compare(const char *svg_path, int n, const char *const *dirs,
                            const char *const *labels, const char *title, jaw_error *err);

#ifdef __cplusplus
}
#endif
JAW_API_END
#endif
