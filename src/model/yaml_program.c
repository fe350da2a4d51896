/* Model file section `program`: activation channels (keyframes, B-splines,
 * Catmull-Rom, CSV and EMG series). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/yaml_schema.h"

static const char *const channel_keys[] = {"target", "keyframes", "bspline",  "catmull_rom", "csv",
                                           "emg",    "repeat",    "period_s", NULL};
/* Channel kinds in jaw_channel_kind order, each the key that selects it. */
static const char *const channel_kinds[] = {"keyframes", "bspline", "catmull_rom",
                                            "csv",       "emg",     NULL};
static const char *const bspline_keys[] = {"degree", "start_s", "end_s", "points", NULL};
static const char *const catmull_keys[] = {"points", NULL};
static const char *const csv_keys[] = {"file", "time_column", NULL};
static const char *const emg_keys[] = {"file",      "time_column", "cutoff_hz",
                                       "normalise", "mvc",         NULL};
static const char *const normalise_names[] = {"column_max", "mvc", NULL};

/* [[t, v], ...] under `key` into pts (at most `max`, limit named `limit`),
 * each a `noun` [time_s, <vname>]: strictly increasing t >= 0, v a number (in
 * [0, 1] when `unit`), at least `min` of them. Returns the count stored. */
int jaw_yload_time_pairs(jaw_yctx *c, yaml_node_t *v, const char *key, const char *noun,
                         const char *vname, int unit, int min, int max, const char *limit,
                         double (*pts)[2]) {
  yaml_node_item_t *items;
  int n;
  if (!jaw_y_seq(c, v, key, &items, &n)) return 0;
  if (n < min && min == 1)
    jaw_y_error(c, v, key, "'%s' needs at least one [time_s, %s]", key, vname);
  else if (n < min)
    jaw_y_error(c, v, key, "'%s' needs at least %d [time_s, %s] points, got %d", key, min, vname,
                n);
  if (n > max) jaw_y_error(c, v, key, "too many %ss: %d (limit %s = %d)", noun, n, limit, max);
  int count = n < max ? n : max;
  char d[64];
  for (int k = 0; k < count; ++k) {
    yaml_node_t *it = jaw_y_node(c, items[k]);
    if (!it || it->type != YAML_SEQUENCE_NODE ||
        it->data.sequence.items.top - it->data.sequence.items.start != 2) {
      jaw_y_error(c, it, key, "each %s must be [time_s, %s], got %s", noun, vname,
                  jaw_y_describe(it, d, sizeof(d)));
      continue;
    }
    yaml_node_t *vt = jaw_y_node(c, it->data.sequence.items.start[0]);
    yaml_node_t *ve = jaw_y_node(c, it->data.sequence.items.start[1]);
    double t, e;
    if (jaw_y_double(c, vt, key, &t) && jaw_y_check(c, vt, key, t >= 0.0, "a time >= 0 s")) {
      if (k > 0 && !(t > pts[k - 1][0])) {
        char req[96];
        snprintf(req, sizeof(req), "a time after the previous %s (%g s)", noun, pts[k - 1][0]);
        jaw_y_check(c, vt, key, 0, req);
      }
      pts[k][0] = t;
    }
    if (jaw_y_double(c, ve, key, &e) &&
        (!unit || jaw_y_check(c, ve, key, e >= 0.0 && e <= 1.0, "an excitation in [0, 1]")))
      pts[k][1] = e;
  }
  return count;
}

/* ---- program ---- */

/* [[t, e], ...] under `key` (a keyframe list or Catmull-Rom points, each a
 * `noun`): strictly increasing t >= 0, e in [0, 1], at least `min` of them. */
static void load_time_points(jaw_yctx *c, yaml_node_t *v, const char *key, const char *noun,
                             int min, jaw_channel_def *ch) {
  ch->num_points =
      jaw_yload_time_pairs(c, v, key, noun, "excitation", 1, min, JAW_MAX_CHANNEL_POINTS,
                           "JAW_MAX_CHANNEL_POINTS", ch->points);
}

/* keyframes: [[t, e], ...], piecewise linear. */
static void load_keyframes(jaw_yctx *c, yaml_node_t *v, jaw_channel_def *ch) {
  ch->kind = JAW_CHANNEL_KIND_KEYFRAMES;
  load_time_points(c, v, "keyframes", "keyframe", 1, ch);
}

