/* Muscle attachment points against their bones' surfaces: nearest points and
 * the off-surface check done at compile time. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "core/geom.h"
#include "core/vec.h"
#include "model/attach.h"

/* Squared distance from p to triangle abc and the closest point. */
static double closest_tri(jaw_v3 p, jaw_v3 a, jaw_v3 b, jaw_v3 c, jaw_v3 *q) {
  *q = jaw_closest_on_triangle(p, a, b, c, NULL);
  jaw_v3 d = jaw_v3_sub(p, *q);
  return jaw_v3_dot(d, d);
}

double jaw_attach_nearest(const jaw_model *m, int b, const double pin[3], double out[3]) {
  double best = DBL_MAX;
  jaw_v3 p = jaw_v3_load(pin), bestq = p;
  int any = 0;
  for (int i = 0; i < m->num_meshes; ++i) {
    if (m->meshes[i].body != b || !m->meshes[i].mesh) continue;
    const jaw_mesh *me = m->meshes[i].mesh;
    any = 1;
    for (int t = 0; t < me->num_triangles; ++t) {
      const int *T = &me->triangles[3 * t];
      jaw_v3 a = jaw_v3_load(&me->vertices[3 * T[0]]);
      jaw_v3 bb = jaw_v3_load(&me->vertices[3 * T[1]]);
      jaw_v3 c = jaw_v3_load(&me->vertices[3 * T[2]]);
      /* skip triangles whose box is already further than the best */
      double gap2 = 0;
      for (int k = 0; k < 3; ++k) {
        double lo = fmin(fmin((&a.x)[k], (&bb.x)[k]), (&c.x)[k]);
        double hi = fmax(fmax((&a.x)[k], (&bb.x)[k]), (&c.x)[k]);
        double v = (&p.x)[k], g = v < lo ? lo - v : (v > hi ? v - hi : 0);
        gap2 += g * g;
      }
      if (gap2 >= best) continue;
      jaw_v3 q;
      double d2 = closest_tri(p, a, bb, c, &q);
      if (d2 < best) {
        best = d2;
        bestq = q;
      }
    }
  }
  if (!any) return -1;
  if (out) jaw_v3_store(bestq, out);
  return sqrt(best);
}

/* Is p within `grow` mm of the bounding box of any mesh of body b? */
static int near_body_boxes(const jaw_model *m, int b, const double p[3], double grow) {
  for (int i = 0; i < m->num_meshes; ++i) {
    if (m->meshes[i].body != b || !m->meshes[i].mesh) continue;
    double lo[3], hi[3];
    jaw_mesh_bounds(m->meshes[i].mesh, lo, hi);
    int in = 1;
    for (int k = 0; k < 3; ++k)
      in &= p[k] >= lo[k] - grow && p[k] <= hi[k] + grow;
    if (in) return 1;
  }
  return 0;
}

double jaw_attach_surface_distance(const jaw_model *m, int b, const double p[3], double q[3]) {
  if (b < 0 || !near_body_boxes(m, b, p, JAW_ATTACH_UNMODELLED_MM)) return -1;
  return jaw_attach_nearest(m, b, p, q);
}

/* Warn about one via point off its body's surface. */
static void check_via(jaw_model *m, const jaw_muscle_def *mu, int k, double tol) {
  const jaw_via_point_def *v = &mu->via[k];
  int b = jaw_model_find_body(m, v->body);
  if (b < 0 || !near_body_boxes(m, b, v->point_mm, JAW_ATTACH_UNMODELLED_MM)) return;
  double q[3];
  double d = jaw_attach_nearest(m, b, v->point_mm, q);
  if (d > tol)
    jaw_warnings_add(&m->warnings,
                     "muscle '%s': via point %d (%.2f, %.2f, %.2f) mm is %.2f mm from the surface "
                     "of '%s' (tolerance %.1f mm)",
                     mu->name, k + 1, v->point_mm[0], v->point_mm[1], v->point_mm[2], d, v->body,
                     tol);
}

