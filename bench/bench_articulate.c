/* jawsim articulate's speed against real time: a 10 s motion sampled at 1 kHz (the five
 * articulator movements, 2 s each, or a motion CSV given on the command line) checked pose by
 * pose on the default anatomy, files written, as `jawsim articulate` does it (the checking
 * loop's wall time, jaw_articulate_summary.wall_s: the model's compile and the queries' creation
 * are not in it).
 * Usage: bench_articulate [MODEL.yaml] [MOTION.csv] [--reps R]
 * Output: the CPU model, the real-time factor (motion time / wall time) of the best of R runs
 * and the time per pose, on the default threads (one per processor) and on one, side by side
 * with a stateless query per pose on one thread (the pose query without its temporal culling,
 * the same band, sampled gaps and no contact points), and a GATE line: the articulation at least
 * 100x faster than real time on the default threads. Exits 1 when the gate fails. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "jawsim/jawsim.h"
#include "stats.h"

int main(int argc, char **argv) {
  const char *model_path = JAW_SOURCE_DIR "/examples/jaw_default.yaml", *motion_path = NULL;
  int reps = 3;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--reps") && i + 1 < argc)
      reps = atoi(argv[++i]);
    else if (strstr(argv[i], ".yaml"))
      model_path = argv[i];
    else
      motion_path = argv[i];
  }
  if (reps < 1) {
    fprintf(stderr, "bench_articulate: --reps >= 1\n");
    return 2;
  }
  jaw_error err;
  jaw_model *m = NULL;
  if (jaw_model_load(model_path, &m, &err) != JAW_STATUS_OK) {
    fprintf(stderr, "bench_articulate: %s: %s\n", model_path, err.message);
    return 2;
  }
  jaw_kin_def k;
  jaw_motion *mo = NULL;
  jaw_status st = jaw_kin_def_from_model(m, &k, &err);
  if (st == JAW_STATUS_OK && motion_path)
    st = jaw_motion_read_csv(motion_path, m, JAW_MOTION_FRAME_MODEL, &mo, &err);
  else if (st == JAW_STATUS_OK) {
    jaw_articulator_program p = jaw_articulator_program_default();
    p.num_moves = JAW_ARTIC_MOVEMENT_COUNT;
    static const double dist[JAW_ARTIC_MOVEMENT_COUNT] = {5, 5, 5, 20, 1};
    for (int i = 0; i < JAW_ARTIC_MOVEMENT_COUNT; ++i)
      p.moves[i] = (jaw_articulator_move){(jaw_articulator_movement)i, dist[i], 2.0, 1};
    p.rate_hz = 1000;
    st = jaw_articulator_motion(&p, &k, &mo, &err);
  }
  if (st != JAW_STATUS_OK) {
    fprintf(stderr, "bench_articulate: %s\n", err.message);
    jaw_model_destroy(m);
    return 2;
  }
  char dir[] = "/tmp/jaw_bench_articulate.XXXXXX";
  if (!mkdtemp(dir)) {
    perror("bench_articulate: mkdtemp");
    return 2;
  }
  char out[64];
  snprintf(out, sizeof(out), "%s/out", dir);
  double duration = mo->time_s[mo->count - 1] - mo->time_s[0];
  printf("bench_articulate: %s, %d poses over %.3f s (%s), best of %d\n", model_path, mo->count,
         duration, motion_path ? motion_path : "articulator program", reps);
  char cpu[256];
  bench_cpu_model(cpu, sizeof(cpu));
  printf("cpu: %s\n", cpu);
  /* the command's run: coherent query, files written; on one thread and on the default
   * (one per processor) */
  double best = INFINITY, best1 = INFINITY;
  jaw_articulate_summary s;
  for (int r = 0; r < reps; ++r)
    for (int one = 0; one < 2; ++one) {
      jaw_articulate_run_def rd = jaw_articulate_run_def_default();
      rd.out_dir = out;
      if (one) rd.articulate.threads = 1;
      if (jaw_articulate_run(m, mo, &rd, &s, &err) != JAW_STATUS_OK) {
        fprintf(stderr, "bench_articulate: %s\n", err.message);
        return 2;
      }
      double *b = one ? &best1 : &best;
      if (s.wall_s < *b) *b = s.wall_s;
    }
  long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  /* the same poses through a stateless query, for comparison */
  jaw_query_def qd = jaw_query_def_default();
  qd.band_mm = jaw_articulate_def_default().band_mm;
  qd.exact_gap = 0; /* as the articulation without --exact or --points */
  qd.points = 0;
  jaw_query *q = NULL;
  double stateless = INFINITY;
  if (jaw_query_create(m, &qd, &q, &err) == JAW_STATUS_OK) {
    for (int r = 0; r < reps; ++r) {
      double t0 = bench_now_s();
      for (int i = 0; i < mo->count; ++i)
        jaw_query_pose(q, &mo->pose[i], &err);
      double t = bench_now_s() - t0;
      if (t < stateless) stateless = t;
    }
  }
  jaw_query_destroy(q);
  double factor = duration / best;
  printf("  articulate (%ld threads)       %9.3f s  %8.2f us/pose  %8.1fx real time\n",
         cpus > 8 ? 8 : cpus, best, 1e6 * best / mo->count, factor);
  printf("  articulate (1 thread)         %9.3f s  %8.2f us/pose  %8.1fx real time\n", best1,
         1e6 * best1 / mo->count, duration / best1);
  printf("  stateless query per pose      %9.3f s  %8.2f us/pose  %8.1fx real time\n", stateless,
         1e6 * stateless / mo->count, duration / stateless);
  printf("  ratio stateless / articulate: x%.2f\n", stateless / best);
  printf("csv,%d,%.6f,%.6f,%.6f,%.2f\n", mo->count, duration, best, stateless, factor);
  int ok = factor >= 100;
  printf("GATE articulate real time: %.1fx >= 100x: %s\n", factor, ok ? "PASS" : "FAIL");
  char cmd[128];
  snprintf(cmd, sizeof(cmd), "rm -rf '%s'", dir);
  if (system(cmd) != 0) fprintf(stderr, "bench_articulate: could not remove %s\n", dir);
  jaw_motion_destroy(mo);
  jaw_model_destroy(m);
  return ok ? 0 : 1;
}
