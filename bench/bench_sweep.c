/* bench_sweep: sweep throughput, runs per minute, of one sweep file run three ways side by
 * side in one process's lifetime: 1 local worker, 2 local workers, and 2 MPI ranks
 * (`mpirun -np 2 --oversubscribe jawsim sweep ...`, where mpirun and an MPI build of jawsim
 * are there), and the parallel efficiency of each: its runs per minute / (workers x the
 * 1-worker runs per minute). Each mode sweeps into a fresh directory; the time is the wall
 * time of the whole sweep, the base model's compile included (as a user waits for it).
 *
 * The sweep: the default jaw's opening task (examples/opening.yaml) cut to --duration s
 * (default 0.3), opener strength over --runs values (default 16) from 0.3 to 1.0.
 *
 * Gate: the 2-worker parallel efficiency at least --min-efficiency (default 0.6); the exit
 * status is 1 when it fails. On a 2-core machine, a second worker cannot give more than 2x;
 * the base model's compile (about 2 s, once per sweep and per MPI rank) is serial.
 *
 * usage: bench_sweep [--runs N] [--duration S] [--min-efficiency E] [--jawsim PATH]
 *                    [--out DIR] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "jawsim/jawsim.h"
#include "stats.h"

static void write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  if (!f || fputs(text, f) < 0 || fclose(f) != 0) {
    fprintf(stderr, "bench_sweep: cannot write %s\n", path);
    exit(2);
  }
}

/* The wall time of a local sweep on `workers`, s; -1 on failure. */
static double local_sweep(const char *sweep, const char *out, int workers, int runs) {
  jaw_study_def *def = malloc(sizeof(*def));
  jaw_error err;
  if (!def || jaw_study_load(sweep, def, &err) != JAW_STATUS_OK) {
    fprintf(stderr, "bench_sweep: %s\n", def ? err.message : "out of memory");
    free(def);
    return -1;
  }
  jaw_study_run_def rd = jaw_study_run_def_default();
  rd.out_dir = out;
  rd.workers = workers;
  jaw_study_summary s;
  double t0 = bench_now_s();
  jaw_status st = jaw_study_run(def, &rd, &s, &err);
  double wall = bench_now_s() - t0;
  free(def);
  if (st != JAW_STATUS_OK || s.done != runs || s.failed) {
    fprintf(stderr, "bench_sweep: the %d-worker sweep: %s (%d of %d runs, %d failed)\n", workers,
            st == JAW_STATUS_OK ? "incomplete" : err.message, s.done, runs, s.failed);
    return -1;
  }
  return wall;
}

/* The wall time of the sweep under mpirun -np 2, s; NAN when MPI is not there, -1 on
 * failure. */
static double mpi_sweep(const char *jawsim, const char *sweep, const char *out) {
  if (system("command -v mpirun >/dev/null 2>&1") != 0) return NAN;
  char cmd[2048];
  snprintf(cmd, sizeof(cmd),
           "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np 2 --oversubscribe "
           "%s sweep %s -o %s -q 2>&1",
           jawsim, sweep, out);
  double t0 = bench_now_s();
  FILE *p = popen(cmd, "r");
  if (!p) return -1;
  char buf[4096];
  size_t n = fread(buf, 1, sizeof(buf) - 1, p);
  buf[n] = 0;
  int st = pclose(p);
  double wall = bench_now_s() - t0;
  if (strstr(buf, "built without MPI")) return NAN;
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
    fprintf(stderr, "bench_sweep: mpirun failed:\n%s\n", buf);
    return -1;
  }
  return wall;
}

