/* The result files of a run (see run_files.h). */
#include "output/run_files.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "model/contact_data.h"
#include "model/model_internal.h"
#include "output/fs.h"
#include "output/pressure.h"
#include "output/run_summary.h"

static const char *const k_files[JAW_RUN_NFILES] = {"trace.csv", "muscles.csv", "contacts.csv",
                                                    "ligaments.csv", "summary.json"};

/* Shortest round-trip decimal of a double, for bit-faithful CSV. */
static void put_num(FILE *f, double v) { fprintf(f, ",%.17g", v); }

/* The header line of every CSV file. */
static void write_headers(jaw_run_files *rf) {
  const jaw_model *model = rf->model;
  FILE *fp[JAW_RUN_NCSV] = {rf->af[0].f, rf->af[1].f, rf->af[2].f, rf->af[3].f};
  fprintf(fp[0], "time_s,incisal_x_mm,incisal_y_mm,incisal_z_mm,"
                 "condyle_left_x_mm,condyle_left_y_mm,condyle_left_z_mm,"
                 "condyle_right_x_mm,condyle_right_y_mm,condyle_right_z_mm,"
                 "mandible_x_mm,mandible_y_mm,mandible_z_mm,"
                 "mandible_qw,mandible_qx,mandible_qy,mandible_qz");
  double upper[3];
  if (jaw_run_upper_incisal(model, upper)) fputs(",opening_mm", fp[0]);
  for (int k = 1; k < model->num_dynamic; ++k) { /* the other dynamic bodies, e.g. a hyoid */
    const char *n = model->bodies[model->dynamic[k]].def.name;
    fprintf(fp[0], ",%s_x_mm,%s_y_mm,%s_z_mm,%s_qw,%s_qx,%s_qy,%s_qz", n, n, n, n, n, n, n);
  }
  fputc('\n', fp[0]);
  fprintf(fp[1], "time_s");
  for (int m = 0; m < model->def.num_muscles; ++m) {
    const char *n = model->def.muscles[m].name;
    fprintf(fp[1], ",%s_excitation,%s_activation,%s_length_mm,%s_speed_mm_s,%s_force_N", n, n, n, n,
            n);
  }
  fprintf(fp[1], ",skull_reaction_fx_N,skull_reaction_fy_N,skull_reaction_fz_N\n");
  fprintf(fp[2], "time_s,tmj_left_fx_N,tmj_left_fy_N,tmj_left_fz_N,tmj_left_count,"
                 "tmj_right_fx_N,tmj_right_fy_N,tmj_right_fz_N,tmj_right_count,"
                 "occlusal_fx_N,occlusal_fy_N,occlusal_fz_N,occlusal_count,"
                 "other_fx_N,other_fy_N,other_fz_N,other_count,max_penetration_mm");
  for (int k = 0; k < model->def.num_probes; ++k) {
    const char *n = model->def.probes[k].name;
    fprintf(fp[2], ",%s_fx_N,%s_fy_N,%s_fz_N", n, n, n);
  }
  fprintf(fp[2], ",residual_fx_N,residual_fy_N,residual_fz_N,largest_force_N");
  for (int k = 0; k < model->def.num_regions; ++k) {
    const char *n = model->def.regions[k].name;
    fprintf(fp[2], ",region_%s_fx_N,region_%s_fy_N,region_%s_fz_N", n, n, n);
  }
  /* food boluses: force on the mandible, compression, state (0 off, 1 on, 2 collapsed) */
  for (int k = 0; k < model->def.num_boluses; ++k) {
    const char *n = model->def.boluses[k].name;
    fprintf(fp[2], ",%s_fx_N,%s_fy_N,%s_fz_N,%s_compression_mm,%s_state", n, n, n, n, n);
  }
  /* external loads: force on the mandible */
  for (int k = 0; k < model->def.num_loads; ++k) {
    const char *n = model->def.loads[k].name;
    fprintf(fp[2], ",load_%s_fx_N,load_%s_fy_N,load_%s_fz_N", n, n, n);
  }
  fputc('\n', fp[2]);
  /* ligaments.csv: length, strain and tension of every ligament */
  fprintf(fp[3], "time_s");
  for (int k = 0; k < model->def.num_ligaments; ++k) {
    const char *n = model->def.ligaments[k].name;
    fprintf(fp[3], ",%s_length_mm,%s_strain,%s_tension_N", n, n, n);
  }
  fputc('\n', fp[3]);
}

