/* Tests of the batched PECK fibres (forces/fibre_batch.h): the Peck window against libm's
 * cosine, the batch against a fibre-by-fibre evaluation written out here (the same bits),
 * and against the textbook formulas (libm cos, plain quotients) to 1e-12; degenerate and
 * unused fibres; the probes-only mode; a simulation with the batch against the same one
 * fibre by fibre; and the fixed-step activation update against jaw_activation_step. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "core/units.h"
#include "core/vec.h"
#include "forces/activation.h"
#include "forces/fibre_batch.h"
#include "forces/hill_peck.h"
#include "jawsim/jawsim.h"
#include "model/dynamics.h"

#define PI 3.14159265358979323846

/* A small deterministic generator (xorshift64*), uniform in [lo, hi). */
static double uniform(uint64_t *s, double lo, double hi) {
  *s ^= *s >> 12, *s ^= *s << 25, *s ^= *s >> 27;
  return lo + (hi - lo) * (double)((*s * 2685821657736338717ull) >> 11) * 0x1p-53;
}

static void test_window_accuracy(void **state) {
  (void)state;
  double worst = 0;
  for (int i = 1; i < 200000; ++i) {
    double x = 0.5 + i / 200000.0;
    /* reference in extended precision (x is exact; 2 pi x rounded far below a double ulp) */
    long double ref = 0.5L * (1.0L + cosl(2.0L * 3.141592653589793238462643383279503L * x));
    double d = (double)fabsl((long double)jaw_peck_window(x) - ref);
    if (d > worst) worst = d;
  }
  print_message("Peck window: largest error %.3g\n", worst);
  assert_true(worst < 5e-16);
  assert_true(jaw_peck_window(0.5) == 0.0 && jaw_peck_window(1.5) == 0.0);
  assert_true(jaw_peck_window(0.25) == 0.0 && jaw_peck_window(3.0) == 0.0);
  assert_true(jaw_peck_window(-1e300) == 0.0 && jaw_peck_window(NAN) == 0.0);
  assert_true(jaw_peck_window(1.0) == 1.0);
}

typedef struct fibre {
  double s[3], q[3];
  jaw_hill_params p;
  double share;
} fibre;

/* Fibre-by-fibre, the operations of the simulation's one-fibre path (sim_forces.c). */
static void one_fibre(const fibre *f, const jaw_fibre_batch_pose *x, double a, double *L, double *v,
                      double *Fs, jaw_v3 *pull, jaw_v3 *torque) {
  jaw_v3 q = jaw_v3_load(f->q), w = jaw_v3_load(x->w);
  jaw_v3 r = jaw_v3_make(x->R[0] * q.x + x->R[1] * q.y + x->R[2] * q.z,
                         x->R[3] * q.x + x->R[4] * q.y + x->R[5] * q.z,
                         x->R[6] * q.x + x->R[7] * q.y + x->R[8] * q.z);
  jaw_v3 P = jaw_v3_add(jaw_v3_load(x->p), r),
         V = jaw_v3_add(jaw_v3_load(x->v), jaw_v3_cross(w, r));
  jaw_v3 d = jaw_v3_sub(P, jaw_v3_load(f->s));
  double l = jaw_v3_norm(d);
  jaw_v3 U = l > 1e-12 ? jaw_v3_scale(d, 1.0 / l) : jaw_v3_make(0, 0, 0);
  *L = 0.0 + l;
  *v = 0.0 + jaw_v3_dot(V, U);
  double F = jaw_hill_usable(a, *L, *v) && *L > 1e-9 ? jaw_peck_force(&f->p, a, *L, *v) : 0.0;
  *Fs = f->share * F;
  double k = *Fs * JAW_MN_PER_N;
  *pull = jaw_v3_scale(jaw_v3_sub(jaw_v3_make(0, 0, 0), U), k);
  *torque = jaw_v3_cross(r, *pull);
  if (!(*L > 1e-9)) *L = *v = 0.0;
}

