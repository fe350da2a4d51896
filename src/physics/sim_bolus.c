/* Food boluses in the simulation: bite point geometry from the mandible
 * pose, the bolus laws of src/forces/bolus.c, forces applied at the bite
 * point with the reaction recorded on the skull. No allocation. */
#include <math.h>
#include <string.h>

#include "core/mat3.h"
#include "core/units.h"
#include "model/bolus_spec.h"
#include "physics/sim_bolus.h"

/* Explicit stability margin: k h^2 / m_eff + b h / m_eff at most this (the
 * substep's symplectic Euler is stable below 4 without damping; 1 keeps the
 * bolus response well damped on the TMJ-constrained jaw). */
#define JAW_BOLUS_STABILITY 1.0

/* Effective mass (kg) of the free body at local point r along local unit n:
 * 1 / (1/m + (r x n)^T I^-1 (r x n)), I diagonal in the principal frame. */
static double effective_mass(double mass, const double I[3], jaw_v3 r, jaw_v3 n) {
  jaw_v3 c = jaw_v3_cross(r, n);
  double inv = 1.0 / mass + c.x * c.x / I[0] + c.y * c.y / I[1] + c.z * c.z / I[2];
  return 1.0 / inv;
}

/* The stiffness a collapsing bolus uses, or an error/warning when it is too
 * stiff for the substep. Engine stiffness: N/mm = 1000 kg/s^2. */
static jaw_status collapsing_stiffness(jaw_sim_bolus *b, const jaw_model *model, double m_eff,
                                       double h, jaw_warnings *warnings, jaw_error *err) {
  const jaw_bolus_def *d = b->def;
  double k = jaw_bolus_stiffness_N_mm(&b->law);
  double damp = d->damping_N_s_mm * JAW_MN_PER_N * h / m_eff;
  double kmax = (JAW_BOLUS_STABILITY - damp) * m_eff / (h * h) / JAW_MN_PER_N;
  if (!(kmax > 0))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, model->def.source_file, -1, -1, NULL, -1,
                         "bolus '%s': damping_N_s_mm %g is too high for substeps of %g s (limit "
                         "%.3g N s/mm)",
                         d->name, d->damping_N_s_mm, h,
                         JAW_BOLUS_STABILITY * m_eff / h / JAW_MN_PER_N);
  if (k > kmax) {
    if (d->stiffness_N_mm > 0)
      return jaw_error_set(err, JAW_STATUS_ERR_INVALID, model->def.source_file, -1, -1, NULL, -1,
                           "bolus '%s': stiffness_N_mm %g is too stiff for substeps of %g s "
                           "(stable up to %.4g N/mm at this bite point; use more substeps or a "
                           "softer bolus)",
                           d->name, d->stiffness_N_mm, h, kmax);
    jaw_warnings_add(warnings,
                     "bolus '%s': stiffness resistance_N / diameter_mm = %g N/mm is too stiff for "
                     "substeps of %g s; using %.4g N/mm (set stiffness_N_mm or more substeps)",
                     d->name, k, h, kmax);
    k = kmax;
  }
  b->stiffness_N_mm = k;
  return JAW_STATUS_OK;
}

