/* Condylar paths of the slope groups and the glenoid fossa heightfield solids.
 * The fossa cavity is the sweep of the condyle ellipsoid, inflated by the
 * clearance, along the condyle-centre path; the solid is the closed block
 * between the cavity roof z = h(x, y) and a flat top at z = 16 mm. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/condylar_path.h"
#include "mesh/phantom.h"

/* Fossa block: flat top, lowest roof, footprint half-width and margins, mm. */
#define FOSSA_TOP_Z 16.0
#define FOSSA_FLOOR_Z (-12.0)
#define FOSSA_HALF_Y 16.0
#define FOSSA_X_MIN (-14.0)
#define FOSSA_X_MARGIN 6.0
/* The block ends this far in front of the condyle centre at rest at most, so
 * it stays clear of the coronoid process (tip near x = 33.5). */
#define FOSSA_X_MAX 29.0
/* Path sampling step (mm) and samples per bounding chunk. */
#define FOSSA_DS 0.02
#define FOSSA_CHUNK 50
/* Cavity walls are the inflated ellipsoid where it is at most 60 degrees steep
 * in x (elliptic radius rho <= sqrt(3)/2), then continue along the tangent. */
#define FOSSA_RHO0 0.86602540378443864676

jaw_slope_params jaw_phantom_slope_params(jaw_slope_group g) {
  jaw_slope_params p;
  switch (g) {
  case JAW_SLOPE_GROUP_RG: p = (jaw_slope_params){47.25, 6.12, 2.0, 3.75}; break;
  case JAW_SLOPE_GROUP_TG: p = (jaw_slope_params){18.28, 11.42, 2.0, 9.5}; break;
  case JAW_SLOPE_GROUP_CG:
  default: p = (jaw_slope_params){30.42, 10.52, 2.0, 4.52}; break;
  }
  return p;
}

jaw_status jaw_slope_group_parse(const char *s, jaw_slope_group *out, jaw_error *err) {
  if (!s || !out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "slope group: NULL argument");
  if (!strcmp(s, "RG"))
    *out = JAW_SLOPE_GROUP_RG;
  else if (!strcmp(s, "CG"))
    *out = JAW_SLOPE_GROUP_CG;
  else if (!strcmp(s, "TG"))
    *out = JAW_SLOPE_GROUP_TG;
  else
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "unknown slope group '%s' (known: RG, CG, TG)", s);
  return JAW_STATUS_OK;
}

double jaw_phantom_condyle_path_z(jaw_slope_group g, double s_mm) {
  jaw_slope_params sp = jaw_phantom_slope_params(g);
  return jaw_path_phantom_profile(jaw_path_tan_deg(sp.alpha_deg), sp.x_ats, sp.x_atc, s_mm, NULL,
                                  NULL);
}

double jaw_phantom_condyle_path_dz(jaw_slope_group g, double s_mm) {
  jaw_slope_params sp = jaw_phantom_slope_params(g);
  double d;
  jaw_path_phantom_profile(jaw_path_tan_deg(sp.alpha_deg), sp.x_ats, sp.x_atc, s_mm, &d, NULL);
  return d;
}

double jaw_phantom_path_end(jaw_slope_group g) {
  jaw_slope_params sp = jaw_phantom_slope_params(g);
  return sp.x_ats + sp.x_atc + sp.x_pp + FOSSA_X_MARGIN;
}

/* What the cavity follows: a condylar path, or (path NULL) the phantom
 * profile of slope group g; `travel` is the forward extent, mm. */
typedef struct fossa_profile {
  const jaw_condylar_path_def *path;
  jaw_slope_group g;
  double travel;
} fossa_profile;

static fossa_profile profile_of_group(jaw_slope_group g) {
  jaw_slope_params sp = jaw_phantom_slope_params(g);
  fossa_profile pr = {NULL, g, sp.x_ats + sp.x_atc + sp.x_pp};
  return pr;
}

static double profile_z(const fossa_profile *pr, double s) {
  return pr->path ? jaw_condylar_path_z(pr->path, s, NULL, NULL)
                  : jaw_phantom_condyle_path_z(pr->g, s);
}

