/* The pose query against FCL's exact distance on the same poses, side by side in one run.
 *
 * The size argument is the triangles of EACH dentition (lower and upper teeth): the phantom is
 * generated with size / 0.15 triangles in all (the teeth get 15 % each, the mandible 35 %,
 * the maxilla 15 %, each fossa 10 %), so 100000 makes a 653,552-triangle set. On it, with the
 * model file (default examples/chew.yaml):
 *   stateless  --poses N poses near contact: the rest pose opened about the condylar axis by
 *              -0.05..0.75 degrees, turned about the vertical by up to 0.3 degrees and shifted
 *              by up to 0.3 mm (a fixed pseudo-random set), so that most put the teeth 0..1 mm
 *              apart and some touch or penetrate (the condyles too: seated, lifted or pressed
 *              in); each pose timed after one untimed warm-up call (best of --reps calls) for
 *                query          jaw_query_pose, stateless, every pair's minimum gap exact
 *                query (sampled gaps)  the same with exact_gap = 0 (for comparison)
 *                fcl_distance   jaw_collide_distance of every contact pair's meshes (FCL
 *                               OBBRSS), summed
 *   coherent   --steps S consecutive poses of a run of the model at its 1 kHz output rate
 *              (1 ms apart: chew.yaml opens, closes onto the teeth and slides), the query
 *              created with coherent = 1 and called pose after pose (best of --reps passes,
 *              each from a new query), against FCL on the same poses; every coherent answer
 *              is compared with a stateless query's at the same pose (pairs, regions and
 *              points, bit for bit), whose time is printed too.
 * At every pose, each pair's gap is compared with FCL's: within 0.01 mm where FCL's distance
 * is in (0, 1) mm, and every intersection FCL finds must be reported as penetration.
 * With --default it also runs the shipped default anatomy (the model file's own meshes): its
 * coherent row is the time per pose, for all pairs, that a replay such as `jawsim articulate`
 * pays.
 * Usage: bench_query [MODEL.yaml] [--poses N] [--steps S] [--reps R] [--default]
 *                    [DENTITION_TRIANGLES ...]  (default 100000; --poses 100, --steps 700,
 *                    --reps 3)
 * Output: the CPU model, per size a table of times (p50, p95, mean, max) with the ratios
 * fcl_distance / query, CSV lines prefixed "csv,", and GATE lines: the poses are near
 * contact (at least half have a pair 0..1 mm apart, at least one touches or penetrates),
 * agreement with FCL, coherent answers equal to stateless ones, and at dentitions of
 * 50k..200k triangles the speed: stateless FCL / query >= 50 on the p50 and the p95, coherent
 * FCL / query >= 500 on the mean (the replay's total time) and the p50. Ratios are measured
 * side by side in one run; no absolute time is gated. Exits 1 when a gate fails. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anatomy.h"
#include "core/mat3.h"
#include "jawsim/jawsim.h"
#include "stats.h"

#define MAX_POSES 20000
#define MAXPTS 65536
/* The teeth's share of the phantom's triangle budget (jaw_phantom_generate). */
#define TEETH_SHARE 0.15

/* Smallest of `reps` timings of one call, seconds. */
#define TIME_MIN(reps, out, call)                                                                  \
  do {                                                                                             \
    double best_ = INFINITY;                                                                       \
    for (int r_ = 0; r_ < (reps); ++r_) {                                                          \
      double t0_ = bench_now_s();                                                                  \
      call;                                                                                        \
      double dt_ = bench_now_s() - t0_;                                                            \
      if (dt_ < best_) best_ = dt_;                                                                \
    }                                                                                              \
    (out) = best_;                                                                                 \
  } while (0)

/* A reproducible uniform number in [a, b) (64-bit LCG). */
static double uniform(unsigned long long *s, double a, double b) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return a + (b - a) * (double)(*s >> 11) / 9007199254740992.0;
}

/* Poses near occlusion: the rest pose opened about the condylar axis (the model frame's y
 * axis), turned about the vertical and shifted. */
