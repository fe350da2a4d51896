/* Validation of a model description built in code (the YAML loader checks
 * the same rules with file positions): counts, names, ranges. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "core/mat3.h"
#include "model/ligament_spec.h"
#include "model/model_internal.h"
#include "model/rules.h"

/* Set err for element `index` of field `key` (file: the def's source file,
 * if any); returns st. Shared with the ligaments (ligament_spec.c). */
jaw_status jaw_model_def_fail(const jaw_model_def *def, jaw_error *err, jaw_status st,
                              const char *key, long index, const char *fmt, ...) {
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof(msg), fmt, ap);
  va_end(ap);
  return jaw_error_set(err, st, def->source_file[0] ? def->source_file : NULL, -1, -1, key, index,
                       "model: %s", msg);
}

/* An invalid element: JAW_STATUS_ERR_INVALID for element `index` of field `key`. */
#define bad(def, err, key, index, ...)                                                             \
  jaw_model_def_fail(def, err, JAW_STATUS_ERR_INVALID, key, index, __VA_ARGS__)

/* Finite and inside [lo, hi] (open ends by flag). */
static int in_range(double v, double lo, int lo_open, double hi, int hi_open) {
  if (!isfinite(v)) return 0;
  if (lo_open ? !(v > lo) : !(v >= lo)) return 0;
  if (hi_open ? !(v < hi) : !(v <= hi)) return 0;
  return 1;
}

/* A coordinate: finite and within JAW_MAX_COORD_MM. */
static int coord_ok(double v) { return isfinite(v) && fabs(v) <= JAW_MAX_COORD_MM; }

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
  return JAW_STATUS_OK;
}

/* Bodies and their meshes. */
static jaw_status check_bodies(const jaw_model_def *def, jaw_error *err) {
  jaw_status st = check_names(def, err, "body", "bodies.name", def->bodies[0].name,
                              sizeof(jaw_body_def), def->num_bodies);
  if (st) return st;
  for (int b = 0; b < def->num_bodies; ++b) {
    const jaw_body_def *bd = &def->bodies[b];
    if (bd->type != JAW_BODY_TYPE_STATIC && bd->type != JAW_BODY_TYPE_DYNAMIC)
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
      if (r->unit != JAW_LENGTH_UNIT_MM && r->unit != JAW_LENGTH_UNIT_CM &&
          r->unit != JAW_LENGTH_UNIT_M)
        return bad(def, err, "bodies.meshes.unit", b, "mesh '%s' has an invalid unit %d", r->name,
                   (int)r->unit);
      if (r->has_transform &&
          (!jaw_mat3_is_rotation(r->rotation, 1e-6) || !(r->scale > 0 && r->scale <= 1e3) ||
           !coord_ok(r->translation_mm[0]) || !coord_ok(r->translation_mm[1]) ||
           !coord_ok(r->translation_mm[2])))
        return bad(def, err, "bodies.meshes.transform", b,
                   "mesh '%s': the transform needs a rotation (orthonormal rows, determinant "
                   "+1), a scale in (0, 1000] and a translation within %g mm",
                   r->name, JAW_MAX_COORD_MM);
      if (r->has_crop && (!(r->crop_radius_mm > 0 && r->crop_radius_mm <= 1e4) ||
                          !coord_ok(r->crop_center_mm[0]) || !coord_ok(r->crop_center_mm[1]) ||
                          !coord_ok(r->crop_center_mm[2])))
        return bad(def, err, "bodies.meshes.crop", b,
                   "mesh '%s': the crop needs a radius in (0, 1e4] mm and a centre within %g mm",
                   r->name, JAW_MAX_COORD_MM);
      /* Mesh names are unique over the whole model. */
      for (int b2 = 0; b2 <= b; ++b2)
        for (int k2 = 0; k2 < (b2 == b ? k : def->bodies[b2].num_meshes); ++k2)
          if (strcmp(def->bodies[b2].meshes[k2].name, r->name) == 0)
            return bad(def, err, "bodies.meshes.name", b, "duplicate mesh name '%s'", r->name);
    }
    if ((st = jaw_rules_validate(def, &jaw_rules_body_damping, NULL, bd, -1, b, bd->name, err)))
      return st;
    if (bd->type != JAW_BODY_TYPE_DYNAMIC) continue;
    if ((st = jaw_rules_validate(def, &jaw_rules_body_mass, "mass_kg", bd, -1, b, bd->name, err)))
      return st;
    if (bd->has_inertia) {
      if (!(bd->mass_kg > 0))
        return bad(def, err, "bodies.mass.mass_kg", b,
                   "body '%s': explicit inertia needs mass_kg > 0", bd->name);
      for (int a = 0; a < 3; ++a) {
        if (!(isfinite(bd->inertia_kg_mm2[a]) && bd->inertia_kg_mm2[a] > 0) ||
            !coord_ok(bd->com_mm[a]))
          return bad(def, err, "bodies.mass.inertia_kg_mm2", b,
                     "body '%s': inertia moments must be finite and > 0, com_mm finite and "
                     "within %g mm",
                     bd->name, JAW_MAX_COORD_MM);
      }
    } else if ((st = jaw_rules_validate(def, &jaw_rules_body_mass, "density_kg_mm3", bd, -1, b,
                                        bd->name, err))) {
      return st;
    }
  }
  return JAW_STATUS_OK;
}