/* The sampled path and per-chunk maxima for bounding. */
typedef struct fossa_path {
  int n; /* samples s_k = k * ds, k < n */
  double ds;
  double *p; /* path z at the samples */
  int nchunk;
  double *cmax;  /* max p per chunk */
  double ax, ay; /* inflated semi-axes: x and z, y */
  double yc;     /* fossa centre y */
} fossa_path;

static int fossa_path_init(fossa_path *fp, const fossa_profile *pr, double yc) {
  memset(fp, 0, sizeof(*fp));
  double xend = pr->travel + FOSSA_X_MARGIN;
  int k = (int)ceil(xend / FOSSA_DS);
  fp->n = k + 1;
  fp->ds = xend / k;
  fp->nchunk = (fp->n + FOSSA_CHUNK - 1) / FOSSA_CHUNK;
  fp->p = malloc(sizeof(double) * (size_t)fp->n);
  fp->cmax = malloc(sizeof(double) * (size_t)fp->nchunk);
  if (!fp->p || !fp->cmax) return -1;
  for (int i = 0; i < fp->n; ++i)
    fp->p[i] = profile_z(pr, i * fp->ds);
  for (int c = 0; c < fp->nchunk; ++c) {
    double m = -INFINITY;
    for (int i = c * FOSSA_CHUNK; i < fp->n && i < (c + 1) * FOSSA_CHUNK; ++i)
      m = fmax(m, fp->p[i]);
    fp->cmax[c] = m;
  }
  fp->ax = JAW_PHANTOM_CONDYLE_AX + JAW_PHANTOM_FOSSA_CLEARANCE;
  fp->ay = JAW_PHANTOM_CONDYLE_AY + JAW_PHANTOM_FOSSA_CLEARANCE;
  fp->yc = yc;
  return 0;
}

static void fossa_path_free(fossa_path *fp) {
  free(fp->p);
  free(fp->cmax);
}

/* Height of the slope-limited inflated ellipsoid top at elliptic radius^2 r2. */
static double cap_height(double a, double r2) {
  if (r2 <= FOSSA_RHO0 * FOSSA_RHO0) return a * sqrt(1 - r2);
  return a * (0.5 - 1.7320508075688772935 * (sqrt(r2) - FOSSA_RHO0));
}

/* Max over the samples of chunk c. */
static double chunk_max(const fossa_path *fp, int c, double x, double v2, double best) {
  int i1 = (c + 1) * FOSSA_CHUNK < fp->n ? (c + 1) * FOSSA_CHUNK : fp->n;
  for (int i = c * FOSSA_CHUNK; i < i1; ++i) {
    double u = (x - i * fp->ds) / fp->ax;
    double z = fp->p[i] + cap_height(fp->ax, u * u + v2);
    if (z > best) best = z;
  }
  return best;
}

/* Roof height: max over the path samples, chunks near x first, the rest only
 * when their bound can beat the current maximum. */
static double fossa_h(const fossa_path *fp, double x, double y) {
  double v = (y - fp->yc) / fp->ay, v2 = v * v;
  double clen = FOSSA_CHUNK * fp->ds;
  int cx = (int)floor(x / clen);
  double best = -INFINITY;
  int w = (int)ceil(fp->ax / clen) + 1;
  int c0 = cx - w < 0 ? 0 : cx - w, c1 = cx + w >= fp->nchunk ? fp->nchunk - 1 : cx + w;
  if (c0 > fp->nchunk - 1) c0 = c1 = fp->nchunk - 1;
  if (c1 < 0) c0 = c1 = 0;
  for (int c = c0; c <= c1; ++c)
    best = chunk_max(fp, c, x, v2, best);
  for (int c = 0; c < fp->nchunk; ++c) {
    if (c >= c0 && c <= c1) continue;
    double slo = c * clen, shi = fmin((c + 1) * clen, (fp->n - 1) * fp->ds);
    double du = x < slo ? slo - x : (x > shi ? x - shi : 0);
    du /= fp->ax;
    if (fp->cmax[c] + cap_height(fp->ax, du * du + v2) > best) best = chunk_max(fp, c, x, v2, best);
  }
  return best > FOSSA_FLOOR_Z ? best : FOSSA_FLOOR_Z;
}