static void near_poses(int n, jaw_pose *poses) {
  unsigned long long s = 12345;
  for (int k = 0; k < n; ++k) {
    double th = uniform(&s, -0.05, 0.75) * JAW_PI / 180.0;
    double ps = uniform(&s, -0.3, 0.3) * JAW_PI / 180.0;
    double t[3] = {uniform(&s, -0.2, 0.3), uniform(&s, -0.3, 0.3), uniform(&s, -0.15, 0.05)};
    double Ry[9] = {cos(th), 0, sin(th), 0, 1, 0, -sin(th), 0, cos(th)};
    double Rz[9] = {cos(ps), -sin(ps), 0, sin(ps), cos(ps), 0, 0, 0, 1};
    jaw_mat3_mul(Rz, Ry, poses[k].R);
    memcpy(poses[k].t_mm, t, sizeof(t));
  }
}

/* The mandible's pose before each of the first `count` output steps of a run of the model. */
static int record_sequence(const jaw_model *m, int count, jaw_pose *poses, jaw_error *err) {
  jaw_sim *sim = NULL;
  if (jaw_sim_create(m, NULL, &sim, err) != JAW_STATUS_OK) return -1;
  int k = 0;
  for (; k < count; ++k) {
    jaw_sim_state s;
    jaw_sim_get_state(sim, &s);
    const double *o = s.orientation; /* w, x, y, z */
    jaw_quat_to_mat3((jaw_quat){o[0], o[1], o[2], o[3]}, poses[k].R);
    memcpy(poses[k].t_mm, s.position_mm, sizeof(poses[k].t_mm));
    if (jaw_sim_step(sim, err) != JAW_STATUS_OK) break;
  }
  jaw_sim_destroy(sim);
  return k;
}

/* FCL hierarchies of every contact pair's meshes. */
typedef struct fcl_set {
  int np;
  jaw_collide_mesh *mov[JAW_MAX_CONTACTS], *fix[JAW_MAX_CONTACTS];
} fcl_set;

static int fcl_create(const jaw_model *m, fcl_set *f, jaw_error *err) {
  memset(f, 0, sizeof(*f));
  f->np = m->def.num_contacts;
  for (int i = 0; i < f->np; ++i) {
    const jaw_contact_def *cd = &m->def.contacts[i];
    if (jaw_collide_mesh_create(m->meshes[jaw_model_find_mesh(m, cd->moving_mesh)].mesh, &f->mov[i],
                                err) != JAW_STATUS_OK ||
        jaw_collide_mesh_create(m->meshes[jaw_model_find_mesh(m, cd->fixed_mesh)].mesh, &f->fix[i],
                                err) != JAW_STATUS_OK)
      return -1;
  }
  return 0;
}

static void fcl_destroy(fcl_set *f) {
  for (int i = 0; i < f->np; ++i) {
    jaw_collide_mesh_destroy(f->mov[i]);
    jaw_collide_mesh_destroy(f->fix[i]);
  }
}

static void fcl_all(const fcl_set *f, const jaw_pose *p, jaw_collide_distance_result *d) {
  jaw_pose id = jaw_pose_identity();
  jaw_error err;
  for (int i = 0; i < f->np; ++i)
    jaw_collide_distance(f->mov[i], p, f->fix[i], &id, &d[i], &err);
}

/* Agreement of the query's pairs with FCL's distances over a set of poses. */
typedef struct agreement {
  int compared;            /* pair gaps in (0, 1) mm */
  int crossing;            /* intersections FCL found */
  int missed;              /* of them not reported as penetration */
  double worst;            /* largest |query - FCL| of the compared gaps, mm */
  double worst_q, worst_f; /* the query's and FCL's gaps there, mm */
  int near_poses;          /* poses with a pair 0..1 mm apart */
  int touch_poses;         /* poses with a pair intersecting (FCL) or reported penetrating */
  int occl_near;           /* poses with the occlusion pair 0..1 mm apart */
  int worst_pose, worst_pair;
} agreement;

