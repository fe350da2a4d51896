/* Activation programs: keyframe and B-spline channels targeting muscles or groups. */
#include "control/program.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "jawsim/model.h"

/* One compiled channel: its time function and the muscles it drives. */
typedef struct jaw_program_channel {
  jaw_channel_kind kind;
  int num_points;
  double points[JAW_MAX_CHANNEL_POINTS][2];
  double control[JAW_MAX_CHANNEL_POINTS]; /* B-spline control values (points[k][1]) */
  int degree;
  double start_s, end_s; /* B-spline window */
  double origin_s;       /* start of the first period: 0 (keyframes) or start_s */
  double period_s;       /* repetition period (> 0 when repeat > 1) */
  int repeat;            /* >= 1 */
  int num_targets;
  int targets[JAW_MAX_MUSCLES]; /* muscle indices */
} jaw_program_channel;

struct jaw_program {
  int num_muscles;
  int num_channels;
  jaw_program_channel channels[]; /* num_channels entries */
};

/* Index of the muscle or group called `name` in the def, or -1. */
static int jaw_program_find_muscle(const jaw_model *m, const char *name) {
  for (int i = 0; i < m->def.num_muscles && i < JAW_MAX_MUSCLES; ++i)
    if (strcmp(m->def.muscles[i].name, name) == 0) return i;
  return -1;
}
static int jaw_program_find_group(const jaw_model *m, const char *name) {
  for (int i = 0; i < m->def.num_groups && i < JAW_MAX_GROUPS; ++i)
    if (strcmp(m->def.groups[i].name, name) == 0) return i;
  return -1;
}

/* Check one channel's data and fill its compiled form (targets excluded). */
static jaw_status jaw_program_compile_channel(const jaw_channel_def *c, int i,
                                              jaw_program_channel *pc, jaw_error *err) {
  char key[128] = "";
  if (c->num_points < 1 || c->num_points > JAW_MAX_CHANNEL_POINTS) {
    snprintf(key, sizeof(key), "channels[%d].points", i);
    jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1, "channel %d (%s): needs 1..%d points, has %d",
                  i, c->target, JAW_MAX_CHANNEL_POINTS, c->num_points);
    goto fail;
  }
  for (int k = 0; k < c->num_points; ++k) {
    int need_time = c->kind == JAW_CHANNEL_KEYFRAMES;
    if (!isfinite(c->points[k][1]) || (need_time && !isfinite(c->points[k][0]))) {
      snprintf(key, sizeof(key), "channels[%d].points", i);
      jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1, "channel %d (%s): point %d is not finite",
                    i, c->target, k);
      goto fail;
    }
    if (need_time && k > 0 && !(c->points[k][0] > c->points[k - 1][0])) {
      snprintf(key, sizeof(key), "channels[%d].points", i);
      jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1,
                    "channel %d (%s): keyframe times must strictly increase (point %d)", i,
                    c->target, k);
      goto fail;
    }
  }
  pc->kind = c->kind;
  pc->num_points = c->num_points;
  memcpy(pc->points, c->points, sizeof(pc->points));
  for (int k = 0; k < c->num_points; ++k)
    pc->control[k] = c->points[k][1];
  pc->degree = c->degree;
  pc->start_s = c->start_s;
  pc->end_s = c->end_s;
  pc->repeat = c->repeat < 1 ? 1 : c->repeat;
  if (c->kind == JAW_CHANNEL_BSPLINE) {
    if (!isfinite(c->start_s) || !isfinite(c->end_s) || !(c->end_s > c->start_s)) {
      snprintf(key, sizeof(key), "channels[%d].end", i);
      jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1,
                    "channel %d (%s): B-spline needs start < end (got %g, %g)", i, c->target,
                    c->start_s, c->end_s);
      goto fail;
    }
    if (c->degree < 0) {
      snprintf(key, sizeof(key), "channels[%d].degree", i);
      jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1, "channel %d (%s): negative degree %d", i,
                    c->target, c->degree);
      goto fail;
    }
    pc->origin_s = c->start_s;
    pc->period_s = c->end_s - c->start_s;
  } else if (c->kind == JAW_CHANNEL_KEYFRAMES) {
    pc->origin_s = 0.0;
    pc->period_s = c->points[c->num_points - 1][0];
  } else {
    snprintf(key, sizeof(key), "channels[%d].kind", i);
    jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1, "channel %d (%s): unknown kind %d", i,
                  c->target, (int)c->kind);
    goto fail;
  }
  if (c->period_s > 0.0 && isfinite(c->period_s)) pc->period_s = c->period_s;
  if (pc->repeat > 1 && !(pc->period_s > 0.0)) {
    snprintf(key, sizeof(key), "channels[%d].period", i);
    jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1,
                  "channel %d (%s): repeat %d needs a positive period", i, c->target, pc->repeat);
    goto fail;
  }
  return JAW_OK;
fail:
  if (err) {
    snprintf(err->key, sizeof(err->key), "%s", key);
    err->index = i;
  }
  return err ? err->status : JAW_ERR_INVALID;
}