double jaw_phantom_fossa_height(jaw_slope_group g, double x, double y) {
  fossa_path fp;
  fossa_profile pr = profile_of_group(g);
  if (fossa_path_init(&fp, &pr, JAW_PHANTOM_CONDYLE_Y) != 0) {
    fossa_path_free(&fp);
    return NAN;
  }
  double h = fossa_h(&fp, x, y);
  fossa_path_free(&fp);
  return h;
}

/* Node density along an axis: 1 in [a, b], 1/3 beyond a 2 mm ramp. */
static double node_density(double x, double a, double b) {
  double d = x < a ? a - x : (x > b ? x - b : 0);
  if (d >= 2) return 1.0 / 3.0;
  return 1.0 - (2.0 / 3.0) * d / 2;
}

/* Integral of the density over [lo, hi] (midpoint rule, 1e-3 mm). */
static double density_integral(double lo, double hi, double a, double b) {
  int n = (int)ceil((hi - lo) / 1e-3);
  double dx = (hi - lo) / n, s = 0;
  for (int i = 0; i < n; ++i)
    s += node_density(lo + (i + 0.5) * dx, a, b) * dx;
  return s;
}

/* n + 1 nodes over [lo, hi] equally spaced in the density's measure. */
static void axis_nodes(double lo, double hi, double a, double b, int n, double *out) {
  int m = (int)ceil((hi - lo) / 1e-3);
  double dx = (hi - lo) / m, total = density_integral(lo, hi, a, b);
  out[0] = lo;
  out[n] = hi;
  double acc = 0;
  int k = 1;
  for (int i = 0; i < m && k < n; ++i) {
    double x0 = lo + i * dx, w = node_density(x0 + 0.5 * dx, a, b) * dx;
    while (k < n && acc + w >= total * k / n) {
      out[k] = x0 + dx * (total * k / n - acc) / w;
      ++k;
    }
    acc += w;
  }
  for (; k < n; ++k)
    out[k] = out[k - 1] + (hi - out[k - 1]) / (n - k + 1);
}

/* Triangles of an nx x ny heightfield block (bottom, walls, strip top). */
static long fossa_tris(long nx, long ny) { return 2 * nx * ny + 4 * (nx + ny) + 2 * (nx + ny) - 2; }

/* The fossa of a profile for the condyle at (0, yc, 0) (left; side -1 mirrors). */
static double path_h(const void *ctx, double x, double y) { return fossa_h(ctx, x, y); }

static jaw_status fossa_build(const fossa_profile *pr, double yc, int side, int triangles,
                              jaw_mesh **out, jaw_error *err) {
  *out = NULL;
  double ax = JAW_PHANTOM_CONDYLE_AX + JAW_PHANTOM_FOSSA_CLEARANCE;
  jaw_fossa_shape sh;
  sh.xlo = FOSSA_X_MIN;
  sh.xhi = fmin(pr->travel + FOSSA_X_MARGIN + FOSSA_X_MARGIN, FOSSA_X_MAX);
  sh.ylo = yc - FOSSA_HALF_Y;
  sh.yhi = yc + FOSSA_HALF_Y;
  /* Dense where the condyle can touch: behind it at rest to in front of the path end. */
  sh.dxa = -ax;
  sh.dxb = fmin(pr->travel + ax, sh.xhi);
  sh.dya = yc - 9.0;
  sh.dyb = yc + 9.0;
  sh.top_z = FOSSA_TOP_Z;
  fossa_path fp;
  if (fossa_path_init(&fp, pr, yc) != 0) {
    fossa_path_free(&fp);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                         "phantom: out of memory (fossa)");
  }
  sh.h = path_h;
  sh.ctx = &fp;
  jaw_status st = jaw_fossa_heightfield_build(&sh, side, triangles, out, err);
  fossa_path_free(&fp);
  return st;
}