static void agree(const jaw_query_pair *qr, const jaw_collide_distance_result *d, int np, int pose,
                  agreement *a) {
  int any_near = 0, any_touch = 0;
  for (int i = 0; i < np; ++i) {
    any_touch |= qr[i].penetrating;
    if (d[i].intersecting) {
      a->crossing++;
      any_touch = 1;
      if (!qr[i].penetrating) a->missed++;
    } else if (d[i].distance_mm > 0 && d[i].distance_mm < 1.0) {
      a->compared++;
      any_near = 1;
      double e = fabs(qr[i].min_gap_mm - d[i].distance_mm);
      if (!(e <= a->worst)) {
        a->worst = e;
        a->worst_q = qr[i].min_gap_mm;
        a->worst_f = d[i].distance_mm;
        a->worst_pose = pose;
        a->worst_pair = i;
      }
    }
  }
  a->near_poses += any_near;
  a->touch_poses += any_touch;
}

/* One query's answers at a pose, for comparing two queries bit for bit. */
typedef struct answers {
  jaw_query_pair pairs[JAW_MAX_CONTACTS];
  jaw_query_region regions[JAW_MAX_REGIONS];
  int np, nr, npts;
  jaw_query_point *pts;
} answers;

static void answers_get(const jaw_query *q, answers *a) {
  a->np = jaw_query_get_pairs(q, a->pairs, JAW_MAX_CONTACTS);
  a->nr = jaw_query_get_regions(q, a->regions, JAW_MAX_REGIONS);
  a->npts = jaw_query_get_points(q, a->pts, MAXPTS);
}

static int answers_equal(const answers *a, const answers *b) {
  return a->np == b->np && a->nr == b->nr && a->npts == b->npts && a->npts <= MAXPTS &&
         !memcmp(a->pairs, b->pairs, sizeof(jaw_query_pair) * (size_t)a->np) &&
         !memcmp(a->regions, b->regions, sizeof(jaw_query_region) * (size_t)a->nr) &&
         !memcmp(a->pts, b->pts, sizeof(jaw_query_point) * (size_t)a->npts);
}

static void print_row(const char *name, const double *t, int n) {
  bench_stats s = bench_stats_of(t, n);
  printf("  %-22s %10.2f %10.2f %10.2f %10.2f\n", name, s.p50 * 1e6, s.p95 * 1e6, s.mean * 1e6,
         s.max * 1e6);
}

static void print_agreement(const char *what, const agreement *a) {
  printf("  agreement (%s): %d gaps in (0, 1) mm, largest |query - FCL| %.2e mm (pose %d pair "
         "%d: %.6f / %.6f mm); %d intersections, %d not reported as penetration\n",
         what, a->compared, a->worst, a->worst_pose, a->worst_pair, a->worst_q, a->worst_f,
         a->crossing, a->missed);
}

static int gate(const char *what, int pass) {
  printf("GATE %s: %s\n", what, pass ? "PASS" : "FAIL");
  return !pass;
}

