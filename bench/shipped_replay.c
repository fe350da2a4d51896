/* Bench helper: the shipped contact method replayed at recorded poses. */
#include "shipped_replay.h"

#include <stdlib.h>
#include <string.h>

#include "core/mat3.h"
#include "model/contact_data.h"
#include "physics/world.h"

struct bench_shipped {
  jaw_world_def wd;                /* pose fields are set per run */
  double Rp[9];                    /* principal axes of the body in the model frame */
  jaw_v3 com;                      /* centre of mass at rest, model frame */
  double *local[JAW_MAX_CONTACTS]; /* sample points in the principal frame */
  int num_pairs;
  double h; /* substep, s */
};

void bench_shipped_destroy(bench_shipped *s) {
  if (!s) return;
  for (int i = 0; i < JAW_MAX_CONTACTS; ++i)
    free(s->local[i]);
  free(s);
}

jaw_status bench_shipped_create(const jaw_model *model, bench_shipped **out, jaw_error *err) {
  *out = NULL;
  if (model->dynamic_body < 0 || !model->contact_data)
    return jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1, "bench: model has no contacts");
  for (int j = 0; j < 2; ++j)
    if (model->def.tmj[j].mode == JAW_TMJ_ANALYTIC)
      return jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1,
                           "bench: the replay supports mesh TMJs only (tmj %d is analytic)", j);
  bench_shipped *s = calloc(1, sizeof(*s));
  if (!s) return jaw_error_set(err, JAW_ERR_NOMEM, NULL, -1, -1, "bench: out of memory");
  const jaw_model_body *b = &model->bodies[model->dynamic_body];
  const jaw_sim_settings *ss = &model->def.sim;
  /* the body's principal frame exactly as the simulation builds it (sim.c) */
  double I[9], w[3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      I[3 * i + j] = b->mass.inertia_kg_mm2[i][j];
  jaw_mat3_sym_eigen(I, w, s->Rp);
  s->com = jaw_v3_load(b->mass.com_mm);
  s->h = ss->step_s / ss->substeps;
  jaw_world_def *wd = &s->wd;
  wd->mass_kg = b->mass.mass_kg;
  for (int k = 0; k < 3; ++k) {
    wd->inertia_kg_mm2[k] = w[k];
    wd->gravity_mm_s2[k] = ss->gravity_mm_s2[k];
  }
  wd->linear_damping = b->def.linear_damping;
  wd->angular_damping = b->def.angular_damping;
  wd->solver_iterations = model->def.contact.solver_iterations;
  wd->erp = model->def.contact.erp;
  wd->implicit_solver = model->def.contact.solver == JAW_SOLVER_IMPLICIT;
  wd->contacts = model->contact_data;
  s->num_pairs = model->contact_data->num_pairs;
  for (int i = 0; i < s->num_pairs; ++i) {
    const jaw_contact_pair_data *pd = &model->contact_data->pairs[i];
    s->local[i] = malloc(sizeof(double) * 3 * (size_t)(pd->num_points ? pd->num_points : 1));
    if (!s->local[i]) {
      bench_shipped_destroy(s);
      return jaw_error_set(err, JAW_ERR_NOMEM, NULL, -1, -1, "bench: out of memory");
    }
    for (int k = 0; k < pd->num_points; ++k) {
      jaw_v3 x = jaw_v3_sub(jaw_v3_load(&pd->points_mm[3 * k]), s->com);
      jaw_v3_store(jaw_mat3_apply_t(s->Rp, x), &s->local[i][3 * k]);
    }
    wd->local_points[i] = s->local[i];
  }
  *out = s;
  return JAW_OK;
}

jaw_status bench_shipped_run(bench_shipped *s, const double R[9], const double t_mm[3],
                             bench_shipped_result *out, jaw_error *err) {
  memset(out, 0, sizeof(*out));
  /* principal frame at the pose: orientation R Rp, centre of mass R com + t */
  double Q[9];
  jaw_mat3_mul(R, s->Rp, Q);
  jaw_v3 c = jaw_v3_add(jaw_mat3_apply(R, s->com), jaw_v3_load(t_mm));
  jaw_v3_store(c, s->wd.com_pos_mm);
  jaw_quat q = jaw_mat3_to_quat(Q);
  s->wd.com_quat[0] = q.w;
  s->wd.com_quat[1] = q.x;
  s->wd.com_quat[2] = q.y;
  s->wd.com_quat[3] = q.z;
  jaw_world *w = NULL;
  jaw_status st = jaw_world_create(&s->wd, &w, err);
  if (st != JAW_OK) return st;
  st = jaw_world_substep(w, s->h, err);
  if (st == JAW_OK) {
    jaw_world_last_timing(w, &out->detect_s, &out->solve_s);
    const jaw_world_pair_result *pr = jaw_world_pair_results(w);
    for (int i = 0; i < s->num_pairs; ++i) {
      out->points[i] = pr[i].points;
      out->total_points += pr[i].points;
      if (pr[i].max_penetration_mm > out->max_penetration_mm)
        out->max_penetration_mm = pr[i].max_penetration_mm;
    }
    long unconverged;
    jaw_world_solver_stats(w, &out->iterations, &out->loaded, &unconverged);
  }
  jaw_world_destroy(w);
  return st;
}