/* The textbook PECK force: libm cosine, plain quotients. */
static double peck_textbook(const jaw_hill_params *p, double a, double L, double v) {
  double lf0 = (1 - p->tendon_ratio) * p->opt_length_mm;
  double x = (L - p->tendon_ratio * p->opt_length_mm) / lf0;
  double fl = x > 0.5 && x < 1.5 ? 0.5 * (1 + cos(2 * PI * x)) : 0.0;
  double ramp = (L - p->opt_length_mm) / (p->max_length_mm - p->opt_length_mm);
  ramp = ramp < 0 ? 0 : (ramp > 1 ? 1 : ramp);
  return p->max_force_N * (a * fl + p->passive_fraction * ramp) + p->damping_N_s_mm * v;
}

/* A rotation about axis (unit) by angle, row-major. */
static void rotation(double ax, double ay, double az, double ang, double R[9]) {
  double n = sqrt(ax * ax + ay * ay + az * az), c = cos(ang), s = sin(ang), t = 1 - c;
  ax /= n, ay /= n, az /= n;
  double M[9] = {t * ax * ax + c,      t * ax * ay - s * az, t * ax * az + s * ay,
                 t * ax * ay + s * az, t * ay * ay + c,      t * ay * az - s * ax,
                 t * ax * az - s * ay, t * ay * az + s * ax, t * az * az + c};
  memcpy(R, M, sizeof(M));
}

enum { RUNS = 3 };
static const int RUN_N[RUNS] = {8, 5, 8};      /* a short run: unused slots */
static const int RUN_MUSCLE[RUNS] = {0, 1, 1}; /* muscle 1 takes two runs */

static void make(uint64_t *seed, jaw_fibre_batch *b, fibre f[RUNS][8]) {
  assert_int_equal(jaw_fibre_batch_alloc(b, RUNS, RUN_N, RUN_MUSCLE), 0);
  for (int r = 0; r < RUNS; ++r) {
    jaw_hill_params p = jaw_hill_params_default();
    p.kind = JAW_HILL_KIND_PECK;
    p.max_force_N = uniform(seed, 50, 300);
    p.passive_fraction = uniform(seed, 0, 0.1);
    p.damping_N_s_mm = uniform(seed, 0, 0.05);
    p.tendon_ratio = uniform(seed, 0.1, 0.6);
    for (int i = 0; i < RUN_N[r]; ++i) {
      fibre *g = &f[r][i];
      g->p = p;
      g->p.opt_length_mm = uniform(seed, 30, 60);
      g->p.max_length_mm = g->p.opt_length_mm * uniform(seed, 1.1, 1.5);
      g->share = 1.0 / RUN_N[r];
      for (int k = 0; k < 3; ++k) {
        g->s[k] = uniform(seed, -40, 40);
        g->q[k] = uniform(seed, -40, 40);
      }
      jaw_fibre_batch_set(b, r, i, g->s, g->q, &g->p, g->share);
    }
  }
}

static void pose(uint64_t *seed, jaw_fibre_batch_pose *x) {
  rotation(uniform(seed, -1, 1), uniform(seed, -1, 1), uniform(seed, -1, 1),
           uniform(seed, -0.5, 0.5), x->R);
  for (int k = 0; k < 3; ++k) {
    x->p[k] = uniform(seed, -10, 10);
    x->v[k] = uniform(seed, -100, 100);
    x->w[k] = uniform(seed, -3, 3);
  }
}