/* Stateless and coherent timings of one compiled model; returns the failed gates. */
static int bench_model(const jaw_model *m, const char *label, int size_gates, int npose, int nsteps,
                       int reps, const char *cpu) {
  static jaw_pose poses[MAX_POSES], seq[MAX_POSES];
  static double tq[MAX_POSES], tg[MAX_POSES], tf[MAX_POSES], tc[MAX_POSES], tcf[MAX_POSES],
      tcs[MAX_POSES];
  static jaw_query_point pts_a[MAXPTS], pts_b[MAXPTS];
  jaw_error err;
  jaw_error_clear(&err);
  int failed = 0;
  jaw_query_def qd = jaw_query_def_default();
  jaw_query *q = NULL, *qg = NULL;
  double t0 = bench_now_s();
  if (jaw_query_create(m, &qd, &q, &err) != JAW_STATUS_OK) {
    fprintf(stderr, "query: %s\n", err.message);
    return 1;
  }
  double query_build_s = bench_now_s() - t0;
  qd.exact_gap = 0;
  if (jaw_query_create(m, &qd, &qg, &err) != JAW_STATUS_OK) {
    fprintf(stderr, "query: %s\n", err.message);
    return 1;
  }
  fcl_set f;
  t0 = bench_now_s();
  if (fcl_create(m, &f, &err) != 0) {
    fprintf(stderr, "fcl: %s\n", err.message);
    return 1;
  }
  double fcl_build_s = bench_now_s() - t0;
  int np = f.np, occl = -1;
  for (int i = 0; i < np; ++i)
    if (m->def.contacts[i].kind == JAW_CONTACT_KIND_OCCLUSION) occl = i;
  printf("\n%s: build query %.2f s, FCL hierarchies %.2f s\n", label, query_build_s, fcl_build_s);

  /* stateless, near contact */
  near_poses(npose, poses);
  agreement as;
  memset(&as, 0, sizeof(as));
  for (int k = 0; k < npose; ++k) {
    jaw_collide_distance_result d[JAW_MAX_CONTACTS];
    jaw_query_pair qr[JAW_MAX_CONTACTS];
    if (jaw_query_pose(q, &poses[k], &err) != JAW_STATUS_OK) { /* warm-up */
      fprintf(stderr, "query at pose %d: %s\n", k, err.message);
      return 1;
    }
    TIME_MIN(reps, tq[k], jaw_query_pose(q, &poses[k], &err));
    jaw_query_get_pairs(q, qr, JAW_MAX_CONTACTS);
    jaw_query_pose(qg, &poses[k], &err);
    TIME_MIN(reps, tg[k], jaw_query_pose(qg, &poses[k], &err));
    fcl_all(&f, &poses[k], d);
    TIME_MIN(reps, tf[k], fcl_all(&f, &poses[k], d));
    agree(qr, d, np, k, &as);
    if (occl >= 0 && !d[occl].intersecting && d[occl].distance_mm > 0 && d[occl].distance_mm < 1.0)
      as.occl_near++;
  }
  /* coherent, along a run */
  int ns = nsteps > 0 ? record_sequence(m, nsteps, seq, &err) : 0;
  if (nsteps > 0 && ns < 2) {
    fprintf(stderr, "run: %s\n", err.message);
    return 1;
  }
  agreement ac;
  memset(&ac, 0, sizeof(ac));
  int mismatch = 0, first_mismatch = -1;
  answers aa = {.pts = pts_a}, ab = {.pts = pts_b};
  for (int k = 0; k < ns; ++k)
    tc[k] = INFINITY;
  for (int r = 0; r < reps && ns > 0; ++r) {
    jaw_query_def cdef = jaw_query_def_default();
    cdef.coherent = 1;
    jaw_query *qc = NULL;
    if (jaw_query_create(m, &cdef, &qc, &err) != JAW_STATUS_OK) {
      fprintf(stderr, "query: %s\n", err.message);
      return 1;
    }
    for (int k = 0; k < ns; ++k) {
      double s0 = bench_now_s();
      jaw_query_pose(qc, &seq[k], &err);
      double dt = bench_now_s() - s0;
      if (dt < tc[k]) tc[k] = dt;
      if (r == 0) { /* the same answers as a stateless query's */
        answers_get(qc, &aa);
        double s1 = bench_now_s();
        jaw_query_pose(q, &seq[k], &err);
        tcs[k] = bench_now_s() - s1;
        answers_get(q, &ab);
        if (!answers_equal(&aa, &ab)) {
          if (first_mismatch < 0) first_mismatch = k;
          mismatch++;
        }
      }
    }
    jaw_query_destroy(qc);
  }
  for (int k = 0; k < ns; ++k) {
    jaw_collide_distance_result d[JAW_MAX_CONTACTS];
    fcl_all(&f, &seq[k], d);
    TIME_MIN(reps, tcf[k], fcl_all(&f, &seq[k], d));
    jaw_query_pose(q, &seq[k], &err);
    jaw_query_pair qr[JAW_MAX_CONTACTS];
    jaw_query_get_pairs(q, qr, JAW_MAX_CONTACTS);
    agree(qr, d, np, k, &ac);
  }

  bench_stats sq = bench_stats_of(tq, npose), sf = bench_stats_of(tf, npose);
  printf("stateless, %d poses near contact: %d with a pair 0..1 mm apart (%d the teeth), %d "
         "touching or penetrating\n",
         npose, as.near_poses, as.occl_near, as.touch_poses);
  printf("  %-22s %10s %10s %10s %10s\n", "method (us per pose)", "p50", "p95", "mean", "max");
  print_row("query", tq, npose);
  print_row("query (sampled gaps)", tg, npose);
  print_row("fcl_distance", tf, npose);
  double r50 = sf.p50 / sq.p50, r95 = sf.p95 / sq.p95, rmean = sf.mean / sq.mean;
  printf("  ratio fcl_distance / query: x%.1f (p50), x%.1f (p95), x%.1f (mean)\n", r50, r95, rmean);
  print_agreement("stateless", &as);
  double rc50 = 0, rc95 = 0, rcmean = 0;
  bench_stats sc = {0}, scf = {0};
  if (ns > 0) {
    sc = bench_stats_of(tc, ns);
    scf = bench_stats_of(tcf, ns);
    printf("coherent, %d poses 1 ms apart (%.2f s of the run): %d with a pair 0..1 mm apart, %d "
           "touching or penetrating\n",
           ns, ns * m->def.sim.step_s, ac.near_poses, ac.touch_poses);
    printf("  %-22s %10s %10s %10s %10s\n", "method (us per pose)", "p50", "p95", "mean", "max");
    print_row("query (coherent)", tc, ns);
    print_row("query (stateless)", tcs, ns);
    print_row("fcl_distance", tcf, ns);
    rc50 = scf.p50 / sc.p50;
    rc95 = scf.p95 / sc.p95;
    rcmean = scf.mean / sc.mean;
    printf("  ratio fcl_distance / query: x%.1f (p50), x%.1f (p95), x%.1f (mean)\n", rc50, rc95,
           rcmean);
    print_agreement("coherent poses", &ac);
    printf("  coherent answers equal to stateless ones at %d of %d poses (first difference at "
           "pose %d)\n",
           ns - mismatch, ns, first_mismatch);
  }
  printf("csv,%s,%d,%.3f,%.3f,%.3f,%.3f,%.1f,%.1f,%d,%.3f,%.3f,%.3f,%.1f,%.1f,%.2e,%.2e,%d\n",
         label, npose, sq.p50 * 1e6, sq.p95 * 1e6, sf.p50 * 1e6, sf.p95 * 1e6, r50, r95, ns,
         sc.p50 * 1e6, sc.mean * 1e6, scf.mean * 1e6, rc50, rcmean, as.worst, ac.worst,
         as.missed + ac.missed);
  char buf[512];
  snprintf(buf, sizeof(buf),
           "poses near contact %s: %d of %d with a pair 0..1 mm apart >= half, %d touching >= 1",
           label, as.near_poses, npose, as.touch_poses);
  failed |= gate(buf, 2 * as.near_poses >= npose && as.touch_poses >= 1);
  snprintf(buf, sizeof(buf),
           "agreement %s: max gap difference %.2e / %.2e mm <= 0.01, %d missed intersections",
           label, as.worst, ac.worst, as.missed + ac.missed);
  failed |= gate(buf, as.worst <= 0.01 && ac.worst <= 0.01 && as.missed + ac.missed == 0);
  if (ns > 0) {
    snprintf(buf, sizeof(buf), "coherent equals stateless %s: %d of %d poses differ", label,
             mismatch, ns);
    failed |= gate(buf, mismatch == 0);
  }
  if (size_gates) {
    snprintf(buf, sizeof(buf),
             "speed stateless %s: fcl_distance / query = x%.1f (p50), x%.1f (p95) >= 50 [%s]",
             label, r50, r95, cpu);
    failed |= gate(buf, r50 >= 50 && r95 >= 50);
    if (ns > 0) {
      snprintf(buf, sizeof(buf),
               "speed coherent %s: fcl_distance / query = x%.1f (mean), x%.1f (p50) >= 500 [%s]",
               label, rcmean, rc50, cpu);
      failed |= gate(buf, rcmean >= 500 && rc50 >= 500);
    }
  }
  fflush(stdout);
  fcl_destroy(&f);
  jaw_query_destroy(q);
  jaw_query_destroy(qg);
  return failed;
}