/* catmull_rom: {points: [[t, e], ...]}, at least two points, interpolated through them. */
static void load_catmull(jaw_yctx *c, yaml_node_t *v, jaw_channel_def *ch) {
  jaw_ymap m;
  size_t p = jaw_y_push(c, "catmull_rom");
  ch->kind = JAW_CHANNEL_KIND_CATMULL_ROM;
  if (jaw_ymap_open(c, v, "catmull_rom", catmull_keys, &m)) {
    yaml_node_t *vp = jaw_ymap_need(c, &m, "points", "catmull_rom");
    if (vp) load_time_points(c, vp, "points", "point", 2, ch);
  }
  jaw_y_pop(c, p);
}

/* One B-spline {degree, start_s, end_s, points}: control values appended at
 * ch->points[*used]; prev_end >= 0 is the previous segment's end. */
static void load_bspline_segment(jaw_yctx *c, yaml_node_t *v, jaw_channel_def *ch, int *used,
                                 double prev_end, jaw_bspline_segment_def *sg) {
  jaw_ymap m;
  if (!jaw_ymap_open(c, v, "bspline", bspline_keys, &m)) return;
  int have_deg = 1;
  if (jaw_ymap_get(&m, "degree"))
    have_deg = jaw_yload_rule(c, &m, "bspline", 0, &jaw_rules_bspline, "degree", sg);
  int have_start = jaw_yload_rule(c, &m, "bspline", 1, &jaw_rules_bspline, "start_s", sg);
  if (have_start && prev_end >= 0.0 && sg->start_s < prev_end) {
    char req[80];
    snprintf(req, sizeof(req), ">= the previous segment's end_s (%g)", prev_end);
    jaw_y_check(c, jaw_ymap_get(&m, "start_s"), "start_s", 0, req);
  }
  jaw_yload_rule(c, &m, "bspline", 1, &jaw_rules_bspline, "end_s", sg);
  yaml_node_t *vp = jaw_ymap_need(c, &m, "points", "bspline");
  yaml_node_item_t *items;
  int n;
  if (!vp || !jaw_y_seq(c, vp, "points", &items, &n)) return;
  int room_left = JAW_MAX_CHANNEL_POINTS - *used;
  if (n > room_left)
    jaw_y_error(c, vp, "points", "too many B-spline points: %d (limit %s = %d)", *used + n,
                "JAW_MAX_CHANNEL_POINTS", JAW_MAX_CHANNEL_POINTS);
  else if (have_deg && n <= sg->degree)
    jaw_y_error(c, vp, "points", "a degree-%d B-spline needs more than %d points, got %d",
                sg->degree, sg->degree, n);
  int take = n < room_left ? n : room_left;
  sg->first_point = *used;
  sg->num_points = take;
  for (int k = 0; k < take; ++k) {
    yaml_node_t *it = jaw_y_node(c, items[k]);
    double e;
    ch->points[*used + k][0] = 0.0;
    if (jaw_y_double(c, it, "points", &e) &&
        jaw_y_check(c, it, "points", e >= 0.0 && e <= 1.0, "an excitation in [0, 1]"))
      ch->points[*used + k][1] = e;
  }
  *used += take;
}

/* bspline: {degree, start_s, end_s, points}, or a list of such segments
 * evaluated back to back (start_s of each >= end_s of the previous). */
