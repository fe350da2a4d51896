/* Strength sweeps: one run per strength factor of a muscle or group. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "jawsim/output.h"

jaw_sweep_def jaw_sweep_def_default(void) {
  jaw_sweep_def d;
  memset(&d, 0, sizeof(d));
  return d;
}

/* mkdir -p */
static int mkdir_one(const char *dir) {
  char buf[1024];
  snprintf(buf, sizeof(buf), "%s", dir);
  for (char *p = buf + 1; *p; ++p)
    if (*p == '/') {
      *p = 0;
      if (mkdir(buf, 0755) != 0 && errno != EEXIST) return -1;
      *p = '/';
    }
  if (mkdir(buf, 0755) != 0 && errno != EEXIST) return -1;
  return 0;
}

/* Members of `target` (a muscle or a group) as flags over the def's muscles,
 * resolved by compiling the def once. Returns the number of members. */
static int resolve_target(const jaw_model *m, const char *target, unsigned char *member) {
  memset(member, 0, JAW_MAX_MUSCLES);
  int mi = jaw_model_find_muscle(m, target);
  if (mi >= 0) {
    member[mi] = 1;
    return 1;
  }
  int g = jaw_model_find_group(m, target);
  if (g < 0) return 0;
  int n = 0;
  for (int i = 0; i < m->def.num_muscles; ++i)
    if (m->group_muscles[g][i]) {
      member[i] = 1;
      n++;
    }
  return n;
}

jaw_status jaw_sweep_strength(const jaw_model_def *def, const jaw_sweep_def *sw,
                              jaw_run_summary *summaries, jaw_error *err) {
  if (!def || !sw || !sw->target || !sw->out_dir || sw->num_factors < 1 ||
      sw->num_factors > JAW_SWEEP_MAX_VALUES)
    return jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1,
                         "sweep: need a target, an output directory and 1..%d factors",
                         JAW_SWEEP_MAX_VALUES);
  for (int k = 0; k < sw->num_factors; ++k)
    if (!(sw->factors[k] >= 0))
      return jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1,
                           "sweep: strength factor %d is %g; factors must be >= 0", k + 1,
                           sw->factors[k]);
  jaw_model *base = NULL;
  jaw_status st = jaw_model_compile(def, &base, err);
  if (st != JAW_OK) return st;
  unsigned char member[JAW_MAX_MUSCLES];
  int nmem = resolve_target(base, sw->target, member);
  jaw_model_destroy(base);
  if (nmem == 0)
    return jaw_error_set(err, JAW_ERR_INVALID, def->source_file, -1, -1,
                         "sweep: '%s' is neither a muscle nor a group of the model", sw->target);
  if (mkdir_one(sw->out_dir) != 0)
    return jaw_error_set(err, JAW_ERR_IO, sw->out_dir, -1, -1, "cannot create directory: %s",
                         strerror(errno));
  char csv_tmp[1200], csv_final[1200];
  snprintf(csv_final, sizeof(csv_final), "%s/sweep.csv", sw->out_dir);
  snprintf(csv_tmp, sizeof(csv_tmp), "%s/.sweep.csv.tmp.%ld", sw->out_dir, (long)getpid());
  FILE *f = fopen(csv_tmp, "w");
  if (!f)
    return jaw_error_set(err, JAW_ERR_IO, csv_tmp, -1, -1, "cannot write: %s", strerror(errno));
  fprintf(f, "strength_factor,max_opening_mm,max_lateral_mm,max_condyle_forward_mm,"
             "peak_tmj_force_left_N,peak_tmj_force_right_N,peak_occlusal_force_N,"
             "peak_other_force_N,max_penetration_mm,run_dir");
  for (int k = 0; k < def->num_probes; ++k)
    fprintf(f, ",peak_%s_N", def->probes[k].name);
  fputc('\n', f);
  jaw_model_def *d = malloc(sizeof(*d));
  if (!d) {
    fclose(f);
    unlink(csv_tmp);
    return jaw_error_set(err, JAW_ERR_NOMEM, NULL, -1, -1, "sweep: out of memory");
  }
  for (int k = 0; k < sw->num_factors && st == JAW_OK; ++k) {
    /* a copy of the def with the target's forces scaled */
    *d = *def;
    for (int i = 0; i < d->num_muscles; ++i)
      if (member[i]) d->muscles[i].hill.max_force_N *= sw->factors[k];
    jaw_model *m = NULL;
    st = jaw_model_compile(d, &m, err);
    if (st != JAW_OK) break;
    char run_dir[1100];
    snprintf(run_dir, sizeof(run_dir), "%s/run_%d", sw->out_dir, k + 1);
    jaw_run_def rd = jaw_run_def_default();
    rd.out_dir = run_dir;
    jaw_run_summary s;
    st = jaw_run(m, &rd, &s, err);
    jaw_model_destroy(m);
    if (st != JAW_OK) {
      char msg[sizeof(err->message)];
      snprintf(msg, sizeof(msg), "sweep run %d (%s x %g): %s", k + 1, sw->target, sw->factors[k],
               err ? err->message : "");
      if (err) snprintf(err->message, sizeof(err->message), "%s", msg);
      break;
    }
    if (summaries) summaries[k] = s;
    fprintf(f, "%.6g,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,run_%d", sw->factors[k],
            s.max_opening_mm, s.max_lateral_mm, s.max_condyle_forward_mm, s.peak_tmj_force_left_N,
            s.peak_tmj_force_right_N, s.peak_occlusal_force_N, s.peak_other_force_N,
            s.max_penetration_mm, k + 1);
    for (int q = 0; q < s.num_probes; ++q)
      fprintf(f, ",%.6f", s.peak_probe_force_N[q]);
    fputc('\n', f);
    if (sw->progress) sw->progress(sw->progress_user, k + 1, sw->num_factors, 0);
  }
  free(d);
  int bad = ferror(f) != 0;
  bad |= fclose(f) != 0;
  if (st == JAW_OK && bad) st = jaw_error_set(err, JAW_ERR_IO, csv_tmp, -1, -1, "write failed");
  if (st == JAW_OK && rename(csv_tmp, csv_final) != 0)
    st = jaw_error_set(err, JAW_ERR_IO, csv_final, -1, -1, "cannot rename: %s", strerror(errno));
  if (st != JAW_OK) unlink(csv_tmp);
  return st;
}
