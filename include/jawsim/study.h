/* jawsim: studies of many runs of one model: parameter sweeps from a sweep file, run on local
 * worker processes.
 *
 * A sweep file (YAML) names a base model, the parameters to vary, each by a dotted path into
 * the model file, how to sample them, and the summary metrics to collect:
 *
 *   model: opening.yaml              # the base model, relative to the sweep file
 *   sampling: grid                   # grid | list | lhs
 *   samples: 20                      # lhs: how many runs
 *   seed: 1                          # lhs: the random stream (same seed, same samples)
 *   parameters:
 *     - {path: strength.openers, values: [0.25, 0.5, 1.0]}
 *     - {path: muscles.right_anterior_digastric.max_force_N, range: [20, 60], steps: 3}
 *   metrics: [max_opening_mm, max_condyle_forward_mm]
 *
 * A path's first word says where the value goes in the run's model file, which includes the
 * base model: muscles.<name>.<key...>, bodies.<name>.<key...> and ligaments.<name>.<key...>
 * become `overrides` of that entry (any key the model file takes there, nested keys joined by
 * dots: bodies.mandible.mass.mass_kg); any other path is a setting of that section
 * (simulation.duration_s, contact.rigid_stiffness_N_mm3, strength.<muscle or group>: a factor
 * multiplied onto the base's own strength entries, as the section appends). The model loader
 * checks every path and value, and its errors name the run's model file.
 *
 * Sampling: grid, every combination of the parameters' values (the first parameter varying
 * slowest); list, the k-th values of every parameter together (all the same count); lhs, a
 * Latin hypercube of `samples` points over the parameters' ranges ([lo, hi], each range cut
 * into `samples` equal strata and every stratum used once per parameter) from a SplitMix64
 * stream seeded by `seed`. A parameter gives its values as `values: [...]` or as `range:
 * [lo, hi]` with `steps: n` (n >= 2 values from lo to hi; grid and list) or alone (lhs).
 *
 * Metrics are keys of a run's summary.json (jaw_run_summary), nested ones joined by dots
 * (peak_region_force_N.36, force_balance.relative); default: max_opening_mm,
 * max_condyle_forward_mm, peak_tmj_force_left_N, peak_tmj_force_right_N,
 * peak_occlusal_force_N.
 *
 * Lengths mm, forces N, times s, as in the model file. */
#ifndef JAWSIM_STUDY_H
#define JAWSIM_STUDY_H

#include <signal.h>
#include <stdint.h>
#include <sys/types.h>

#include "error.h"
#include "export.h"
#include "model.h"
#include "output.h"

