/* Straight PECK fibres evaluated together (see fibre_batch.h). The loop is written so that
 * every fibre takes the same instructions: the choices are selects, and the divisions and
 * the square root get safe operands, so the compiler may evaluate lanes side by side. This
 * file is built with -fno-math-errno (sqrt of a sum of squares never sets errno) and
 * -fno-trapping-math (both sides of a select may be evaluated; no trap is ever enabled). */
#include "forces/fibre_batch.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>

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
  /* one allocation for the blocks and the runs' lengths, muscles and offsets, so that a
   * substep reads as few pages as it can */
  size_t runs = (size_t)(num_runs > 0 ? num_runs : 0);
  size_t bytes = total * sizeof(double) + runs * (sizeof(size_t) + 2 * sizeof(int));
  b->mem = calloc(bytes > 0 ? bytes : 1, 1);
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

/* One run at pose x: per fibre length, speed, share of tension, pull and torque into o.
 * Always inlined, so that it is compiled for each instruction set of its caller. */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void
eval_run(const jaw_fibre_batch *b, int r, double activation, const jaw_fibre_batch_pose *x,
         jaw_fibre_batch_out *o) {
  const double R0 = x->R[0], R1 = x->R[1], R2 = x->R[2], R3 = x->R[3], R4 = x->R[4], R5 = x->R[5],
               R6 = x->R[6], R7 = x->R[7], R8 = x->R[8];
  const double px = x->p[0], py = x->p[1], pz = x->p[2];
  const double vx = x->v[0], vy = x->v[1], vz = x->v[2];
  const double wx = x->w[0], wy = x->w[1], wz = x->w[2];
  const double *head = b->mem + b->run_offset[r];
  const int n = b->run_n[r];
  const double tr = head[HEAD_TR], fa = head[HEAD_FMAX] * activation;
  const double fpass = head[HEAD_FPASS], damp = head[HEAD_DAMP];
  const double *f = head + HEAD_COUNT;
#define FIELD(k) (f + (size_t)(k) * (size_t)n)
  const double *sx = FIELD(FIELD_SX), *sy = FIELD(FIELD_SY), *sz = FIELD(FIELD_SZ);
  const double *qx = FIELD(FIELD_QX), *qy = FIELD(FIELD_QY), *qz = FIELD(FIELD_QZ);
  const double *lo = FIELD(FIELD_LOPT), *lm = FIELD(FIELD_LMAX);
  const double *ilf0 = FIELD(FIELD_INV_LF0), *ispan = FIELD(FIELD_INV_SPAN);
  const double *share = FIELD(FIELD_SHARE);
#undef FIELD
  /* the model's blocks are only read and the run's results only written: no fibre's
   * results feed another's */
#pragma GCC ivdep
  for (int i = 0; i < n; ++i) {
    /* the moving end: lever r = R q, position p + r, velocity v + w x r */
    double rx = R0 * qx[i] + R1 * qy[i] + R2 * qz[i];
    double ry = R3 * qx[i] + R4 * qy[i] + R5 * qz[i];
    double rz = R6 * qx[i] + R7 * qy[i] + R8 * qz[i];
    double Px = px + rx, Py = py + ry, Pz = pz + rz;
    double Vx = vx + (wy * rz - wz * ry), Vy = vy + (wz * rx - wx * rz),
           Vz = vz + (wx * ry - wy * rx);
    /* length and unit direction from the fixed end */
    double dx = Px - sx[i], dy = Py - sy[i], dz = Pz - sz[i];
    double l = sqrt(dx * dx + dy * dy + dz * dz);
    double inv = 1.0 / (l > 1e-12 ? l : 1.0);
    double ux = l > 1e-12 ? dx * inv : 0.0, uy = l > 1e-12 ? dy * inv : 0.0,
           uz = l > 1e-12 ? dz * inv : 0.0;
    double L = 0.0 + l;
    double v = 0.0 + (Vx * ux + Vy * uy + Vz * uz);
    /* PECK tension (jaw_peck_force): active, passive ramp, damping */
    const double lopt = lo[i], lmax = lm[i];
    double fl = jaw_peck_window((L - tr * lopt) * ilf0[i]);
    double fp = L <= lopt ? 0.0 : (L >= lmax ? 1.0 : (L - lopt) * ispan[i]);
    double F = fa * fl + (lmax > lopt ? fpass * fp : 0.0) + damp * v;
    int usable = (L > 1e-9) & (L <= DBL_MAX) & (v >= -DBL_MAX) & (v <= DBL_MAX);
    double Fs = share[i] * (usable ? F : 0.0);
    /* the pull on the moving end, toward the fixed end, and its torque r x f */
    double k = Fs * JAW_MN_PER_N;
    double fx = (0.0 - ux) * k, fy = (0.0 - uy) * k, fz = (0.0 - uz) * k;
    int measured = L > 1e-9; /* else degenerate: counts as 0 */
    o->L[i] = measured ? L : 0.0;
    o->v[i] = measured ? v : 0.0;
    o->F[i] = Fs;
    o->fx[i] = fx;
    o->fy[i] = fy;
    o->fz[i] = fz;
    o->tx[i] = ry * fz - rz * fy;
    o->ty[i] = rz * fx - rx * fz;
    o->tz[i] = rx * fy - ry * fx;
  }
  for (int i = n; i < JAW_FIBRE_BATCH_RUN; ++i) /* the sums' unused slots */
    o->L[i] = o->v[i] = o->F[i] = o->fx[i] = o->fy[i] = o->fz[i] = o->tx[i] = o->ty[i] = o->tz[i] =
        0.0;
}

/* All the runs: each evaluated, then its sums added. Always inlined into the two builds
 * below. */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void
eval_runs(const jaw_fibre_batch *b, int r0, int r1, const double *activation,
          const jaw_fibre_batch_pose *x, int apply, jaw_fibre_batch_sums *sums,
          double (*probe)[3]) {
  jaw_fibre_batch_out o;
  for (int r = r0; r < r1; ++r) {
    const int m = b->run_muscle[r];
    eval_run(b, r, activation[m], x, &o);
    const double f[3] = {jaw_fibre_batch_sum8(o.fx), jaw_fibre_batch_sum8(o.fy),
                         jaw_fibre_batch_sum8(o.fz)};
    const double t[3] = {jaw_fibre_batch_sum8(o.tx), jaw_fibre_batch_sum8(o.ty),
                         jaw_fibre_batch_sum8(o.tz)};
    for (int k = 0; k < 3; ++k) {
      sums->reaction[k] -= f[k];
      if (apply) {
        sums->force[k] += f[k];
        sums->torque[k] += t[k];
        sums->applied[k] += f[k];
      }
    }
    probe[m][0] += jaw_fibre_batch_sum8(o.L);
    probe[m][1] += jaw_fibre_batch_sum8(o.v);
    probe[m][2] += jaw_fibre_batch_sum8(o.F);
  }
}

/* Built twice, for the default x86-64 instruction set and for AVX2 (four lanes), chosen by
 * the processor at run time; the lanes do the same IEEE operations either way (no
 * contraction into FMA, no reassociation), so the two give the same bits. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define JAW_FIBRE_BATCH_AVX2 1
__attribute__((target("avx2"))) static void eval_avx2(const jaw_fibre_batch *b, int r0, int r1,
                                                      const double *activation,
                                                      const jaw_fibre_batch_pose *x, int apply,
                                                      jaw_fibre_batch_sums *sums,
                                                      double (*probe)[3]) {
  eval_runs(b, r0, r1, activation, x, apply, sums, probe);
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
  eval_runs(b, r0, r1, activation, x, apply, sums, probe);
}
