/* The Posselt envelope of the incisal point (jawsim/envelope.h). */
#include "jawsim/envelope.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "jawsim/contact.h"

struct jaw_envelope {
  const jaw_model *model;
  jaw_kin_def kin;
  jaw_envelope_def def;
  jaw_query *query; /* NULL without a model */
  int occlusion;    /* the occlusion pair's index, or -1 */
  double o[3];      /* the condylar midpoint at rest, mm */
  jaw_query_pair pairs[JAW_MAX_CONTACTS];
  jaw_envelope_point *sag, *front, *upper, *side; /* results; upper and side are scratch */
  int cap_sag, cap_front, cap_upper, cap_side;
  int n_sag, n_front;
  int done; /* points traced so far (progress) */
  jaw_envelope_summary sum;
};

const char *jaw_envelope_segment_name(jaw_envelope_segment s) {
  static const char *const names[JAW_ENVELOPE_SEGMENT_COUNT] = {
      "hinge", "opening", "anterior", "upper", "lateral", "lateral_opening", "return"};
  return (int)s >= 0 && s < JAW_ENVELOPE_SEGMENT_COUNT ? names[s] : "?";
}

jaw_envelope_def jaw_envelope_def_default(void) {
  jaw_envelope_def d;
  memset(&d, 0, sizeof(d));
  d.step_deg = 0.5;
  d.step_mm = 0.25;
  d.lo = (jaw_kin_pose){0, -2, -7, -4, -4, -10};
  d.hi = (jaw_kin_pose){15, 2, 0, 4, 34, 10};
  d.hinge_deg = 16;
  d.teeth = 1;
  d.band_mm = 0.02;
  d.tol_deg = 1e-3;
  return d;
}

/* Samples of a border from a to b at resolution step: at least 1. */
static int nseg(double a, double b, double step) {
  double n = ceil(fabs(b - a) / step - 1e-9);
  return n < 1 ? 1 : (int)n;
}

jaw_status jaw_envelope_def_check(const jaw_envelope_def *d, jaw_error *err) {
  if (!d)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1, "envelope: no def");
  const char *key = NULL, *want = NULL;
  double v = 0;
  if (!(d->step_deg >= 0.01 && d->step_deg <= 10))
    key = "step_deg", v = d->step_deg, want = "0.01..10 degrees";
  else if (!(d->step_mm >= 0.01 && d->step_mm <= 10))
    key = "step_mm", v = d->step_mm, want = "0.01..10 mm";
  else if (!(d->lo.X < d->hi.X && d->hi.X - d->lo.X < 100))
    key = "hi.X", v = d->hi.X, want = "above lo.X (and less than 100 mm beyond it)";
  else if (!(d->lo.beta < 0 && d->lo.beta > -90))
    key = "lo.beta", v = d->lo.beta, want = "-90..0 degrees";
  else if (!(0 <= d->hinge_deg && d->hinge_deg < d->hi.beta))
    key = "hinge_deg", v = d->hinge_deg, want = "0 up to hi.beta";
  else if (!(d->hi.beta < 90))
    key = "hi.beta", v = d->hi.beta, want = "below 90 degrees";
  else if (!(d->lo.Y <= 0 && 0 <= d->hi.Y && d->hi.Y - d->lo.Y < 100))
    key = "lo.Y", v = d->lo.Y, want = "lo.Y <= 0 <= hi.Y";
  else if (!(d->lo.gamma <= 0 && 0 <= d->hi.gamma && d->hi.gamma - d->lo.gamma < 180))
    key = "lo.gamma", v = d->lo.gamma, want = "lo.gamma <= 0 <= hi.gamma";
  else if (!(d->lo.alpha <= d->hi.alpha))
    key = "lo.alpha", v = d->lo.alpha, want = "at most hi.alpha";
  else if (!(d->lo.Z <= d->hi.Z))
    key = "lo.Z", v = d->lo.Z, want = "at most hi.Z";
  else if (!(d->band_mm > 0 && d->band_mm < 10))
    key = "band_mm", v = d->band_mm, want = "0..10 mm";
  else if (!(d->tol_deg > 0 && d->tol_deg <= 1))
    key = "tol_deg", v = d->tol_deg, want = "0..1 degrees";
  if (key)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, key, -1,
                         "envelope: %s %g is out of range (want %s)", key, v, want);
  return JAW_STATUS_OK;
}