/* A curve: body name, kind, 1..JAW_MAX_CURVE_POINTS finite points. */
static jaw_status check_curve(const jaw_model_def *def, jaw_error *err, int mi, const char *key,
                              const jaw_curve_def *cv) {
  const char *mn = def->muscles[mi].name;
  if (cv->kind != JAW_CURVE_KIND_POLYLINE && cv->kind != JAW_CURVE_KIND_CATMULL_ROM)
    return bad(def, err, key, mi, "muscle '%s' %s: invalid curve kind %d", mn, key, (int)cv->kind);
  if (cv->num_points < 1 || cv->num_points > JAW_MAX_CURVE_POINTS)
    return bad(def, err, key, mi,
               "muscle '%s' %s: %d points (need 1..%d, limit JAW_MAX_CURVE_POINTS)", mn, key,
               cv->num_points, JAW_MAX_CURVE_POINTS);
  for (int k = 0; k < cv->num_points; ++k)
    for (int a = 0; a < 3; ++a)
      if (!coord_ok(cv->points_mm[k][a]))
        return bad(def, err, key, mi, "muscle '%s' %s: point %d is not finite or beyond %g mm", mn,
                   key, k, JAW_MAX_COORD_MM);
  return JAW_STATUS_OK;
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
      if (!coord_ok(vp->point_mm[a]))
        return bad(def, err, "muscles.via.point_mm", mi,
                   "muscle '%s' via point %d is not finite or beyond %g mm", mu->name, k + 1,
                   JAW_MAX_COORD_MM);
  }
  return JAW_STATUS_OK;
}

/* The Hill parameters: the ranges of the rule table, then the tendon conditions. */
static jaw_status check_hill(const jaw_model_def *def, jaw_error *err, int i) {
  const char *mn = def->muscles[i].name;
  const jaw_hill_params *h = &def->muscles[i].hill;
  jaw_status st = jaw_rules_validate(def, &jaw_rules_muscle, NULL, h, (int)h->kind, i, mn, err);
  if (st) return st;
  if (h->kind == JAW_HILL_KIND_ZAJAC && h->elastic_tendon != 0 && h->elastic_tendon != 1)
    return bad(def, err, "muscles.tendon", i, "muscle '%s': elastic_tendon must be 0 or 1", mn);
  if (h->kind == JAW_HILL_KIND_ZAJAC && h->elastic_tendon && !(h->tendon_ratio > 0))
    return bad(def, err, "muscles.tendon_ratio", i,
               "muscle '%s': an elastic tendon needs tendon_ratio > 0", mn);
  if (h->kind == JAW_HILL_KIND_THREE_ELEMENT && !(h->tendon_ratio > 0))
    return bad(def, err, "muscles.tendon_ratio", i,
               "muscle '%s': model three_element needs tendon_ratio > 0 (UBC jaw thesis: 1/6)", mn);
  return JAW_STATUS_OK;
}