jaw_status jaw_fossa_heightfield_build(const jaw_fossa_shape *sh, int side, int triangles,
                                       jaw_mesh **out, jaw_error *err) {
  *out = NULL;
  double xlo = sh->xlo, xhi = sh->xhi, ylo = sh->ylo, yhi = sh->yhi;
  double dxa = sh->dxa, dxb = sh->dxb, dya = sh->dya, dyb = sh->dyb;
  double Fx = density_integral(xlo, xhi, dxa, dxb), Fy = density_integral(ylo, yhi, dya, dyb);
  /* Spacing (in density measure) that meets the budget, by bisection. */
  double lo = 1e-3, hi = 50;
  for (int it = 0; it < 60; ++it) {
    double mid = 0.5 * (lo + hi);
    long nx = (long)ceil(Fx / mid), ny = (long)ceil(Fy / mid);
    if (fossa_tris(nx, ny) > triangles)
      lo = mid;
    else
      hi = mid;
  }
  int nx = (int)ceil(Fx / hi), ny = (int)ceil(Fy / hi);
  if (nx < 3) nx = 3;
  if (ny < 2) ny = 2;
  int NX = nx + 1, NY = ny + 1;
  size_t nn = (size_t)NX * NY;
  double *xs = malloc(sizeof(double) * NX), *ys = malloc(sizeof(double) * NY);
  double *H = malloc(sizeof(double) * nn), *lift = calloc(nn, sizeof(double));
  double *eh = malloc(sizeof(double) * (size_t)nx * NY); /* midpoints of x-edges */
  double *ev = malloc(sizeof(double) * (size_t)NX * ny); /* midpoints of y-edges */
  int nv = (int)nn + 2 * (nx + ny);
  long ntri = fossa_tris(nx, ny);
  double *V = malloc(sizeof(double) * 3 * (size_t)nv);
  int *Tr = malloc(sizeof(int) * 3 * (size_t)ntri);
  unsigned char *diag = malloc((size_t)nx * ny);
  jaw_status st = JAW_STATUS_OK;
  if (!xs || !ys || !H || !lift || !eh || !ev || !V || !Tr || !diag) {
    st = jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                       "phantom: out of memory (fossa)");
    goto done;
  }
  axis_nodes(xlo, xhi, dxa, dxb, nx, xs);
  axis_nodes(ylo, yhi, dya, dyb, ny, ys);
  for (int j = 0; j < NY; ++j)
    for (int i = 0; i < NX; ++i)
      H[(size_t)j * NX + i] = sh->h(sh->ctx, xs[i], ys[j]);
  for (int j = 0; j < NY; ++j)
    for (int i = 0; i < nx; ++i)
      eh[(size_t)j * nx + i] = sh->h(sh->ctx, 0.5 * (xs[i] + xs[i + 1]), ys[j]);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < NX; ++i)
      ev[(size_t)j * NX + i] = sh->h(sh->ctx, xs[i], 0.5 * (ys[j] + ys[j + 1]));
  /* Per cell: diagonal through the higher pair (better for a concave roof),
   * then lift the corners so the linear roof does not dip below h at the
   * edge midpoints and centroids (interpolation sag of the concave cavity). */
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      size_t i00 = (size_t)j * NX + i, i10 = i00 + 1, i01 = i00 + NX, i11 = i01 + 1;
      double h00 = H[i00], h10 = H[i10], h01 = H[i01], h11 = H[i11];
      int d = h00 + h11 >= h10 + h01; /* 1: diagonal 00-11 */
      diag[(size_t)j * nx + i] = (unsigned char)d;
      double xm = 0.5 * (xs[i] + xs[i + 1]), ym = 0.5 * (ys[j] + ys[j + 1]);
      double eb = eh[(size_t)j * nx + i] - 0.5 * (h00 + h10);       /* y = y_j edge */
      double et = eh[(size_t)(j + 1) * nx + i] - 0.5 * (h01 + h11); /* y = y_j+1 edge */
      double el = ev[(size_t)j * NX + i] - 0.5 * (h00 + h01);       /* x = x_i edge */
      double er = ev[(size_t)j * NX + i + 1] - 0.5 * (h10 + h11);   /* x = x_i+1 edge */
      double hd = sh->h(sh->ctx, xm, ym), tA, tB, ed;
      size_t ta[3], tb[3];
      if (d) {
        ed = hd - 0.5 * (h00 + h11);
        /* triangles (00,10,11) and (00,11,01) */
        double cA = sh->h(sh->ctx, (xs[i] + 2 * xs[i + 1]) / 3, (2 * ys[j] + ys[j + 1]) / 3) -
                    (h00 + h10 + h11) / 3;
        double cB = sh->h(sh->ctx, (2 * xs[i] + xs[i + 1]) / 3, (ys[j] + 2 * ys[j + 1]) / 3) -
                    (h00 + h11 + h01) / 3;
        tA = fmax(fmax(eb, er), fmax(ed, cA));
        tB = fmax(fmax(et, el), fmax(ed, cB));
        ta[0] = i00, ta[1] = i10, ta[2] = i11;
        tb[0] = i00, tb[1] = i11, tb[2] = i01;
      } else {
        ed = hd - 0.5 * (h10 + h01);
        /* triangles (00,10,01) and (10,11,01) */
        double cA = sh->h(sh->ctx, (2 * xs[i] + xs[i + 1]) / 3, (2 * ys[j] + ys[j + 1]) / 3) -
                    (h00 + h10 + h01) / 3;
        double cB = sh->h(sh->ctx, (xs[i] + 2 * xs[i + 1]) / 3, (ys[j] + 2 * ys[j + 1]) / 3) -
                    (h10 + h11 + h01) / 3;
        tA = fmax(fmax(eb, el), fmax(ed, cA));
        tB = fmax(fmax(et, er), fmax(ed, cB));
        ta[0] = i00, ta[1] = i10, ta[2] = i01;
        tb[0] = i10, tb[1] = i11, tb[2] = i01;
      }
      for (int k = 0; k < 3; ++k) {
        if (tA > lift[ta[k]]) lift[ta[k]] = tA;
        if (tB > lift[tb[k]]) lift[tb[k]] = tB;
      }
    }
  /* Vertices: roof grid, then the top ring (counter-clockwise seen from +z). */
  for (int j = 0; j < NY; ++j)
    for (int i = 0; i < NX; ++i) {
      size_t q = (size_t)j * NX + i;
      V[3 * q] = xs[i];
      V[3 * q + 1] = ys[j];
      V[3 * q + 2] = H[q] + lift[q];
    }
  int ring = 2 * (nx + ny);
  int *rnode = malloc(sizeof(int) * (size_t)ring);
  if (!rnode) {
    st = jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                       "phantom: out of memory (fossa)");
    goto done;
  }
  {
    int r = 0;
    for (int i = 0; i < nx; ++i)
      rnode[r++] = i; /* y = ylo */
    for (int j = 0; j < ny; ++j)
      rnode[r++] = j * NX + nx; /* x = xhi */
    for (int i = nx; i > 0; --i)
      rnode[r++] = ny * NX + i; /* y = yhi */
    for (int j = ny; j > 0; --j)
      rnode[r++] = j * NX; /* x = xlo */
  }
  for (int r = 0; r < ring; ++r) {
    int q = (int)nn + r;
    V[3 * q] = V[3 * rnode[r]];
    V[3 * q + 1] = V[3 * rnode[r] + 1];
    V[3 * q + 2] = sh->top_z;
  }
  {
    long t = 0;
#define TRI(a, b, c) (Tr[3 * t] = (int)(a), Tr[3 * t + 1] = (int)(b), Tr[3 * t + 2] = (int)(c), ++t)
    /* Roof, facing down: reverse the counter-clockwise cell triangles. */
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        int i00 = j * NX + i, i10 = i00 + 1, i01 = i00 + NX, i11 = i01 + 1;
        if (diag[(size_t)j * nx + i]) {
          TRI(i00, i11, i10);
          TRI(i00, i01, i11);
        } else {
          TRI(i00, i01, i10);
          TRI(i10, i01, i11);
        }
      }
    /* Walls: ring edge A -> B, outward to the right. */
    for (int r = 0; r < ring; ++r) {
      int a = rnode[r], b = rnode[(r + 1) % ring];
      int at = (int)nn + r, bt = (int)nn + (r + 1) % ring;
      TRI(a, b, bt);
      TRI(a, bt, at);
    }
    /* Top: ring index of node (i, j) on the boundary. */
