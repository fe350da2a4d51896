/* Straight PECK fibres evaluated together (see fibre_batch.h). The loop is written so that
 * every fibre takes the same instructions: the choices are selects, and the divisions and
 * the square root get safe operands, so the compiler may evaluate lanes side by side. This
 * file is built with -fno-math-errno (sqrt of a sum of squares never sets errno) and
 * -fno-trapping-math (both sides of a select may be evaluated; no trap is ever enabled). */
#include "forces/fibre_batch.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/page_alloc.h"
#include "core/units.h"
#include "forces/hill_peck.h"

/* A run's block: the muscle's PECK constants, then one array of n per fibre quantity. */
enum { HEAD_TR, HEAD_FMAX, HEAD_FPASS, HEAD_DAMP, HEAD_COUNT };
enum {
  FIELD_SX, /* fixed end, world, mm */
  FIELD_SY,
  FIELD_SZ,
  FIELD_QX, /* moving end, body frame, mm */
  FIELD_QY,
  FIELD_QZ,
  FIELD_LOPT,     /* optimal length, mm */
  FIELD_LMAX,     /* maximum length, mm */
  FIELD_INV_LF0,  /* 1 / ((1 - tendon_ratio) lopt), 1/mm; 0 when that is not positive */
  FIELD_INV_SPAN, /* 1 / (lmax - lopt), 1/mm; 0 when that is not positive */
  FIELD_SHARE,    /* fraction of the muscle's force */
  FIELD_COUNT
};

int jaw_fibre_batch_alloc(jaw_fibre_batch *b, int num_runs, const int *run_n,
                          const int *run_muscle) {
  memset(b, 0, sizeof(*b));
  size_t total = 0;
  for (int r = 0; r < num_runs; ++r) {
    if (run_n[r] < 1 || run_n[r] > JAW_FIBRE_BATCH_RUN) return -1;
    total += HEAD_COUNT + (size_t)FIELD_COUNT * (size_t)run_n[r];
  }
  /* one page-aligned allocation for the blocks and the runs' lengths, muscles and offsets,
   * so that a substep reads as few pages as it can */
  size_t runs = (size_t)(num_runs > 0 ? num_runs : 0);
  size_t bytes = total * sizeof(double) + runs * (sizeof(size_t) + 2 * sizeof(int));
  b->mem = jaw_page_calloc(bytes);
  if (!b->mem) return -1;
  b->run_offset = (size_t *)(b->mem + total);
  b->run_n = (int *)(b->run_offset + runs);
  b->run_muscle = b->run_n + runs;
  size_t off = 0;
  for (int r = 0; r < num_runs; ++r) {
    b->run_n[r] = run_n[r];
    b->run_muscle[r] = run_muscle[r];
    b->run_offset[r] = off;
    off += HEAD_COUNT + (size_t)FIELD_COUNT * (size_t)run_n[r];
  }
  b->num_runs = num_runs > 0 ? num_runs : 0;
  return 0;
}

void jaw_fibre_batch_set(jaw_fibre_batch *b, int r, int i, const double s[3], const double q[3],
                         const jaw_hill_params *p, double share) {
  double *head = b->mem + b->run_offset[r];
  const size_t n = (size_t)b->run_n[r];
  double *f = head + HEAD_COUNT;
  head[HEAD_TR] = p->tendon_ratio;
  head[HEAD_FMAX] = p->max_force_N;
  head[HEAD_FPASS] = p->max_force_N * p->passive_fraction;
  head[HEAD_DAMP] = p->damping_N_s_mm;
  double lf0 = (1.0 - p->tendon_ratio) * p->opt_length_mm;
  double span = p->max_length_mm - p->opt_length_mm;
  const double v[FIELD_COUNT] = {
      [FIELD_SX] = s[0],
      [FIELD_SY] = s[1],
      [FIELD_SZ] = s[2],
      [FIELD_QX] = q[0],
      [FIELD_QY] = q[1],
      [FIELD_QZ] = q[2],
      [FIELD_LOPT] = p->opt_length_mm,
      [FIELD_LMAX] = p->max_length_mm,
      [FIELD_INV_LF0] = lf0 > 0.0 ? 1.0 / lf0 : 0.0, /* 0: x = 0, outside the window */
      [FIELD_INV_SPAN] = span > 0.0 ? 1.0 / span : 0.0,
      [FIELD_SHARE] = share,
  };
  for (int k = 0; k < FIELD_COUNT; ++k)
    f[(size_t)k * n + (size_t)i] = v[k];
}

