/* Real-time factor and contact cost of examples/open_close.yaml on the
 * default anatomy at several resolutions. For each total triangle count it
 * generates the phantom into a temporary directory, points the model's
 * meshes there, runs the whole simulation and prints:
 *   triangles, real-time factor, contact mean and 95th-percentile wall time
 *   per substep (detection + solve), model compile time (meshes + grids).
 *   It also reports the muscle layer's time per substep with every muscle
 *   split into --fibres F fibres (default 8: 18 muscles x 8 fibres).
 * Usage: bench_realtime [MODEL.yaml] [--fibres F] [N1 N2 ...]   (default 20000 200000)
 * Output: a table on stdout and CSV lines prefixed "csv," for scripts. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "jawsim/jawsim.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_d(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static void rm_dir(const char *dir) {
  for (int i = 0; i < JAW_PHANTOM_PARTS; ++i) {
    char p[1200];
    snprintf(p, sizeof(p), "%s/%s.ply", dir, jaw_phantom_part_name(i));
    unlink(p);
  }
  rmdir(dir);
}

int main(int argc, char **argv) {
  const char *model_path = JAW_SOURCE_DIR "/examples/open_close.yaml";
  int counts[16], nc = 0, fibres = 8;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--fibres") && i + 1 < argc)
      fibres = atoi(argv[++i]);
    else if (strstr(argv[i], ".yaml"))
      model_path = argv[i];
    else if (nc < 16)
      counts[nc++] = atoi(argv[i]);
  }
  if (nc == 0) {
    counts[nc++] = 20000;
    counts[nc++] = 200000;
  }
  printf("bench_realtime: %s\n", model_path);
  printf("fibres per muscle: %d\n", fibres);
  printf("%10s %10s %10s %12s %12s %12s %12s %10s %10s\n", "requested", "triangles", "rtf",
         "contact_mean_us", "contact_p95_us", "muscle_mean_us", "substep_us", "compile_s",
         "max_pen_mm");
  for (int c = 0; c < nc; ++c) {
    char dir[] = "/tmp/jawsim-bench-XXXXXX";
    if (!mkdtemp(dir)) return 1;
    jaw_error err;
    jaw_error_clear(&err);
    jaw_phantom_def pd = jaw_phantom_def_default();
    pd.triangles = counts[c];
    jaw_phantom ph;
    memset(&ph, 0, sizeof(ph));
    if (jaw_phantom_generate(&pd, &ph, &err) != JAW_OK ||
        jaw_phantom_write(&ph, dir, &err) != JAW_OK) {
      fprintf(stderr, "phantom: %s\n", err.message);
      return 1;
    }
    jaw_mesh *parts[JAW_PHANTOM_PARTS] = {ph.mandible,    ph.lower_teeth, ph.maxilla,
                                          ph.upper_teeth, ph.fossa_left,  ph.fossa_right};
    long tris = 0;
    for (int i = 0; i < JAW_PHANTOM_PARTS; ++i)
      tris += parts[i]->num_triangles;
    jaw_phantom_free(&ph);
    jaw_model_def *def = jaw_model_def_create();
    jaw_warnings probs;
    memset(&probs, 0, sizeof(probs));
    if (jaw_model_def_load(model_path, def, &probs, &err) != JAW_OK) {
      fprintf(stderr, "model: %s\n", err.message);
      return 1;
    }
    for (int k = 0; k < def->num_muscles; ++k)
      def->muscles[k].num_fibres = fibres;
    /* point every mesh of the model at the generated set (by file name) */
    for (int b = 0; b < def->num_bodies; ++b)
      for (int k = 0; k < def->bodies[b].num_meshes; ++k) {
        jaw_mesh_ref_def *mr = &def->bodies[b].meshes[k];
        const char *base = strrchr(mr->path, '/');
        base = base ? base + 1 : mr->path;
        char np[JAW_PATH_LEN];
        snprintf(np, sizeof(np), "%s/%s", dir, base);
        snprintf(mr->path, sizeof(mr->path), "%s", np);
      }
    jaw_model *model = NULL;
    double g0 = now_s();
    if (jaw_model_compile(def, &model, &err) != JAW_OK) {
      fprintf(stderr, "compile: %s\n", err.message);
      return 1;
    }
    free(def);
    jaw_sim_def sd = jaw_sim_def_default();
    sd.record_contact_timing = 1;
    double compile_s = now_s() - g0; /* mesh loading and distance grids */
    jaw_sim *sim = NULL;
    if (jaw_sim_create(model, &sd, &sim, &err) != JAW_OK) {
      fprintf(stderr, "sim: %s\n", err.message);
      return 1;
    }
    long nsteps = (long)(model->def.sim.duration_s / model->def.sim.step_s + 0.5);
    double max_pen = 0;
    double w0 = now_s();
    for (long i = 0; i < nsteps; ++i) {
      if (jaw_sim_step(sim, &err) != JAW_OK) {
        fprintf(stderr, "step: %s\n", err.message);
        break;
      }
      jaw_sim_state st;
      jaw_sim_get_state(sim, &st);
      if (st.max_penetration_mm > max_pen) max_pen = st.max_penetration_mm;
    }
    double wall = now_s() - w0;
    const double *tm;
    int n = jaw_sim_contact_timings(sim, &tm);
    double *sorted = malloc(sizeof(double) * (size_t)(n ? n : 1));
    double mean = 0;
    for (int i = 0; i < n; ++i) {
      sorted[i] = tm[i];
      mean += tm[i];
    }
    mean /= n ? n : 1;
    qsort(sorted, (size_t)n, sizeof(double), cmp_d);
    double p95 = n ? sorted[(int)(0.95 * (n - 1))] : 0;
    const double *mt;
    int nmt = jaw_sim_muscle_timings(sim, &mt);
    double mmean = 0;
    for (int i = 0; i < nmt; ++i)
      mmean += mt[i];
    mmean /= nmt ? nmt : 1;
    double simt = jaw_sim_time(sim);
    printf("%10d %10ld %10.3f %12.1f %12.1f %12.2f %12.1f %10.2f %10.3f\n", counts[c], tris,
           simt / wall, mean * 1e6, p95 * 1e6, mmean * 1e6, n ? wall / n * 1e6 : 0, compile_s,
           max_pen);
    printf("csv,%d,%ld,%.4f,%.2f,%.2f,%.3f,%.2f,%.3f,%.4f\n", counts[c], tris, simt / wall,
           mean * 1e6, p95 * 1e6, mmean * 1e6, n ? wall / n * 1e6 : 0, compile_s, max_pen);
    fflush(stdout);
    free(sorted);
    jaw_sim_destroy(sim);
    jaw_model_destroy(model);
    rm_dir(dir);
  }
  return 0;
}