jaw_status jaw_sim_boluses_init(jaw_sim_boluses *sb, const jaw_model *model, const double Rp[9],
                                jaw_v3 com, double mass_kg, const double inertia_kg_mm2[3],
                                double h, jaw_warnings *warnings, jaw_error *err) {
  memset(sb, 0, sizeof(*sb));
  const jaw_model_def *md = &model->def;
  for (int i = 0; i < md->num_boluses && i < JAW_MAX_BOLUSES; ++i) {
    jaw_sim_bolus *b = &sb->b[i];
    const jaw_bolus_def *d = &md->boluses[i];
    int lb = jaw_model_find_landmark(model, d->bite_point);
    int ll = d->molar_line[0] ? jaw_model_find_landmark(model, d->molar_line) : -1;
    if (lb < 0 || (d->molar_line[0] && ll < 0))
      return jaw_error_set(err, JAW_STATUS_ERR_INVALID, md->source_file, -1, -1, NULL, -1,
                           "bolus '%s': unknown landmark '%s'", d->name,
                           lb < 0 ? d->bite_point : d->molar_line);
    double dir[3];
    jaw_bolus_direction(d, md->landmarks[lb].point_mm, ll >= 0 ? md->landmarks[ll].point_mm : NULL,
                        dir);
    b->def = d;
    b->law = jaw_bolus_law_of(d);
    b->rest = jaw_v3_load(md->landmarks[lb].point_mm);
    b->local = jaw_mat3_apply_t(Rp, jaw_v3_sub(b->rest, com));
    b->dir_rest = jaw_v3_load(dir);
    b->dir_local = jaw_mat3_apply_t(Rp, b->dir_rest);
    b->follow_mandible = d->frame == JAW_BOLUS_FRAME_MANDIBLE ||
                         (d->frame == JAW_BOLUS_FRAME_AUTO && d->kind == JAW_BOLUS_KIND_CONSTANT);
    if (d->kind == JAW_BOLUS_KIND_COLLAPSING) {
      double m_eff = effective_mass(mass_kg, inertia_kg_mm2, b->local, b->dir_local);
      jaw_status st = collapsing_stiffness(b, model, m_eff, h, warnings, err);
      if (st != JAW_STATUS_OK) return st;
    }
    jaw_bolus_input in = {0.0, 0.0, 0.0};
    jaw_bolus_memory_init(&b->law, in, &b->mem);
    sb->n = i + 1;
  }
  /* readout at rest: the principal frame sits at the centre of mass with axes Rp */
  jaw_sim_boluses_eval(sb, Rp, com, (jaw_v3){0, 0, 0}, (jaw_v3){0, 0, 0}, NULL);
  return JAW_STATUS_OK;
}

void jaw_sim_boluses_eval(jaw_sim_boluses *sb, const double R[9], jaw_v3 p, jaw_v3 v, jaw_v3 w,
                          jaw_wrench *wrench) {
  jaw_v3 reaction = {0, 0, 0};
  for (int i = 0; i < sb->n; ++i) {
    jaw_sim_bolus *b = &sb->b[i];
    /* bite point position and velocity from the pose */
    jaw_v3 r = jaw_mat3_apply(R, b->local);
    jaw_v3 x = jaw_v3_add(p, r);
    jaw_v3 xv = jaw_v3_add(v, jaw_v3_cross(w, r));
    jaw_v3 dx = jaw_v3_sub(x, b->rest);
    jaw_bolus_input in;
    in.gap_mm = jaw_v3_dot(b->dir_rest, dx);
    in.distance_mm = jaw_v3_norm(dx);
    in.closing_speed_mm_s = -jaw_v3_dot(b->dir_rest, xv);
    jaw_bolus_memory mem = b->mem;
    jaw_bolus_output o = jaw_bolus_step(&b->law, b->stiffness_N_mm, wrench ? &b->mem : &mem, in);
    jaw_v3 dir = b->follow_mandible ? jaw_mat3_apply(R, b->dir_local) : b->dir_rest;
    jaw_v3 f = jaw_v3_scale(dir, o.force_N);
    jaw_v3 f_mN = jaw_v3_scale(f, JAW_MN_PER_N);
    if (wrench && o.force_N != 0.0) jaw_wrench_add(wrench, f_mN, r);
    reaction = jaw_v3_sub(reaction, f_mN);
    jaw_bolus_probe *pr = &b->probe;
    jaw_v3_store(f, pr->force_N);
    pr->force_mag_N = o.force_N;
    pr->gap_mm = in.gap_mm;
    pr->distance_mm = in.distance_mm;
    pr->compression_mm = o.compression_mm;
    pr->state = o.state;
    pr->hits = (wrench ? &b->mem : &mem)->hits;
    pr->collapses = (wrench ? &b->mem : &mem)->collapses;
  }
  sb->reaction_mN = reaction;
}