#define RX0(i) ((int)nn + (i))                  /* (i, 0) */
#define RXN(i) ((int)nn + nx + ny + (nx - (i))) /* (i, ny) */
#define RLEFT(j) ((j) == 0 ? RX0(0) : (int)nn + 2 * nx + ny + (ny - (j)))
#define RRIGHT(j) ((j) == ny ? RXN(nx) : (int)nn + nx + (j))
    for (int i = 1; i <= nx - 2; ++i) {
      TRI(RX0(i), RX0(i + 1), RXN(i + 1));
      TRI(RX0(i), RXN(i + 1), RXN(i));
    }
    TRI(RX0(1), RXN(1), RXN(0));
    for (int j = ny - 1; j >= 0; --j)
      TRI(RX0(1), RLEFT(j + 1), RLEFT(j));
    TRI(RXN(nx - 1), RX0(nx - 1), RX0(nx));
    for (int j = 0; j < ny; ++j)
      TRI(RXN(nx - 1), RRIGHT(j), RRIGHT(j + 1));
#undef RX0
#undef RXN
#undef RLEFT
#undef RRIGHT
#undef TRI
    if (t != ntri) {
      free(rnode);
      st = jaw_error_set(err, JAW_STATUS_ERR_INTERNAL, NULL, -1, -1, NULL, -1,
                         "phantom: fossa triangle count");
      goto done;
    }
  }
  free(rnode);
  /* Right side: mirror y and reverse the winding. */
  if (side < 0) {
    for (int q = 0; q < nv; ++q)
      V[3 * q + 1] = -V[3 * q + 1];
    for (long t = 0; t < ntri; ++t) {
      int tmp = Tr[3 * t + 1];
      Tr[3 * t + 1] = Tr[3 * t + 2];
      Tr[3 * t + 2] = tmp;
    }
  }
  st = jaw_mesh_create(nv, V, (int)ntri, Tr, out, err);