void jaw_attach_check(jaw_model *m, double tol) {
  for (int i = 0; i < m->def.num_muscles; ++i) {
    const jaw_muscle_def *mu = &m->def.muscles[i];
    for (int k = 0; k < mu->num_via; ++k)
      check_via(m, mu, k, tol);
    const jaw_curve_def *curves[2] = {&mu->origin, &mu->insertion};
    const char *what[2] = {"origin", "insertion"};
    for (int c = 0; c < 2; ++c) {
      int b = jaw_model_find_body(m, curves[c]->body);
      if (b < 0) continue;
      for (int k = 0; k < curves[c]->num_points; ++k) {
        const double *p = curves[c]->points_mm[k];
        if (!near_body_boxes(m, b, p, JAW_ATTACH_UNMODELLED_MM)) continue;
        double q[3];
        double d = jaw_attach_nearest(m, b, p, q);
        if (d > tol)
          jaw_warnings_add(&m->warnings,
                           "muscle '%s': %s point %d (%.2f, %.2f, %.2f) mm is %.2f mm from the "
                           "surface of '%s' (tolerance %.1f mm; nearest surface point %.2f, %.2f, "
                           "%.2f)",
                           mu->name, what[c], k + 1, p[0], p[1], p[2], d, curves[c]->body, tol,
                           q[0], q[1], q[2]);
      }
    }
  }
}

/* The nearest surface of any body but b, mm (-1: none modelled near p). */
static double other_body_distance(const jaw_model *m, int b, const double p[3]) {
  double best = -1;
  for (int o = 0; o < m->num_bodies; ++o) {
    if (o == b) continue;
    double q[3], d = jaw_attach_surface_distance(m, o, p, q);
    if (d >= 0 && (best < 0 || d < best)) best = d;
  }
  return best;
}

/* May point p of muscle `who` (its `what`) snap the distance d onto body b? Warns when not. */
static int snap_allowed(jaw_model *m, const char *who, const char *what, int k, int b,
                        const double p[3], double d) {
  double lim =
      m->def.attachment_max_snap_mm > 0 ? m->def.attachment_max_snap_mm : JAW_ATTACH_MAX_SNAP_MM;
  if (d > lim) {
    jaw_warnings_add(&m->warnings,
                     "muscle '%s': %s point %d (%.2f, %.2f, %.2f) mm is %.2f mm from '%s' (more "
                     "than attachments.max_snap_mm = %.1f mm): not snapped; is it a point of "
                     "another anatomy?",
                     who, what, k + 1, p[0], p[1], p[2], d, m->def.bodies[b].name, lim);
    return 0;
  }
  double o = other_body_distance(m, b, p);
  if (o >= 0 && o < d) {
    jaw_warnings_add(&m->warnings,
                     "muscle '%s': %s point %d (%.2f, %.2f, %.2f) mm lies nearer another bone "
                     "(%.2f mm) than its own '%s' (%.2f mm): not snapped",
                     who, what, k + 1, p[0], p[1], p[2], o, m->def.bodies[b].name, d);
    return 0;
  }
  return 1;
}

void jaw_attach_snap(jaw_model *m) {
  for (int i = 0; i < m->def.num_muscles; ++i) {
    jaw_muscle_def *mu = &m->def.muscles[i];
    for (int k = 0; k < mu->num_via; ++k) {
      jaw_via_point_def *v = &mu->via[k];
      int b = jaw_model_find_body(m, v->body);
      if (b < 0 || !near_body_boxes(m, b, v->point_mm, JAW_ATTACH_UNMODELLED_MM)) continue;
      double q[3], d = jaw_attach_nearest(m, b, v->point_mm, q);
      if (d > 0 && snap_allowed(m, mu->name, "via", k, b, v->point_mm, d))
        memcpy(v->point_mm, q, sizeof(q));
    }
    jaw_curve_def *curves[2] = {&mu->origin, &mu->insertion};
    for (int c = 0; c < 2; ++c) {
      int b = jaw_model_find_body(m, curves[c]->body);
      if (b < 0) continue;
      for (int k = 0; k < curves[c]->num_points; ++k) {
        double *p = curves[c]->points_mm[k];
        if (!near_body_boxes(m, b, p, JAW_ATTACH_UNMODELLED_MM)) continue;
        double q[3];
        double d = jaw_attach_nearest(m, b, p, q);
        if (d <= 0 || !snap_allowed(m, mu->name, c ? "insertion" : "origin", k, b, p, d)) continue;
        jaw_log(JAW_LOG_LEVEL_INFO, "muscle '%s': %s point %d moved %.3f mm onto '%s'", mu->name,
                c ? "insertion" : "origin", k + 1, d, curves[c]->body);
        memcpy(p, q, sizeof(q));
      }
    }
  }
}
