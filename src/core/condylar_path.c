/* Condylar paths Z(X) in the sagittal plane: presets of condylar_slopes.csv,
 * parsing, checks, evaluation and the signed distance to the path curve (see
 * jawsim/condylar_path.h). Pure functions; nothing here allocates. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/condylar_path.h"
#include "jawsim/condylar_path.h"

/* Default forward extent of LINE and CUBIC paths, mm (Jehn 2021 Sec. 4.2.2). */
#define PATH_DEFAULT_LENGTH_MM 15.0
/* Newton iterations of the nearest-point search, and its largest step, mm. */
#define PATH_NEWTON_ITERS 24
#define PATH_NEWTON_MAX_STEP 2.0

double jaw_path_tan_deg(double alpha_deg) {
  return tan(alpha_deg * 3.14159265358979323846 / 180.0);
}

/* The phantom profile: the arithmetic of the original phantom generator (the
 * default fossa meshes depend on its exact bits). */
double jaw_path_phantom_profile(double T, double x_ats, double x_atc, double s_mm, double *dz,
                                double *ddz) {
  double s = fabs(s_mm), z, d, dd;
  if (s <= 1) {
    z = -0.5 * T * s * s;
    d = -T * s;
    dd = -T;
  } else if (s <= x_ats) {
    z = -T * (s - 0.5);
    d = -T;
    dd = 0;
  } else {
    double pa = -T * (x_ats - 0.5), u = s - x_ats;
    if (u <= x_atc) {
      z = pa - T * u + T * u * u / (2 * x_atc);
      d = -T + T * u / x_atc;
      dd = T / x_atc;
    } else {
      z = pa - 0.5 * T * x_atc;
      d = 0;
      dd = 0;
    }
  }
  if (dz) *dz = s_mm < 0 ? -d : d;
  if (ddz) *ddz = dd;
  return z;
}

/* Slope-group parameters of condylar_slopes.csv (Jehn 2021 Sec. 4.2.2): alpha, x_ATS, x_PP. */
static int slope_group(const char *name, double *alpha, double *x_ats, double *x_pp) {
  static const struct {
    const char *name;
    double alpha, x_ats, x_pp;
  } groups[] = {{"RG", 47.25, 6.12, 3.75}, {"CG", 30.42, 10.52, 4.52}, {"TG", 18.28, 11.42, 9.5}};
  for (size_t i = 0; i < sizeof(groups) / sizeof(groups[0]); ++i)
    if (!strcmp(name, groups[i].name)) {
      *alpha = groups[i].alpha;
      *x_ats = groups[i].x_ats;
      *x_pp = groups[i].x_pp;
      return 0;
    }
  return -1;
}

/* A preset, or -1 for an unknown kind or name. */
static int preset(const char *kind, const char *name, jaw_condylar_path_def *out) {
  jaw_condylar_path_def p;
  memset(&p, 0, sizeof(p));
  if (!strcmp(kind, "slope_group") || !strcmp(kind, "phantom")) {
    p.kind = kind[0] == 's' ? JAW_CONDYLAR_PATH_KIND_PIECEWISE : JAW_CONDYLAR_PATH_KIND_PHANTOM;
    if (slope_group(name, &p.alpha_deg, &p.x_ats_mm, &p.x_pp_mm) != 0) return -1;
    p.x_atc_mm = 2.0; /* Jehn 2021: x_ATC chosen as 2 mm */
  } else if (!strcmp(kind, "cubic")) {
    p.kind = JAW_CONDYLAR_PATH_KIND_CUBIC;
    if (!strcmp(name, "wen")) { /* Jehn 2021 Eq. 3.1 (Wen et al. jaw robot) */
      p.a = 0.0052, p.b = -0.072, p.c = -0.3837;
    } else if (!strcmp(name, "artisynth")) { /* Jehn 2021 Sec. 6.1 (original ArtiSynth slope) */
      p.a = -0.0003, p.b = 0.0247, p.c = -0.6981;
    } else {
      return -1;
    }
  } else if (!strcmp(kind, "line")) {
    if (name[0] && strcmp(name, "oop_line")) return -1;
    p.kind = JAW_CONDYLAR_PATH_KIND_LINE;
    p.angle_deg = 30.0; /* UBC jaw thesis Sec. 2.7 */
  } else {
    return -1;
  }
  snprintf(p.name, sizeof(p.name), "%s", name);
  *out = p;
  return 0;
}

