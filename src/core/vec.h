/* Small inline 3-vector, quaternion and rigid-transform helpers (double). */
#ifndef JAW_CORE_VEC_H
#define JAW_CORE_VEC_H

#include <math.h>

#define JAW_PI 3.14159265358979323846

typedef struct jaw_v3 {
  double x, y, z;
} jaw_v3;

static inline jaw_v3 jaw_v3_make(double x, double y, double z) {
  jaw_v3 r = {x, y, z};
  return r;
}
static inline jaw_v3 jaw_v3_load(const double *p) { return jaw_v3_make(p[0], p[1], p[2]); }
static inline void jaw_v3_store(jaw_v3 a, double *p) {
  p[0] = a.x;
  p[1] = a.y;
  p[2] = a.z;
}
static inline jaw_v3 jaw_v3_add(jaw_v3 a, jaw_v3 b) {
  return jaw_v3_make(a.x + b.x, a.y + b.y, a.z + b.z);
}
static inline jaw_v3 jaw_v3_sub(jaw_v3 a, jaw_v3 b) {
  return jaw_v3_make(a.x - b.x, a.y - b.y, a.z - b.z);
}
static inline jaw_v3 jaw_v3_scale(jaw_v3 a, double s) {
  return jaw_v3_make(a.x * s, a.y * s, a.z * s);
}
static inline double jaw_v3_dot(jaw_v3 a, jaw_v3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline jaw_v3 jaw_v3_cross(jaw_v3 a, jaw_v3 b) {
  return jaw_v3_make(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline double jaw_v3_norm(jaw_v3 a) { return sqrt(jaw_v3_dot(a, a)); }
static inline jaw_v3 jaw_v3_normalize(jaw_v3 a) {
  double n = jaw_v3_norm(a);
  return n > 0 ? jaw_v3_scale(a, 1.0 / n) : a;
}
static inline double jaw_v3_dist(jaw_v3 a, jaw_v3 b) { return jaw_v3_norm(jaw_v3_sub(a, b)); }
static inline jaw_v3 jaw_v3_lerp(jaw_v3 a, jaw_v3 b, double t) {
  return jaw_v3_add(a, jaw_v3_scale(jaw_v3_sub(b, a), t));
}

/* Unit quaternion (w, x, y, z). */
typedef struct jaw_quat {
  double w, x, y, z;
} jaw_quat;

static inline jaw_v3 jaw_quat_rotate(jaw_quat q, jaw_v3 v) {
  jaw_v3 u = jaw_v3_make(q.x, q.y, q.z);
  jaw_v3 t = jaw_v3_scale(jaw_v3_cross(u, v), 2.0);
  return jaw_v3_add(jaw_v3_add(v, jaw_v3_scale(t, q.w)), jaw_v3_cross(u, t));
}

/* Rigid transform x' = R x + p with R from q. */
typedef struct jaw_xform {
  jaw_quat q;
  jaw_v3 p;
} jaw_xform;

static inline jaw_v3 jaw_xform_apply(jaw_xform t, jaw_v3 v) {
  return jaw_v3_add(jaw_quat_rotate(t.q, v), t.p);
}
static inline jaw_xform jaw_xform_identity(void) {
  jaw_xform t = {{1, 0, 0, 0}, {0, 0, 0}};
  return t;
}

#endif