int main(int argc, char **argv) {
  const char *model_path = JAW_SOURCE_DIR "/examples/chew.yaml";
  int counts[16], nc = 0, npose = 100, nsteps = 700, reps = 3, with_default = 0, failed = 0;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--poses") && i + 1 < argc)
      npose = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--steps") && i + 1 < argc)
      nsteps = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--reps") && i + 1 < argc)
      reps = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--default"))
      with_default = 1;
    else if (strstr(argv[i], ".yaml"))
      model_path = argv[i];
    else if (nc < 16)
      counts[nc++] = atoi(argv[i]);
  }
  if (npose < 1 || npose > MAX_POSES || nsteps < 0 || nsteps > MAX_POSES || reps < 1) {
    fprintf(stderr, "bench_query: --poses 1..%d, --steps 0..%d, --reps >= 1\n", MAX_POSES,
            MAX_POSES);
    return 2;
  }
  if (nc == 0) counts[nc++] = 100000;
  char cpu[256];
  bench_cpu_model(cpu, sizeof(cpu));
  printf("bench_query: %s, %d near-contact poses, %d coherent steps, best of %d calls each\n"
         "cpu: %s\n",
         model_path, npose, nsteps, reps, cpu);
  for (int c = 0; c < nc; ++c) {
    jaw_error err;
    jaw_error_clear(&err);
    bench_anatomy an;
    int total = (int)(counts[c] / TEETH_SHARE + 0.5);
    if (bench_anatomy_make(total, "ply", &an, &err) != JAW_STATUS_OK) {
      fprintf(stderr, "phantom: %s\n", err.message);
      return 1;
    }
    jaw_model_def *def = bench_anatomy_model_def(model_path, &an, &err);
    jaw_model *m = NULL;
    double t0 = bench_now_s();
    if (!def || jaw_model_compile(def, &m, &err) != JAW_STATUS_OK) {
      fprintf(stderr, "model: %s\n", err.message);
      return 1;
    }
    double compile_s = bench_now_s() - t0;
    jaw_model_def_destroy(def);
    char label[128];
    snprintf(label, sizeof(label), "dentitions %d + %d triangles (%ld in all)",
             an.part_triangles[1], an.part_triangles[3], an.triangles);
    printf("\n== %s; phantom %.1f s, model compile %.1f s\n", label, an.generate_s, compile_s);
    int teeth =
        an.part_triangles[1] < an.part_triangles[3] ? an.part_triangles[1] : an.part_triangles[3];
    failed |= bench_model(m, label, teeth >= 50000 && teeth <= 200000, npose, nsteps, reps, cpu);
    jaw_model_destroy(m);
    bench_anatomy_remove(&an);
  }
  if (with_default) {
    jaw_error err;
    jaw_model *m = NULL;
    if (jaw_model_load(model_path, &m, &err) != JAW_STATUS_OK) {
      fprintf(stderr, "model: %s\n", err.message);
      return 1;
    }
    printf("\n== default anatomy (%s as shipped)\n", model_path);
    failed |= bench_model(m, "default anatomy", 0, npose, nsteps, reps, cpu);
    jaw_model_destroy(m);
  }
  return failed;
}