JAW_API_BEGIN
#ifdef __cplusplus
extern "C" {
#endif

#define JAW_STUDY_MAX_PARAMS 16   /* parameters of a sweep */
#define JAW_STUDY_MAX_VALUES 1000 /* values of one parameter */
#define JAW_STUDY_MAX_RUNS 100000 /* runs of a sweep */
#define JAW_STUDY_MAX_METRICS 32  /* metrics collected */
#define JAW_STUDY_PATH_LEN 128    /* a dotted path or a metric name, with its NUL */

/* How the parameters are sampled. */
typedef enum jaw_study_sampling {
  JAW_STUDY_SAMPLING_GRID = 0, /* every combination */
  JAW_STUDY_SAMPLING_LIST,     /* the k-th values together */
  JAW_STUDY_SAMPLING_LHS,      /* a Latin hypercube over the ranges */
  JAW_STUDY_SAMPLING_COUNT
} jaw_study_sampling;

/* One swept parameter. */
typedef struct jaw_study_param {
  char path[JAW_STUDY_PATH_LEN]; /* dotted path into the model file */
  int num_values;                /* values given or made from range and steps (0: lhs range) */
  double values[JAW_STUDY_MAX_VALUES]; /* in the unit of the model-file key */
  double lo, hi;                       /* range (lhs), in that unit */
  int line;                            /* 1-based line of the parameter in the sweep file */
} jaw_study_param;

/* A sweep as read from its file. Large (about 130 kB a parameter): allocate on the heap. */
typedef struct jaw_study_def {
  char source_file[JAW_PATH_LEN]; /* the sweep file */
  char model[JAW_PATH_LEN];       /* the base model file, absolute */
  jaw_study_sampling sampling;
  int samples;   /* lhs: runs (1..JAW_STUDY_MAX_RUNS) */
  uint64_t seed; /* lhs: the random stream */
  int num_params;
  jaw_study_param params[JAW_STUDY_MAX_PARAMS];
  int num_metrics;
  char metrics[JAW_STUDY_MAX_METRICS][JAW_STUDY_PATH_LEN];
} jaw_study_def;

/* No model, grid sampling, 0 samples, seed 1, no parameters, the default metrics. */
void jaw_study_def_init(jaw_study_def *def);

/* Read a sweep file. Errors name the file, line and column and the key
 * (JAW_STATUS_ERR_FORMAT: YAML syntax, an unknown key, a bad value, a list of values of
 * another length than the others', more runs than JAW_STUDY_MAX_RUNS; JAW_STATUS_ERR_IO). */
jaw_status jaw_study_load(const char *path, jaw_study_def *def, jaw_error *err);

/* How many runs the sweep has. */
int jaw_study_count(const jaw_study_def *def);

/* The parameter values of every run: table[k * num_params + i] is parameter i of run k
 * (0-based; jaw_study_count rows). JAW_STATUS_ERR_NOMEM (lhs needs a permutation). */
jaw_status jaw_study_samples(const jaw_study_def *def, double *table, jaw_error *err);

/* How a sweep is run. */
typedef struct jaw_study_run_def {
  const char *out_dir;      /* results directory (created if missing) */
  int workers;              /* worker processes, 1..256 (default 1) */
  jaw_progress_fn progress; /* finished runs (JAW_PROGRESS_UNIT_RUNS), may be NULL */
  void *progress_user;
  /* may be NULL; when *cancel becomes non-zero the workers are stopped, their unfinished
   * runs left to be redone, and the sweep returns JAW_STATUS_ERR_CANCELLED */
  const volatile sig_atomic_t *cancel;
} jaw_study_run_def;

/* One worker, no output directory, no progress report. */
jaw_study_run_def jaw_study_run_def_default(void);

/* What a sweep did. */
typedef struct jaw_study_summary {
  int runs;               /* runs of the sweep */
  int done;               /* run now */
  int skipped;            /* found finished in out_dir (an earlier, interrupted sweep) */
  int failed;             /* runs that failed (recorded with their error; the others go on) */
  double wall_s;          /* wall time of this call, s */
  double runs_per_minute; /* done / wall_s x 60 */
} jaw_study_summary;

/* Run every run of the sweep not yet finished in OUT_DIR, on `workers` processes forked from
 * this one after the base model is compiled once (jaw_model_compile_shared: each run borrows
 * its meshes and contact data). Writes:
 *   OUT_DIR/sweep.json       the sweep: parameters, sampling, every run's values; a rerun
 *                            into OUT_DIR must be of the same sweep
 *   OUT_DIR/runs/<id>/       each run: model.yaml (the base plus its values), the result
 *                            files of jaw_run and result.json (status, metrics, error, wall
 *                            time), which marks it finished; ids 1-based, zero-padded
 *   OUT_DIR/results.csv      one row per run in id order: id, the parameters, the metrics,
 *                            status (ok / failed), error, wall_s; every column but wall_s the
 *                            same bits whatever the number of workers
 * A failed run (bad parameter, a run that blows up, a worker killed) is recorded and the
 * sweep goes on; its status is still JAW_STATUS_OK. A run interrupted (the sweep killed or
 * cancelled) is redone by the next call. */
jaw_status jaw_study_run(const jaw_study_def *def, const jaw_study_run_def *run,
                         jaw_study_summary *summary, jaw_error *err);

/* ---- the pieces of a sweep, for other schedulers (jawsim sweep under mpirun) ---- */

/* A sweep ready to run into out_dir: its samples, the base model compiled once and, with
 * `primary` 1, out_dir/sweep.json checked or written (jaw_study_run's rules); a worker
 * process elsewhere (an MPI rank) passes 0 and only reads the sweep and the base model. */
typedef struct jaw_study_plan jaw_study_plan;
jaw_status jaw_study_plan_create(const jaw_study_def *def, const char *out_dir, int primary,
                                 jaw_study_plan **out, jaw_error *err);
void jaw_study_plan_destroy(jaw_study_plan *p);

/* Runs of the sweep. */
int jaw_study_plan_runs(const jaw_study_plan *p);

/* The runs not yet finished (no result.json), 0-based, ascending, into `runs` (may be NULL;
 * room for jaw_study_plan_runs); returns how many. */
int jaw_study_plan_todo(const jaw_study_plan *p, int *runs);

/* Run k: its model file and result files in out_dir/runs/<id>/; *result gets its
 * result.json text (free it), a failed run's too. JAW_STATUS_ERR_CANCELLED when *cancel
 * became non-zero (nothing to record: the run is redone later); another error when the
 * run's files cannot be written. */
jaw_status jaw_study_plan_run(const jaw_study_plan *p, int k, const volatile sig_atomic_t *cancel,
                              char **result, jaw_error *err);

/* Write run k's result.json (the text of jaw_study_plan_run, from this or another process),
 * which marks it finished; or record it as failed with `why` (a worker that died). */
jaw_status jaw_study_plan_record(const jaw_study_plan *p, int k, const char *result,
                                 jaw_error *err);
jaw_status jaw_study_plan_fail(const jaw_study_plan *p, int k, const char *why, jaw_error *err);

/* Run k in a worker process forked from this one (it runs, records and exits: 0 recorded, 2
 * cancelled, 1 its result could not be written); the pid, or -1 with errno. Then, with the
 * status waitpid gave for it: a worker that died or could not record is recorded as a failed
 * run; *finished_run is 1 when run k is finished (recorded), 0 when it was cancelled and is
 * left to be redone. */
pid_t jaw_study_plan_fork(const jaw_study_plan *p, int k, const volatile sig_atomic_t *cancel);
jaw_status jaw_study_plan_reap(const jaw_study_plan *p, int k, int wait_status,
                               const volatile sig_atomic_t *cancel, int *finished_run,
                               jaw_error *err);

/* results.csv from every run's result.json; *failed (may be NULL) gets the runs not ok. */
jaw_status jaw_study_plan_merge(const jaw_study_plan *p, int *failed, jaw_error *err);

/* ---- optimisation: fitting parameters to target metrics or a target trace ---- */

/* An optimisation file (YAML):
 *
 *   model: opening.yaml              # the base model, relative to this file
 *   algorithm: bobyqa                # bobyqa | cobyla | sbplx (local), crs2 | esch (global)
 *   parameters:
 *     - {path: strength.openers, start: 0.5, bounds: [0.05, 1.5]}
 *   targets:                         # summary.json metrics: value, and weight (default 1)
 *     - {metric: max_opening_mm, value: 28.0, weight: 1.0}
 *   trace:                           # and/or a target trace: RMS over columns of trace.csv
 *     file: target_trace.csv         # time_s and the columns, relative to this file
 *     columns: [opening_mm]
 *     weight: 1.0
 *   max_evaluations: 40
 *   x_tolerance: 1e-4                # relative change of the parameters that stops it
 *   f_tolerance: 1e-6                # change of the objective that stops it (its unit)
 *   seed: 1                          # the global algorithms' random stream
 *   starts: 1                        # independent starts (the first at `start`, the others
 *                                    # at Latin-hypercube points), one per worker at a time
 *
 * The objective is the weighted sum of squares of (metric - value) over the targets plus the
 * trace's weight times the square of the RMS difference between the run's trace.csv columns
 * (interpolated linearly at the target's times) and the target's; a run that fails counts
 * as 1e30. Parameters paths are a sweep file's (above). */
#define JAW_OPTIM_MAX_TARGETS 32
#define JAW_OPTIM_MAX_COLUMNS 16
#define JAW_OPTIM_MAX_STARTS 64

typedef enum jaw_optim_algorithm {
  JAW_OPTIM_BOBYQA = 0, /* NLopt LN_BOBYQA: quadratic models in a trust region (local) */
  JAW_OPTIM_COBYLA,     /* NLopt LN_COBYLA: linear approximations (local) */
  JAW_OPTIM_SBPLX,      /* NLopt LN_SBPLX: Nelder-Mead on subspaces (local) */
  JAW_OPTIM_CRS2,       /* NLopt GN_CRS2_LM: controlled random search (global) */
  JAW_OPTIM_ESCH,       /* NLopt GN_ESCH: an evolutionary strategy (global) */
  JAW_OPTIM_ALGORITHM_COUNT
} jaw_optim_algorithm;

typedef struct jaw_optim_target {
  char metric[JAW_STUDY_PATH_LEN]; /* a summary.json key, nested ones by dots */
  double value;                    /* its target, in its unit */
  double weight;                   /* 1/unit^2 (default 1) */
} jaw_optim_target;

/* An optimisation as read from its file. Large: allocate on the heap. */
typedef struct jaw_optim_def {
  char source_file[JAW_PATH_LEN];
  char model[JAW_PATH_LEN]; /* absolute */
  jaw_optim_algorithm algorithm;
  int num_params;
  char paths[JAW_STUDY_MAX_PARAMS][JAW_STUDY_PATH_LEN];
  double start[JAW_STUDY_MAX_PARAMS], lo[JAW_STUDY_MAX_PARAMS], hi[JAW_STUDY_MAX_PARAMS];
  int line[JAW_STUDY_MAX_PARAMS]; /* of each parameter in the file */
  int num_targets;
  jaw_optim_target targets[JAW_OPTIM_MAX_TARGETS];
  char trace_file[JAW_PATH_LEN]; /* "" none; absolute */
  int num_columns;
  char columns[JAW_OPTIM_MAX_COLUMNS][JAW_STUDY_PATH_LEN];
  double trace_weight; /* 1/mm^2 for mm columns (default 1) */
  int max_evaluations; /* per start, 1..100000 (default 50) */
  double x_tolerance;  /* default 1e-4 */
  double f_tolerance;  /* default 0: off */
  uint64_t seed;       /* default 1 */
  int starts;          /* 1..JAW_OPTIM_MAX_STARTS (default 1) */
} jaw_optim_def;

/* Read an optimisation file; errors as jaw_study_load's. */
jaw_status jaw_optim_load(const char *path, jaw_optim_def *def, jaw_error *err);

typedef struct jaw_optim_run_def {
  const char *out_dir;
  int workers; /* worker processes for the starts, 1..256 (default 1) */
  /* one start: its evaluations (JAW_PROGRESS_UNIT_RUNS) of max_evaluations after each;
   * several: the starts finished of all */
  jaw_progress_fn progress;
  void *progress_user;
  const volatile sig_atomic_t *cancel;
} jaw_optim_run_def;

jaw_optim_run_def jaw_optim_run_def_default(void);

typedef struct jaw_optim_summary {
  int evaluations;                   /* runs, over every start */
  int failed;                        /* of them, failed runs */
  int best_start, best_evaluation;   /* where the best was found (1-based) */
  double best_f;                     /* the objective there */
  double best[JAW_STUDY_MAX_PARAMS]; /* the parameters there */
  double start_f;                    /* the objective at the first start */
  int nlopt_result;                  /* NLopt's return code of the best start (> 0: success) */
  double wall_s;
} jaw_optim_summary;

/* Minimise the objective from every start (on `workers` forked processes, the base model
 * compiled once before) and write into out_dir:
 *   evals/<start>/<n>/     every evaluation's run (its model file, results)
 *   evaluations.csv        one row per evaluation: start, n, the parameters, the objective,
 *                          each target metric, status, error, wall_s
 *   best.yaml              the base model with the best parameters (jawsim run takes it)
 *   optimize.json          the algorithm, the best parameters and objective, per start its
 *                          best, evaluations and NLopt's result
 *   history.svg            the objective of every evaluation and the best so far */
jaw_status jaw_optim_run(const jaw_optim_def *def, const jaw_optim_run_def *run,
                         jaw_optim_summary *summary, jaw_error *err);

/* The pieces of jaw_optim_run, for other schedulers (jawsim optimize under mpirun): the
 * starts and the base model compiled once; start s (1-based) run here, its runs under
 * out_dir/evals/<s>/ and *result its outcome (its rows of evaluations.csv and its best, a
 * text to free); that outcome written into out_dir/evals/<s>/ from whichever process ran it;
 * a start forked into a worker process (exit 0 recorded, 2 cancelled, 1 failed) and its
 * worker's wait status read; and the
 * merge of every start into evaluations.csv, best.yaml, optimize.json and history.svg. */
typedef struct jaw_optim_plan jaw_optim_plan;
jaw_status jaw_optim_plan_create(const jaw_optim_def *def, const char *out_dir,
                                 jaw_optim_plan **out, jaw_error *err);
void jaw_optim_plan_destroy(jaw_optim_plan *p);
int jaw_optim_plan_starts(const jaw_optim_plan *p);
jaw_status jaw_optim_plan_run(const jaw_optim_plan *p, int s, const volatile sig_atomic_t *cancel,
                              jaw_progress_fn progress, void *progress_user, char **result,
                              jaw_error *err);
jaw_status jaw_optim_plan_record(const jaw_optim_plan *p, int s, const char *result,
                                 jaw_error *err);
pid_t jaw_optim_plan_fork(const jaw_optim_plan *p, int s, const volatile sig_atomic_t *cancel);
/* The wait status of start s's worker: *finished 1 when it recorded the start, 0 when it was
 * cancelled; a worker that failed is an error (JAW_STATUS_ERR_IO naming the start). */
jaw_status jaw_optim_plan_reap(const jaw_optim_plan *p, int s, int wait_status,
                               const volatile sig_atomic_t *cancel, int *finished, jaw_error *err);
jaw_status jaw_optim_plan_merge(const jaw_optim_plan *p, jaw_optim_summary *summary,
                                jaw_error *err);

#ifdef __cplusplus
}
#endif
JAW_API_END
#endif