static void test_batch_equals_fibre_by_fibre(void **state) {
  (void)state;
  uint64_t seed = 0x9e3779b97f4a7c15ull;
  jaw_fibre_batch b;
  fibre f[RUNS][8];
  make(&seed, &b, f);
  double worst_rel = 0;
  for (int trial = 0; trial < 200; ++trial) {
    jaw_fibre_batch_pose x;
    pose(&seed, &x);
    double act[2] = {uniform(&seed, 0, 1), uniform(&seed, 0, 1)};
    /* as the processor dispatches it (AVX2 where there is one), and the default build */
    jaw_fibre_batch_sums sums = {{1, 2, 3}, {4, 5, 6}, {0, 0, 0}, {7, 8, 9}}, gsums = sums;
    double probe[2][3] = {{0}}, gprobe[2][3] = {{0}};
    jaw_fibre_batch_eval(&b, 0, RUNS, act, &x, 1, &sums, probe);
    jaw_fibre_batch_eval_generic(&b, 0, RUNS, act, &x, 1, &gsums, gprobe);
    assert_memory_equal(&sums, &gsums, sizeof(sums));
    assert_memory_equal(probe, gprobe, sizeof(probe));
    /* the same sums fibre by fibre: each run a fixed tree, then added */
    double ef[3] = {1, 2, 3}, et[3] = {4, 5, 6}, ea[3] = {0, 0, 0}, ec[3] = {7, 8, 9};
    double ep[2][3] = {{0}};
    for (int r = 0; r < RUNS; ++r) {
      double q[9][8] = {{0}};
      for (int i = 0; i < RUN_N[r]; ++i) {
        double L, v, Fs;
        jaw_v3 pull, tq;
        one_fibre(&f[r][i], &x, act[RUN_MUSCLE[r]], &L, &v, &Fs, &pull, &tq);
        double vals[9] = {pull.x, pull.y, pull.z, tq.x, tq.y, tq.z, L, v, Fs};
        for (int k = 0; k < 9; ++k)
          q[k][i] = vals[k];
        double ref = f[r][i].share * peck_textbook(&f[r][i].p, act[RUN_MUSCLE[r]], L, v);
        double rel = fabs(Fs - ref) / (fabs(ref) > 1e-3 ? fabs(ref) : 1e-3);
        if (rel > worst_rel) worst_rel = rel;
      }
      for (int k = 0; k < 3; ++k) {
        double fk = jaw_fibre_batch_sum8(q[k]);
        ef[k] += fk, ea[k] += fk, ec[k] -= fk;
        et[k] += jaw_fibre_batch_sum8(q[3 + k]);
        ep[RUN_MUSCLE[r]][k] += jaw_fibre_batch_sum8(q[6 + k]);
      }
    }
    for (int k = 0; k < 3; ++k) {
      assert_true(sums.force[k] == ef[k]);
      assert_true(sums.torque[k] == et[k]);
      assert_true(sums.applied[k] == ea[k]);
      assert_true(sums.reaction[k] == ec[k]);
      assert_true(probe[0][k] == ep[0][k] && probe[1][k] == ep[1][k]);
    }
  }
  assert_true(worst_rel < 1e-12);
  jaw_fibre_batch_free(&b);
}

/* jaw_fibre_batch_eval, checked against the default build's bits. */
static void eval_both(const jaw_fibre_batch *b, int r0, int r1, const double *act,
                      const jaw_fibre_batch_pose *x, int apply, jaw_fibre_batch_sums *sums,
                      double (*probe)[3]) {
  jaw_fibre_batch_sums g = *sums;
  double gp[2][3];
  memcpy(gp, probe, sizeof(gp));
  jaw_fibre_batch_eval(b, r0, r1, act, x, apply, sums, probe);
  jaw_fibre_batch_eval_generic(b, r0, r1, act, x, apply, &g, gp);
  assert_memory_equal(sums, &g, sizeof(g));
  assert_memory_equal(probe, gp, sizeof(gp));
}

/* A fibre with coincident ends adds nothing; unusable speeds give no force; without
 * `apply` only the reaction and the probes move. */