jaw_status jaw_envelope_create(const jaw_model *model, const jaw_kin_def *kin,
                               const jaw_envelope_def *def, jaw_envelope **out, jaw_error *err) {
  if (!out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "envelope: no output");
  *out = NULL;
  jaw_envelope_def d = def ? *def : jaw_envelope_def_default();
  jaw_status st = jaw_envelope_def_check(&d, err);
  if (st != JAW_STATUS_OK) return st;
  int occlusion = -1;
  if (model)
    for (int p = 0; p < model->def.num_contacts && occlusion < 0; ++p)
      if (model->def.contacts[p].kind == JAW_CONTACT_KIND_OCCLUSION) occlusion = p;
  if (d.teeth && occlusion < 0)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, model ? model->def.source_file : NULL, -1, -1,
                         "contact.pairs", -1,
                         model ? "envelope: the model has no contact pair of kind 'occlusion' "
                                 "for the teeth to bound the upper border (trace without teeth)"
                               : "envelope: tooth contact needs a model (trace without teeth)");
  jaw_envelope *e = calloc(1, sizeof(*e));
  if (!e) return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "out of memory");
  e->model = model;
  e->def = d;
  e->occlusion = occlusion;
  if (kin)
    e->kin = *kin;
  else if (model) {
    st = jaw_kin_def_from_model(model, &e->kin, err);
    if (st != JAW_STATUS_OK) {
      free(e);
      return st;
    }
  } else
    e->kin = jaw_kin_def_default();
  for (int i = 0; i < 3; ++i)
    e->o[i] = 0.5 * (e->kin.condyle_left_mm[i] + e->kin.condyle_right_mm[i]);
  /* room for every border at this resolution (see jaw_envelope_trace) */
  int m = nseg(d.lo.X, d.hi.X, d.step_mm);
  int nb = nseg(d.lo.beta, d.hi.beta, d.step_deg);
  e->cap_upper = m + 1;
  e->cap_sag = nseg(0, d.hinge_deg, d.step_deg) + (m > nb ? m : nb) + nb + m + 1;
  e->cap_side = nseg(d.lo.gamma, d.hi.gamma, d.step_deg) + 1 + (m > nb ? m : nb) +
                nseg(d.lo.gamma, d.hi.gamma, d.step_deg);
  e->cap_front = 2 * e->cap_side;
  e->sag = malloc(sizeof(*e->sag) * (size_t)e->cap_sag);
  e->front = malloc(sizeof(*e->front) * (size_t)e->cap_front);
  e->upper = malloc(sizeof(*e->upper) * (size_t)e->cap_upper);
  e->side = malloc(sizeof(*e->side) * (size_t)e->cap_side);
  if (!e->sag || !e->front || !e->upper || !e->side) {
    jaw_envelope_destroy(e);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "out of memory");
  }
  if (occlusion >= 0) {
    jaw_query_def qd = jaw_query_def_default();
    qd.coherent = 1; /* neighbouring border poses */
    st = jaw_query_create(model, &qd, &e->query, err);
    if (st != JAW_STATUS_OK) {
      jaw_envelope_destroy(e);
      return st;
    }
  }
  *out = e;
  return JAW_STATUS_OK;
}

void jaw_envelope_destroy(jaw_envelope *e) {
  if (!e) return;
  jaw_query_destroy(e->query);
  free(e->sag);
  free(e->front);
  free(e->upper);
  free(e->side);
  free(e);
}

/* ---- one border pose ---- */