/* Muscles: Hill parameters, fibres, curves. */
static jaw_status check_muscles(const jaw_model_def *def, jaw_error *err) {
  jaw_status st = check_names(def, err, "muscle", "muscles.name", def->muscles[0].name,
                              sizeof(jaw_muscle_def), def->num_muscles);
  if (st) return st;
  for (int i = 0; i < def->num_muscles; ++i) {
    const jaw_muscle_def *mu = &def->muscles[i];
    const jaw_hill_params *h = &mu->hill;
    if ((int)h->kind < 0 || (int)h->kind >= JAW_HILL_KIND_COUNT)
      return bad(def, err, "muscles.model", i, "muscle '%s': unknown model %d", mu->name,
                 (int)h->kind);
    if ((st = check_hill(def, err, i))) return st;
    if ((st = jaw_rules_validate(def, &jaw_rules_muscle_def, NULL, mu, -1, i, mu->name, err)))
      return st;
    if ((st = check_curve(def, err, i, "origin", &mu->origin))) return st;
    if ((st = check_curve(def, err, i, "insertion", &mu->insertion))) return st;
    if ((st = check_via(def, err, i))) return st;
  }
  return JAW_STATUS_OK;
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
    jaw_status st = jaw_rules_validate(def, &jaw_rules_bspline, NULL, sg, -1, i, NULL, err);
    if (st) return st;
    if (k > 0 && sg->start_s < ch->segments[k - 1].end_s)
      return bad(def, err, "program.bspline.start_s", i,
                 "channel %d segment %d: start_s %g is before the previous segment's end_s %g", i,
                 k, sg->start_s, ch->segments[k - 1].end_s);
  }
  return JAW_STATUS_OK;
}

/* CSV and EMG channels: file, time column, EMG filter and normalisation. */
static jaw_status check_series_channel(const jaw_model_def *def, jaw_error *err, int i) {
  const jaw_channel_def *ch = &def->channels[i];
  const char *kind = ch->kind == JAW_CHANNEL_KIND_EMG ? "program.emg" : "program.csv";
  if (!memchr(ch->file, 0, JAW_PATH_LEN) || !ch->file[0])
    return bad(def, err, kind, i, "channel %d: needs a file name (shorter than JAW_PATH_LEN)", i);
  if (!memchr(ch->time_column, 0, JAW_NAME_LEN))
    return bad(def, err, kind, i, "channel %d: time_column is not terminated", i);
  if (ch->kind != JAW_CHANNEL_KIND_EMG) return JAW_STATUS_OK;
  jaw_status st = jaw_rules_validate(def, &jaw_rules_channel, "cutoff_hz", ch, -1, i, NULL, err);
  if (st) return st;
  if (ch->normalise != JAW_EMG_NORMALISE_COLUMN_MAX && ch->normalise != JAW_EMG_NORMALISE_MVC)
    return bad(def, err, "program.emg.normalise", i, "channel %d: invalid normalise %d", i,
               (int)ch->normalise);
  if (ch->num_mvc < 0 || ch->num_mvc > JAW_MAX_CHANNEL_COLUMNS)
    return bad(def, err, "program.emg.mvc", i,
               "channel %d: %d mvc entries (limit JAW_MAX_CHANNEL_COLUMNS = %d)", i, ch->num_mvc,
               JAW_MAX_CHANNEL_COLUMNS);
  if (ch->normalise == JAW_EMG_NORMALISE_MVC && ch->num_mvc < 1)
    return bad(def, err, "program.emg.mvc", i, "channel %d: normalise mvc needs mvc values", i);
  for (int k = 0; k < ch->num_mvc; ++k) {
    if (!memchr(ch->mvc[k].target, 0, JAW_NAME_LEN) || !ch->mvc[k].target[0])
      return bad(def, err, "program.emg.mvc", i, "channel %d: mvc entry %d needs a name", i, k);
    if ((st = jaw_rules_validate(def, &jaw_rules_mvc, NULL, &ch->mvc[k], -1, i, NULL, err)))
      return st;
  }
  return JAW_STATUS_OK;
}

