/* Bench helper: the contact methods bench_contact compares, their per-pose
 * measurements and the summaries it prints and writes. */
#ifndef JAW_BENCH_CONTACT_METHODS_H
#define JAW_BENCH_CONTACT_METHODS_H

#include <stdio.h>

#include "stats.h"

/* The methods, in report order. */
typedef enum bench_method {
  BENCH_SHIPPED_PHASE = 0, /* shipped, in the simulation: detection + solve of the substep */
  BENCH_SHIPPED_DETECT,    /* shipped, replayed at the pose: detection only */
  BENCH_SHIPPED_SOLVE,     /* shipped, replayed at the pose: solve only (no warm start) */
  BENCH_GIMPACT_BVH,       /* Bullet btGImpactMeshShape vs static btBvhTriangleMeshShape */
  BENCH_GIMPACT_GIMPACT,   /* Bullet btGImpactMeshShape vs btGImpactMeshShape */
  BENCH_FCL,               /* FCL OBBRSS BVHModel all-pairs collide with contacts */
  BENCH_METHODS
} bench_method;

/* Short name ("shipped_phase", "gimpact_bvh", ...). */
const char *bench_method_name(int m);

/* One method at one pose: wall time summed over the contact pairs (median
 * of the repetitions) and the contacts it produced; us < 0 if not timed. */
typedef struct bench_sample {
  double us;
  int contacts; /* generated (shipped phase: active after the solve) */
  int kept;     /* kept for the solver (GImpact: manifold points; others = contacts) */
} bench_sample;

/* Summary of one method over the poses it was timed on, with ratios to the
 * shipped method on exactly those poses. */
typedef struct bench_summary {
  bench_stats t;          /* microseconds */
  double ratio_detect[3]; /* mean, p50, p95 over shipped detection */
  double ratio_phase[3];  /* mean, p50, p95 over the shipped contact phase */
  double contacts_mean, kept_mean;
  double contacts_poses_frac; /* fraction of timed poses with at least one contact */
} bench_summary;

/* Summarise method m over n poses of samples[pose * BENCH_METHODS + method]. */
bench_summary bench_summarise(const bench_sample *samples, int n, int m);

/* Print the table header and one row of a summary (note may be ""). */
void bench_print_header(FILE *f);
void bench_print_row(FILE *f, int m, int poses_total, const bench_summary *s, const char *note);

#endif
