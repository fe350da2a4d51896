/* Shape primitives for the phantom's implicit bones: signed distance bounds
 * (negative inside, |gradient| <= 1), smooth unions and swept cross-sections. */
#ifndef JAW_MESH_PHANTOM_SDF_H
#define JAW_MESH_PHANTOM_SDF_H

/* Polynomial smooth minimum; blends over |a - b| < k (mm), never above min(a, b). */
static inline double jaw_sdf_smin(double a, double b, double k) {
  double d = a - b;
  double h = k - (d < 0 ? -d : d);
  if (h <= 0) return a < b ? a : b;
  h /= k;
  return (a < b ? a : b) - h * h * k * 0.25;
}

/* Ellipsoid centred at c with semi-axes r: (|q / r| - 1) * min(r). Zero set is
 * exactly the ellipsoid; 1-Lipschitz. */
double jaw_sdf_ellipsoid(const double p[3], const double c[3], const double r[3]);

/* Capsule: segment a-b inflated by radius. Exact. */
double jaw_sdf_capsule(const double p[3], const double a[3], const double b[3], double radius);

/* Signed distance to a simple polygon (n vertices, xy pairs), negative inside. Exact. */
double jaw_sdf_polygon(double px, double py, const double *xy, int n);

/* Extrusion of a 2-D distance d2 by |dz| <= half with edges rounded by radius r
 * (the outline at dz = 0 is d2 = 0). Exact when d2 is exact. */
double jaw_sdf_extrude_round(double d2, double dz, double half, double r);

/* 2-D rounded box centred at the origin: half sizes hx, hy, corner radius r. Exact. */
double jaw_sdf_round_box2(double px, double py, double hx, double hy, double r);

/* A polyline in the xy plane with per-vertex profile values, for sweeps. */
#define JAW_SWEEP_MAX 512
#define JAW_SWEEP_VALUES 4
#define JAW_SWEEP_CHUNK 8
typedef struct jaw_sweep {
  int n;                                                   /* vertices */
  double xy[2 * JAW_SWEEP_MAX];                            /* mm */
  double val[JAW_SWEEP_VALUES * JAW_SWEEP_MAX];            /* profile values at the vertices */
  double lo[2], hi[2];                                     /* bounds of the vertices */
  int nchunk;                                              /* groups of JAW_SWEEP_CHUNK segments */
  double chunk[3 * (JAW_SWEEP_MAX / JAW_SWEEP_CHUNK + 1)]; /* bounding circle: x, y, r */
} jaw_sweep;

/* Build a Catmull-Rom curve through `nctl` control points (xy pairs), with
 * `sub` segments per span. */
void jaw_sweep_catmull(jaw_sweep *s, const double *ctl, int nctl, int sub);

/* Closest point of the polyline to (x, y): distance (>= 0) and the profile
 * values interpolated there (JAW_SWEEP_VALUES doubles). Segments are visited
 * by bounding circles, nearest group first. */
double jaw_sweep_closest(const jaw_sweep *s, double x, double y, double *val);

#endif