static void load_bspline(jaw_yctx *c, yaml_node_t *v, jaw_channel_def *ch) {
  size_t p = jaw_y_push(c, "bspline");
  ch->kind = JAW_CHANNEL_KIND_BSPLINE;
  int used = 0;
  if (v && v->type == YAML_SEQUENCE_NODE) {
    yaml_node_item_t *items;
    int n;
    jaw_y_seq(c, v, "bspline", &items, &n);
    if (n == 0)
      jaw_y_error(c, v, NULL,
                  "'bspline' needs at least one segment {degree, start_s, end_s, points}");
    if (n > JAW_MAX_CHANNEL_SEGMENTS)
      jaw_y_error(c, v, NULL, "too many B-spline segments: %d (limit %s = %d)", n,
                  "JAW_MAX_CHANNEL_SEGMENTS", JAW_MAX_CHANNEL_SEGMENTS);
    int ns = n < JAW_MAX_CHANNEL_SEGMENTS ? n : JAW_MAX_CHANNEL_SEGMENTS;
    for (int k = 0; k < ns; ++k) {
      size_t p1 = jaw_y_push(c, "[%d]", k);
      jaw_bspline_segment_def *sg = &ch->segments[k];
      memset(sg, 0, sizeof(*sg));
      sg->degree = ch->degree;
      load_bspline_segment(c, jaw_y_node(c, items[k]), ch, &used,
                           k > 0 ? ch->segments[k - 1].end_s : -1.0, sg);
      jaw_y_pop(c, p1);
    }
    ch->num_segments = ns;
    if (ns > 0) {
      ch->degree = ch->segments[0].degree;
      ch->start_s = ch->segments[0].start_s;
      ch->end_s = ch->segments[ns - 1].end_s;
    }
  } else {
    jaw_bspline_segment_def sg = jaw_bspline_segment_def_default();
    sg.degree = ch->degree; /* the channel's */
    load_bspline_segment(c, v, ch, &used, -1.0, &sg);
    ch->degree = sg.degree;
    ch->start_s = sg.start_s;
    ch->end_s = sg.end_s;
  }
  ch->num_points = used;
  jaw_y_pop(c, p);
}

/* mvc: mapping muscle or group -> envelope value at MVC (> 0). */
static void load_mvc(jaw_yctx *c, yaml_node_t *v, int index, jaw_channel_def *ch) {
  jaw_ymap m;
  size_t p = jaw_y_push(c, "mvc");
  if (jaw_ymap_open(c, v, "mvc", NULL, &m)) {
    if (m.n == 0) jaw_y_error(c, v, NULL, "'mvc' needs at least one {muscle_or_group: value}");
    char who[96];
    snprintf(who, sizeof(who), "program channel %d mvc", index);
    for (int i = 0; i < m.n; ++i) {
      if (ch->num_mvc >= JAW_MAX_CHANNEL_COLUMNS) {
        jaw_y_error(c, m.key[i], NULL, "too many mvc values (limit %s = %d)",
                    "JAW_MAX_CHANNEL_COLUMNS", JAW_MAX_CHANNEL_COLUMNS);
        break;
      }
      jaw_emg_mvc_def *e = &ch->mvc[ch->num_mvc];
      const char *name = jaw_y_text(m.key[i]);
      double x;
      if (!jaw_y_name(c, m.key[i], "mvc", e->target)) continue;
      jaw_y_refer(c, JAW_YREF_MUSCLE_OR_GROUP, e->target, jaw_y_loc(c, m.key[i]), "mvc", who);
      if (jaw_y_double(c, m.val[i], name, &x) &&
          jaw_yload_rule_check(c, m.val[i], name, &jaw_rules_mvc, &jaw_rules_mvc.rules[0], e, x)) {
        e->value = x;
        ch->num_mvc++;
      }
    }
  }
  jaw_y_pop(c, p);
}

/* csv: {file, time_column}; emg: {file, time_column, cutoff_hz, normalise, mvc}. */
static void load_series(jaw_yctx *c, yaml_node_t *v, const char *key, int index,
                        jaw_channel_def *ch) {
  int emg = strcmp(key, "emg") == 0;
  jaw_ymap m;
  size_t p = jaw_y_push(c, "%s", key);
  ch->kind = emg ? JAW_CHANNEL_KIND_EMG : JAW_CHANNEL_KIND_CSV;
  if (!jaw_ymap_open(c, v, key, emg ? emg_keys : csv_keys, &m)) {
    jaw_y_pop(c, p);
    return;
  }
  char file[JAW_PATH_LEN] = "";
  yaml_node_t *vf = jaw_ymap_need(c, &m, "file", key), *vt = jaw_ymap_get(&m, "time_column");
  if (vf && jaw_y_string(c, vf, "file", file, sizeof(file), "JAW_PATH_LEN")) {
    if (!file[0])
      jaw_y_check(c, vf, "file", 0, "a non-empty file name");
    else
      jaw_yload_path(c, vf, file, ch->file);
  }
  if (vt && jaw_y_string(c, vt, "time_column", ch->time_column, JAW_NAME_LEN, "JAW_NAME_LEN"))
    jaw_y_check(c, vt, "time_column", ch->time_column[0] != 0, "a non-empty column name");
  if (emg) {
    jaw_yload_rule(c, &m, key, 0, &jaw_rules_channel, "cutoff_hz", ch);
    yaml_node_t *vn = jaw_ymap_get(&m, "normalise"), *vm = jaw_ymap_get(&m, "mvc");
    int k;
    ch->normalise = vm ? JAW_EMG_NORMALISE_MVC : JAW_EMG_NORMALISE_COLUMN_MAX;
    if (vn && jaw_y_enum(c, vn, "normalise", normalise_names, &k))
      ch->normalise = (jaw_emg_normalise)k;
    if (vm && ch->normalise == JAW_EMG_NORMALISE_MVC)
      load_mvc(c, vm, index, ch);
    else if (vm)
      jaw_y_error(c, vm, "mvc", "'mvc' values are only used with 'normalise: mvc'");
    else if (ch->normalise == JAW_EMG_NORMALISE_MVC)
      jaw_y_error(c, vn, "normalise",
                  "'normalise: mvc' needs 'mvc' values {muscle_or_group: value, ...}");
  }
  jaw_y_pop(c, p);
}

