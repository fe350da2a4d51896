/* The pose query against FCL's exact distance on the same poses, side by side in one run.
 *
 * For each anatomy size it generates the phantom, runs a model (default examples/clench.yaml:
 * teeth and joints in contact) and keeps the mandible's pose at --poses evenly spaced steps.
 * At each pose it times, after one untimed warm-up call:
 *   query        jaw_query_pose, stateless, every pair's minimum gap exact (the default)
 *   query_grid   the same with exact_gap = 0 (the distance grids' sampled gaps only)
 *   fcl_distance jaw_collide_distance of every contact pair's meshes (FCL OBBRSS), summed
 * and checks that the query's exact gaps agree with FCL's (within 0.02 mm where 0 < gap < 2 mm)
 * and that every intersection FCL finds is reported as penetration.
 * Usage: bench_query [MODEL.yaml] [--poses N] [--reps R] [N1 N2 ...]  (default 20000 200000)
 * Output: the CPU model, a table per size, ratios of mean times (fcl_distance / query), CSV
 * lines prefixed "csv,", and GATE lines: agreement with FCL at every size, and at sizes of
 * 150k..250k triangles the query no slower than FCL's distance. Exits 1 when a gate fails. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anatomy.h"
#include "core/mat3.h"
#include "jawsim/jawsim.h"
#include "stats.h"

#define MAX_POSES 400

/* Poses of the mandible at `count` evenly spaced output steps of a run of the model. */
static int record_poses(const jaw_model *m, int count, jaw_pose *poses, jaw_error *err) {
  jaw_sim *sim = NULL;
  if (jaw_sim_create(m, NULL, &sim, err) != JAW_STATUS_OK) return -1;
  long steps = (long)(m->def.sim.duration_s / m->def.sim.step_s + 0.5);
  int k = 0;
  for (long i = 1; i <= steps && k < count; ++i) {
    if (jaw_sim_step(sim, err) != JAW_STATUS_OK) break;
    if (i == (long)((double)(k + 1) * steps / count)) {
      jaw_sim_state s;
      jaw_sim_get_state(sim, &s);
      const double *o = s.orientation; /* w, x, y, z */
      jaw_quat_to_mat3((jaw_quat){o[0], o[1], o[2], o[3]}, poses[k].R);
      memcpy(poses[k].t_mm, s.position_mm, sizeof(poses[k].t_mm));
      k++;
    }
  }
  jaw_sim_destroy(sim);
  return k;
}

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

