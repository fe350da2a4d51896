/* jaw_articulate_run: a motion checked pose by pose, its result files committed as one set. */
#define _XOPEN_SOURCE 700
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "collide/pose.h"
#include "core/clock.h"
#include "core/fmt.h"
#include "core/mat3.h"
#include "jawsim/output.h"
#include "output/json.h"
#include "output/result_dir.h"

jaw_articulate_run_def jaw_articulate_run_def_default(void) {
  jaw_articulate_run_def d;
  memset(&d, 0, sizeof(d));
  d.articulate = jaw_articulate_def_default();
  d.every = 1;
  d.map_band_mm = 1.0;
  d.map_every = 10;
  return d;
}

typedef struct files {
  FILE *poses, *gaps, *events, *artic, *summary, *points;
} files;

static FILE *open_in(const char *dir, const char *name, jaw_status *st, jaw_error *err) {
  char path[JAW_ATOMIC_PATH_LEN];
  snprintf(path, sizeof(path), "%s/%s", dir, name);
  FILE *f = fopen(path, "wb");
  if (!f && *st == JAW_STATUS_OK)
    *st = jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1, "cannot create the file");
  return f;
}

/* Rows of the per-pose CSV files, put together in memory and written with one fwrite: the
 * numbers come from core/fmt.h, the bytes fprintf's "%.*f" and "%.17g" wrote, several times
 * faster (printf was most of a row's cost). A longer text goes out in pieces. */
typedef struct csv_row {
  FILE *f;
  size_t n; /* bytes in b */
  char b[2048];
} csv_row;

static void row_begin(csv_row *r, FILE *f) {
  r->f = f;
  r->n = 0;
}

static void row_flush(csv_row *r) {
  if (r->n) fwrite(r->b, 1, r->n, r->f);
  r->n = 0;
}

/* Where `need` more bytes fit. */
static char *row_room(csv_row *r, size_t need) {
  if (r->n + need > sizeof(r->b)) row_flush(r);
  return r->b + r->n;
}

static void row_char(csv_row *r, char c) {
  *row_room(r, 1) = c;
  r->n++;
}

static void row_str(csv_row *r, const char *s) {
  size_t len = strlen(s);
  if (len > sizeof(r->b)) {
    row_flush(r);
    fputs(s, r->f);
    return;
  }
  memcpy(row_room(r, len), s, len);
  r->n += len;
}

/* "%.*f" of x (decimals 0..9). */
static void row_fixed(csv_row *r, double x, int decimals) {
  r->n += (size_t)jaw_fmt_fixed(row_room(r, JAW_FMT_MAX), x, decimals);
}

/* ",%.*f" of x. */
static void row_comma_fixed(csv_row *r, double x, int decimals) {
  row_char(r, ',');
  row_fixed(r, x, decimals);
}

/* ",%.17g" of x. */
static void row_comma_g17(csv_row *r, double x) {
  row_char(r, ',');
  r->n += (size_t)jaw_fmt_g17(row_room(r, JAW_FMT_MAX), x);
}

/* ",%.6f" of a gap, mm; ",inf" for one beyond reach. */
static void put_gap(csv_row *r, double g) {
  if (isinf(g))
    row_str(r, ",inf");
  else
    row_comma_fixed(r, g, 6);
}

/* The next batch of checked poses (every `every`-th and the last) from motion index `from`: at
 * most `cap`, into poses and index (*n of them); returns the index after the batch's last. */
static int gather_batch(const jaw_motion *motion, int every, int from, int cap, jaw_pose *poses,
                        int *index, int *n) {
  int i = from;
  *n = 0;
  for (; i < motion->count && *n < cap; ++i)
    if (i % every == 0 || i == motion->count - 1) {
      index[*n] = i;
      poses[(*n)++] = motion->pose[i];
    }
  return i;
}

/* A batch's error names the motion's pose, not the batch's. */
static void batch_error(jaw_error *err, const int *index, int n) {
  if (err && err->index >= 0 && err->index < n) err->index = index[err->index];
}

