/* Bench helper: poses of the mandible recorded substep by substep from a real
 * simulation, with the shipped contact method's in-situ cost of each. */
#ifndef JAW_BENCH_POSE_RECORD_H
#define JAW_BENCH_POSE_RECORD_H

#include "jawsim/jawsim.h"

/* The pose at which one substep's contact detection runs. */
typedef struct bench_pose {
  double t_s;        /* simulated time at the start of the substep, s */
  double R[9];       /* model-frame pose of the mandible: x_world = R x + t (row-major) */
  double t_mm[3];    /* translation, mm */
  double insitu_s;   /* shipped contact phase (detection + solve) of this substep, wall s */
  int active[3];     /* contacts with positive impulse after it: tmj_left, tmj_right, occlusion */
  double force_N[3]; /* contact force magnitude after it, same order, N */
} bench_pose;

/* A whole recorded run. */
typedef struct bench_recording {
  int n;                     /* substeps (= poses) */
  bench_pose *poses;         /* n poses, in time order */
  double wall_s;             /* wall time of the run */
  double cpu_share;          /* CPU time / wall time of the run (< 1: machine contended) */
  double sim_s;              /* simulated time */
  double max_penetration_mm; /* deepest penetration seen */
  int failed;                /* 1 if the run stopped early (err was filled) */
} bench_recording;

/* Run `model` (compiled with one substep per step, so every step is a
 * substep) for up to `duration_s` (<= 0: the model's duration), recording
 * the pose before each substep and the in-situ contact timing. A numerical
 * failure ends the recording early (failed = 1, the poses so far are kept). */
jaw_status bench_record(const jaw_model *model, double duration_s, bench_recording *out,
                        jaw_error *err);
void bench_recording_free(bench_recording *r);

/* Choose up to `count` poses spread evenly over the substeps with t >= t_from
 * whose sum of active contacts over the kinds in kind_mask (bit k = kind k)
 * is at least 1. Writes indices to idx; returns how many. */
int bench_recording_sample(const bench_recording *r, double t_from, int kind_mask, int count,
                           int *idx);

#endif
