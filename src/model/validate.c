/* Validation of a model description built in code (the YAML loader checks
 * the same rules with file positions): counts, names, ranges. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "model/ligament_spec.h"
#include "model/model_internal.h"

/* Set err for element `index` of field `key` (file: the def's source file,
 * if any); returns st. Shared with the ligaments (ligament_spec.c). */
jaw_status jaw_model_def_fail(const jaw_model_def *def, jaw_error *err, jaw_status st,
                              const char *key, long index, const char *fmt, ...) {
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof(msg), fmt, ap);
  va_end(ap);
  jaw_error_set(err, st, def->source_file[0] ? def->source_file : NULL, -1, -1, "model: %s", msg);
  if (err) {
    snprintf(err->key, sizeof(err->key), "%s", key);
    err->index = index;
  }
  return st;
}

/* An invalid element: JAW_ERR_INVALID for element `index` of field `key`. */
#define bad(def, err, key, index, ...)                                                             \
  jaw_model_def_fail(def, err, JAW_ERR_INVALID, key, index, __VA_ARGS__)

/* Finite and inside [lo, hi] (open ends by flag). */
static int in_range(double v, double lo, int lo_open, double hi, int hi_open) {
  if (!isfinite(v)) return 0;
  if (lo_open ? !(v > lo) : !(v >= lo)) return 0;
  if (hi_open ? !(v < hi) : !(v <= hi)) return 0;
  return 1;
}