/* Resolve a channel target to muscle indices (muscle name first, then group). */
static jaw_status jaw_program_resolve(const jaw_model *model, const jaw_channel_def *c, int i,
                                      jaw_program_channel *pc, jaw_error *err) {
  int m = jaw_program_find_muscle(model, c->target);
  pc->num_targets = 0;
  if (m >= 0) {
    pc->targets[pc->num_targets++] = m;
    return JAW_OK;
  }
  int g = jaw_program_find_group(model, c->target);
  if (g < 0) {
    jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1,
                  "channel %d: target '%s' is neither a muscle nor a group", i, c->target);
    if (err) {
      snprintf(err->key, sizeof(err->key), "channels[%d].target", i);
      err->index = i;
    }
    return JAW_ERR_INVALID;
  }
  for (int k = 0; k < model->def.num_muscles && k < JAW_MAX_MUSCLES; ++k)
    if (model->group_muscles[g][k]) pc->targets[pc->num_targets++] = k;
  return JAW_OK;
}

/* Compile all channels of the model into one allocation. */
jaw_status jaw_program_create(const jaw_model *model, jaw_program **out, jaw_error *err) {
  if (!out) return jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1, "program: no output");
  *out = NULL;
  if (!model) return jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1, "program: no model");
  int nc = model->def.num_channels;
  int nm = model->def.num_muscles;
  if (nc < 0 || nc > JAW_MAX_CHANNELS || nm < 0 || nm > JAW_MAX_MUSCLES)
    return jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1,
                         "program: %d channels / %d muscles out of range", nc, nm);
  jaw_program *p = calloc(1, sizeof(*p) + (size_t)nc * sizeof(jaw_program_channel));
  if (!p) return jaw_error_set(err, JAW_ERR_NOMEM, NULL, -1, -1, "program: out of memory");
  p->num_muscles = nm;
  p->num_channels = nc;
  for (int i = 0; i < nc; ++i) {
    const jaw_channel_def *c = &model->def.channels[i];
    jaw_status st = jaw_program_compile_channel(c, i, &p->channels[i], err);
    if (st == JAW_OK) st = jaw_program_resolve(model, c, i, &p->channels[i], err);
    if (st != JAW_OK) {
      free(p);
      return st;
    }
  }
  *out = p;
  return JAW_OK;
}

void jaw_program_destroy(jaw_program *p) { free(p); }

/* Piecewise-linear keyframes, held at the first/last value outside. */
static double jaw_program_keyframes(const jaw_program_channel *c, double t) {
  int n = c->num_points;
  if (t <= c->points[0][0]) return c->points[0][1];
  if (t >= c->points[n - 1][0]) return c->points[n - 1][1];
  int lo = 0, hi = n - 1; /* points[lo].t <= t < points[hi].t */
  while (hi - lo > 1) {
    int mid = lo + (hi - lo) / 2;
    if (c->points[mid][0] <= t)
      lo = mid;
    else
      hi = mid;
  }
  double t0 = c->points[lo][0], t1 = c->points[hi][0];
  double f = (t - t0) / (t1 - t0);
  return c->points[lo][1] + f * (c->points[hi][1] - c->points[lo][1]);
}

/* B-spline over [start_s, end_s], 0 outside. */
static double jaw_program_bspline(const jaw_program_channel *c, double t) {
  if (t < c->start_s || t > c->end_s) return 0.0;
  double u = (t - c->start_s) / (c->end_s - c->start_s);
  return jaw_bspline_eval(c->degree, c->num_points, c->control, u);
}

/* One channel at time t, with repetitions folded into the first period. */
static double jaw_program_channel_at(const jaw_program_channel *c, double t) {
  if (c->repeat > 1) {
    double q = (t - c->origin_s) / c->period_s;
    if (q >= (double)c->repeat) /* after the last repetition */
      return c->kind == JAW_CHANNEL_KEYFRAMES ? c->points[c->num_points - 1][1] : 0.0;
    if (q >= 1.0) t -= floor(q) * c->period_s;
  }
  return c->kind == JAW_CHANNEL_KEYFRAMES ? jaw_program_keyframes(c, t) : jaw_program_bspline(c, t);
}

double jaw_program_channel_value(const jaw_program *p, int index, double t) {
  if (!p || index < 0 || index >= p->num_channels || !isfinite(t)) return 0.0;
  return jaw_program_channel_at(&p->channels[index], t);
}

/* Sum of channel values per muscle, clamped to [0,1]. */
void jaw_program_eval(const jaw_program *p, double t, double *excitation) {
  if (!p || !excitation) return;
  for (int m = 0; m < p->num_muscles; ++m)
    excitation[m] = 0.0;
  if (!isfinite(t)) return;
  for (int i = 0; i < p->num_channels; ++i) {
    const jaw_program_channel *c = &p->channels[i];
    double v = jaw_program_channel_at(c, t);
    for (int k = 0; k < c->num_targets; ++k)
      excitation[c->targets[k]] += v;
  }
  for (int m = 0; m < p->num_muscles; ++m) {
    double e = excitation[m];
    excitation[m] = e > 1.0 ? 1.0 : (e > 0.0 ? e : 0.0);
  }
}