static void test_degenerate_and_probes_only(void **state) {
  (void)state;
  uint64_t seed = 12345;
  jaw_fibre_batch b;
  fibre f[RUNS][8];
  make(&seed, &b, f);
  jaw_fibre_batch_pose x;
  memset(&x, 0, sizeof(x));
  x.R[0] = x.R[4] = x.R[8] = 1;
  /* fibre 0 of run 0: fixed end at the moving end */
  jaw_fibre_batch_set(&b, 0, 0, f[0][0].q, f[0][0].q, &f[0][0].p, f[0][0].share);
  double act[2] = {1, 1};
  jaw_fibre_batch_sums a, c;
  memset(&a, 0, sizeof(a));
  memset(&c, 0, sizeof(c));
  double pa[2][3] = {{0}}, pc[2][3] = {{0}};
  eval_both(&b, 0, 1, act, &x, 1, &a, pa);
  /* the same run without the degenerate fibre */
  jaw_fibre_batch_set(&b, 0, 0, f[0][1].s, f[0][1].q, &f[0][1].p, 0.0);
  f[0][0] = f[0][1];
  eval_both(&b, 0, 1, act, &x, 1, &c, pc);
  for (int k = 0; k < 3; ++k) { /* no pull: the same sums as a fibre of share 0 */
    assert_true(a.force[k] == c.force[k] && a.torque[k] == c.torque[k]);
    assert_true(a.reaction[k] == c.reaction[k] && a.applied[k] == c.applied[k]);
  }
  assert_true(pa[0][2] == pc[0][2]);
  /* its length and speed count as 0: the share-0 copy adds its own */
  assert_true(pa[0][0] < pc[0][0]);
  /* probes only */
  jaw_fibre_batch_sums z;
  memset(&z, 0, sizeof(z));
  double pz[2][3] = {{0}};
  x.v[0] = 10;
  eval_both(&b, 0, RUNS, act, &x, 0, &z, pz);
  for (int k = 0; k < 3; ++k)
    assert_true(z.force[k] == 0 && z.torque[k] == 0 && z.applied[k] == 0);
  assert_true(z.reaction[0] != 0 || z.reaction[1] != 0 || z.reaction[2] != 0);
  assert_true(pz[0][2] > 0 && pz[1][2] > 0);
  /* an infinite speed: no force from any fibre */
  x.v[0] = INFINITY;
  jaw_fibre_batch_sums inf;
  memset(&inf, 0, sizeof(inf));
  double pi[2][3] = {{0}};
  eval_both(&b, 0, RUNS, act, &x, 1, &inf, pi);
  assert_true(pi[0][2] == 0 && pi[1][2] == 0);
  for (int k = 0; k < 3; ++k)
    assert_true(inf.force[k] == 0 && inf.torque[k] == 0 && inf.reaction[k] == 0);
  jaw_fibre_batch_free(&b);
}

static void test_bad_runs(void **state) {
  (void)state;
  jaw_fibre_batch b;
  int n[2] = {8, JAW_FIBRE_BATCH_RUN + 1}, m[2] = {0, 1};
  assert_int_equal(jaw_fibre_batch_alloc(&b, 2, n, m), -1);
  n[1] = 0;
  assert_int_equal(jaw_fibre_batch_alloc(&b, 2, n, m), -1);
  assert_int_equal(jaw_fibre_batch_alloc(&b, 0, n, m), 0);
  jaw_fibre_batch_free(&b);
}

/* open_close.yaml with its straight PECK muscles batched and the same model evaluated fibre
 * by fibre (the simulation's general path): the same motion and muscle forces up to the
 * order of the sums. One compiled model: the batched run first, then the general one with
 * the model's batch ranges cleared (and put back). Its distance grids are coarser than the
 * example's (1 mm cells): the two paths must agree on any, and it compiles at once. */
enum { BATCH_STEPS = 400 };
typedef struct batch_rec {
  double incisal_mm[BATCH_STEPS][3];
  jaw_muscle_probe mp[BATCH_STEPS][JAW_MAX_MUSCLES];
} batch_rec;

static void record_run(const jaw_model *m, int steps, batch_rec *r) {
  jaw_error err;
  jaw_sim *sim = NULL;
  assert_int_equal(jaw_sim_create(m, NULL, &sim, &err), JAW_STATUS_OK);
  for (int i = 0; i < steps; ++i) {
    assert_int_equal(jaw_sim_step(sim, &err), JAW_STATUS_OK);
    jaw_sim_state x;
    jaw_sim_get_state(sim, &x);
    memcpy(r->incisal_mm[i], x.incisal_mm, sizeof(x.incisal_mm));
    assert_int_equal(jaw_sim_get_muscles(sim, r->mp[i], JAW_MAX_MUSCLES), m->def.num_muscles);
  }
  jaw_sim_destroy(sim);
}