/* A count within 0..max. */
#define CHECK_COUNT(n, max, key)                                                                   \
  do {                                                                                             \
    if ((n) < 0 || (n) > (max))                                                                    \
      return bad(def, err, key, -1, "%s = %d is outside 0..%d (limit %s)", key, (n), (max), #max); \
  } while (0)

/* Name validity and uniqueness in a namespace of `count` names `stride` bytes apart. */
static jaw_status check_names(const jaw_model_def *def, jaw_error *err, const char *what,
                              const char *key, const char *base, size_t stride, int count) {
  for (int i = 0; i < count; ++i) {
    const char *a = base + stride * (size_t)i;
    if (memchr(a, 0, JAW_NAME_LEN) == NULL || !jaw_model_name_valid(a))
      return bad(def, err, key, i,
                 "%s %d has an invalid name (non-empty, letters, digits, '_', '-', '.', shorter "
                 "than JAW_NAME_LEN)",
                 what, i);
    for (int j = 0; j < i; ++j)
      if (strcmp(a, base + stride * (size_t)j) == 0)
        return bad(def, err, key, i, "duplicate %s name '%s'", what, a);
  }
  return JAW_OK;
}

/* Bodies and their meshes. */
static jaw_status check_bodies(const jaw_model_def *def, jaw_error *err) {
  jaw_status st = check_names(def, err, "body", "bodies.name", def->bodies[0].name,
                              sizeof(jaw_body_def), def->num_bodies);
  if (st) return st;
  for (int b = 0; b < def->num_bodies; ++b) {
    const jaw_body_def *bd = &def->bodies[b];
    if (bd->type != JAW_BODY_STATIC && bd->type != JAW_BODY_DYNAMIC)
      return bad(def, err, "bodies.type", b, "body '%s' has an invalid type %d", bd->name,
                 (int)bd->type);
    if (bd->num_meshes < 0 || bd->num_meshes > JAW_MAX_BODY_MESHES)
      return bad(def, err, "bodies.meshes", b,
                 "body '%s' has %d meshes (limit JAW_MAX_BODY_MESHES = %d)", bd->name,
                 bd->num_meshes, JAW_MAX_BODY_MESHES);
    for (int k = 0; k < bd->num_meshes; ++k) {
      const jaw_mesh_ref_def *r = &bd->meshes[k];
      if (!jaw_model_name_valid(r->name))
        return bad(def, err, "bodies.meshes.name", b, "body '%s' mesh %d has an invalid name",
                   bd->name, k);
      if (!r->path[0] || memchr(r->path, 0, JAW_PATH_LEN) == NULL)
        return bad(def, err, "bodies.meshes.file", b, "mesh '%s' has no file path", r->name);
      if (r->unit != JAW_UNIT_MM && r->unit != JAW_UNIT_CM && r->unit != JAW_UNIT_M)
        return bad(def, err, "bodies.meshes.unit", b, "mesh '%s' has an invalid unit %d", r->name,
                   (int)r->unit);
      /* Mesh names are unique over the whole model. */
      for (int b2 = 0; b2 <= b; ++b2)
        for (int k2 = 0; k2 < (b2 == b ? k : def->bodies[b2].num_meshes); ++k2)
          if (strcmp(def->bodies[b2].meshes[k2].name, r->name) == 0)
            return bad(def, err, "bodies.meshes.name", b, "duplicate mesh name '%s'", r->name);
    }
    if (!in_range(bd->linear_damping, 0, 0, 1, 0) || !in_range(bd->angular_damping, 0, 0, 1, 0))
      return bad(def, err, "bodies.damping", b, "body '%s': damping must be in [0, 1]", bd->name);
    if (bd->type != JAW_BODY_DYNAMIC) continue;
    if (!in_range(bd->mass_kg, 0, 0, INFINITY, 1))
      return bad(def, err, "bodies.mass.mass_kg", b,
                 "body '%s': mass_kg must be >= 0 (0: from mesh)", bd->name);
    if (bd->has_inertia) {
      if (!(bd->mass_kg > 0))
        return bad(def, err, "bodies.mass.mass_kg", b,
                   "body '%s': explicit inertia needs mass_kg > 0", bd->name);
      for (int a = 0; a < 3; ++a) {
        if (!in_range(bd->inertia_kg_mm2[a], 0, 1, INFINITY, 1) || !isfinite(bd->com_mm[a]))
          return bad(def, err, "bodies.mass.inertia_kg_mm2", b,
                     "body '%s': inertia moments must be finite and > 0, com finite", bd->name);
      }
    } else if (!in_range(bd->density_kg_mm3, 0, 1, INFINITY, 1)) {
      return bad(def, err, "bodies.mass.density_kg_mm3", b, "body '%s': density must be > 0",
                 bd->name);
    }
  }
  return JAW_OK;
}

/* A curve: body name, kind, 1..JAW_MAX_CURVE_POINTS finite points. */
static jaw_status check_curve(const jaw_model_def *def, jaw_error *err, int mi, const char *key,
                              const jaw_curve_def *cv) {
  const char *mn = def->muscles[mi].name;
  if (cv->kind != JAW_CURVE_POLYLINE && cv->kind != JAW_CURVE_CATMULL_ROM)
    return bad(def, err, key, mi, "muscle '%s' %s: invalid curve kind %d", mn, key, (int)cv->kind);
  if (cv->num_points < 1 || cv->num_points > JAW_MAX_CURVE_POINTS)
    return bad(def, err, key, mi,
               "muscle '%s' %s: %d points (need 1..%d, limit JAW_MAX_CURVE_POINTS)", mn, key,
               cv->num_points, JAW_MAX_CURVE_POINTS);
  for (int k = 0; k < cv->num_points; ++k)
    for (int a = 0; a < 3; ++a)
      if (!isfinite(cv->points_mm[k][a]))
        return bad(def, err, key, mi, "muscle '%s' %s: point %d is not finite", mn, key, k);
  return JAW_OK;
}

/* Via points: 0..JAW_MAX_VIA, each on a body of the model, finite. */
static jaw_status check_via(const jaw_model_def *def, jaw_error *err, int mi) {
  const jaw_muscle_def *mu = &def->muscles[mi];
  if (mu->num_via < 0 || mu->num_via > JAW_MAX_VIA)
    return bad(def, err, "muscles.via", mi,
               "muscle '%s': %d via points (need 0..%d, limit JAW_MAX_VIA)", mu->name, mu->num_via,
               JAW_MAX_VIA);
  for (int k = 0; k < mu->num_via; ++k) {
    const jaw_via_point_def *vp = &mu->via[k];
    if (memchr(vp->body, 0, JAW_NAME_LEN) == NULL || jaw_model_def_find_body(def, vp->body) < 0)
      return bad(def, err, "muscles.via.body", mi,
                 "muscle '%s' via point %d refers to unknown body '%.*s'", mu->name, k + 1,
                 JAW_NAME_LEN - 1, vp->body);
    for (int a = 0; a < 3; ++a)
      if (!isfinite(vp->point_mm[a]))
        return bad(def, err, "muscles.via.point_mm", mi, "muscle '%s' via point %d is not finite",
                   mu->name, k + 1);
  }
  return JAW_OK;
}

/* Issue-3 Hill parameters: activation dynamics and the constants of the model in use. */
static jaw_status check_hill(const jaw_model_def *def, jaw_error *err, int i) {
  const char *mn = def->muscles[i].name;
  const jaw_hill_params *h = &def->muscles[i].hill;
  if (!in_range(h->activation_time_s, 0, 0, INFINITY, 1) ||
      !in_range(h->deactivation_time_s, 0, 0, INFINITY, 1))
    return bad(def, err, "muscles.activation_time_s", i,
               "muscle '%s': activation_time_s and deactivation_time_s must be >= 0", mn);
  if (h->kind == JAW_HILL_ZAJAC) {
    if (!in_range(h->max_velocity_lopt_s, 0, 1, INFINITY, 1) ||
        !in_range(h->fv_curvature, 0, 1, INFINITY, 1) ||
        !in_range(h->fv_eccentric, 1, 0, INFINITY, 1) || !in_range(h->fl_width, 0, 1, 1, 0))
      return bad(def, err, "muscles.fv_curvature", i,
                 "muscle '%s': max_velocity_lopt_s and fv_curvature must be > 0, fv_eccentric "
                 ">= 1, fl_width in (0, 1]",
                 mn);
    if (!in_range(h->passive_strain, 0, 1, INFINITY, 1) ||
        !in_range(h->passive_shape, 0, 0, INFINITY, 1) ||
        !in_range(h->tendon_strain, 0, 1, INFINITY, 1))
      return bad(def, err, "muscles.passive_strain", i,
                 "muscle '%s': passive_strain and tendon_strain must be > 0, passive_shape >= 0",
                 mn);
    if (h->elastic_tendon != 0 && h->elastic_tendon != 1)
      return bad(def, err, "muscles.tendon", i, "muscle '%s': elastic_tendon must be 0 or 1", mn);
    if (h->elastic_tendon && !(h->tendon_ratio > 0))
      return bad(def, err, "muscles.tendon_ratio", i,
                 "muscle '%s': an elastic tendon needs tendon_ratio > 0", mn);
    if (!in_range(h->damping_ratio, 0, 0, INFINITY, 1) ||
        !in_range(h->critical_damping_N_s_mm, 0, 0, INFINITY, 1))
      return bad(def, err, "muscles.damping_ratio", i,
                 "muscle '%s': damping_ratio and critical_damping_N_s_mm must be >= 0", mn);
  }
  if (h->kind == JAW_HILL_THREE_ELEMENT || h->kind == JAW_HILL_LINEAR) {
    if (!in_range(h->parallel_stiffness, 0, 0, INFINITY, 1) ||
        !in_range(h->series_stiffness, 0, 1, INFINITY, 1) ||
        !in_range(h->dashpot_s_per_mm, 0, 0, INFINITY, 1))
      return bad(def, err, "muscles.series_stiffness", i,
                 "muscle '%s': series_stiffness must be > 0, parallel_stiffness and "
                 "dashpot_s_per_mm >= 0",
                 mn);
  }
  if (h->kind == JAW_HILL_THREE_ELEMENT && !in_range(h->rise_time_s, 0, 0, INFINITY, 1))
    return bad(def, err, "muscles.rise_time_s", i, "muscle '%s': rise_time_s must be >= 0", mn);
  if (h->kind == JAW_HILL_THREE_ELEMENT && !(h->tendon_ratio > 0))
    return bad(def, err, "muscles.tendon_ratio", i,
               "muscle '%s': model three_element needs tendon_ratio > 0 (003: 1/6)", mn);
  if (h->kind == JAW_HILL_LINEAR && !in_range(h->width_ratio, 0, 1, INFINITY, 1))
    return bad(def, err, "muscles.width_ratio", i, "muscle '%s': width_ratio must be > 0", mn);
  return JAW_OK;
}

/* Muscles: Hill parameters, fibres, curves. */
static jaw_status check_muscles(const jaw_model_def *def, jaw_error *err) {
  jaw_status st = check_names(def, err, "muscle", "muscles.name", def->muscles[0].name,
                              sizeof(jaw_muscle_def), def->num_muscles);
  if (st) return st;
  for (int i = 0; i < def->num_muscles; ++i) {
    const jaw_muscle_def *mu = &def->muscles[i];
    const jaw_hill_params *h = &mu->hill;
    if ((int)h->kind < 0 || (int)h->kind >= JAW_HILL_NUM_KINDS)
      return bad(def, err, "muscles.model", i, "muscle '%s': unknown model %d", mu->name,
                 (int)h->kind);
    /* 0 is a paralysed muscle (strength factor 0) */
    if (!in_range(h->max_force_N, 0, 0, INFINITY, 1))
      return bad(def, err, "muscles.max_force_N", i, "muscle '%s': max_force_N must be >= 0",
                 mu->name);
    /* three_element and linear take their rest length from the closed jaw */
    if ((h->kind == JAW_HILL_PECK || h->kind == JAW_HILL_ZAJAC) &&
        !in_range(h->opt_length_mm, 0, 1, INFINITY, 1))
      return bad(def, err, "muscles.opt_length_mm", i, "muscle '%s': opt_length_mm must be > 0",
                 mu->name);
    if (h->kind == JAW_HILL_PECK && !in_range(h->max_length_mm, h->opt_length_mm, 1, INFINITY, 1))
      return bad(def, err, "muscles.max_length_mm", i,
                 "muscle '%s': max_length_mm must be > opt_length_mm", mu->name);
    if ((st = check_hill(def, err, i))) return st;
    if (!in_range(h->tendon_ratio, 0, 0, 1, 1))
      return bad(def, err, "muscles.tendon_ratio", i, "muscle '%s': tendon_ratio must be in [0, 1)",
                 mu->name);
    if (!in_range(h->passive_fraction, 0, 0, INFINITY, 1) ||
        !in_range(h->damping_N_s_mm, 0, 0, INFINITY, 1))
      return bad(def, err, "muscles.passive_fraction", i,
                 "muscle '%s': passive_fraction and damping_N_s_mm must be >= 0", mu->name);
    if (mu->num_fibres < 1)
      return bad(def, err, "muscles.fibres", i, "muscle '%s': fibres must be >= 1", mu->name);
    if ((st = check_curve(def, err, i, "origin", &mu->origin))) return st;
    if ((st = check_curve(def, err, i, "insertion", &mu->insertion))) return st;
    if ((st = check_via(def, err, i))) return st;
  }
  return JAW_OK;
}

/* Joined B-spline segments: ranges, order, points inside the channel's points. */
static jaw_status check_segments(const jaw_model_def *def, jaw_error *err, int i) {
  const jaw_channel_def *ch = &def->channels[i];
  if (ch->num_segments < 0 || ch->num_segments > JAW_MAX_CHANNEL_SEGMENTS)
    return bad(def, err, "program.bspline", i,
               "channel %d: %d B-spline segments (limit JAW_MAX_CHANNEL_SEGMENTS = %d)", i,
               ch->num_segments, JAW_MAX_CHANNEL_SEGMENTS);
  for (int k = 0; k < ch->num_segments; ++k) {
    const jaw_bspline_segment_def *sg = &ch->segments[k];
    if (sg->degree < 1 || sg->num_points <= sg->degree)
      return bad(def, err, "program.bspline.degree", i,
                 "channel %d segment %d: a degree-%d B-spline needs more than %d points (has %d)",
                 i, k, sg->degree, sg->degree, sg->num_points);
    if (sg->first_point < 0 || sg->first_point + sg->num_points > ch->num_points)
      return bad(def, err, "program.bspline.points", i,
                 "channel %d segment %d: points %d..%d outside the channel's %d points", i, k,
                 sg->first_point, sg->first_point + sg->num_points - 1, ch->num_points);
    if (!in_range(sg->start_s, 0, 0, INFINITY, 1) ||
        !in_range(sg->end_s, sg->start_s, 1, INFINITY, 1))
      return bad(def, err, "program.bspline.end_s", i,
                 "channel %d segment %d: need 0 <= start_s < end_s", i, k);
    if (k > 0 && sg->start_s < ch->segments[k - 1].end_s)
      return bad(def, err, "program.bspline.start_s", i,
                 "channel %d segment %d: start_s %g is before the previous segment's end_s %g", i,
                 k, sg->start_s, ch->segments[k - 1].end_s);
  }
  return JAW_OK;
}

/* CSV and EMG channels: file, time column, EMG filter and normalisation. */
static jaw_status check_series_channel(const jaw_model_def *def, jaw_error *err, int i) {
  const jaw_channel_def *ch = &def->channels[i];
  const char *kind = ch->kind == JAW_CHANNEL_EMG ? "program.emg" : "program.csv";
  if (!memchr(ch->file, 0, JAW_PATH_LEN) || !ch->file[0])
    return bad(def, err, kind, i, "channel %d: needs a file name (shorter than JAW_PATH_LEN)", i);
  if (!memchr(ch->time_column, 0, JAW_NAME_LEN))
    return bad(def, err, kind, i, "channel %d: time_column is not terminated", i);
  if (ch->kind != JAW_CHANNEL_EMG) return JAW_OK;
  if (!in_range(ch->cutoff_hz, 0, 0, INFINITY, 1))
    return bad(def, err, "program.emg.cutoff_hz", i, "channel %d: cutoff_hz must be >= 0 (0: 6 Hz)",
               i);
  if (ch->normalise != JAW_EMG_COLUMN_MAX && ch->normalise != JAW_EMG_MVC)
    return bad(def, err, "program.emg.normalise", i, "channel %d: invalid normalise %d", i,
               (int)ch->normalise);
  if (ch->num_mvc < 0 || ch->num_mvc > JAW_MAX_CHANNEL_COLUMNS)
    return bad(def, err, "program.emg.mvc", i,
               "channel %d: %d mvc entries (limit JAW_MAX_CHANNEL_COLUMNS = %d)", i, ch->num_mvc,
               JAW_MAX_CHANNEL_COLUMNS);
  if (ch->normalise == JAW_EMG_MVC && ch->num_mvc < 1)
    return bad(def, err, "program.emg.mvc", i, "channel %d: normalise mvc needs mvc values", i);
  for (int k = 0; k < ch->num_mvc; ++k)
    if (!memchr(ch->mvc[k].target, 0, JAW_NAME_LEN) || !ch->mvc[k].target[0] ||
        !in_range(ch->mvc[k].value, 0, 1, INFINITY, 1))
      return bad(def, err, "program.emg.mvc", i,
                 "channel %d: mvc entry %d needs a name and a value > 0", i, k);
  return JAW_OK;
}

/* One channel's time function. */
static jaw_status check_channel(const jaw_model_def *def, jaw_error *err, int i) {
  const jaw_channel_def *ch = &def->channels[i];
  jaw_status st;
  if (ch->kind == JAW_CHANNEL_CSV || ch->kind == JAW_CHANNEL_EMG) {
    if ((st = check_series_channel(def, err, i))) return st;
  } else if (ch->num_points < 1 || ch->num_points > JAW_MAX_CHANNEL_POINTS) {
    return bad(def, err, "program.points", i,
               "channel %d: %d points (need 1..%d, limit JAW_MAX_CHANNEL_POINTS)", i,
               ch->num_points, JAW_MAX_CHANNEL_POINTS);
  } else {
    for (int k = 0; k < ch->num_points; ++k)
      if (!in_range(ch->points[k][1], 0, 0, 1, 0))
        return bad(def, err, "program.points", i, "channel %d: excitation %d not in [0, 1]", i, k);
  }
  if (ch->kind == JAW_CHANNEL_KEYFRAMES || ch->kind == JAW_CHANNEL_CATMULL_ROM) {
    const char *key =
        ch->kind == JAW_CHANNEL_KEYFRAMES ? "program.keyframes" : "program.catmull_rom.points";
    if (ch->kind == JAW_CHANNEL_CATMULL_ROM && ch->num_points < 2)
      return bad(def, err, key, i, "channel %d: a Catmull-Rom channel needs at least 2 points", i);
    for (int k = 0; k < ch->num_points; ++k) {
      if (!in_range(ch->points[k][0], 0, 0, INFINITY, 1))
        return bad(def, err, key, i, "channel %d: keyframe %d time must be >= 0", i, k);
      if (k > 0 && !(ch->points[k][0] > ch->points[k - 1][0]))
        return bad(def, err, key, i,
                   "channel %d: keyframe times must increase strictly (keyframe %d)", i, k);
    }
  } else if (ch->kind == JAW_CHANNEL_BSPLINE && ch->num_segments != 0) {
    if ((st = check_segments(def, err, i))) return st;
  } else if (ch->kind == JAW_CHANNEL_BSPLINE) {
    if (ch->degree < 1 || ch->num_points <= ch->degree)
      return bad(def, err, "program.bspline.degree", i,
                 "channel %d: a degree-%d B-spline needs more than %d points (has %d)", i,
                 ch->degree, ch->degree, ch->num_points);
    if (!in_range(ch->start_s, 0, 0, INFINITY, 1) ||
        !in_range(ch->end_s, ch->start_s, 1, INFINITY, 1))
      return bad(def, err, "program.bspline.end_s", i, "channel %d: need 0 <= start_s < end_s", i);
  } else if (ch->kind != JAW_CHANNEL_CSV && ch->kind != JAW_CHANNEL_EMG) {
    return bad(def, err, "program", i, "channel %d: invalid kind %d", i, (int)ch->kind);
  }
  if (ch->repeat < 1 || !in_range(ch->period_s, 0, 0, INFINITY, 1))
    return bad(def, err, "program.repeat", i, "channel %d: repeat must be >= 1 and period_s >= 0",
               i);
  return JAW_OK;
}

/* Strength entries: count, target names, factors >= 0 (targets resolve at compile). */
static jaw_status check_strength(const jaw_model_def *def, jaw_error *err) {
  CHECK_COUNT(def->num_strength, JAW_MAX_STRENGTH, "num_strength");
  for (int i = 0; i < def->num_strength; ++i) {
    const jaw_strength_def *s = &def->strength[i];
    if (!memchr(s->target, 0, JAW_NAME_LEN) || !s->target[0])
      return bad(def, err, "strength", i, "strength entry %d has no target name", i);
    if (!in_range(s->factor, 0, 0, INFINITY, 1))
      return bad(def, err, "strength", i, "strength '%s': factor must be finite and >= 0",
                 s->target);
  }
  return JAW_OK;
}

/* External loads: count, names, finite point and force, keyframes (issue 4). */
static jaw_status check_loads(const jaw_model_def *def, jaw_error *err) {
  CHECK_COUNT(def->num_loads, JAW_MAX_LOADS, "num_loads");
  jaw_status st = check_names(def, err, "load", "loads.name", def->loads[0].name,
                              sizeof(jaw_load_def), def->num_loads);
  if (st) return st;
  for (int i = 0; i < def->num_loads; ++i) {
    const jaw_load_def *l = &def->loads[i];
    for (int a = 0; a < 3; ++a)
      if (!isfinite(l->point_mm[a]) || !isfinite(l->force_N[a]))
        return bad(def, err, "loads.force_N", i, "load '%s': point_mm and force_N must be finite",
                   l->name);
    if (l->num_keys < 0 || l->num_keys > JAW_MAX_LOAD_KEYS)
      return bad(def, err, "loads.keyframes", i,
                 "load '%s': %d keyframes is outside 0..%d (limit JAW_MAX_LOAD_KEYS)", l->name,
                 l->num_keys, JAW_MAX_LOAD_KEYS);
    for (int k = 0; k < l->num_keys; ++k)
      if (!in_range(l->keys[k][0], k ? l->keys[k - 1][0] : 0, k > 0, INFINITY, 1) ||
          !isfinite(l->keys[k][1]))
        return bad(def, err, "loads.keyframes", i,
                   "load '%s': keyframe %d needs a time >= 0 after the previous one and a finite "
                   "scale",
                   l->name, k);
  }
  return JAW_OK;
}

/* Settings, contacts, channels. */
static jaw_status check_settings(const jaw_model_def *def, jaw_error *err) {
  const jaw_sim_settings *s = &def->sim;
  if (!in_range(s->step_s, 0, 1, INFINITY, 1) || s->substeps < 1 ||
      !in_range(s->duration_s, 0, 1, INFINITY, 1) ||
      !in_range(s->max_speed_mm_s, 0, 1, INFINITY, 1))
    return bad(def, err, "simulation", -1,
               "simulation: step_s, duration_s and max_speed_mm_s must be > 0, substeps >= 1");
  for (int a = 0; a < 3; ++a)
    if (!isfinite(s->gravity_mm_s2[a]))
      return bad(def, err, "simulation.gravity_mm_s2", -1, "simulation: gravity must be finite");
  const jaw_contact_settings *cs = &def->contact;
  if (!in_range(cs->grid_cell_mm, 0, 1, INFINITY, 1) ||
      !in_range(cs->max_penetration_mm, 0, 1, INFINITY, 1) || cs->solver_iterations < 1 ||
      !in_range(cs->erp, 0, 1, 1, 0))
    return bad(def, err, "contact", -1,
               "contact: grid_cell_mm and max_penetration_mm must be > 0, solver_iterations >= 1, "
               "erp in (0, 1]");
  jaw_status st = check_names(def, err, "contact", "contact.pairs.name", def->contacts[0].name,
                              sizeof(jaw_contact_def), def->num_contacts);
  if (st) return st;
  for (int i = 0; i < def->num_contacts; ++i) {
    const jaw_contact_def *c = &def->contacts[i];
    if (c->kind < JAW_CONTACT_TMJ_LEFT || c->kind > JAW_CONTACT_OTHER)
      return bad(def, err, "contact.pairs.kind", i, "contact '%s': invalid kind", c->name);
    if (!in_range(c->friction, 0, 0, INFINITY, 1) || !in_range(c->margin_mm, 0, 0, INFINITY, 1))
      return bad(def, err, "contact.pairs.friction", i,
                 "contact '%s': friction and margin_mm must be >= 0", c->name);
    if (c->region_landmark[0] && !in_range(c->region_radius_mm, 0, 1, INFINITY, 1))
      return bad(def, err, "contact.pairs.region.radius_mm", i,
                 "contact '%s': region radius_mm must be > 0", c->name);
    if (c->law == JAW_LAW_EXPONENTIAL &&
        !(in_range(c->exp_force_N, 0, 1, INFINITY, 1) &&
          in_range(c->exp_depth_mm, 0, 1, INFINITY, 1) &&
          in_range(c->exp_area_mm2, 0, 1, INFINITY, 1) && in_range(c->exp_shape, 0, 1, 50, 0)))
      return bad(def, err, "contact.pairs.force_N", i,
                 "contact '%s': law exponential needs force_N, at_depth_mm, area_mm2 > 0 and "
                 "shape in (0, 50]",
                 c->name);
    if (c->law != JAW_LAW_RIGID && c->law != JAW_LAW_FOUNDATION && c->law != JAW_LAW_EXPONENTIAL)
      return bad(def, err, "contact.pairs.law", i, "contact '%s': invalid law", c->name);
    if (c->law == JAW_LAW_FOUNDATION && !in_range(c->stiffness_N_mm3, 0, 1, INFINITY, 1))
      return bad(def, err, "contact.pairs.stiffness_N_mm3", i,
                 "contact '%s': law foundation needs stiffness_N_mm3 > 0", c->name);
    if (!in_range(c->damping_s, 0, 0, INFINITY, 1))
      return bad(def, err, "contact.pairs.damping_s", i, "contact '%s': damping_s must be >= 0",
                 c->name);
    if (c->friction > 0 && def->contact.solver == JAW_SOLVER_IMPLICIT)
      return bad(def, err, "contact.pairs.friction", i,
                 "contact '%s': friction %g needs contact.solver: bullet (the implicit solver "
                 "is frictionless)",
                 c->name, c->friction);
  }
  if (def->contact.solver != JAW_SOLVER_IMPLICIT && def->contact.solver != JAW_SOLVER_BULLET)
    return bad(def, err, "contact.solver", -1, "contact: invalid solver");
  if (!in_range(def->contact.sample_spacing_mm, 0, 0, INFINITY, 1))
    return bad(def, err, "contact.sample_spacing_mm", -1,
               "contact: sample_spacing_mm must be >= 0 (0: every vertex)");
  if (!in_range(def->contact.rigid_stiffness_N_mm3, 0, 1, INFINITY, 1))
    return bad(def, err, "contact.rigid_stiffness_N_mm3", -1,
               "contact: rigid_stiffness_N_mm3 must be > 0");
  for (int i = 0; i < def->num_channels; ++i)
    if ((st = check_channel(def, err, i))) return st;
  if ((st = check_loads(def, err))) return st;
  return check_strength(def, err);
}

/* ---- Added (issue 4): food boluses: count, names, model, parameter ranges ---- */
static jaw_status check_boluses(const jaw_model_def *def, jaw_error *err) {
  CHECK_COUNT(def->num_boluses, JAW_MAX_BOLUSES, "num_boluses");
  jaw_status st = check_names(def, err, "bolus", "boluses.name", def->boluses[0].name,
                              sizeof(jaw_bolus_def), def->num_boluses);
  if (st) return st;
  for (int i = 0; i < def->num_boluses; ++i) {
    const jaw_bolus_def *b = &def->boluses[i];
    if ((int)b->kind < 0 || b->kind >= JAW_BOLUS_NUM_KINDS)
      return bad(def, err, "boluses.model", i, "bolus '%s': unknown model %d", b->name,
                 (int)b->kind);
    if (!memchr(b->bite_point, 0, JAW_NAME_LEN) || !b->bite_point[0] ||
        !memchr(b->molar_line, 0, JAW_NAME_LEN))
      return bad(def, err, "boluses.bite_point", i, "bolus '%s' needs a bite_point landmark",
                 b->name);
    if (b->frame < JAW_BOLUS_FRAME_AUTO || b->frame > JAW_BOLUS_FRAME_SKULL)
      return bad(def, err, "boluses.frame", i, "bolus '%s': invalid frame %d", b->name,
                 (int)b->frame);
    if (b->has_direction) {
      double n2 = 0;
      for (int a = 0; a < 3; ++a)
        n2 += isfinite(b->direction[a]) ? b->direction[a] * b->direction[a] : NAN;
      if (!(n2 > 1e-18))
        return bad(def, err, "boluses.direction", i,
                   "bolus '%s': direction must be a finite non-zero vector", b->name);
    }
    if (!in_range(b->force_N, 0, 0, INFINITY, 1) || !in_range(b->onset_mm, 0, 1, INFINITY, 1) ||
        !in_range(b->release_mm, 0, 1, INFINITY, 1))
      return bad(def, err, "boluses.force_N", i,
                 "bolus '%s': force_N must be >= 0, onset_mm and release_mm > 0", b->name);
    if (!in_range(b->thickness_mm, 0, 1, INFINITY, 1) ||
        !in_range(b->edge_mm, 0, 1, b->thickness_mm, 0) ||
        !in_range(b->max_force_N, 0, 0, INFINITY, 1))
      return bad(def, err, "boluses.edge_mm", i,
                 "bolus '%s': thickness_mm must be > 0, edge_mm in (0, thickness_mm], "
                 "max_force_N >= 0",
                 b->name);
    if (!in_range(b->diameter_mm, 0, 1, INFINITY, 1) ||
        !in_range(b->resistance_N, 0, 1, INFINITY, 1) ||
        !in_range(b->stiffness_N_mm, 0, 0, INFINITY, 1) ||
        !in_range(b->damping_N_s_mm, 0, 0, INFINITY, 1) ||
        !in_range(b->residual_mm, 0, 0, b->diameter_mm, 1))
      return bad(def, err, "boluses.diameter_mm", i,
                 "bolus '%s': diameter_mm and resistance_N must be > 0, stiffness_N_mm and "
                 "damping_N_s_mm >= 0, residual_mm in [0, diameter_mm)",
                 b->name);
  }
  return JAW_OK;
}

/* Public-to-the-layer entry: every rule that does not need meshes. */
jaw_status jaw_model_def_validate(const jaw_model_def *def, jaw_error *err) {
  CHECK_COUNT(def->num_bodies, JAW_MAX_BODIES, "num_bodies");
  CHECK_COUNT(def->num_landmarks, JAW_MAX_LANDMARKS, "num_landmarks");
  CHECK_COUNT(def->num_muscles, JAW_MAX_MUSCLES, "num_muscles");
  CHECK_COUNT(def->num_groups, JAW_MAX_GROUPS, "num_groups");
  CHECK_COUNT(def->num_contacts, JAW_MAX_CONTACTS, "num_contacts");
  CHECK_COUNT(def->num_channels, JAW_MAX_CHANNELS, "num_channels");
  jaw_status st;
  if ((st = check_bodies(def, err))) return st;
  if ((st = check_names(def, err, "landmark", "landmarks", def->landmarks[0].name,
                        sizeof(jaw_landmark_def), def->num_landmarks)))
    return st;
  for (int i = 0; i < def->num_landmarks; ++i)
    for (int a = 0; a < 3; ++a)
      if (!isfinite(def->landmarks[i].point_mm[a]))
        return bad(def, err, "landmarks.point_mm", i, "landmark '%s' is not finite",
                   def->landmarks[i].name);
  if ((st = check_muscles(def, err))) return st;
  if ((st = check_names(def, err, "group", "groups", def->groups[0].name, sizeof(jaw_group_def),
                        def->num_groups)))
    return st;
  for (int g = 0; g < def->num_groups; ++g) {
    if (def->groups[g].num_members < 1 || def->groups[g].num_members > JAW_MAX_GROUP_MEMBERS)
      return bad(def, err, "groups", g, "group '%s' has %d members (need 1..%d, limit %s)",
                 def->groups[g].name, def->groups[g].num_members, JAW_MAX_GROUP_MEMBERS,
                 "JAW_MAX_GROUP_MEMBERS");
    if (jaw_model_def_find_muscle(def, def->groups[g].name) >= 0)
      return bad(def, err, "groups", g, "group '%s' has the name of a muscle", def->groups[g].name);
  }
  if ((st = jaw_model_def_validate_ligaments(def, err))) return st;
  if ((st = check_boluses(def, err))) return st;
  return check_settings(def, err);
}