void jaw_fibre_batch_free(jaw_fibre_batch *b) {
  if (!b) return;
  free(b->mem);
  memset(b, 0, sizeof(*b));
}

/* One fibre (fibre_lane.h with a double for JAW_LANE_T). */
#define JAW_LANE_FN lane_one
#if defined(__GNUC__)
#define JAW_LANE_ATTR __attribute__((always_inline))
#else
#define JAW_LANE_ATTR
#endif
#define JAW_LANE_T double
#define JAW_LANE_M int
#define JAW_LANE_SEL(m, a, b) ((m) ? (a) : (b))
#define JAW_LANE_SPLAT(x) (x)
#define JAW_LANE_LOAD(p) (*(p))
#define JAW_LANE_SQRT(x) sqrt(x)
#include "forces/fibre_lane.h"

/* One run's sums, of its fibres' length, speed, share of tension, pull and torque, in the
 * order of fibre_lane.h's out. */
typedef double run_sums[9];

/* Run r, any length, fibre by fibre (a loop the compiler may run several fibres at a time):
 * each result slot padded with 0 to JAW_FIBRE_BATCH_RUN and summed as jaw_fibre_batch_sum8.
 * Always inlined, so that it is compiled for each instruction set of its caller. */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void
eval_run(const jaw_fibre_batch *b, int r, double activation, const jaw_fibre_batch_pose *x,
         run_sums s) {
  const double *head = b->mem + b->run_offset[r];
  const size_t n = (size_t)b->run_n[r];
  const double tr = head[HEAD_TR], fa = head[HEAD_FMAX] * activation;
  const double fpass = head[HEAD_FPASS], damp = head[HEAD_DAMP];
  const double *f = head + HEAD_COUNT;
  double o[9][JAW_FIBRE_BATCH_RUN];
  /* the model's blocks are only read and the run's results only written: no fibre's
   * results feed another's */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC ivdep
#endif
  for (size_t i = 0; i < n; ++i) {
    double out[9];
    lane_one(x, tr, fa, fpass, damp, f, n, i, out);
    o[0][i] = out[0], o[1][i] = out[1], o[2][i] = out[2]; /* (no inner loop: vectorisable) */
    o[3][i] = out[3], o[4][i] = out[4], o[5][i] = out[5];
    o[6][i] = out[6], o[7][i] = out[7], o[8][i] = out[8];
  }
  for (size_t i = n; i < JAW_FIBRE_BATCH_RUN; ++i) /* the sums' unused slots */
    for (int k = 0; k < 9; ++k)
      o[k][i] = 0.0;
  for (int k = 0; k < 9; ++k)
    s[k] = jaw_fibre_batch_sum8(o[k]);
}

/* Run r's sums into the running sums and muscle m's probe. */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void
add_run(const run_sums s, int m, int apply, jaw_fibre_batch_sums *sums, double (*probe)[3]) {
  for (int k = 0; k < 3; ++k) {
    sums->reaction[k] -= s[3 + k];
    if (apply) {
      sums->force[k] += s[3 + k];
      sums->torque[k] += s[6 + k];
      sums->applied[k] += s[3 + k];
    }
    probe[m][k] += s[k];
  }
}

void jaw_fibre_batch_eval_generic(const jaw_fibre_batch *b, int r0, int r1,
                                  const double *activation, const jaw_fibre_batch_pose *x,
                                  int apply, jaw_fibre_batch_sums *sums, double (*probe)[3]) {
  for (int r = r0; r < r1; ++r) {
    const int m = b->run_muscle[r];
    run_sums s;
    eval_run(b, r, activation[m], x, s);
    add_run(s, m, apply, sums, probe);
  }
}