done:
  free(xs);
  free(ys);
  free(H);
  free(lift);
  free(eh);
  free(ev);
  free(V);
  free(Tr);
  free(diag);
  return st;
}

jaw_status jaw_phantom_fossa_build(jaw_slope_group g, int side, int triangles, jaw_mesh **out,
                                   jaw_error *err) {
  fossa_profile pr = profile_of_group(g);
  return fossa_build(&pr, JAW_PHANTOM_CONDYLE_Y, side, triangles, out, err);
}

/* Public (jawsim/mesh.h): a fossa following a condylar path. */
jaw_status jaw_phantom_fossa_generate(const jaw_condylar_path_def *path, const double condyle_mm[3],
                                      int triangles, jaw_mesh **out, jaw_error *err) {
  if (out) *out = NULL;
  if (!path || !out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "fossa: no path or output");
  jaw_status st = jaw_condylar_path_check(path, err);
  if (st != JAW_STATUS_OK) return st;
  double c[3] = {0, JAW_PHANTOM_CONDYLE_Y, 0};
  if (condyle_mm) memcpy(c, condyle_mm, sizeof(c));
  if (!isfinite(c[0]) || !isfinite(c[1]) || !isfinite(c[2]) || c[1] == 0)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "fossa: the condyle centre must be finite and off the midline (y != 0)");
  if (triangles < 200)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "fossa: at least 200 triangles, got %d", triangles);
  fossa_profile pr = {path, JAW_SLOPE_GROUP_CG, jaw_condylar_path_length(path)};
  st = fossa_build(&pr, fabs(c[1]), c[1] > 0 ? 1 : -1, triangles, out, err);
  /* the condyle's rest position in x and z (the cavity was built at x = z = 0) */
  if (st == JAW_STATUS_OK && (c[0] != 0 || c[2] != 0))
    for (int v = 0; v < (*out)->num_vertices; ++v) {
      (*out)->vertices[3 * v] += c[0];
      (*out)->vertices[3 * v + 2] += c[2];
    }
  return st;
}
