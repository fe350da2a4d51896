/* Strength sweeps: one run per strength factor of a muscle or group. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/atomic_file.h"
#include "core/clock.h"
#include "jawsim/output.h"
#include "output/fs.h"

jaw_sweep_def jaw_sweep_def_default(void) {
  jaw_sweep_def d;
  memset(&d, 0, sizeof(d));
  return d;
}

/* Is `target` a muscle or a group of the def? */
static int is_target(const jaw_model_def *def, const char *target) {
  for (int i = 0; i < def->num_muscles; ++i)
    if (!strcmp(def->muscles[i].name, target)) return 1;
  for (int g = 0; g < def->num_groups; ++g)
    if (!strcmp(def->groups[g].name, target)) return 1;
  return 0;
}

jaw_status jaw_sweep_strength(const jaw_model_def *def, const jaw_sweep_def *sw,
                              jaw_run_summary *summaries, jaw_error *err) {
  if (!def || !sw || !sw->target || !sw->out_dir || sw->num_factors < 1 ||
      sw->num_factors > JAW_SWEEP_MAX_VALUES)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "sweep: need a target, an output directory and 1..%d factors",
                         JAW_SWEEP_MAX_VALUES);
  for (int k = 0; k < sw->num_factors; ++k)
    if (!(sw->factors[k] >= 0))
      return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                           "sweep: strength factor %d is %g; factors must be >= 0", k + 1,
                           sw->factors[k]);
  if (!is_target(def, sw->target))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, def->source_file, -1, -1, NULL, -1,
                         "sweep: '%s' is neither a muscle nor a group of the model", sw->target);
  if (def->num_strength >= JAW_MAX_STRENGTH)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, def->source_file, -1, -1, NULL, -1,
                         "sweep: the model already has JAW_MAX_STRENGTH = %d strength entries",
                         JAW_MAX_STRENGTH);
  jaw_status st = JAW_STATUS_OK;
  if (jaw_mkdir_p(sw->out_dir) != 0)
    return jaw_error_set(err, JAW_STATUS_ERR_IO, sw->out_dir, -1, -1, NULL, -1,
                         "cannot create directory: %s", strerror(errno));
  jaw_atomic_remove_stale(sw->out_dir); /* a killed sweep's sweep.csv; each run sweeps its own */
  char csv_path[JAW_ATOMIC_PATH_LEN];
  snprintf(csv_path, sizeof(csv_path), "%s/sweep.csv", sw->out_dir);
  jaw_atomic_file af;
  if ((st = jaw_atomic_open(&af, csv_path, err)) != JAW_STATUS_OK) return st;
  FILE *f = af.f;
  fprintf(f, "strength_factor,max_opening_mm,max_incisal_displacement_mm,max_lateral_mm,"
             "max_condyle_forward_mm,"
             "peak_tmj_force_left_N,peak_tmj_force_right_N,peak_occlusal_force_N,"
             "peak_other_force_N,max_penetration_mm,run_dir");
  for (int k = 0; k < def->num_probes; ++k)
    fprintf(f, ",peak_%s_N", def->probes[k].name);
  fputc('\n', f);
  /* the summaries, for the plot: the caller's array or one of our own */
  jaw_run_summary *own = summaries ? NULL : calloc((size_t)sw->num_factors, sizeof(*own));
  jaw_run_summary *sums = summaries ? summaries : own;
  jaw_model_def *d = NULL;
  if (!sums) {
    jaw_atomic_abort(&af);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "sweep: out of memory");
  }
  if ((st = jaw_model_def_create(&d, err)) != JAW_STATUS_OK) {
    jaw_atomic_abort(&af);
    free(own);
    return st;
  }
  double wall0 = jaw_clock_s();
  /* the model as given, compiled once: every run borrows its meshes and contact data
   * (jaw_model_compile_shared), a strength factor changing neither */
  jaw_model *base = NULL;
  st = jaw_model_compile(def, &base, err);
  for (int k = 0; k < sw->num_factors && st == JAW_STATUS_OK; ++k) {
    /* a copy of the def with one more strength entry: the target x factor */
    *d = *def;
    jaw_strength_def *sd = &d->strength[d->num_strength++];
    snprintf(sd->target, sizeof(sd->target), "%s", sw->target);
    sd->factor = sw->factors[k];
    jaw_model *m = NULL;
    st = jaw_model_compile_shared(d, base, &m, err);
    if (st != JAW_STATUS_OK) break;
    char run_dir[1100];
    snprintf(run_dir, sizeof(run_dir), "%s/run_%d", sw->out_dir, k + 1);
    jaw_run_def rd = jaw_run_def_default();
    rd.out_dir = run_dir;
    rd.cancel = sw->cancel;
    jaw_run_summary s;
    st = jaw_run(m, &rd, &s, err);
    jaw_model_destroy(m);
    if (st != JAW_STATUS_OK) {
      char msg[sizeof(err->message)];
      snprintf(msg, sizeof(msg), "sweep run %d (%s x %g): %s", k + 1, sw->target, sw->factors[k],
               err ? err->message : "");
      if (err) snprintf(err->message, sizeof(err->message), "%s", msg);
      break;
    }
    sums[k] = s;
    /* an opening that is not measured (no upper incisal point) is an empty field */
    fprintf(f, "%.6g,", sw->factors[k]);
    if (isfinite(s.max_opening_mm)) fprintf(f, "%.6f", s.max_opening_mm);
    fprintf(f, ",%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,run_%d", s.max_incisal_displacement_mm,
            s.max_lateral_mm, s.max_condyle_forward_mm, s.peak_tmj_force_left_N,
            s.peak_tmj_force_right_N, s.peak_occlusal_force_N, s.peak_other_force_N,
            s.max_penetration_mm, k + 1);
    for (int q = 0; q < s.num_probes; ++q)
      fprintf(f, ",%.6f", s.peak_probe_force_N[q]);
    fputc('\n', f);
    if (sw->progress)
      sw->progress(sw->progress_user, k + 1, sw->num_factors, JAW_PROGRESS_UNIT_RUNS,
                   jaw_clock_s() - wall0);
  }
  jaw_model_def_destroy(d);
  jaw_model_destroy(base);
  if (st != JAW_STATUS_OK) {
    jaw_atomic_abort(&af);
    free(own);
    return st;
  }
  st = jaw_atomic_commit(&af, err);
  if (st == JAW_STATUS_OK) {
    char svg[JAW_ATOMIC_PATH_LEN];
    snprintf(svg, sizeof(svg), "%s/sweep.svg", sw->out_dir);
    st = jaw_plot_sweep(svg, sw->target, sw->num_factors, sw->factors, sums, err);
  }
  free(own);
  return st;
}