static void write_pose_row(FILE *f, const jaw_kin_def *k, double t, const jaw_pose *p) {
  const double *pts[3] = {k->incisal_mm, k->condyle_left_mm, k->condyle_right_mm};
  csv_row r;
  row_begin(&r, f);
  row_fixed(&r, t, 6);
  for (int i = 0; i < 3; ++i) {
    jaw_v3 x = jaw_pose_apply(p, pts[i]);
    row_comma_g17(&r, x.x);
    row_comma_g17(&r, x.y);
    row_comma_g17(&r, x.z);
  }
  jaw_quat q = jaw_mat3_to_quat(p->R);
  const double v[7] = {p->t_mm[0], p->t_mm[1], p->t_mm[2], q.w, q.x, q.y, q.z};
  for (int i = 0; i < 7; ++i)
    row_comma_g17(&r, v[i]);
  row_char(&r, '\n');
  row_flush(&r);
}

static void write_values(jaw_json *j, const jaw_articulator_values *v) {
  static const char *const lens[3] = {"at_3mm", "at_5mm", "at_10mm"};
  jaw_json_object_open(j, NULL);
  jaw_json_string(j, "movement", jaw_articulator_movement_name(v->kind));
  jaw_json_number(j, "t_start_s", v->t_start_s);
  jaw_json_number(j, "t_peak_s", v->t_peak_s);
  jaw_json_number(j, "t_end_s", v->t_end_s);
  jaw_json_array_open(j, "incisal_excursion_mm");
  for (int i = 0; i < 3; ++i)
    jaw_json_number(j, NULL, v->incisal_excursion_mm[i]);
  jaw_json_array_close(j);
  static const char *const side[2] = {"condylar_inclination_left_deg",
                                      "condylar_inclination_right_deg"};
  for (int s = 0; s < 2; ++s) {
    jaw_json_object_open(j, side[s]);
    for (int i = 0; i < 3; ++i)
      jaw_json_number(j, lens[i], v->condylar_inclination_deg[s][i]);
    jaw_json_object_close(j);
  }
  jaw_json_object_open(j, "bennett_deg");
  for (int i = 0; i < 3; ++i)
    jaw_json_number(j, lens[i], v->bennett_deg[i]);
  jaw_json_object_close(j);
  jaw_json_number(j, "progressive_bennett_deg", v->progressive_bennett_deg);
  jaw_json_number(j, "immediate_side_shift_mm", v->side_shift_mm);
  jaw_json_number(j, "working_condyle_shift_mm", v->working_condyle_shift_mm);
  jaw_json_number(j, "incisal_guidance_deg", v->incisal_guidance_deg);
  static const char *const rc[2] = {"rotation_centre_left_mm", "rotation_centre_right_mm"};
  for (int s = 0; s < 2; ++s) {
    jaw_json_object_open(j, rc[s]);
    jaw_json_number(j, "x", v->rotation_centre_mm[s][0]);
    jaw_json_number(j, "z", v->rotation_centre_mm[s][1]);
    jaw_json_object_close(j);
  }
  jaw_json_number(j, "opening_rotation_deg", v->opening_rotation_deg);
  jaw_json_object_close(j);
}