/* Slope group CG (PIECEWISE), the most prevalent group of Jehn 2021 Sec. 4.2.2. */
jaw_condylar_path_def jaw_condylar_path_def_default(void) {
  jaw_condylar_path_def p;
  preset("slope_group", "CG", &p);
  return p;
}

jaw_status jaw_condylar_path_preset(const char *kind, const char *name, jaw_condylar_path_def *out,
                                    jaw_error *err) {
  if (!kind || !out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "condylar path preset: NULL argument");
  if (!name) name = "";
  if (preset(kind, name, out) == 0) return JAW_STATUS_OK;
  return jaw_error_set(
      err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
      "unknown condylar path preset %s '%s' (known: slope_group or phantom RG, CG, "
      "TG; cubic wen, artisynth; line oop_line)",
      kind, name);
}

/* Up to `max` comma-separated numbers of s; their count, or -1 on junk. */
static int parse_numbers(const char *s, double *v, int max) {
  int n = 0;
  while (*s) {
    char *end;
    double x = strtod(s, &end);
    if (end == s || n >= max || !isfinite(x)) return -1;
    v[n++] = x;
    s = end;
    if (*s == ',' && s[1])
      ++s;
    else if (*s)
      return -1;
  }
  return n;
}

/* A path of the command-line syntax, or -1. */
static int parse(const char *spec, jaw_condylar_path_def *out) {
  const char *colon = strchr(spec, ':');
  if (!colon) return preset("slope_group", spec, out);
  char kind[32];
  size_t kl = (size_t)(colon - spec);
  if (kl >= sizeof(kind)) return -1;
  memcpy(kind, spec, kl);
  kind[kl] = 0;
  const char *rest = colon + 1;
  if (!rest[0]) return -1;
  if (preset(kind, rest, out) == 0) return 0;
  double v[4];
  int n = parse_numbers(rest, v, 4);
  jaw_condylar_path_def p;
  memset(&p, 0, sizeof(p));
  if (!strcmp(kind, "line") && n == 1) {
    p.kind = JAW_CONDYLAR_PATH_KIND_LINE;
    p.angle_deg = v[0];
  } else if (!strcmp(kind, "cubic") && n == 4) {
    p.kind = JAW_CONDYLAR_PATH_KIND_CUBIC;
    p.a = v[0], p.b = v[1], p.c = v[2], p.d = v[3];
  } else if (!strcmp(kind, "piecewise") && (n == 3 || n == 4)) {
    p.kind = JAW_CONDYLAR_PATH_KIND_PIECEWISE;
    p.alpha_deg = v[0], p.x_ats_mm = v[1], p.x_pp_mm = v[2];
    p.x_atc_mm = n == 4 ? v[3] : 2.0;
  } else {
    return -1;
  }
  *out = p;
  return 0;
}

jaw_status jaw_condylar_path_parse(const char *spec, jaw_condylar_path_def *out, jaw_error *err) {
  if (!spec || !out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "condylar path: NULL argument");
  if (parse(spec, out) == 0) return JAW_STATUS_OK;
  return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                       "condylar path '%s' is none of RG|CG|TG, KIND:NAME (a preset), line:DEG, "
                       "cubic:A,B,C,D, piecewise:ALPHA,X_ATS,X_PP[,X_ATC]",
                       spec);
}