/* Forward kinematics at (X, Y, beta, gamma) of q and the occlusion gap there, into *pt. */
static jaw_status eval(jaw_envelope *e, jaw_kin_pose q, jaw_envelope_segment seg, int side,
                       jaw_envelope_point *pt, jaw_error *err) {
  q.alpha = 0;
  q.Z = 0;
  memset(pt, 0, sizeof(*pt));
  jaw_status st = jaw_kin_forward(&e->kin, &q, pt->ip_mm, err);
  if (st != JAW_STATUS_OK) return st;
  pt->segment = seg;
  pt->side = side;
  pt->q = q;
  pt->gap_mm = NAN;
  if (!e->query) return JAW_STATUS_OK;
  /* the kinematic pose is about the condylar midpoint o: x = o + t + R (p - o) */
  double R[9], t[3];
  jaw_kin_transform(&q, R, t);
  jaw_pose pose;
  memcpy(pose.R, R, sizeof(R));
  for (int k = 0; k < 3; ++k)
    pose.t_mm[k] =
        e->o[k] + t[k] - (R[3 * k] * e->o[0] + R[3 * k + 1] * e->o[1] + R[3 * k + 2] * e->o[2]);
  st = jaw_query_pose(e->query, &pose, err);
  if (st != JAW_STATUS_OK) return st;
  ++e->sum.queries;
  jaw_query_get_pairs(e->query, e->pairs, JAW_MAX_CONTACTS);
  const jaw_query_pair *p = &e->pairs[e->occlusion];
  pt->gap_mm = p->min_gap_mm;
  pt->penetrating = p->penetrating || !(p->min_gap_mm > 0);
  return JAW_STATUS_OK;
}

/* One more border point traced: the progress callback. */
static void tick(jaw_envelope *e) {
  ++e->done;
  if (e->def.progress) e->def.progress(e->def.progress_user, e->done, e->cap_sag + e->cap_front);
}

/* A border point: eval and tick. */
static jaw_status point(jaw_envelope *e, jaw_kin_pose q, jaw_envelope_segment seg, int side,
                        jaw_envelope_point *pt, jaw_error *err) {
  jaw_status st = eval(e, q, seg, side, pt, err);
  if (st == JAW_STATUS_OK) tick(e);
  return st;
}

/* The kinematic upper border: the line from A (X lower bound, beta 0) to D (X upper bound,
 * beta lower bound), degrees. */
static double beta_top(const jaw_envelope *e, double X) {
  const jaw_envelope_def *d = &e->def;
  return d->lo.beta * (X - d->lo.X) / (d->hi.X - d->lo.X) + 0.0; /* + 0: no -0 */
}

/* The posterior border B-C: the largest beta at X, degrees. */
static double beta_post(const jaw_envelope *e, double X) {
  const jaw_envelope_def *d = &e->def;
  return d->hinge_deg + (d->hi.beta - d->hinge_deg) * (X - d->lo.X) / (d->hi.X - d->lo.X);
}

/* The upper border at (X, Y, gamma) of q: the kinematic line, or with teeth the smallest beta
 * at or above it, up to the posterior border, at which the teeth do not penetrate (a march
 * by step_deg from the line, then bisection to the band). */
static jaw_status upper_border(jaw_envelope *e, jaw_kin_pose q, jaw_envelope_segment seg, int side,
                               jaw_envelope_point *out, jaw_error *err) {
  const jaw_envelope_def *d = &e->def;
  double b0 = beta_top(e, q.X), b1 = beta_post(e, q.X);
  q.beta = b0;
  jaw_status st = eval(e, q, seg, side, out, err);
  if (st != JAW_STATUS_OK) return st;
  if (!d->teeth || !out->penetrating) {
    tick(e);
    return JAW_STATUS_OK;
  }
  double lo = b0, hi = b0;
  jaw_envelope_point p;
  for (;;) {
    if (hi >= b1)
      return jaw_error_set(err, JAW_STATUS_ERR_INVALID, e->model->def.source_file, -1, -1, NULL, -1,
                           "envelope: the teeth penetrate at every opening up to %.2f deg at X "
                           "%.3f mm, Y %.3f mm, gamma %.3f deg",
                           b1, q.X, q.Y, q.gamma);
    lo = hi;
    hi = fmin(hi + d->step_deg, b1);
    q.beta = hi;
    if ((st = eval(e, q, seg, side, &p, err)) != JAW_STATUS_OK) return st;
    if (!p.penetrating) break;
  }
  while (hi - lo > d->tol_deg && !(p.gap_mm <= d->band_mm)) {
    jaw_envelope_point mid;
    q.beta = 0.5 * (lo + hi);
    if ((st = eval(e, q, seg, side, &mid, err)) != JAW_STATUS_OK) return st;
    if (mid.penetrating)
      lo = q.beta;
    else {
      hi = q.beta;
      p = mid;
    }
  }
  p.tooth_limited = 1;
  *out = p;
  tick(e);
  return JAW_STATUS_OK;
}