/* One channel: a target and exactly one kind (csv and emg name their targets in the file). */
static void load_channel(jaw_yctx *c, yaml_node_t *node, int index, jaw_channel_def *ch) {
  jaw_ymap m;
  if (!jaw_ymap_open(c, node, "program channel", channel_keys, &m)) return;
  yaml_node_t *kv[5];
  int which = -1, other = -1;
  for (int k = 0; k < 5; ++k) {
    kv[k] = jaw_ymap_get(&m, channel_kinds[k]);
    if (kv[k] && which < 0)
      which = k;
    else if (kv[k] && other < 0)
      other = k;
  }
  if (other >= 0)
    jaw_y_error(c, kv[other], channel_kinds[other],
                "a channel has exactly one of 'keyframes', 'bspline', 'catmull_rom', 'csv' or "
                "'emg'; this one has '%s' and '%s'",
                channel_kinds[which], channel_kinds[other]);
  else if (which < 0)
    jaw_y_error(c, node, "keyframes",
                "a channel needs one of 'keyframes', 'bspline', 'catmull_rom', 'csv' or 'emg'");
  else if (which == 0)
    load_keyframes(c, kv[0], ch);
  else if (which == 1)
    load_bspline(c, kv[1], ch);
  else if (which == 2)
    load_catmull(c, kv[2], ch);
  else
    load_series(c, kv[which], channel_kinds[which], index, ch);
  yaml_node_t *vt = jaw_ymap_get(&m, "target");
  if (which >= 3 && other < 0) {
    if (vt)
      jaw_y_error(c, vt, "target",
                  "a %s channel drives the muscles and groups named by its file's columns; "
                  "remove 'target'",
                  channel_kinds[which]);
  } else {
    char who[96];
    snprintf(who, sizeof(who), "program channel %d", index);
    jaw_yload_ref(c, &m, "target", "program channel", JAW_YREF_MUSCLE_OR_GROUP, who, ch->target);
  }
  jaw_yload_rule(c, &m, "program channel", 0, &jaw_rules_channel, "repeat", ch);
  jaw_yload_rule(c, &m, "program channel", 0, &jaw_rules_channel, "period_s", ch);
}

/* program: list of channels. */
void jaw_yload_program(jaw_yctx *c, yaml_node_t *node) {
  yaml_node_item_t *items;
  int n;
  size_t p0 = jaw_y_push(c, "program");
  if (jaw_y_seq(c, node, "program", &items, &n)) {
    for (int i = 0; i < n; ++i) {
      size_t p1 = jaw_y_push(c, "[%d]", i);
      yaml_node_t *item = jaw_y_node(c, items[i]);
      jaw_channel_def *ch = malloc(sizeof(*ch));
      if (!ch) {
        jaw_y_report(c, JAW_STATUS_ERR_NOMEM, jaw_y_loc(c, item), NULL, "out of memory");
        jaw_y_pop(c, p1);
        break;
      }
      *ch = jaw_channel_def_default();
      load_channel(c, item, i, ch);
      if (jaw_yload_room(c, c->def->num_channels, JAW_MAX_CHANNELS, JAW_YLIM_CHANNELS,
                         "program channels", "JAW_MAX_CHANNELS", item))
        c->def->channels[c->def->num_channels++] = *ch;
      free(ch);
      jaw_y_pop(c, p1);
    }
  }
  jaw_y_pop(c, p0);
}