jaw_status jaw_articulate_run(const jaw_model *model, const jaw_motion *motion,
                              const jaw_articulate_run_def *def, jaw_articulate_summary *summary,
                              jaw_error *err) {
  if (!model || !motion || !def || !def->out_dir || !def->out_dir[0])
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "articulate: no model, motion or output directory");
  if (def->every < 1)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "every", -1,
                         "articulate: every %d must be >= 1", def->every);
  if (def->maps && (def->map_every < 1 || def->num_map_times < 0 ||
                    def->num_map_times > JAW_ARTIC_MAX_MAP_TIMES))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "map_every", -1,
                         "articulate: maps need map_every >= 1 and 0..%d map times",
                         JAW_ARTIC_MAX_MAP_TIMES);
  jaw_articulate_summary sum;
  memset(&sum, 0, sizeof(sum));
  jaw_articulate *a = NULL;
  jaw_articulate_def ad = def->articulate;
  if (def->points) ad.points = 1; /* contact_points.csv needs them */
  jaw_status st = jaw_articulate_create(model, &ad, &a, err);
  if (st != JAW_STATUS_OK) return st;
  const jaw_kin_def *k = jaw_articulate_get_kin(a);
  jaw_result_dir rd;
  memset(&rd, 0, sizeof(rd));
  if ((st = jaw_result_dir_begin(&rd, def->out_dir, err)) != JAW_STATUS_OK) {
    jaw_articulate_destroy(a);
    return st;
  }
  files fs = {0};
  fs.poses = open_in(rd.stage, "poses.csv", &st, err);
  fs.gaps = open_in(rd.stage, "gaps.csv", &st, err);
  fs.events = open_in(rd.stage, "interferences.csv", &st, err);
  fs.artic = open_in(rd.stage, "articulator.json", &st, err);
  fs.summary = open_in(rd.stage, "summary.json", &st, err);
  if (def->points) fs.points = open_in(rd.stage, "contact_points.csv", &st, err);
  const jaw_model_def *md = &model->def;
  /* proximity maps of the occlusion pair */
  jaw_proximity *prox = NULL;
  int map_pair = -1, map_done[JAW_ARTIC_MAX_MAP_TIMES] = {0};
  if (st == JAW_STATUS_OK && def->maps) {
    for (int p = 0; p < md->num_contacts && map_pair < 0; ++p)
      if (md->contacts[p].kind == JAW_CONTACT_KIND_OCCLUSION) map_pair = p;
    int mi = map_pair >= 0 ? jaw_model_find_mesh(model, md->contacts[map_pair].moving_mesh) : -1;
    int fi = map_pair >= 0 ? jaw_model_find_mesh(model, md->contacts[map_pair].fixed_mesh) : -1;
    if (mi < 0 || fi < 0)
      st = jaw_error_set(err, JAW_STATUS_ERR_INVALID, md->source_file, -1, -1, "contact", -1,
                         "articulate: maps need an occlusion pair with its two meshes");
    jaw_proximity_def pd = jaw_proximity_def_default();
    pd.band_mm = def->map_band_mm;
    if (st == JAW_STATUS_OK)
      st = jaw_proximity_create(model->meshes[mi].mesh, model->meshes[fi].mesh, &pd, &prox, err);
    if (st == JAW_STATUS_OK) {
      char path[JAW_ATOMIC_PATH_LEN];
      snprintf(path, sizeof(path), "%s/proximity_legend.svg", rd.stage);
      st = jaw_proximity_write_legend_svg(&pd, path, err);
    }
  }
  const int npairs = md->num_contacts < JAW_MAX_CONTACTS ? md->num_contacts : JAW_MAX_CONTACTS;
  if (st == JAW_STATUS_OK) {
    fputs("time_s,incisal_x_mm,incisal_y_mm,incisal_z_mm,condyle_left_x_mm,condyle_left_y_mm,"
          "condyle_left_z_mm,condyle_right_x_mm,condyle_right_y_mm,condyle_right_z_mm,"
          "mandible_x_mm,mandible_y_mm,mandible_z_mm,mandible_qw,mandible_qx,mandible_qy,"
          "mandible_qz\n",
          fs.poses);
    fputs("time_s,phase", fs.gaps);
    for (int p = 0; p < npairs; ++p)
      fprintf(fs.gaps, ",%s_gap_mm,%s_penetration_mm", md->contacts[p].name, md->contacts[p].name);
    for (int r = 0; r < md->num_regions; ++r)
      fprintf(fs.gaps, ",tooth_%s_gap_mm", md->regions[r].name);
    fputc('\n', fs.gaps);
    if (fs.points) fputs("time_s,pair,tooth,x_mm,y_mm,z_mm,nx,ny,nz,gap_mm,area_mm2\n", fs.points);
  }
  for (int p = 0; p < JAW_MAX_CONTACTS; ++p)
    sum.min_gap_mm[p] = INFINITY, sum.min_gap_time_s[p] = NAN;
  double t0 = jaw_clock_s(), next_report = 0;
  jaw_query_pair pairs[JAW_MAX_CONTACTS];
  jaw_artic_region regs[JAW_MAX_REGIONS];
  double tooth_min[JAW_MAX_REGIONS], tooth_at[JAW_MAX_REGIONS];
  for (int r = 0; r < JAW_MAX_REGIONS; ++r)
    tooth_min[r] = INFINITY, tooth_at[r] = NAN;
  /* the checked poses are measured a batch at a time on the articulation's threads, the next
   * batch while the last is taken in order and written */
  const int batch = jaw_articulate_batch(a);
  jaw_pose *batch_pose = st == JAW_STATUS_OK ? malloc(sizeof(jaw_pose) * (size_t)batch) : NULL;
  int *batch_index = st == JAW_STATUS_OK ? malloc(sizeof(int) * 2 * (size_t)batch) : NULL;
  if (st == JAW_STATUS_OK && (!batch_pose || !batch_index))
    st = jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                       "articulate: out of memory");
  /* slot s: a batch's motion indexes batch_index[s * batch ..], its count and end; slot cur is
   * taken from (none before the first pose), slot 1 - cur is being measured */
  int slot_n[2] = {0, 0}, slot_end[2] = {0, 0}, cur = 0, pending = 0, taken = 0;
  if (st == JAW_STATUS_OK) {
    slot_end[1] =
        gather_batch(motion, def->every, 0, batch, batch_pose, batch_index + batch, &slot_n[1]);
    st = jaw_articulate_measure_start(a, batch_pose, slot_n[1], err);
    pending = st == JAW_STATUS_OK;
  }
  for (int i = 0; i < motion->count && st == JAW_STATUS_OK; ++i) {
    if (def->cancel && *def->cancel) {
      st = jaw_error_set(err, JAW_STATUS_ERR_CANCELLED, NULL, -1, -1, NULL, -1,
                         "articulate: cancelled at pose %d of %d", i, motion->count);
      break;
    }
    if (i == slot_end[cur] && pending) { /* the next batch: wait for it, start the one after */
      pending = 0;
      cur = 1 - cur;
      taken = 0;
      st = jaw_articulate_measure_wait(a, err);
      if (st != JAW_STATUS_OK) {
        batch_error(err, batch_index + cur * batch, slot_n[cur]);
        break;
      }
      if (slot_end[cur] < motion->count) {
        int o = 1 - cur;
        slot_end[o] = gather_batch(motion, def->every, slot_end[cur], batch, batch_pose,
                                   batch_index + o * batch, &slot_n[o]);
        st = jaw_articulate_measure_start(a, batch_pose, slot_n[o], err);
        if (st != JAW_STATUS_OK) break;
        pending = 1;
      }
    }
    const int *checked = batch_index + cur * batch;
    write_pose_row(fs.poses, k, motion->time_s[i], &motion->pose[i]);
    if (taken >= slot_n[cur] || checked[taken] != i) continue;
    st = jaw_articulate_take(a, taken++, motion->time_s[i], err);
    if (st != JAW_STATUS_OK) {
      if (err) err->index = i;
      break;
    }
    if (prox) {
      /* the running minimum every map_every-th checked pose; the maps at their times */
      int at_time = -1;
      for (int t = 0; t < def->num_map_times; ++t)
        if (!map_done[t] && motion->time_s[i] >= def->map_times_s[t]) at_time = t;
      if (sum.poses_checked % def->map_every == 0 || at_time >= 0 || i == motion->count - 1)
        st = jaw_proximity_pose(prox, &motion->pose[i], NULL, err);
      for (int t = 0; t < def->num_map_times && st == JAW_STATUS_OK; ++t) {
        if (map_done[t] || motion->time_s[i] < def->map_times_s[t]) continue;
        map_done[t] = 1;
        static const char *const who[2] = {"lower", "upper"};
        for (int side = 0; side < 2 && st == JAW_STATUS_OK; ++side) {
          char path[JAW_ATOMIC_PATH_LEN];
          snprintf(path, sizeof(path), "%s/proximity_%s_%.3fs.ply", rd.stage, who[side],
                   def->map_times_s[t]);
          st = jaw_proximity_write_ply(prox, (jaw_proximity_side)side, JAW_PROXIMITY_VALUE_CURRENT,
                                       side == 0 ? &motion->pose[i] : NULL, path, err);
        }
      }
      if (st != JAW_STATUS_OK) break;
    }
    sum.poses_checked++;
    jaw_articulate_get_pairs(a, pairs, JAW_MAX_CONTACTS);
    int nr = jaw_articulate_get_regions(a, regs, JAW_MAX_REGIONS);
    csv_row row;
    row_begin(&row, fs.gaps);
    row_fixed(&row, motion->time_s[i], 6);
    row_char(&row, ',');
    row_str(&row, jaw_artic_phase_name(jaw_articulate_get_phase(a)));
    for (int p = 0; p < npairs; ++p) {
      put_gap(&row, pairs[p].min_gap_mm);
      row_comma_fixed(&row, pairs[p].max_penetration_mm, 6);
      if (pairs[p].min_gap_mm < sum.min_gap_mm[p]) {
        sum.min_gap_mm[p] = pairs[p].min_gap_mm;
        sum.min_gap_time_s[p] = motion->time_s[i];
      }
    }
    for (int r = 0; r < nr && r < JAW_MAX_REGIONS; ++r) {
      put_gap(&row, regs[r].gap_mm);
      if (regs[r].gap_mm < tooth_min[r])
        tooth_min[r] = regs[r].gap_mm, tooth_at[r] = motion->time_s[i];
    }
    row_char(&row, '\n');
    row_flush(&row);
    if (fs.points) {
      /* "%.6f,%s,%s,%.5f,%.5f,%.5f,%.6f,%.6f,%.6f,%.6f,%.6f" a point */
      int np = 0;
      const jaw_query_point *pt = jaw_articulate_get_points(a, &np);
      char time_text[JAW_FMT_MAX];
      jaw_fmt_fixed(time_text, motion->time_s[i], 6);
      row_begin(&row, fs.points);
      for (int q = 0; q < np; ++q) {
        row_str(&row, time_text);
        row_char(&row, ',');
        row_str(&row, md->contacts[pt[q].pair].name);
        row_char(&row, ',');
        row_str(&row, pt[q].region >= 0 ? md->regions[pt[q].region].name : "");
        for (int c = 0; c < 3; ++c)
          row_comma_fixed(&row, pt[q].point_mm[c], 5);
        for (int c = 0; c < 3; ++c)
          row_comma_fixed(&row, pt[q].normal[c], 6);
        row_comma_fixed(&row, pt[q].gap_mm, 6);
        row_comma_fixed(&row, pt[q].area_mm2, 6);
        row_char(&row, '\n');
      }
      row_flush(&row);
    }
    if (def->progress && (double)i >= next_report) {
      def->progress(def->progress_user, i, motion->count, JAW_PROGRESS_UNIT_POSES,
                    jaw_clock_s() - t0);
      next_report = i + 0.01 * motion->count;
    }
  }
  jaw_articulate_measure_wait(a, NULL); /* a batch still measured after an error */
  free(batch_pose);
  free(batch_index);
  jaw_articulate_finish(a);
  sum.wall_s = jaw_clock_s() - t0;
  sum.duration_s = motion->time_s[motion->count - 1] - motion->time_s[0];
  sum.realtime_factor = sum.wall_s > 0 ? sum.duration_s / sum.wall_s : INFINITY;
  if (st == JAW_STATUS_OK && def->progress)
    def->progress(def->progress_user, motion->count, motion->count, JAW_PROGRESS_UNIT_POSES,
                  sum.wall_s);
  if (st == JAW_STATUS_OK && prox) {
    static const char *const who[2] = {"lower", "upper"};
    for (int side = 0; side < 2 && st == JAW_STATUS_OK; ++side) {
      char path[JAW_ATOMIC_PATH_LEN];
      snprintf(path, sizeof(path), "%s/proximity_%s_min.ply", rd.stage, who[side]);
      st = jaw_proximity_write_ply(prox, (jaw_proximity_side)side, JAW_PROXIMITY_VALUE_MIN, NULL,
                                   path, err);
      if (st == JAW_STATUS_OK)
        st = jaw_proximity_get_summary(prox, (jaw_proximity_side)side, JAW_PROXIMITY_VALUE_MIN,
                                       &sum.map[side], err);
    }
  }
  if (st == JAW_STATUS_OK) {
    /* interference report */
    jaw_artic_event *ev = malloc(sizeof(*ev) * JAW_ARTIC_MAX_EVENTS);
    int ne = ev ? jaw_articulate_get_events(a, ev, JAW_ARTIC_MAX_EVENTS) : 0;
    if (!ev)
      st = jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                         "articulate: out of memory");
    if (ne > JAW_ARTIC_MAX_EVENTS) ne = JAW_ARTIC_MAX_EVENTS;
    sum.events = ne;
    fputs("t_start_s,t_end_s,t_deepest_s,lower_tooth,upper_tooth,side,phase,working_side,role,"
          "min_gap_mm,depth_mm,x_mm,y_mm,z_mm\n",
          fs.events);
    for (int e = 0; e < ne; ++e) {
      const jaw_artic_event *v = &ev[e];
      sum.events_by_role[v->role]++;
      fprintf(fs.events, "%.6f,%.6f,%.6f,%s,%s,%s,%s,%s,%s,%.6f,%.6f,%.4f,%.4f,%.4f\n",
              v->t_start_s, v->t_end_s, v->t_deepest_s, md->regions[v->region].name,
              v->antagonist[0] ? v->antagonist : "", v->side ? "right" : "left",
              jaw_artic_phase_name(v->phase),
              v->working < 0 ? "" : (v->working ? "working" : "balancing"),
              jaw_artic_role_name(v->role), v->min_gap_mm, fmax(0.0, -v->min_gap_mm),
              v->point_mm[0], v->point_mm[1], v->point_mm[2]);
    }
    sum.first_contact_s = jaw_articulate_get_first_contact(a, &sum.first_contact_region);
    /* articulator values */
    jaw_articulator_values vals[JAW_ARTIC_MAX_SEGMENTS];
    int nv = jaw_articulator_values_measure(k, motion, vals, JAW_ARTIC_MAX_SEGMENTS);
    sum.excursions = nv < JAW_ARTIC_MAX_SEGMENTS ? nv : JAW_ARTIC_MAX_SEGMENTS;
    jaw_json j;
    jaw_json_begin(&j, fs.artic);
    jaw_json_object_open(&j, NULL);
    jaw_json_string(&j, "motion", motion->source);
    if (def->program) {
      const jaw_articulator_def *ad = &def->program->articulator;
      jaw_json_object_open(&j, "articulator_settings");
      jaw_json_number(&j, "condylar_inclination_deg", ad->condylar_inclination_deg);
      jaw_json_number(&j, "bennett_deg", ad->bennett_deg);
      jaw_json_number(&j, "side_shift_mm", ad->side_shift_mm);
      jaw_json_number(&j, "side_shift_travel_mm", ad->side_shift_travel_mm);
      jaw_json_number(&j, "incisal_guidance_deg", ad->incisal_guidance_deg);
      jaw_json_number(&j, "lateral_guidance_deg", ad->lateral_guidance_deg);
      jaw_json_object_close(&j);
    }
    jaw_json_int(&j, "excursions_found", nv);
    jaw_json_array_open(&j, "excursions");
    for (int v = 0; v < sum.excursions; ++v)
      write_values(&j, &vals[v]);
    jaw_json_array_close(&j);
    jaw_json_object_close(&j);
    jaw_json_end(&j);
    /* summary */
    jaw_json_begin(&j, fs.summary);
    jaw_json_object_open(&j, NULL);
    jaw_json_string(&j, "model", md->source_file);
    jaw_json_string(&j, "motion", motion->source);
    jaw_json_int(&j, "poses", motion->count);
    jaw_json_int(&j, "poses_checked", sum.poses_checked);
    jaw_json_number(&j, "duration_s", sum.duration_s);
    jaw_json_number(&j, "wall_s", sum.wall_s);
    jaw_json_number(&j, "realtime_factor", sum.realtime_factor);
    if (!strcmp(motion->source, "incisal_path"))
      jaw_json_number(&j, "max_ik_miss_mm", motion->max_ik_miss_mm);
    jaw_json_number(&j, "contact_mm", def->articulate.contact_mm);
    jaw_json_int(&j, "exact_tooth_gaps", def->articulate.exact_regions);
    jaw_json_object_open(&j, "pairs");
    for (int p = 0; p < npairs; ++p) {
      jaw_json_object_open(&j, md->contacts[p].name);
      jaw_json_number(&j, "min_gap_mm", sum.min_gap_mm[p]);
      jaw_json_number(&j, "at_s", sum.min_gap_time_s[p]);
      jaw_json_object_close(&j);
    }
    jaw_json_object_close(&j);
    jaw_json_object_open(&j, "teeth");
    for (int r = 0; r < md->num_regions && r < JAW_MAX_REGIONS; ++r) {
      jaw_json_object_open(&j, md->regions[r].name);
      jaw_json_number(&j, "min_gap_mm", tooth_min[r]);
      jaw_json_number(&j, "at_s", tooth_at[r]);
      jaw_json_number(&j, "max_penetration_mm", fmax(0.0, -tooth_min[r]));
      jaw_json_object_close(&j);
    }
    jaw_json_object_close(&j);
    jaw_json_object_open(&j, "first_contact");
    jaw_json_number(&j, "time_s", sum.first_contact_s);
    jaw_json_string(&j, "tooth",
                    sum.first_contact_region >= 0 ? md->regions[sum.first_contact_region].name
                                                  : "");
    jaw_json_object_close(&j);
    jaw_json_object_open(&j, "events");
    jaw_json_int(&j, "total", sum.events);
    for (int r = 0; r < 4; ++r)
      jaw_json_int(&j, jaw_artic_role_name((jaw_artic_role)r), sum.events_by_role[r]);
    jaw_json_object_close(&j);
    jaw_json_array_open(&j, "interferences");
    for (int e = 0; e < ne; ++e) {
      if (ev[e].role != JAW_ARTIC_ROLE_INTERFERING) continue;
      jaw_json_object_open(&j, NULL);
      jaw_json_string(&j, "lower_tooth", md->regions[ev[e].region].name);
      jaw_json_string(&j, "upper_tooth", ev[e].antagonist);
      jaw_json_string(&j, "phase", jaw_artic_phase_name(ev[e].phase));
      jaw_json_number(&j, "t_deepest_s", ev[e].t_deepest_s);
      jaw_json_number(&j, "depth_mm", fmax(0.0, -ev[e].min_gap_mm));
      jaw_json_number(&j, "min_gap_mm", ev[e].min_gap_mm);
      jaw_json_object_close(&j);
    }
    jaw_json_array_close(&j);
    jaw_json_int(&j, "excursions", sum.excursions);
    if (prox) {
      static const char *const who[2] = {"lower", "upper"};
      jaw_json_object_open(&j, "proximity_maps");
      jaw_json_number(&j, "band_mm", def->map_band_mm);
      jaw_json_int(&j, "map_every", def->map_every);
      for (int side = 0; side < 2; ++side) {
        jaw_json_object_open(&j, who[side]);
        jaw_json_int(&j, "poses", sum.map[side].poses);
        jaw_json_number(&j, "min_distance_mm", sum.map[side].min_distance_mm);
        jaw_json_int(&j, "vertices_within_band", sum.map[side].within_band);
        jaw_json_int(&j, "vertices_penetrating", sum.map[side].penetrating);
        jaw_json_number(&j, "area_within_band_mm2", sum.map[side].area_within_mm2);
        jaw_json_object_close(&j);
      }
      jaw_json_object_close(&j);
    }
    jaw_json_object_close(&j);
    jaw_json_end(&j);
    free(ev);
  }
  FILE **all[6] = {&fs.poses, &fs.gaps, &fs.events, &fs.artic, &fs.summary, &fs.points};
  static const char *const names[6] = {"poses.csv",        "gaps.csv",     "interferences.csv",
                                       "articulator.json", "summary.json", "contact_points.csv"};
  for (int i = 0; i < 6; ++i) {
    if (!*all[i]) continue;
    int bad = ferror(*all[i]);
    if (fclose(*all[i]) != 0 || bad)
      if (st == JAW_STATUS_OK)
        st = jaw_error_set(err, JAW_STATUS_ERR_IO, def->out_dir, -1, -1, names[i], -1,
                           "articulate: writing %s failed", names[i]);
  }
  jaw_articulate_destroy(a);
  jaw_proximity_destroy(prox);
  if (st == JAW_STATUS_OK) st = jaw_result_dir_commit(&rd, err);
  if (st != JAW_STATUS_OK) {
    jaw_result_dir_abort(&rd);
    return st;
  }
  if (summary) *summary = sum;
  return JAW_STATUS_OK;
}