/* X at which the working condyle (left for side +1) keeps its rest x at (Y, gamma) of q on
 * the upper kinematic line, within the X bounds (a few fixed-point steps: the condyle's x
 * depends on alpha, which the forward kinematics solve). */
static double working_x(const jaw_envelope *e, jaw_kin_pose q, int side) {
  const double *c = side > 0 ? e->kin.condyle_left_mm : e->kin.condyle_right_mm;
  double dvec[3] = {c[0] - e->o[0], c[1] - e->o[1], c[2] - e->o[2]};
  double X = e->def.lo.X;
  for (int it = 0; it < 6; ++it) {
    q.X = X;
    q.beta = beta_top(e, X);
    q.alpha = q.Z = 0;
    jaw_error e2;
    if (jaw_kin_forward(&e->kin, &q, NULL, &e2) != JAW_STATUS_OK) break;
    double R[9], t[3];
    jaw_kin_transform(&q, R, t);
    double rx = R[0] * dvec[0] + R[1] * dvec[1] + R[2] * dvec[2];
    X = fmin(fmax(dvec[0] - rx, e->def.lo.X), e->def.hi.X);
  }
  return X;
}

/* ---- the two views ---- */

static jaw_status trace_sagittal(jaw_envelope *e, jaw_error *err) {
  const jaw_envelope_def *d = &e->def;
  jaw_status st;
  /* the upper border first, D to A: it places A and D */
  int m = nseg(d->lo.X, d->hi.X, d->step_mm);
  for (int j = 0; j <= m; ++j) {
    jaw_kin_pose q = {j == m ? d->lo.X : d->hi.X - (d->hi.X - d->lo.X) * j / m, 0, 0, 0, 0, 0};
    if ((st = upper_border(e, q, JAW_ENVELOPE_SEGMENT_UPPER, 0, &e->upper[j], err)) !=
        JAW_STATUS_OK)
      return st;
  }
  const jaw_envelope_point A = e->upper[m], D = e->upper[0];
  int n = 0;
  /* A-B: hinge opening at the lower X bound */
  int n1 = nseg(A.q.beta, d->hinge_deg, d->step_deg);
  e->sag[n] = A;
  e->sag[n++].segment = JAW_ENVELOPE_SEGMENT_HINGE;
  for (int i = 1; i < n1; ++i) {
    jaw_kin_pose q = {d->lo.X, 0, 0, 0, A.q.beta + (d->hinge_deg - A.q.beta) * i / n1, 0};
    if ((st = point(e, q, JAW_ENVELOPE_SEGMENT_HINGE, 0, &e->sag[n++], err)) != JAW_STATUS_OK)
      return st;
  }
  /* B-C: X and beta together to their upper bounds */
  int n2 = nseg(d->lo.X, d->hi.X, d->step_mm), nb = nseg(d->hinge_deg, d->hi.beta, d->step_deg);
  if (nb > n2) n2 = nb;
  for (int i = 0; i < n2; ++i) {
    double u = (double)i / n2;
    jaw_kin_pose q = {d->lo.X + (d->hi.X - d->lo.X) * u,
                      0,
                      0,
                      0,
                      d->hinge_deg + (d->hi.beta - d->hinge_deg) * u,
                      0};
    if ((st = point(e, q, JAW_ENVELOPE_SEGMENT_OPENING, 0, &e->sag[n++], err)) != JAW_STATUS_OK)
      return st;
  }
  /* C-D: closing at maximal protrusion */
  int n3 = nseg(d->hi.beta, D.q.beta, d->step_deg);
  for (int i = 0; i < n3; ++i) {
    jaw_kin_pose q = {d->hi.X, 0, 0, 0, d->hi.beta + (D.q.beta - d->hi.beta) * i / n3, 0};
    if ((st = point(e, q, JAW_ENVELOPE_SEGMENT_ANTERIOR, 0, &e->sag[n++], err)) != JAW_STATUS_OK)
      return st;
  }
  /* D-A */
  for (int j = 0; j <= m; ++j)
    e->sag[n++] = e->upper[j];
  e->n_sag = n;
  e->sum.corner[JAW_ENVELOPE_CORNER_A] = e->sag[0];
  e->sum.corner[JAW_ENVELOPE_CORNER_B] = e->sag[n1];
  e->sum.corner[JAW_ENVELOPE_CORNER_C] = e->sag[n1 + n2];
  e->sum.corner[JAW_ENVELOPE_CORNER_D] = e->sag[n1 + n2 + n3];
  return JAW_STATUS_OK;
}