int main(int argc, char **argv) {
  int runs = 16;
  double duration = 0.3, min_eff = 0.6;
  char jawsim[1024], out[1024];
  snprintf(jawsim, sizeof(jawsim), "%s", "./jawsim");
  snprintf(out, sizeof(out), "%s", "bench_sweep_out");
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--runs") && i + 1 < argc)
      runs = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--duration") && i + 1 < argc)
      duration = atof(argv[++i]);
    else if (!strcmp(argv[i], "--min-efficiency") && i + 1 < argc)
      min_eff = atof(argv[++i]);
    else if (!strcmp(argv[i], "--jawsim") && i + 1 < argc)
      snprintf(jawsim, sizeof(jawsim), "%s", argv[++i]);
    else if (!strcmp(argv[i], "--out") && i + 1 < argc)
      snprintf(out, sizeof(out), "%s", argv[++i]);
    else {
      fprintf(stderr, "usage: bench_sweep [--runs N] [--duration S] [--min-efficiency E] "
                      "[--jawsim PATH] [--out DIR]\n");
      return 2;
    }
  }
  if (runs < 2 || runs > 1000 || !(duration > 0)) {
    fprintf(stderr, "bench_sweep: --runs 2..1000 and --duration > 0\n");
    return 2;
  }
  char cmd[2200], path[1200], text[2048];
  snprintf(cmd, sizeof(cmd), "rm -rf '%s' && mkdir -p '%s'", out, out);
  if (system(cmd) != 0) return 2;
  snprintf(path, sizeof(path), "%s/base.yaml", out);
  snprintf(text, sizeof(text), "include: %s/examples/opening.yaml\nsimulation:\n  duration_s: %g\n",
           JAW_SOURCE_DIR, duration);
  write_text(path, text);
  char sweep[1200];
  snprintf(sweep, sizeof(sweep), "%s/sweep.yaml", out);
  snprintf(text, sizeof(text),
           "model: base.yaml\nparameters:\n  - {path: strength.openers, range: [0.3, 1.0], "
           "steps: %d}\nmetrics: [max_opening_mm]\n",
           runs);
  write_text(sweep, text);
  char cpu[256];
  bench_cpu_model(cpu, sizeof(cpu));
  printf("bench_sweep: CPU %s, %ld online cores\n", cpu, sysconf(_SC_NPROCESSORS_ONLN));
  printf("  sweep: %d runs of examples/opening.yaml cut to %.3g s (strength.openers 0.3..1.0)\n",
         runs, duration);
  char o1[1300], o2[1300], om[1300];
  snprintf(o1, sizeof(o1), "%s/w1", out);
  snprintf(o2, sizeof(o2), "%s/w2", out);
  snprintf(om, sizeof(om), "%s/mpi2", out);
  double w1 = local_sweep(sweep, o1, 1, runs);
  double w2 = w1 > 0 ? local_sweep(sweep, o2, 2, runs) : -1;
  double wm = w2 > 0 ? mpi_sweep(jawsim, sweep, om) : -1;
  if (w1 <= 0 || w2 <= 0 || (wm < 0 && !isnan(wm))) return 1;
  double r1 = 60.0 * runs / w1, r2 = 60.0 * runs / w2;
  double e2 = r2 / (2 * r1);
  printf("  %-22s %8s %12s %11s\n", "mode", "wall s", "runs/minute", "efficiency");
  printf("  %-22s %8.2f %12.1f %11.2f\n", "local, 1 worker", w1, r1, 1.0);
  printf("  %-22s %8.2f %12.1f %11.2f\n", "local, 2 workers", w2, r2, e2);
  if (isnan(wm)) {
    printf("  %-22s %8s %12s %11s  (no mpirun or jawsim built without MPI)\n", "MPI, 2 ranks", "-",
           "-", "-");
  } else {
    double rm = 60.0 * runs / wm;
    printf("  %-22s %8.2f %12.1f %11.2f\n", "MPI, 2 ranks", wm, rm, rm / (2 * r1));
  }
  int pass = e2 >= min_eff;
  printf("  gate: 2-worker efficiency %.2f >= %.2f: %s\n", e2, min_eff, pass ? "passes" : "FAILS");
  return pass ? 0 : 1;
}