jaw_status jaw_condylar_path_check(const jaw_condylar_path_def *p, jaw_error *err) {
  const char *bad = NULL, *need = "";
  switch (p->kind) {
  case JAW_CONDYLAR_PATH_KIND_LINE:
    if (!(fabs(p->angle_deg) < 90)) bad = "angle_deg", need = "in (-90, 90) degrees";
    break;
  case JAW_CONDYLAR_PATH_KIND_CUBIC:
    if (!isfinite(p->a) || !isfinite(p->b) || !isfinite(p->c) || !isfinite(p->d))
      bad = "a, b, c, d", need = "finite";
    break;
  case JAW_CONDYLAR_PATH_KIND_PIECEWISE:
  case JAW_CONDYLAR_PATH_KIND_PHANTOM:
    if (!(p->alpha_deg > 0 && p->alpha_deg < 90))
      bad = "alpha_deg", need = "in (0, 90) degrees";
    else if (!(p->x_ats_mm > 0) || !isfinite(p->x_ats_mm))
      bad = "x_ats_mm", need = "> 0 mm";
    else if (!(p->x_atc_mm > 0) || !isfinite(p->x_atc_mm))
      bad = "x_atc_mm", need = "> 0 mm";
    else if (!(p->x_pp_mm >= 0) || !isfinite(p->x_pp_mm))
      bad = "x_pp_mm", need = ">= 0 mm";
    break;
  default: bad = "kind", need = "line, cubic, piecewise or phantom"; break;
  }
  if (!bad && !(p->length_mm >= 0 && isfinite(p->length_mm))) bad = "length_mm", need = ">= 0 mm";
  if (!bad && p->kind == JAW_CONDYLAR_PATH_KIND_PIECEWISE && p->length_mm > 0 &&
      p->length_mm < p->x_ats_mm)
    bad = "length_mm", need = "0 or >= x_ats_mm";
  if (!bad) return JAW_STATUS_OK;
  char key[64];
  snprintf(key, sizeof(key), "path.%s", bad);
  return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, key, -1,
                       "condylar path: %s must be %s", bad, need);
}

/* Eq. 4.1 branch `piece` (0: slope line, 1: crest parabola), extended over every X. */
static double piecewise_branch(const jaw_condylar_path_def *p, int piece, double x, double *dz,
                               double *ddz) {
  double T = jaw_path_tan_deg(p->alpha_deg);
  if (piece == 0) {
    *dz = -T;
    *ddz = 0;
    return -T * x;
  }
  double k = T / (2 * p->x_ats_mm), u = x - (p->x_ats_mm + p->x_atc_mm);
  double h = -T * (p->x_ats_mm + p->x_atc_mm * p->x_atc_mm / (2 * p->x_ats_mm));
  *dz = 2 * k * u;
  *ddz = 2 * k;
  return k * u * u + h;
}

/* The formula of one smooth piece (PIECEWISE has two; others one), over every X. */
static double formula_z(const jaw_condylar_path_def *p, int piece, double x, double *dz,
                        double *ddz) {
  switch (p->kind) {
  case JAW_CONDYLAR_PATH_KIND_LINE: {
    double t = jaw_path_tan_deg(p->angle_deg);
    *dz = -t;
    *ddz = 0;
    return -t * x;
  }
  case JAW_CONDYLAR_PATH_KIND_CUBIC:
    *dz = (3 * p->a * x + 2 * p->b) * x + p->c;
    *ddz = 6 * p->a * x + 2 * p->b;
    return ((p->a * x + p->b) * x + p->c) * x + p->d;
  case JAW_CONDYLAR_PATH_KIND_PIECEWISE: return piecewise_branch(p, piece, x, dz, ddz);
  case JAW_CONDYLAR_PATH_KIND_PHANTOM:
    return jaw_path_phantom_profile(jaw_path_tan_deg(p->alpha_deg), p->x_ats_mm, p->x_atc_mm, x, dz,
                                    ddz);
  default: break;
  }
  *dz = *ddz = 0;
  return 0;
}

/* A piece of the path: the formula up to the path length, then (CUBIC,
 * PIECEWISE) its tangent there (C1), as beyond the end of a sampled path. */
static double piece_z(const jaw_condylar_path_def *p, int piece, double x, double *dz,
                      double *ddz) {
  double L = jaw_condylar_path_length(p);
  int extend =
      (p->kind == JAW_CONDYLAR_PATH_KIND_CUBIC || p->kind == JAW_CONDYLAR_PATH_KIND_PIECEWISE) &&
      x > L;
  if (!extend) return formula_z(p, piece, x, dz, ddz);
  double zl = formula_z(p, piece, L, dz, ddz);
  *ddz = 0;
  return zl + *dz * (x - L);
}