/* One side of the frontal envelope into e->side, rest to the midline at maximal opening;
 * the count through *count. */
static jaw_status trace_side(jaw_envelope *e, int side, int *count, jaw_error *err) {
  const jaw_envelope_def *d = &e->def;
  double g_end = side > 0 ? d->hi.gamma : d->lo.gamma, y_end = side > 0 ? d->hi.Y : d->lo.Y;
  jaw_status st;
  int n = 0;
  /* laterotrusion along the upper border */
  int nl = nseg(0, g_end, d->step_deg);
  for (int i = 0; i <= nl; ++i) {
    double u = (double)i / nl;
    jaw_kin_pose q = {0, y_end * u, 0, 0, 0, g_end * u};
    q.X = working_x(e, q, side);
    if ((st = upper_border(e, q, JAW_ENVELOPE_SEGMENT_LATERAL, side, &e->side[n++], err)) !=
        JAW_STATUS_OK)
      return st;
  }
  /* opening at full laterotrusion to the maximal opening */
  const jaw_kin_pose L = e->side[n - 1].q;
  int no = nseg(L.X, d->hi.X, d->step_mm), nb = nseg(L.beta, d->hi.beta, d->step_deg);
  if (nb > no) no = nb;
  for (int i = 1; i <= no; ++i) {
    double u = (double)i / no;
    jaw_kin_pose q = {L.X + (d->hi.X - L.X) * u,          y_end, 0, 0,
                      L.beta + (d->hi.beta - L.beta) * u, g_end};
    if ((st = point(e, q, JAW_ENVELOPE_SEGMENT_LATERAL_OPENING, side, &e->side[n++], err)) !=
        JAW_STATUS_OK)
      return st;
  }
  /* back to the midline at maximal opening */
  int nr = nseg(g_end, 0, d->step_deg);
  for (int i = 1; i <= nr; ++i) {
    double u = 1 - (double)i / nr;
    jaw_kin_pose q = {d->hi.X, y_end * u, 0, 0, d->hi.beta, g_end * u};
    if ((st = point(e, q, JAW_ENVELOPE_SEGMENT_RETURN, side, &e->side[n++], err)) != JAW_STATUS_OK)
      return st;
  }
  *count = n;
  return JAW_STATUS_OK;
}

static jaw_status trace_frontal(jaw_envelope *e, jaw_error *err) {
  int nl = 0, nr = 0;
  jaw_status st = trace_side(e, +1, &nl, err);
  if (st != JAW_STATUS_OK) return st;
  memcpy(e->front, e->side, sizeof(*e->front) * (size_t)nl);
  if ((st = trace_side(e, -1, &nr, err)) != JAW_STATUS_OK) return st;
  /* the right side backwards, from the midline at maximal opening (the left side's last
   * point) back to the rest */
  int n = nl;
  for (int i = nr - 2; i >= 0; --i)
    e->front[n++] = e->side[i];
  e->n_front = n;
  return JAW_STATUS_OK;
}