static void test_sim_batch_equals_general_path(void **state) {
  (void)state;
  jaw_error err;
  jaw_model *m = NULL;
  jaw_model_def *def = NULL;
  assert_int_equal(jaw_model_def_create(&def, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_model_def_load(JAW_SOURCE_DIR "/examples/open_close.yaml", def, NULL, &err),
                   JAW_STATUS_OK);
  def->contact.grid_cell_mm = 1.0;
  assert_int_equal(jaw_model_compile(def, &m, &err), JAW_STATUS_OK);
  jaw_model_def_destroy(def);
  assert_true(m->dynamics->batch.num_runs > 0);
  int nm = m->def.num_muscles, steps = (int)(0.4 / m->def.sim.step_s + 0.5);
  assert_true(steps <= BATCH_STEPS);
  batch_rec *rb = malloc(sizeof(*rb)), *rg = malloc(sizeof(*rg));
  assert_non_null(rb);
  assert_non_null(rg);
  record_run(m, steps, rb);
  jaw_model_dynamics *d = (jaw_model_dynamics *)m->dynamics; /* the test's own model */
  int start[JAW_MAX_MUSCLES], end[JAW_MAX_MUSCLES];
  for (int k = 0; k < nm; ++k) {
    assert_true(d->batch_start[k] >= 0); /* every muscle of the example is batched */
    start[k] = d->batch_start[k], end[k] = d->batch_end[k];
    d->batch_start[k] = d->batch_end[k] = -1;
  }
  record_run(m, steps, rg);
  for (int k = 0; k < nm; ++k)
    d->batch_start[k] = start[k], d->batch_end[k] = end[k];
  double worst_mm = 0, worst_N = 0, peak_N = 0;
  for (int i = 0; i < steps; ++i) {
    for (int k = 0; k < 3; ++k) {
      double dd = fabs(rb->incisal_mm[i][k] - rg->incisal_mm[i][k]);
      if (dd > worst_mm) worst_mm = dd;
    }
    for (int k = 0; k < nm; ++k) {
      const jaw_muscle_probe *pb = &rb->mp[i][k], *pg = &rg->mp[i][k];
      double dd = fabs(pb->force_N - pg->force_N);
      if (dd > worst_N) worst_N = dd;
      if (fabs(pb->force_N) > peak_N) peak_N = fabs(pb->force_N);
      assert_true(fabs(pb->length_mm - pg->length_mm) < 1e-9);
    }
  }
  print_message("batch vs fibre by fibre over %d steps: incisal %.3g mm, muscle force %.3g N "
                "(peak %.3g N)\n",
                steps, worst_mm, worst_N, peak_N);
  assert_true(peak_N > 1.0); /* the openers pulled */
  assert_true(worst_mm < 1e-9);
  assert_true(worst_N < 1e-9 * peak_N);
  free(rb);
  free(rg);
  jaw_model_destroy(m);
}

/* The fixed-step update gives jaw_activation_step's bits. */
static void test_activation_advance(void **state) {
  (void)state;
  uint64_t seed = 777;
  const double taus[] = {0.01, 0.04, 0.0, -1.0, INFINITY, 1e-9, 5.0};
  for (int i = 0; i < 20000; ++i) {
    double a = uniform(&seed, -0.2, 1.2), e = uniform(&seed, -0.2, 1.2);
    double dt = i % 3 ? 0.0005 : uniform(&seed, 1e-6, 0.01);
    double ta = taus[i % 7], td = taus[(i / 7) % 7];
    double ref = jaw_activation_step(a, e, dt, ta, td);
    double got =
        jaw_activation_advance(a, e, jaw_activation_decay(dt, ta), jaw_activation_decay(dt, td));
    assert_true(got == ref);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_window_accuracy),
      cmocka_unit_test(test_batch_equals_fibre_by_fibre),
      cmocka_unit_test(test_degenerate_and_probes_only),
      cmocka_unit_test(test_bad_runs),
      cmocka_unit_test(test_sim_batch_equals_general_path),
      cmocka_unit_test(test_activation_advance),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