/* Mirrored behind the rest position? */
static int mirrored(const jaw_condylar_path_def *p) {
  return p->kind != JAW_CONDYLAR_PATH_KIND_PHANTOM && p->posterior == JAW_PATH_POSTERIOR_MIRROR;
}

/* Smooth piece of the forward path at x (PIECEWISE: 1 from the corner on). */
static int piece_at(const jaw_condylar_path_def *p, double x) {
  return p->kind == JAW_CONDYLAR_PATH_KIND_PIECEWISE && x >= p->x_ats_mm;
}

double jaw_condylar_path_z(const jaw_condylar_path_def *p, double x_mm, double *dz, double *ddz) {
  double d, dd;
  int back = mirrored(p) && x_mm < 0;
  double x = back ? -x_mm : x_mm;
  double z = piece_z(p, piece_at(p, x), x, &d, &dd);
  if (dz) *dz = back ? -d : d;
  if (ddz) *ddz = dd;
  return z;
}

double jaw_condylar_path_length(const jaw_condylar_path_def *p) {
  if (p->length_mm > 0) return p->length_mm;
  if (p->kind == JAW_CONDYLAR_PATH_KIND_PIECEWISE || p->kind == JAW_CONDYLAR_PATH_KIND_PHANTOM)
    return p->x_ats_mm + p->x_atc_mm + p->x_pp_mm;
  return PATH_DEFAULT_LENGTH_MM;
}

/* Nearest point of piece `piece` over [lo, hi] to (X, Z) by Newton's method
 * on the squared distance (Gauss-Newton where the curvature term would make
 * it indefinite); returns the squared distance and the foot abscissa. */
static double piece_nearest(const jaw_condylar_path_def *p, int piece, double lo, double hi,
                            double X, double Z, double *xf) {
  double x = X < lo ? lo : (X > hi ? hi : X);
  for (int it = 0; it < PATH_NEWTON_ITERS; ++it) {
    double dz, ddz, z = piece_z(p, piece, x, &dz, &ddz);
    double f = (x - X) + (z - Z) * dz;
    double fp = 1 + dz * dz + (z - Z) * ddz;
    if (fp < 0.5 * (1 + dz * dz)) fp = 1 + dz * dz;
    double step = -f / fp;
    if (step > PATH_NEWTON_MAX_STEP) step = PATH_NEWTON_MAX_STEP;
    if (step < -PATH_NEWTON_MAX_STEP) step = -PATH_NEWTON_MAX_STEP;
    double xn = x + step;
    xn = xn < lo ? lo : (xn > hi ? hi : xn);
    double moved = fabs(xn - x);
    x = xn;
    if (moved < 1e-13) break;
  }
  double dz, ddz, z = piece_z(p, piece, x, &dz, &ddz);
  *xf = x;
  return (x - X) * (x - X) + (z - Z) * (z - Z);
}

/* One constraint from the pieces of the forward path over [lo, inf): the
 * nearest point; the gap is the signed distance to it, or (plane_at_lo and
 * the nearest point is lo) the distance to the tangent at lo. */
