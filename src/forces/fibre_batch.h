/* Private: straight PECK fibres from a fixed point to a point on the moving body, evaluated a
 * run at a time (a run: up to JAW_FIBRE_BATCH_RUN fibres of one muscle). The model stores a
 * run as one block, its muscle's parameters then one array per quantity, and the runs one
 * after another, so a substep reads the fibres as a single stream and the per-fibre loop has
 * no branches or calls: several fibres go side by side (fibre_lane.h, written once for one
 * fibre and for a vector of four). Each fibre's length, lengthening speed, tension and pull
 * are the operations of the one-fibre path of the simulation (sim_forces.c) in the same
 * order, with the PECK curve of hill_peck.h, so the two give the same bits; a run's pulls
 * are summed as a fixed tree (jaw_fibre_batch_sum8) and then added to the running sums, the
 * same additions whatever the instruction set. PECK has no state:
 * nothing of jaw_hill_state is read or advanced here.
 * Lengths mm, speeds mm/s, forces N (the pull: engine units, mN). */
#ifndef JAW_FORCES_FIBRE_BATCH_H
#define JAW_FORCES_FIBRE_BATCH_H

#include <stddef.h>

#include "jawsim/muscle.h"

/* Fibres per run at most: a muscle with more takes several runs. */
#define JAW_FIBRE_BATCH_RUN 8

/* The runs, fixed after the model is compiled. */
typedef struct jaw_fibre_batch {
  int num_runs;
  int *run_n;         /* fibres of each run, 1 .. JAW_FIBRE_BATCH_RUN */
  int *run_muscle;    /* the muscle (caller's index) each run belongs to */
  size_t *run_offset; /* where each run's block starts in mem, doubles */
  double *mem;        /* the blocks (one allocation with the three arrays above) */
} jaw_fibre_batch;

/* Pose of the moving body's principal frame: rotation R (row-major), centre of mass p (mm),
 * velocity v (mm/s), angular velocity w (rad/s), all world. */
typedef struct jaw_fibre_batch_pose {
  double R[9], p[3], v[3], w[3];
} jaw_fibre_batch_pose;

/* Running sums the runs add to, run by run: the wrench on the moving body (engine
 * units: force mN, torque about the centre of mass kg mm^2/s^2, world) and the reaction on
 * the fixed bodies (mN). */
typedef struct jaw_fibre_batch_sums {
  double force[3], torque[3], applied[3]; /* applied: the same pulls (gravity kept apart) */
  double reaction[3];
} jaw_fibre_batch_sums;

/* Room for num_runs runs of run_n[r] fibres of muscle run_muscle[r] (zeroed); 0 on success,
 * -1 out of memory or a run length outside 1 .. JAW_FIBRE_BATCH_RUN. */
int jaw_fibre_batch_alloc(jaw_fibre_batch *b, int num_runs, const int *run_n,
                          const int *run_muscle);
/* Fibre i of run r: fixed end s (world), moving end q (body frame), its PECK parameters
 * (lengths scaled to the fibre; tendon ratio, forces and damping are the muscle's and the
 * same for every fibre of a run) and its share of the muscle's force. */
void jaw_fibre_batch_set(jaw_fibre_batch *b, int r, int i, const double s[3], const double q[3],
                         const jaw_hill_params *p, double share);
void jaw_fibre_batch_free(jaw_fibre_batch *b);

/* The sum of x[0..7] as the tree ((x0 + x4) + (x2 + x6)) + ((x1 + x5) + (x3 + x7)). */
static inline double jaw_fibre_batch_sum8(const double x[8]) {
  double a0 = x[0] + x[4], a1 = x[1] + x[5], a2 = x[2] + x[6], a3 = x[3] + x[7];
  return (a0 + a2) + (a1 + a3);
}

/* Runs r0 .. r1 - 1 at pose x, activation[m] of muscle m in [0, 1]. Per fibre: length,
 * speed, tension (a fibre is usable when its length exceeds 1e-9 mm and length and speed are
 * finite; otherwise its tension and pull are 0) and the pull share x tension x direction
 * toward the fixed end with its torque. Per run, the sums of the pulls and torques
 * (jaw_fibre_batch_sum8) are added to `sums` (to the wrench only when `apply`; always to the
 * reaction), and of the fibres' lengths (mm), speeds (mm/s) and shares of tension (N) to
 * probe[m][0..2]. A fibre of length <= 1e-9 mm counts as length, speed and force 0. */
void jaw_fibre_batch_eval(const jaw_fibre_batch *b, int r0, int r1, const double *activation,
                          const jaw_fibre_batch_pose *x, int apply, jaw_fibre_batch_sums *sums,
                          double (*probe)[3]);
/* The same for the default instruction set, whatever the processor (jaw_fibre_batch_eval
 * takes AVX2 where the processor has it): the same bits, for tests to compare. */
void jaw_fibre_batch_eval_generic(const jaw_fibre_batch *b, int r0, int r1,
                                  const double *activation, const jaw_fibre_batch_pose *x,
                                  int apply, jaw_fibre_batch_sums *sums, double (*probe)[3]);

#endif