/* One row of ligaments.csv. */
static void write_ligament_row(FILE *f, double t, const jaw_ligament_probe *lp, int nl) {
  fprintf(f, "%.6f", t);
  for (int k = 0; k < nl; ++k) {
    put_num(f, lp[k].length_mm);
    put_num(f, lp[k].strain);
    put_num(f, lp[k].tension_N);
  }
  fputc('\n', f);
}

void jaw_run_files_rows(jaw_run_files *rf, const jaw_run_sample *s) {
  const jaw_sim_state *st = &s->state;
  const jaw_muscle_probe *mp = s->muscles;
  const jaw_bolus_probe *bp = s->boluses;
  const jaw_load_probe *lf = s->loads;
  int nm = s->num_muscles, nb = s->num_boluses, nload = s->num_loads;
  FILE *f = rf->af[0].f;
  fprintf(f, "%.6f", st->time_s);
  for (int k = 0; k < 3; ++k)
    put_num(f, st->incisal_mm[k]);
  for (int k = 0; k < 3; ++k)
    put_num(f, st->condyle_left_mm[k]);
  for (int k = 0; k < 3; ++k)
    put_num(f, st->condyle_right_mm[k]);
  for (int k = 0; k < 3; ++k)
    put_num(f, st->position_mm[k]);
  for (int k = 0; k < 4; ++k)
    put_num(f, st->orientation[k]);
  double upper[3];
  if (jaw_run_upper_incisal(rf->model, upper))
    put_num(f, jaw_run_opening_mm(st->incisal_mm, upper));
  for (int k = 0; k < st->num_other_bodies; ++k) { /* the other dynamic bodies */
    for (int i = 0; i < 3; ++i)
      put_num(f, st->other_bodies[k].position_mm[i]);
    for (int i = 0; i < 4; ++i)
      put_num(f, st->other_bodies[k].orientation[i]);
  }
  fputc('\n', f);
  f = rf->af[1].f;
  fprintf(f, "%.6f", st->time_s);
  for (int m = 0; m < nm; ++m) {
    put_num(f, mp[m].excitation);
    put_num(f, mp[m].activation);
    put_num(f, mp[m].length_mm);
    put_num(f, mp[m].speed_mm_s);
    put_num(f, mp[m].force_N);
  }
  for (int k = 0; k < 3; ++k)
    put_num(f, st->skull_reaction_N[k]);
  fputc('\n', f);
  f = rf->af[2].f;
  fprintf(f, "%.6f", st->time_s);
  for (int c = 0; c < 4; ++c) {
    for (int k = 0; k < 3; ++k)
      put_num(f, st->contact[c].force_N[k]);
    fprintf(f, ",%d", st->contact[c].count);
  }
  put_num(f, st->max_penetration_mm);
  for (int k = 0; k < st->num_probes; ++k)
    for (int i = 0; i < 3; ++i)
      put_num(f, st->probe_force_N[k][i]);
  for (int i = 0; i < 3; ++i)
    put_num(f, st->force_residual_N[i]);
  put_num(f, st->largest_force_N);
  for (int k = 0; k < st->num_regions; ++k)
    for (int i = 0; i < 3; ++i)
      put_num(f, st->region_force_N[k][i]);
  for (int k = 0; k < nb; ++k) {
    for (int i = 0; i < 3; ++i)
      put_num(f, bp[k].force_N[i]);
    put_num(f, bp[k].compression_mm);
    fprintf(f, ",%d", (int)bp[k].state);
  }
  for (int k = 0; k < nload; ++k)
    for (int i = 0; i < 3; ++i)
      put_num(f, lf[k].force_N[i]);
  fputc('\n', f);
  write_ligament_row(rf->af[3].f, st->time_s, s->ligaments, s->num_ligaments);
}