int main(int argc, char **argv) {
  const char *model_path = JAW_SOURCE_DIR "/examples/clench.yaml";
  int counts[16], nc = 0, npose = 40, reps = 3, failed = 0;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--poses") && i + 1 < argc)
      npose = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--reps") && i + 1 < argc)
      reps = atoi(argv[++i]);
    else if (strstr(argv[i], ".yaml"))
      model_path = argv[i];
    else if (nc < 16)
      counts[nc++] = atoi(argv[i]);
  }
  if (npose < 1 || npose > MAX_POSES || reps < 1) {
    fprintf(stderr, "bench_query: --poses 1..%d, --reps >= 1\n", MAX_POSES);
    return 2;
  }
  if (nc == 0) {
    counts[nc++] = 20000;
    counts[nc++] = 200000;
  }
  char cpu[256];
  bench_cpu_model(cpu, sizeof(cpu));
  printf("bench_query: %s, %d poses, best of %d calls each\ncpu: %s\n", model_path, npose, reps,
         cpu);
  for (int c = 0; c < nc; ++c) {
    jaw_error err;
    jaw_error_clear(&err);
    bench_anatomy an;
    if (bench_anatomy_make(counts[c], "ply", &an, &err) != JAW_STATUS_OK) {
      fprintf(stderr, "phantom: %s\n", err.message);
      return 1;
    }
    jaw_model_def *def = bench_anatomy_model_def(model_path, &an, &err);
    jaw_model *m = NULL;
    if (!def || jaw_model_compile(def, &m, &err) != JAW_STATUS_OK) {
      fprintf(stderr, "model: %s\n", err.message);
      return 1;
    }
    jaw_model_def_destroy(def);
    static jaw_pose poses[MAX_POSES];
    int n = record_poses(m, npose, poses, &err);
    if (n < 1) {
      fprintf(stderr, "run: %s\n", err.message);
      return 1;
    }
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
    int np = m->def.num_contacts;
    jaw_collide_mesh *mov[JAW_MAX_CONTACTS], *fix[JAW_MAX_CONTACTS];
    t0 = bench_now_s();
    for (int i = 0; i < np; ++i) {
      const jaw_contact_def *cd = &m->def.contacts[i];
      if (jaw_collide_mesh_create(m->meshes[jaw_model_find_mesh(m, cd->moving_mesh)].mesh, &mov[i],
                                  &err) != JAW_STATUS_OK ||
          jaw_collide_mesh_create(m->meshes[jaw_model_find_mesh(m, cd->fixed_mesh)].mesh, &fix[i],
                                  &err) != JAW_STATUS_OK) {
        fprintf(stderr, "fcl: %s\n", err.message);
        return 1;
      }
    }
    double fcl_build_s = bench_now_s() - t0;
    double tq[MAX_POSES], tg[MAX_POSES], tf[MAX_POSES], worst = 0;
    int compared = 0, crossing = 0, missed = 0, near = 0;
    jaw_pose id = jaw_pose_identity();
    for (int k = 0; k < n; ++k) {
      jaw_collide_distance_result d[JAW_MAX_CONTACTS];
      jaw_query_pair qr[JAW_MAX_CONTACTS];
      if (jaw_query_pose(q, &poses[k], &err) != JAW_STATUS_OK || /* warm-up */
          jaw_query_pose(qg, &poses[k], &err) != JAW_STATUS_OK) {
        fprintf(stderr, "query at pose %d: %s\n", k, err.message);
        return 1;
      }
      TIME_MIN(reps, tq[k], jaw_query_pose(q, &poses[k], &err));
      jaw_query_get_pairs(q, qr, JAW_MAX_CONTACTS);
      TIME_MIN(reps, tg[k], jaw_query_pose(qg, &poses[k], &err));
      for (int i = 0; i < np; ++i)
        jaw_collide_distance(mov[i], &poses[k], fix[i], &id, &d[i], &err);
      TIME_MIN(reps, tf[k],
               for (int i = 0; i < np; ++i)
                   jaw_collide_distance(mov[i], &poses[k], fix[i], &id, &d[i], &err));
      int any_near = 0;
      for (int i = 0; i < np; ++i) {
        if (d[i].intersecting) {
          crossing++;
          any_near = 1;
          if (!qr[i].penetrating) missed++;
        } else if (d[i].distance_mm > 0 && d[i].distance_mm < 2.0) {
          compared++;
          any_near |= d[i].distance_mm < 0.5;
          worst = fmax(worst, fabs(qr[i].min_gap_mm - d[i].distance_mm));
        }
      }
      near += any_near;
    }
    bench_stats sq = bench_stats_of(tq, n), sg = bench_stats_of(tg, n), sf = bench_stats_of(tf, n);
    long tris = an.triangles;
    printf("\n%ld triangles: %d poses (%d with a pair within 0.5 mm or crossing); build query "
           "%.2f s, FCL hierarchies %.2f s\n",
           tris, n, near, query_build_s, fcl_build_s);
    printf("  %-14s %10s %10s %10s %10s\n", "method", "mean_us", "p50_us", "p95_us", "max_us");
    const char *names[3] = {"query", "query_grid", "fcl_distance"};
    bench_stats *all[3] = {&sq, &sg, &sf};
    for (int i = 0; i < 3; ++i)
      printf("  %-14s %10.1f %10.1f %10.1f %10.1f\n", names[i], all[i]->mean * 1e6,
             all[i]->p50 * 1e6, all[i]->p95 * 1e6, all[i]->max * 1e6);
    double ratio = sq.mean > 0 ? sf.mean / sq.mean : 0,
           ratio_g = sg.mean > 0 ? sf.mean / sg.mean : 0;
    printf("  ratio fcl_distance / query: x%.2f (mean), x%.2f (p95); fcl_distance / query_grid: "
           "x%.2f\n",
           ratio, sq.p95 > 0 ? sf.p95 / sq.p95 : 0, ratio_g);
    printf("  agreement: %d gaps in (0, 2) mm, largest |query - FCL| %.2e mm; %d intersections, "
           "%d not reported as penetration\n",
           compared, worst, crossing, missed);
    printf("csv,%ld,%d,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.3f,%.2e,%d\n", tris, n, sq.mean * 1e6,
           sq.p95 * 1e6, sg.mean * 1e6, sf.mean * 1e6, sf.p95 * 1e6, ratio, ratio_g, worst, missed);
    int agree = worst <= 0.02 && missed == 0;
    printf("GATE agreement %ld triangles: max gap difference %.2e mm <= 0.02, %d missed "
           "intersections: %s\n",
           tris, worst, missed, agree ? "PASS" : "FAIL");
    failed |= !agree;
    if (tris >= 150000 && tris <= 250000) {
      printf("GATE speed %ld triangles: fcl_distance / query = x%.2f >= 1 [%s]: %s\n", tris, ratio,
             cpu, ratio >= 1 ? "PASS" : "FAIL");
      failed |= ratio < 1;
    }
    fflush(stdout);
    for (int i = 0; i < np; ++i) {
      jaw_collide_mesh_destroy(mov[i]);
      jaw_collide_mesh_destroy(fix[i]);
    }
    jaw_query_destroy(q);
    jaw_query_destroy(qg);
    jaw_model_destroy(m);
    bench_anatomy_remove(&an);
  }
  return failed;
}