/* The extents and counts of the summary over the traced points. */
static void summarise(jaw_envelope *e) {
  jaw_envelope_summary *s = &e->sum;
  jaw_kin_pose rest = {0, 0, 0, 0, 0, 0};
  jaw_error e2;
  if (jaw_kin_forward(&e->kin, &rest, s->rest_ip_mm, &e2) != JAW_STATUS_OK)
    memcpy(s->rest_ip_mm, e->kin.incisal_mm, sizeof(s->rest_ip_mm));
  s->num_sagittal = e->n_sag;
  s->num_frontal = e->n_front;
  s->min_gap_mm = e->query ? INFINITY : NAN;
  const jaw_envelope_def *d = &e->def;
  for (int v = 0; v < 2; ++v) {
    const jaw_envelope_point *pts = v ? e->front : e->sag;
    int n = v ? e->n_front : e->n_sag;
    /* the closing point repeats the first: counted once */
    for (int i = 0; i < n - 1; ++i) {
      const jaw_envelope_point *p = &pts[i];
      double dx = p->ip_mm[0] - s->rest_ip_mm[0], dy = p->ip_mm[1] - s->rest_ip_mm[1],
             dz = p->ip_mm[2] - s->rest_ip_mm[2];
      s->max_opening_mm = fmax(s->max_opening_mm, -dz);
      s->max_opening_distance_mm =
          fmax(s->max_opening_distance_mm, sqrt(dx * dx + dy * dy + dz * dz));
      s->max_protrusion_mm = fmax(s->max_protrusion_mm, dx);
      s->laterotrusion_left_mm = fmax(s->laterotrusion_left_mm, dy);
      s->laterotrusion_right_mm = fmax(s->laterotrusion_right_mm, -dy);
      if (e->query && p->gap_mm < s->min_gap_mm) s->min_gap_mm = p->gap_mm;
      s->penetrating += p->penetrating;
      s->tooth_limited += p->tooth_limited;
      const double eps = 1e-9;
      if (p->q.alpha < d->lo.alpha - eps || p->q.alpha > d->hi.alpha + eps ||
          p->q.Z < d->lo.Z - eps || p->q.Z > d->hi.Z + eps)
        ++s->out_of_bounds;
      s->max_abs_alpha_deg = fmax(s->max_abs_alpha_deg, fabs(p->q.alpha));
    }
  }
}

jaw_status jaw_envelope_trace(jaw_envelope *e, jaw_error *err) {
  if (!e)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1, "envelope: NULL");
  memset(&e->sum, 0, sizeof(e->sum));
  e->n_sag = e->n_front = 0;
  e->done = 0;
  jaw_status st = trace_sagittal(e, err);
  if (st == JAW_STATUS_OK) st = trace_frontal(e, err);
  if (st != JAW_STATUS_OK) {
    long queries = e->sum.queries;
    memset(&e->sum, 0, sizeof(e->sum));
    e->sum.queries = queries;
    e->n_sag = e->n_front = 0;
    return st;
  }
  summarise(e);
  if (e->def.progress)
    e->def.progress(e->def.progress_user, e->cap_sag + e->cap_front, e->cap_sag + e->cap_front);
  return JAW_STATUS_OK;
}

int jaw_envelope_get_sagittal(const jaw_envelope *e, jaw_envelope_point *out, int cap) {
  for (int i = 0; out && i < e->n_sag && i < cap; ++i)
    out[i] = e->sag[i];
  return e->n_sag;
}

int jaw_envelope_get_frontal(const jaw_envelope *e, jaw_envelope_point *out, int cap) {
  for (int i = 0; out && i < e->n_front && i < cap; ++i)
    out[i] = e->front[i];
  return e->n_front;
}

void jaw_envelope_get_summary(const jaw_envelope *e, jaw_envelope_summary *out) { *out = e->sum; }

void jaw_envelope_get_def(const jaw_envelope *e, jaw_envelope_def *out) { *out = e->def; }

void jaw_envelope_get_kin(const jaw_envelope *e, jaw_kin_def *out) { *out = e->kin; }
