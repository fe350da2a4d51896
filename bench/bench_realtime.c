/* Real-time factor and contact cost of examples/open_close.yaml on the
 * default anatomy at several resolutions. For each total triangle count it
 * generates the phantom into a temporary directory, points the model's
 * meshes there, runs the whole simulation and prints:
 *   triangles, real-time factor, contact mean and 95th-percentile wall time
 *   per substep (detection + solve), model compile time (meshes + grids).
 *   It also reports the applied-force stage's time per substep (program, activations,
 *   muscles, ligaments, boluses, loads) with every muscle split into --fibres F fibres
 *   (default 8: 18 muscles x 8 fibres).
 * Usage: bench_realtime [MODEL.yaml] [--fibres F] [--solver implicit|bullet] [N1 N2 ...]
 *        (default 20000 200000; the solver defaults to the model's contact.solver)
 * Output: a table on stdout, CSV lines prefixed "csv," for scripts and, at
 * sizes of 150k..250k triangles, GATE lines: real-time factor >= 1, and the applied-force
 * stage (muscles, ligaments, boluses, loads) at most 3 % of a substep. Exits 1 when a gate
 * fails. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anatomy.h"
#include "jawsim/jawsim.h"
#include "stats.h"

int main(int argc, char **argv) {
  const char *model_path = JAW_SOURCE_DIR "/examples/open_close.yaml";
  int counts[16], nc = 0, fibres = 8, solver = -1, failed = 0;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--fibres") && i + 1 < argc)
      fibres = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--solver") && i + 1 < argc)
      solver =
          !strcmp(argv[++i], "bullet") ? JAW_CONTACT_SOLVER_BULLET : JAW_CONTACT_SOLVER_IMPLICIT;
    else if (strstr(argv[i], ".yaml"))
      model_path = argv[i];
    else if (nc < 16)
      counts[nc++] = atoi(argv[i]);
  }
  if (nc == 0) {
    counts[nc++] = 20000;
    counts[nc++] = 200000;
  }
  char cpu[256];
  bench_cpu_model(cpu, sizeof(cpu));
  printf("bench_realtime: %s\ncpu: %s\n", model_path, cpu);
  printf("fibres per muscle: %d\n", fibres);
  printf("%10s %10s %10s %12s %12s %12s %12s %10s %10s\n", "requested", "triangles", "rtf",
         "contact_mean_us", "contact_p95_us", "forces_mean_us", "substep_us", "compile_s",
         "max_pen_mm");
  for (int c = 0; c < nc; ++c) {
    jaw_error err;
    jaw_error_clear(&err);
    bench_anatomy an;
    if (bench_anatomy_make(counts[c], "ply", &an, &err) != JAW_STATUS_OK) {
      fprintf(stderr, "phantom: %s\n", err.message);
      return 1;
    }
    long tris = an.triangles;
    jaw_model_def *def = bench_anatomy_model_def(model_path, &an, &err);
    if (!def) {
      fprintf(stderr, "model: %s\n", err.message);
      return 1;
    }
    for (int k = 0; k < def->num_muscles; ++k)
      def->muscles[k].num_fibres = fibres;
    if (solver >= 0) def->contact.solver = (jaw_contact_solver)solver;
    const char *solver_name =
        def->contact.solver == JAW_CONTACT_SOLVER_BULLET ? "bullet" : "implicit";
    jaw_model *model = NULL;
    double g0 = bench_now_s();
    if (jaw_model_compile(def, &model, &err) != JAW_STATUS_OK) {
      fprintf(stderr, "compile: %s\n", err.message);
      return 1;
    }
    jaw_model_def_destroy(def);
    jaw_sim_def sd = jaw_sim_def_default();
    sd.record_timing = 1;
    double compile_s = bench_now_s() - g0; /* mesh loading and distance grids */
    jaw_sim *sim = NULL;
    if (jaw_sim_create(model, &sd, &sim, &err) != JAW_STATUS_OK) {
      fprintf(stderr, "sim: %s\n", err.message);
      return 1;
    }
    long nsteps = (long)(model->def.sim.duration_s / model->def.sim.step_s + 0.5);
    double max_pen = 0;
    double w0 = bench_now_s(), c0 = bench_cpu_s();
    for (long i = 0; i < nsteps; ++i) {
      if (jaw_sim_step(sim, &err) != JAW_STATUS_OK) {
        fprintf(stderr, "step: %s\n", err.message);
        break;
      }
      jaw_sim_state st;
      jaw_sim_get_state(sim, &st);
      if (st.max_penetration_mm > max_pen) max_pen = st.max_penetration_mm;
    }
    double wall = bench_now_s() - w0, share = wall > 0 ? (bench_cpu_s() - c0) / wall : 0;
    int n = jaw_sim_get_timings(sim, NULL, 0);
    jaw_sim_timing *tm = malloc(sizeof(jaw_sim_timing) * (size_t)(n ? n : 1));
    double *phase = malloc(sizeof(double) * (size_t)(n ? n : 1));
    if (!tm || !phase) {
      fprintf(stderr, "out of memory\n");
      return 1;
    }
    jaw_sim_get_timings(sim, tm, n);
    double mmean = 0;
    for (int i = 0; i < n; ++i) {
      phase[i] = tm[i].detect_s + tm[i].solve_s;
      mmean += tm[i].forces_s;
    }
    mmean /= n ? n : 1;
    bench_stats cs = bench_stats_of(phase, n);
    double mean = cs.mean, p95 = cs.p95;
    free(tm);
    free(phase);
    double simt = jaw_sim_get_time(sim);
    printf("%10d %10ld %10.3f %12.1f %12.1f %12.2f %12.1f %10.2f %10.3f\n", counts[c], tris,
           simt / wall, mean * 1e6, p95 * 1e6, mmean * 1e6, n ? wall / n * 1e6 : 0, compile_s,
           max_pen);
    printf("csv,%d,%ld,%.4f,%.2f,%.2f,%.3f,%.2f,%.3f,%.4f\n", counts[c], tris, simt / wall,
           mean * 1e6, p95 * 1e6, mmean * 1e6, n ? wall / n * 1e6 : 0, compile_s, max_pen);
    if (tris >= 150000 && tris <= 250000) {
      const char *name = strrchr(model_path, '/') ? strrchr(model_path, '/') + 1 : model_path;
      double substep = n ? wall / n : 0, fshare = substep > 0 ? mmean / substep : 0;
      printf("GATE %s [%s] %ld triangles: real-time factor %.2f vs >= 1x: %s (contact phase p95 "
             "%.1f us; %.0f %% of a core)\n",
             name, solver_name, tris, simt / wall, simt / wall >= 1.0 ? "PASS" : "FAIL", p95 * 1e6,
             100 * share);
      printf("GATE %s [%s] %ld triangles: applied-force stage (%d fibres) %.2f us = %.1f %% of "
             "the %.1f us substep vs <= 3 %%: %s\n",
             name, solver_name, tris, model->num_fibres, mmean * 1e6, 100 * fshare, substep * 1e6,
             fshare <= 0.03 ? "PASS" : "FAIL");
      failed |= simt / wall < 1.0 || fshare > 0.03;
    }
    fflush(stdout);
    jaw_sim_destroy(sim);
    jaw_model_destroy(model);
    bench_anatomy_remove(&an);
  }
  return failed;
}