/* One channel's time function. */
static jaw_status check_channel(const jaw_model_def *def, jaw_error *err, int i) {
  const jaw_channel_def *ch = &def->channels[i];
  jaw_status st;
  if (ch->kind == JAW_CHANNEL_KIND_CSV || ch->kind == JAW_CHANNEL_KIND_EMG) {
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
  if (ch->kind == JAW_CHANNEL_KIND_KEYFRAMES || ch->kind == JAW_CHANNEL_KIND_CATMULL_ROM) {
    const char *key =
        ch->kind == JAW_CHANNEL_KIND_KEYFRAMES ? "program.keyframes" : "program.catmull_rom.points";
    if (ch->kind == JAW_CHANNEL_KIND_CATMULL_ROM && ch->num_points < 2)
      return bad(def, err, key, i, "channel %d: a Catmull-Rom channel needs at least 2 points", i);
    for (int k = 0; k < ch->num_points; ++k) {
      if (!in_range(ch->points[k][0], 0, 0, INFINITY, 1))
        return bad(def, err, key, i, "channel %d: keyframe %d time must be >= 0", i, k);
      if (k > 0 && !(ch->points[k][0] > ch->points[k - 1][0]))
        return bad(def, err, key, i,
                   "channel %d: keyframe times must increase strictly (keyframe %d)", i, k);
    }
  } else if (ch->kind == JAW_CHANNEL_KIND_BSPLINE && ch->num_segments != 0) {
    if ((st = check_segments(def, err, i))) return st;
  } else if (ch->kind == JAW_CHANNEL_KIND_BSPLINE) {
    if (ch->degree < 1 || ch->num_points <= ch->degree)
      return bad(def, err, "program.bspline.degree", i,
                 "channel %d: a degree-%d B-spline needs more than %d points (has %d)", i,
                 ch->degree, ch->degree, ch->num_points);
    jaw_bspline_segment_def sg = {ch->degree, ch->start_s, ch->end_s, 0, ch->num_points};
    if ((st = jaw_rules_validate(def, &jaw_rules_bspline, NULL, &sg, -1, i, NULL, err))) return st;
  } else if (ch->kind != JAW_CHANNEL_KIND_CSV && ch->kind != JAW_CHANNEL_KIND_EMG) {
    return bad(def, err, "program", i, "channel %d: invalid kind %d", i, (int)ch->kind);
  }
  if ((st = jaw_rules_validate(def, &jaw_rules_channel, "repeat", ch, -1, i, NULL, err))) return st;
  return jaw_rules_validate(def, &jaw_rules_channel, "period_s", ch, -1, i, NULL, err);
}

/* Strength entries: count, target names, factors >= 0 (targets resolve at compile). */
static jaw_status check_strength(const jaw_model_def *def, jaw_error *err) {
  CHECK_COUNT(def->num_strength, JAW_MAX_STRENGTH, "num_strength");
  for (int i = 0; i < def->num_strength; ++i) {
    const jaw_strength_def *s = &def->strength[i];
    if (!memchr(s->target, 0, JAW_NAME_LEN) || !s->target[0])
      return bad(def, err, "strength", i, "strength entry %d has no target name", i);
    if (!in_range(s->factor, 0, 0, JAW_MAX_STRENGTH_FACTOR, 0))
      return bad(def, err, "strength", i, "strength '%s': factor must be in [0, %g] (got %g)",
                 s->target, JAW_MAX_STRENGTH_FACTOR, s->factor);
  }
  return JAW_STATUS_OK;
}

/* External loads: count, names, finite point and force, keyframes. */
static jaw_status check_loads(const jaw_model_def *def, jaw_error *err) {
  CHECK_COUNT(def->num_loads, JAW_MAX_LOADS, "num_loads");
  jaw_status st = check_names(def, err, "load", "loads.name", def->loads[0].name,
                              sizeof(jaw_load_def), def->num_loads);
  if (st) return st;
  for (int i = 0; i < def->num_loads; ++i) {
    const jaw_load_def *l = &def->loads[i];
    for (int a = 0; a < 3; ++a)
      if (!coord_ok(l->point_mm[a]) || !(fabs(l->force_N[a]) <= 1e6))
        return bad(def, err, "loads.force_N", i,
                   "load '%s': point_mm must be finite and within %g mm, force_N finite and "
                   "within 1e6 N",
                   l->name, JAW_MAX_COORD_MM);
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
  return JAW_STATUS_OK;
}

/* Settings, contacts, channels. */
static jaw_status check_settings(const jaw_model_def *def, jaw_error *err) {
  const jaw_sim_settings *s = &def->sim;
  jaw_status st = jaw_rules_validate(def, &jaw_rules_simulation, NULL, s, -1, -1, NULL, err);
  if (st) return st;
  for (int a = 0; a < 3; ++a)
    if (!isfinite(s->gravity_mm_s2[a]))
      return bad(def, err, "simulation.gravity_mm_s2", -1, "simulation: gravity must be finite");
  /* the run's length in steps and substeps, in double: no overflow before the checks */
  double steps = floor(s->duration_s / s->step_s + 0.5);
  if (!(steps >= 1))
    return bad(def, err, "simulation.duration_s", -1,
               "simulation: duration_s %g with step_s %g makes no output step (duration_s must be "
               "at least half a step)",
               s->duration_s, s->step_s);
  if (!(steps * s->substeps <= s->max_substeps))
    return bad(def, err, "simulation.duration_s", -1,
               "simulation: duration_s %g / step_s %g x substeps %d = %.3g substeps, more than "
               "max_substeps %d (raise it to run this long)",
               s->duration_s, s->step_s, s->substeps, steps * s->substeps, s->max_substeps);
  if ((st = jaw_rules_validate(def, &jaw_rules_contact, NULL, &def->contact, -1, -1, NULL, err)) ||
      (st = jaw_rules_validate(def, &jaw_rules_contact_def, NULL, def, -1, -1, NULL, err)))
    return st;
  st = check_names(def, err, "contact", "contact.pairs.name", def->contacts[0].name,
                   sizeof(jaw_contact_def), def->num_contacts);
  if (st) return st;
  for (int i = 0; i < def->num_contacts; ++i) {
    const jaw_contact_def *c = &def->contacts[i];
    if (c->kind < JAW_CONTACT_KIND_TMJ_LEFT || c->kind > JAW_CONTACT_KIND_OTHER)
      return bad(def, err, "contact.pairs.kind", i, "contact '%s': invalid kind", c->name);
    if (c->law != JAW_CONTACT_LAW_RIGID && c->law != JAW_CONTACT_LAW_FOUNDATION &&
        c->law != JAW_CONTACT_LAW_EXPONENTIAL)
      return bad(def, err, "contact.pairs.law", i, "contact '%s': invalid law", c->name);
    if ((st = jaw_rules_validate(def, &jaw_rules_pair, NULL, c, (int)c->law, i, c->name, err)))
      return st;
    if (c->region_landmark[0] &&
        (st = jaw_rules_validate(def, &jaw_rules_pair_region, NULL, c, -1, i, c->name, err)))
      return st;
    if (c->friction > 0 && def->contact.solver == JAW_CONTACT_SOLVER_IMPLICIT)
      return bad(def, err, "contact.pairs.friction", i,
                 "contact '%s': friction %g needs contact.solver: bullet (the implicit solver "
                 "is frictionless)",
                 c->name, c->friction);
  }
  if (def->contact.solver != JAW_CONTACT_SOLVER_IMPLICIT &&
      def->contact.solver != JAW_CONTACT_SOLVER_BULLET)
    return bad(def, err, "contact.solver", -1, "contact: invalid solver");
  for (int i = 0; i < def->num_probes && i < JAW_MAX_PROBES; ++i)
    if ((st = jaw_rules_validate(def, &jaw_rules_probe, NULL, &def->probes[i], -1, i,
                                 def->probes[i].name, err)))
      return st;
  for (int i = 0; i < def->num_channels; ++i)
    if ((st = check_channel(def, err, i))) return st;
  if ((st = check_loads(def, err))) return st;
  return check_strength(def, err);
}

/* Food boluses: count, names, model, landmarks, direction, parameter ranges. */
static jaw_status check_boluses(const jaw_model_def *def, jaw_error *err) {
  CHECK_COUNT(def->num_boluses, JAW_MAX_BOLUSES, "num_boluses");
  jaw_status st = check_names(def, err, "bolus", "boluses.name", def->boluses[0].name,
                              sizeof(jaw_bolus_def), def->num_boluses);
  if (st) return st;
  for (int i = 0; i < def->num_boluses; ++i) {
    const jaw_bolus_def *b = &def->boluses[i];
    if ((int)b->kind < 0 || b->kind >= JAW_BOLUS_KIND_COUNT)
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
    if ((st = jaw_rules_validate(def, &jaw_rules_bolus, NULL, b, (int)b->kind, i, b->name, err)))
      return st;
  }
  return JAW_STATUS_OK;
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
      if (!coord_ok(def->landmarks[i].point_mm[a]))
        return bad(def, err, "landmarks.point_mm", i, "landmark '%s' is not finite or beyond %g mm",
                   def->landmarks[i].name, JAW_MAX_COORD_MM);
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
