/* jaw_run: run a model for its duration, one output step at a time: each
 * step's sample goes to the result files (run_files.h) and to the summary
 * (run_summary.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/clock.h"
#include "jawsim/output.h"
#include "output/run_files.h"
#include "output/run_summary.h"

jaw_run_def jaw_run_def_default(void) {
  jaw_run_def d;
  memset(&d, 0, sizeof(d));
  d.write_files = 1;
  return d;
}

/* Read the sample of the simulation's current output step. */
static void sample_read(const jaw_sim *sim, jaw_run_sample *s) {
  jaw_sim_get_state(sim, &s->state);
  jaw_sim_get_muscles(sim, s->muscles, s->num_muscles);
  jaw_sim_get_ligaments(sim, s->ligaments, JAW_MAX_LIGAMENTS);
  jaw_sim_get_boluses(sim, s->boluses, JAW_MAX_BOLUSES);
  jaw_sim_get_loads(sim, s->loads, JAW_MAX_LOADS);
}

jaw_status jaw_run(const jaw_model *model, const jaw_run_def *def, jaw_run_summary *summary,
                   jaw_error *err) {
  jaw_run_def d = def ? *def : jaw_run_def_default();
  jaw_run_files rf;
  memset(&rf, 0, sizeof(rf));
  int write = d.write_files && d.out_dir;
  jaw_status st = write ? jaw_run_files_open(&rf, model, d.out_dir, d.points, d.write_model, err)
                        : JAW_STATUS_OK;
  if (st != JAW_STATUS_OK) return st;
  jaw_sim *sim = NULL;
  double wall0 = jaw_clock_s();
  st = jaw_sim_create(model, NULL, &sim, err);
  if (st != JAW_STATUS_OK) {
    jaw_run_files_abort(&rf);
    return st;
  }
  jaw_run_sample smp;
  memset(&smp, 0, sizeof(smp));
  smp.num_muscles = model->def.num_muscles;
  smp.num_ligaments = model->def.num_ligaments;
  smp.muscles = calloc((size_t)(smp.num_muscles ? smp.num_muscles : 1), sizeof(*smp.muscles));
  if (!smp.muscles) {
    jaw_sim_destroy(sim);
    jaw_run_files_abort(&rf);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "run: out of memory");
  }
  smp.num_boluses = jaw_sim_get_boluses(sim, NULL, 0);
  smp.num_loads = jaw_sim_get_loads(sim, NULL, 0);
  sample_read(sim, &smp);
  jaw_run_acc acc;
  jaw_run_acc_begin(&acc, model, &smp);
  if (write && rf.stale_removed > 0)
    jaw_warnings_add(&acc.sum.warnings,
                     "removed %d temporary file(s) that an interrupted run left in '%s'",
                     rf.stale_removed, d.out_dir);
  /* the overlap of the starting pose counts too (no substep has measured it) */
  double pen0 = jaw_sim_get_initial_penetration(sim, NULL);
  if (pen0 > acc.sum.max_penetration_mm) acc.sum.max_penetration_mm = pen0;
  if (write) {
    jaw_run_files_rows(&rf, &smp);
    st = jaw_run_files_maps(&rf, sim, smp.state.time_s, err);
    if (st == JAW_STATUS_OK && d.points) st = jaw_run_files_points(&rf, sim, smp.state.time_s, err);
  }
  double duration = model->def.sim.duration_s;
  long nsteps = (long)floor(duration / model->def.sim.step_s + 0.5);
  long report_every = nsteps / 100 > 0 ? nsteps / 100 : 1;
  for (long i = 0; i < nsteps && st == JAW_STATUS_OK; ++i) {
    if (d.cancel && *d.cancel) {
      st = jaw_error_set(err, JAW_STATUS_ERR_CANCELLED, NULL, -1, -1, NULL, -1,
                         "run stopped on request at t = %.3f s of %.3f s", smp.state.time_s,
                         duration);
      break;
    }
    if ((st = jaw_sim_step(sim, err)) != JAW_STATUS_OK) break;
    sample_read(sim, &smp);
    if (write && (st = jaw_run_files_maps(&rf, sim, smp.state.time_s, err)) != JAW_STATUS_OK) break;
    if (write && d.points && (st = jaw_run_files_points(&rf, sim, smp.state.time_s, err))) break;
    if (write) {
      jaw_run_files_rows(&rf, &smp);
      /* a full disk stops the run now, not after it has simulated to the end */
      if ((st = jaw_run_files_check(&rf, err)) != JAW_STATUS_OK) break;
    }
    jaw_run_acc_add(&acc, &smp);
    if (d.progress && (i % report_every == 0 || i == nsteps - 1))
      d.progress(d.progress_user, smp.state.time_s, duration, JAW_PROGRESS_UNIT_SECONDS,
                 jaw_clock_s() - wall0);
  }
  jaw_run_acc_end(&acc, model, sim, &smp, jaw_clock_s() - wall0);
  jaw_sim_destroy(sim);
  free(smp.muscles);
  jaw_status run_st = st;
  if (st == JAW_STATUS_OK && write) {
    FILE *f = jaw_run_files_summary(&rf, err);
    if (f) jaw_run_acc_write_json(&acc, model, f);
    st = f ? jaw_run_files_commit(&rf, d.plots, err) : JAW_STATUS_ERR_IO;
  }
  jaw_run_files_abort(&rf);
  /* a failed run still reports how far it got; failed files report nothing */
  if (summary && (st == JAW_STATUS_OK || run_st != JAW_STATUS_OK)) *summary = acc.sum;
  return st;
}