jaw_status jaw_run_files_open(jaw_run_files *rf, const jaw_model *model, const char *dir,
                              int all_points, int write_model, jaw_error *err) {
  memset(rf, 0, sizeof(*rf));
  rf->model = model;
  rf->all_points = all_points != 0;
  jaw_status bst = jaw_result_dir_begin(&rf->rd, dir, err);
  if (bst != JAW_STATUS_OK) return bst;
  rf->dir = rf->rd.stage;
  dir = rf->dir; /* every file goes into the staging directory */
  int stale = jaw_atomic_remove_stale(rf->rd.target); /* files of an older layout */
  rf->stale_removed = rf->rd.removed + (stale > 0 ? stale : 0);
  for (int i = 0; i < JAW_RUN_NCSV; ++i) {
    char path[JAW_ATOMIC_PATH_LEN];
    snprintf(path, sizeof(path), "%s/%s", dir, k_files[i]);
    jaw_status st = jaw_atomic_open(&rf->af[i], path, err);
    if (st != JAW_STATUS_OK) {
      jaw_run_files_abort(rf);
      return st;
    }
  }
  write_headers(rf);
  if (write_model) {
    /* the model as run: its file paths relative to the output directory, where it is read;
     * a sibling staging directory has the same relative paths (and the output directory may
     * not exist yet), an inner one is inside the existing output directory */
    char path[JAW_ATOMIC_PATH_LEN];
    snprintf(path, sizeof(path), "%s/model.yaml", dir);
    jaw_status st =
        jaw_model_def_write_parts(&model->def, path, rf->rd.inner ? rf->rd.target : rf->rd.stage,
                                  NULL, JAW_WRITE_ANATOMY | JAW_WRITE_RUN, err);
    if (st != JAW_STATUS_OK) {
      jaw_run_files_abort(rf);
      return st;
    }
  }
  if (model->def.contact.num_pressure_times > 0 || rf->all_points) {
    rf->cap_maps = model->def.contact.num_pressure_times *
                   (model->def.num_contacts ? model->def.num_contacts : 1);
    rf->maps = calloc((size_t)(rf->cap_maps ? rf->cap_maps : 1), sizeof(*rf->maps));
    for (int i = 0; i < model->contact_data->num_pairs; ++i)
      rf->cp_cap += model->contact_data->pairs[i].num_patches;
    rf->cp = calloc((size_t)(rf->cp_cap ? rf->cp_cap : 1), sizeof(jaw_contact_point));
    if (!rf->maps || !rf->cp) {
      jaw_run_files_abort(rf);
      return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "run: out of memory");
    }
  }
  return JAW_STATUS_OK;
}

jaw_status jaw_run_files_check(jaw_run_files *rf, jaw_error *err) {
  for (int i = 0; i < JAW_RUN_NCSV; ++i)
    if (rf->af[i].f && ferror(rf->af[i].f)) return jaw_atomic_close(&rf->af[i], err);
  if (rf->points.f && ferror(rf->points.f)) return jaw_atomic_close(&rf->points, err);
  return JAW_STATUS_OK;
}

jaw_status jaw_run_files_maps(jaw_run_files *rf, const jaw_sim *sim, double t, jaw_error *err) {
  const jaw_model *model = rf->model;
  const char *dir = rf->dir;
  const jaw_contact_settings *cs = &model->def.contact;
  double eps = 1e-9;
  if (rf->next_map_time >= cs->num_pressure_times ||
      t + eps < cs->pressure_times_s[rf->next_map_time])
    return JAW_STATUS_OK;
  while (rf->next_map_time < cs->num_pressure_times &&
         t + eps >= cs->pressure_times_s[rf->next_map_time])
    rf->next_map_time++;
  for (int p = 0; p < model->def.num_contacts && rf->num_maps < rf->cap_maps; ++p) {
    if (!model->contact_data->pairs[p].sdf) continue; /* off: an analytic TMJ's pair */
    char path[JAW_ATOMIC_PATH_LEN];
    snprintf(path, sizeof(path), "%s/pressure_%s_%.4fs.ply", dir, model->def.contacts[p].name, t);
    jaw_atomic_file *af = &rf->maps[rf->num_maps];
    jaw_status st = jaw_atomic_open(af, path, err);
    if (st != JAW_STATUS_OK) return st;
    rf->num_maps++;
    double pmax;
    st = jaw_pressure_map_put(model, sim, p, af->f, path, &pmax, err);
    if (st == JAW_STATUS_OK) st = jaw_atomic_close(af, err);
    if (st != JAW_STATUS_OK) return st;
  }
  return rf->all_points ? JAW_STATUS_OK : jaw_run_files_points(rf, sim, t, err);
}