static void group_constraint(const jaw_condylar_path_def *p, double lo, int plane_at_lo, double X,
                             double Z, double *gap, double foot[2], double normal[2]) {
  int npieces = p->kind == JAW_CONDYLAR_PATH_KIND_PIECEWISE ? 2 : 1, best_piece = 0;
  double best = INFINITY, xf = X;
  for (int k = 0; k < npieces; ++k) {
    double a = lo, b = INFINITY, xk;
    if (p->kind == JAW_CONDYLAR_PATH_KIND_PIECEWISE) {
      if (k == 0) b = p->x_ats_mm;
      if (k == 1) a = p->x_ats_mm > lo ? p->x_ats_mm : lo;
    }
    if (b < a) continue;
    double d2 = piece_nearest(p, k, a, b, X, Z, &xk);
    if (d2 < best) {
      best = d2;
      xf = xk;
      best_piece = k;
    }
  }
  double dz, ddz, zf = piece_z(p, best_piece, xf, &dz, &ddz);
  double len = sqrt(1 + dz * dz), nx = dz / len, nz = -1 / len; /* curve normal, free side */
  double ex = X - xf, ez = Z - zf, d = sqrt(best);
  foot[0] = xf, foot[1] = zf;
  if (plane_at_lo && xf == lo) {
    *gap = ex * nx + ez * nz;
    normal[0] = nx, normal[1] = nz;
    return;
  }
  double sign = ex * nx + ez * nz >= 0 ? 1.0 : -1.0;
  *gap = sign * d;
  if (d > 1e-9) nx = sign * ex / d, nz = sign * ez / d;
  normal[0] = nx, normal[1] = nz;
}

int jaw_path_constraints(const jaw_condylar_path_def *p, double x_mm, double z_mm, double gap[2],
                         double foot[2][2], double normal[2][2]) {
  if (!mirrored(p)) {
    group_constraint(p, -INFINITY, 0, x_mm, z_mm, &gap[0], foot[0], normal[0]);
    return 1;
  }
  /* forward path over X >= 0 and its mirror image over X <= 0 */
  double dz0, ddz0;
  piece_z(p, 0, 0.0, &dz0, &ddz0);
  int ridge = dz0 < 0; /* a descending path: the two sides meet in a ridge, both hold */
  group_constraint(p, 0.0, ridge, x_mm, z_mm, &gap[0], foot[0], normal[0]);
  group_constraint(p, 0.0, ridge, -x_mm, z_mm, &gap[1], foot[1], normal[1]);
  foot[1][0] = -foot[1][0];
  normal[1][0] = -normal[1][0];
  if (ridge) return 2;
  /* a valley or a smooth joint: only the nearer side counts */
  double d0 = hypot(x_mm - foot[0][0], z_mm - foot[0][1]);
  double d1 = hypot(x_mm - foot[1][0], z_mm - foot[1][1]);
  if (d1 < d0) {
    gap[0] = gap[1];
    memcpy(foot[0], foot[1], sizeof(foot[0]));
    memcpy(normal[0], normal[1], sizeof(normal[0]));
  }
  return 1;
}

double jaw_condylar_path_distance(const jaw_condylar_path_def *p, double x_mm, double z_mm,
                                  double foot[2], double normal[2]) {
  double g[2], f[2][2], n[2][2];
  int nc = jaw_path_constraints(p, x_mm, z_mm, g, f, n);
  return jaw_path_distance_of(nc, g, f, n, x_mm, z_mm, foot, normal);
}

double jaw_path_distance_of(int nc, const double gap[2], const double foot_in[2][2],
                            const double normal_in[2][2], double x_mm, double z_mm, double foot[2],
                            double normal[2]) {
  const int two = nc == 2; /* the second constraint's values are set only then */
  double g[2] = {gap[0], two ? gap[1] : 0};
  double n[2][2] = {{normal_in[0][0], normal_in[0][1]},
                    {two ? normal_in[1][0] : 0, two ? normal_in[1][1] : 0}};
  const double(*f)[2] = foot_in;
  int k = nc == 2 && g[1] < g[0];
  if (nc == 2 && g[0] < 0 && g[1] < 0) {
    /* outside both sides of the ridge: the distance to the nearer side's curve */
    double d0 = hypot(x_mm - f[0][0], z_mm - f[0][1]), d1 = hypot(x_mm - f[1][0], z_mm - f[1][1]);
    k = d1 < d0;
    double d = k ? d1 : d0;
    if (d > 1e-9) n[k][0] = (f[k][0] - x_mm) / d, n[k][1] = (f[k][1] - z_mm) / d;
    g[k] = -d;
  }
  if (foot) foot[0] = f[k][0], foot[1] = f[k][1];
  if (normal) normal[0] = n[k][0], normal[1] = n[k][1];
  return g[k];
}