/* With AVX2 (chosen by the processor at run time) a full run is two groups of four fibres,
 * fibre_lane.h on vectors of four doubles, summed in registers by the tree of
 * jaw_fibre_batch_sum8: (x0 + x4) + (x2 + x6) and (x1 + x5) + (x3 + x7), then their sum.
 * Shorter runs take the loop above, compiled for AVX2. The lanes do the same IEEE operations
 * as one fibre does (no contraction into FMA, no reassociation), so both give the same bits
 * as the generic build. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define JAW_FIBRE_BATCH_AVX2 1
typedef double v4d __attribute__((vector_size(32)));
typedef long long v4i __attribute__((vector_size(32)));
typedef double v2d __attribute__((vector_size(16)));

#define JAW_LANE_FN lane_four
#define JAW_LANE_ATTR __attribute__((always_inline, target("avx2")))
#define JAW_LANE_T v4d
#define JAW_LANE_M v4i
#define JAW_LANE_SEL(m, a, b) ((v4d)(((m) & (v4i)(a)) | (~(m) & (v4i)(b))))
#define JAW_LANE_SPLAT(x) ((v4d){(x), (x), (x), (x)})
#define JAW_LANE_LOAD(p) load4(p)
#define JAW_LANE_SQRT(x) sqrt4(x)
__attribute__((always_inline, target("avx2"))) static inline v4d load4(const double *p) {
  v4d v;
  memcpy(&v, p, sizeof(v));
  return v;
}
__attribute__((always_inline, target("avx2"))) static inline v4d sqrt4(v4d x) {
  for (int k = 0; k < 4; ++k) /* one vsqrtpd */
    x[k] = sqrt(x[k]);
  return x;
}
#include "forces/fibre_lane.h"

__attribute__((target("avx2"))) static void eval_avx2(const jaw_fibre_batch *b, int r0, int r1,
                                                      const double *activation,
                                                      const jaw_fibre_batch_pose *x, int apply,
                                                      jaw_fibre_batch_sums *sums,
                                                      double (*probe)[3]) {
  for (int r = r0; r < r1; ++r) {
    const int m = b->run_muscle[r];
    run_sums s;
    if (b->run_n[r] == JAW_FIBRE_BATCH_RUN) {
      const double *head = b->mem + b->run_offset[r];
      const double tr = head[HEAD_TR], fa = head[HEAD_FMAX] * activation[m];
      const double fpass = head[HEAD_FPASS], damp = head[HEAD_DAMP];
      v4d lo[9], hi[9];
      lane_four(x, tr, fa, fpass, damp, head + HEAD_COUNT, JAW_FIBRE_BATCH_RUN, 0, lo);
      lane_four(x, tr, fa, fpass, damp, head + HEAD_COUNT, JAW_FIBRE_BATCH_RUN, 4, hi);
      for (int k = 0; k < 9; ++k) {
        v4d a = lo[k] + hi[k];                         /* x0 + x4, .., x3 + x7 */
        v2d p = (v2d){a[0], a[1]} + (v2d){a[2], a[3]}; /* (a0 + a2), (a1 + a3) */
        s[k] = p[0] + p[1];
      }
    } else {
      eval_run(b, r, activation[m], x, s);
    }
    add_run(s, m, apply, sums, probe);
  }
}
#endif

void jaw_fibre_batch_eval(const jaw_fibre_batch *b, int r0, int r1, const double *activation,
                          const jaw_fibre_batch_pose *x, int apply, jaw_fibre_batch_sums *sums,
                          double (*probe)[3]) {
#ifdef JAW_FIBRE_BATCH_AVX2
  if (__builtin_cpu_supports("avx2")) {
    eval_avx2(b, r0, r1, activation, x, apply, sums, probe);
    return;
  }
#endif
  jaw_fibre_batch_eval_generic(b, r0, r1, activation, x, apply, sums, probe);
}