jaw_status jaw_run_files_points(jaw_run_files *rf, const jaw_sim *sim, double t, jaw_error *err) {
  const jaw_model *model = rf->model;
  if (!rf->points.tmp[0]) {
    char path[JAW_ATOMIC_PATH_LEN];
    snprintf(path, sizeof(path), "%s/contact_points.csv", rf->dir);
    jaw_status st = jaw_atomic_open(&rf->points, path, err);
    if (st != JAW_STATUS_OK) return st;
    fprintf(rf->points.f, "time_s,pair,region,x_mm,y_mm,z_mm,nx,ny,nz,depth_mm,force_N\n");
  }
  FILE *f = rf->points.f;
  int n = jaw_sim_get_contact_points(sim, rf->cp, rf->cp_cap);
  for (int i = 0; i < n && i < rf->cp_cap; ++i) {
    const jaw_contact_point *c = &rf->cp[i];
    fprintf(f, "%.6f,%s,%s", t, model->def.contacts[c->pair].name,
            c->region >= 0 ? model->def.regions[c->region].name : "");
    for (int k = 0; k < 3; ++k)
      put_num(f, c->point_mm[k]);
    for (int k = 0; k < 3; ++k)
      put_num(f, c->normal[k]);
    put_num(f, c->depth_mm);
    put_num(f, c->force_N);
    fputc('\n', f);
  }
  return JAW_STATUS_OK;
}

FILE *jaw_run_files_summary(jaw_run_files *rf, jaw_error *err) {
  char path[JAW_ATOMIC_PATH_LEN];
  snprintf(path, sizeof(path), "%s/%s", rf->dir, k_files[JAW_RUN_SUMMARY]);
  return jaw_atomic_open(&rf->af[JAW_RUN_SUMMARY], path, err) == JAW_STATUS_OK
             ? rf->af[JAW_RUN_SUMMARY].f
             : NULL;
}

jaw_status jaw_run_files_commit(jaw_run_files *rf, int plots, jaw_error *err) {
  jaw_status st = JAW_STATUS_OK;
  for (int i = 0; i < JAW_RUN_NFILES && st == JAW_STATUS_OK; ++i)
    st = jaw_atomic_commit(&rf->af[i], err);
  if (st == JAW_STATUS_OK && rf->points.tmp[0]) st = jaw_atomic_commit(&rf->points, err);
  for (int i = 0; i < rf->num_maps && st == JAW_STATUS_OK; ++i)
    st = jaw_atomic_commit(&rf->maps[i], err);
  if (st == JAW_STATUS_OK && plots) st = jaw_plot_results(rf->dir, err);
  if (st == JAW_STATUS_OK && plots) st = jaw_report_write(rf->model, rf->dir, err);
  if (st == JAW_STATUS_OK) st = jaw_result_dir_commit(&rf->rd, err);
  jaw_run_files_abort(rf);
  return st;
}

void jaw_run_files_abort(jaw_run_files *rf) {
  for (int i = 0; i < JAW_RUN_NFILES; ++i)
    jaw_atomic_abort(&rf->af[i]);
  for (int i = 0; i < rf->num_maps; ++i)
    jaw_atomic_abort(&rf->maps[i]);
  jaw_atomic_abort(&rf->points);
  jaw_result_dir_abort(&rf->rd);
  free(rf->maps);
  free(rf->cp);
  rf->maps = NULL;
  rf->cp = NULL;
  rf->num_maps = rf->cap_maps = 0;
}
