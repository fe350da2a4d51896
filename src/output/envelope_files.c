/* The files of a traced Posselt envelope (jaw_envelope_write, jawsim/envelope.h):
 * sagittal.csv, frontal.csv, envelope.svg and envelope.json, committed as one result set. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/atomic_file.h"
#include "jawsim/envelope.h"
#include "output/json.h"
#include "output/result_dir.h"
#include "output/svg.h"

enum { ENV_FILES = 4 };

static const char *const k_names[ENV_FILES] = {"sagittal.csv", "frontal.csv", "envelope.svg",
                                               "envelope.json"};
static const char *const k_corner_names[JAW_ENVELOPE_CORNER_COUNT] = {"A", "B", "C", "D"};

/* What the writers share. */
typedef struct env_out {
  jaw_envelope_def def;
  jaw_kin_def kin;
  jaw_envelope_summary sum;
  const char *model_path;
  jaw_envelope_point *pts[2]; /* sagittal, frontal */
  int n[2];
  /* per view and point: the incisal point on the kinematic upper border at the point's X, Y
   * and gamma (valid where top_ok) */
  double (*top[2])[3];
  unsigned char *top_ok[2];
  int limited[2]; /* points of the view that tooth contact holds */
} env_out;

/* ---------------------------------------------------------------- CSV */

static void put_num(FILE *f, double v) {
  if (isnan(v))
    fputs(",nan", f);
  else if (isinf(v))
    fputs(v > 0 ? ",inf" : ",-inf", f);
  else
    fprintf(f, ",%.17g", v);
}

static void write_csv(FILE *f, const env_out *o, int view) {
  fputs("segment,side,X_mm,Y_mm,Z_mm,alpha_deg,beta_deg,gamma_deg,incisal_x_mm,incisal_y_mm,"
        "incisal_z_mm,gap_mm,penetrating,tooth_limited\n",
        f);
  for (int i = 0; i < o->n[view]; ++i) {
    const jaw_envelope_point *p = &o->pts[view][i];
    fprintf(f, "%s,%d", jaw_envelope_segment_name(p->segment), p->side);
    const double v[10] = {p->q.X,     p->q.Y,      p->q.Z,      p->q.alpha,  p->q.beta,
                          p->q.gamma, p->ip_mm[0], p->ip_mm[1], p->ip_mm[2], p->gap_mm};
    for (int k = 0; k < 10; ++k)
      put_num(f, v[k]);
    fprintf(f, ",%d,%d\n", p->penetrating, p->tooth_limited);
  }
}

/* ---------------------------------------------------------------- JSON */

static void json_pose(jaw_json *j, const char *key, const jaw_kin_pose *q) {
  jaw_json_object_open(j, key);
  jaw_json_number(j, "X_mm", q->X);
  jaw_json_number(j, "Y_mm", q->Y);
  jaw_json_number(j, "Z_mm", q->Z);
  jaw_json_number(j, "alpha_deg", q->alpha);
  jaw_json_number(j, "beta_deg", q->beta);
  jaw_json_number(j, "gamma_deg", q->gamma);
  jaw_json_object_close(j);
}

static void json_vec(jaw_json *j, const char *key, const double v[3]) {
  jaw_json_array_open(j, key);
  for (int k = 0; k < 3; ++k)
    jaw_json_number(j, NULL, v[k]);
  jaw_json_array_close(j);
}

static void json_path(jaw_json *j, const char *key, const jaw_condylar_path_def *p, double x_hi) {
  static const char *const kinds[JAW_CONDYLAR_PATH_KIND_COUNT] = {"line", "cubic", "piecewise",
                                                                  "phantom"};
  jaw_json_object_open(j, key);
  jaw_json_string(j, "kind",
                  (int)p->kind >= 0 && p->kind < JAW_CONDYLAR_PATH_KIND_COUNT ? kinds[p->kind]
                                                                              : "?");
  jaw_json_string(j, "name", p->name);
  switch (p->kind) {
  case JAW_CONDYLAR_PATH_KIND_LINE: jaw_json_number(j, "angle_deg", p->angle_deg); break;
  case JAW_CONDYLAR_PATH_KIND_CUBIC:
    jaw_json_number(j, "a", p->a);
    jaw_json_number(j, "b", p->b);
    jaw_json_number(j, "c", p->c);
    jaw_json_number(j, "d", p->d);
    break;
  default:
    jaw_json_number(j, "alpha_deg", p->alpha_deg);
    jaw_json_number(j, "x_ats_mm", p->x_ats_mm);
    jaw_json_number(j, "x_atc_mm", p->x_atc_mm);
    jaw_json_number(j, "x_pp_mm", p->x_pp_mm);
  }
  jaw_json_number(j, "length_mm", jaw_condylar_path_length(p));
  jaw_json_number(j, "z_at_X_hi_mm", jaw_condylar_path_z(p, x_hi, NULL, NULL));
  jaw_json_object_close(j);
}

static void write_json(FILE *f, const env_out *o) {
  const jaw_envelope_summary *s = &o->sum;
  jaw_json j;
  jaw_json_begin(&j, f);
  jaw_json_object_open(&j, NULL);
  if (o->model_path)
    jaw_json_string(&j, "model", o->model_path);
  else
    jaw_json_number(&j, "model", NAN);
  jaw_json_string(&j, "upper_border", o->def.teeth ? "tooth contact" : "kinematic bounds");
  jaw_json_object_open(&j, "corners");
  for (int c = 0; c < JAW_ENVELOPE_CORNER_COUNT; ++c) {
    const jaw_envelope_point *p = &s->corner[c];
    jaw_json_object_open(&j, k_corner_names[c]);
    jaw_json_number(&j, "X_mm", p->q.X);
    jaw_json_number(&j, "beta_deg", p->q.beta);
    jaw_json_number(&j, "Z_mm", p->q.Z);
    json_vec(&j, "incisal_mm", p->ip_mm);
    jaw_json_number(&j, "gap_mm", p->gap_mm);
    jaw_json_int(&j, "tooth_limited", p->tooth_limited);
    jaw_json_object_close(&j);
  }
  jaw_json_object_close(&j);
  jaw_json_object_open(&j, "extents");
  jaw_json_number(&j, "max_opening_mm", s->max_opening_mm);
  jaw_json_number(&j, "max_opening_distance_mm", s->max_opening_distance_mm);
  jaw_json_number(&j, "max_protrusion_mm", s->max_protrusion_mm);
  jaw_json_number(&j, "laterotrusion_left_mm", s->laterotrusion_left_mm);
  jaw_json_number(&j, "laterotrusion_right_mm", s->laterotrusion_right_mm);
  jaw_json_object_close(&j);
  jaw_json_object_open(&j, "contact");
  jaw_json_number(&j, "min_gap_mm", s->min_gap_mm);
  jaw_json_int(&j, "penetrating_points", s->penetrating);
  jaw_json_int(&j, "tooth_limited_points", s->tooth_limited);
  jaw_json_int(&j, "queries", s->queries);
  jaw_json_object_close(&j);
  jaw_json_int(&j, "out_of_bounds_points", s->out_of_bounds);
  jaw_json_number(&j, "max_abs_alpha_deg", s->max_abs_alpha_deg);
  jaw_json_int(&j, "sagittal_points", s->num_sagittal);
  jaw_json_int(&j, "frontal_points", s->num_frontal);
  jaw_json_object_open(&j, "kinematics");
  json_vec(&j, "rest_incisal_mm", s->rest_ip_mm);
  json_vec(&j, "condyle_left_mm", o->kin.condyle_left_mm);
  json_vec(&j, "condyle_right_mm", o->kin.condyle_right_mm);
  json_path(&j, "path_left", &o->kin.path[0], o->def.hi.X);
  json_path(&j, "path_right", &o->kin.path[1], o->def.hi.X);
  json_pose(&j, "lo", &o->def.lo);
  json_pose(&j, "hi", &o->def.hi);
  jaw_json_number(&j, "hinge_deg", o->def.hinge_deg);
  jaw_json_object_close(&j);
  jaw_json_object_open(&j, "resolution");
  jaw_json_number(&j, "step_deg", o->def.step_deg);
  jaw_json_number(&j, "step_mm", o->def.step_mm);
  jaw_json_number(&j, "band_mm", o->def.band_mm);
  jaw_json_number(&j, "tol_deg", o->def.tol_deg);
  jaw_json_object_close(&j);
  jaw_json_object_close(&j);
  jaw_json_end(&j);
}

/* ---------------------------------------------------------------- SVG */

#define C_GRID "#e6e6e6"
#define C_FRAME "#444"
#define C_FILL "#eef4fb"

static const char *const k_seg_color[JAW_ENVELOPE_SEGMENT_COUNT] = {
    "#1b9e77", "#d95f02", "#7570b3", "#c2185b", "#c2185b", "#d95f02", "#7570b3"};
static const char *const k_seg_label[JAW_ENVELOPE_SEGMENT_COUNT] = {
    "A\xe2\x80\x93"
    "B hinge opening",
    "B\xe2\x80\x93"
    "C opening with translation",
    "C\xe2\x80\x93"
    "D closing at maximal protrusion",
    "D\xe2\x80\x93"
    "A upper border",
    "laterotrusion (upper border)",
    "opening at full laterotrusion",
    "maximal opening, to the midline"};

static void label(FILE *f, double x, double y, const char *anchor, int size, const char *weight,
                  const char *s) {
  fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"%s\" font-size=\"%d\"%s%s%s>", x, y, anchor,
          size, weight ? " font-weight=\"" : "", weight ? weight : "", weight ? "\"" : "");
  jaw_svg_put_text(f, s);
  fputs("</text>\n", f);
}

/* 1-2-5 step near range/target. */
static double nice_step(double range, double target) {
  double raw = range / target, mag = pow(10, floor(log10(raw))), fr = raw / mag;
  return (fr < 1.5 ? 1 : fr < 3.5 ? 2 : fr < 7.5 ? 5 : 10) * mag;
}

/* A panel: its box in px and its data window, mm. */
typedef struct env_panel {
  double L, T, W, H;
  double x0, x1, y0, y1, step;
  double bx[2], by[2]; /* data bounds */
} env_panel;

static double px(const env_panel *p, double x) {
  return p->L + (x - p->x0) / (p->x1 - p->x0) * p->W;
}
static double py(const env_panel *p, double y) {
  return p->T + (p->y1 - y) / (p->y1 - p->y0) * p->H;
}

static void bound(env_panel *p, double x, double y) {
  p->bx[0] = fmin(p->bx[0], x);
  p->bx[1] = fmax(p->bx[1], x);
  p->by[0] = fmin(p->by[0], y);
  p->by[1] = fmax(p->by[1], y);
}

/* Equal scale (mm per px) in both panels and both axes, each centred on its data. */
static void fit(env_panel *p, int np) {
  double scale = 0;
  for (int i = 0; i < np; ++i) {
    double pad = fmax(3, 0.1 * fmax(p[i].bx[1] - p[i].bx[0], p[i].by[1] - p[i].by[0]));
    scale = fmax(scale, (p[i].bx[1] - p[i].bx[0] + 2 * pad) / p[i].W);
    scale = fmax(scale, (p[i].by[1] - p[i].by[0] + 2 * pad) / p[i].H);
  }
  for (int i = 0; i < np; ++i) {
    double cx = 0.5 * (p[i].bx[0] + p[i].bx[1]), cy = 0.5 * (p[i].by[0] + p[i].by[1]);
    p[i].x0 = cx - 0.5 * scale * p[i].W;
    p[i].x1 = cx + 0.5 * scale * p[i].W;
    p[i].y0 = cy - 0.5 * scale * p[i].H;
    p[i].y1 = cy + 0.5 * scale * p[i].H;
    p[i].step = nice_step(scale * p[i].H, 7);
  }
}

static void axes(FILE *f, const env_panel *p, const char *title, const char *xlabel,
                 const char *ylabel) {
  char b[64];
  fprintf(f, "<g stroke=\"%s\" stroke-width=\"1\">\n", C_GRID);
  for (double v = ceil(p->x0 / p->step) * p->step; v <= p->x1; v += p->step)
    fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", px(p, v), p->T,
            px(p, v), p->T + p->H);
  for (double v = ceil(p->y0 / p->step) * p->step; v <= p->y1; v += p->step)
    fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", p->L, py(p, v),
            p->L + p->W, py(p, v));
  fprintf(f,
          "</g>\n<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
          "stroke=\"%s\"/>\n<g fill=\"#222\">\n",
          p->L, p->T, p->W, p->H, C_FRAME);
  for (double v = ceil(p->x0 / p->step) * p->step; v <= p->x1; v += p->step) {
    snprintf(b, sizeof b, "%.0f", fabs(v) < 1e-9 ? 0 : v);
    label(f, px(p, v), p->T + p->H + 17, "middle", 12, NULL, b);
  }
  for (double v = ceil(p->y0 / p->step) * p->step; v <= p->y1; v += p->step) {
    snprintf(b, sizeof b, "%.0f", fabs(v) < 1e-9 ? 0 : v);
    label(f, p->L - 7, py(p, v) + 4, "end", 12, NULL, b);
  }
  label(f, p->L + 0.5 * p->W, p->T + p->H + 38, "middle", 13, NULL, xlabel);
  fprintf(f,
          "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" font-size=\"13\" "
          "transform=\"rotate(-90 %.1f %.1f)\">",
          p->L - 42, p->T + 0.5 * p->H, p->L - 42, p->T + 0.5 * p->H);
  jaw_svg_put_text(f, ylabel);
  fputs("</text>\n", f);
  label(f, p->L + 0.5 * p->W, p->T - 10, "middle", 14, "bold", title);
  fputs("</g>\n", f);
}

/* The points of one view (horizontal coordinate hx of the incisal point) as a filled area
 * and as one polyline per segment run. */
static void draw_view(FILE *f, const env_panel *p, const jaw_envelope_point *pts, int n, int hx) {
  fprintf(f, "<polygon fill=\"%s\" stroke=\"none\" points=\"", C_FILL);
  for (int i = 0; i < n; ++i)
    fprintf(f, "%s%.2f,%.2f", i ? " " : "", px(p, pts[i].ip_mm[hx]), py(p, pts[i].ip_mm[2]));
  fputs("\"/>\n", f);
  for (int i = 0; i < n - 1;) {
    int k = i;
    while (k + 1 < n && pts[k + 1].segment == pts[i].segment && pts[k + 1].side == pts[i].side)
      ++k;
    int end = k + 1 < n ? k + 1 : k; /* joined to the next run's first point */
    fprintf(f,
            "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"2.4\" stroke-linejoin=\"round\" "
            "points=\"",
            k_seg_color[pts[i].segment]);
    for (int m = i; m <= end; ++m)
      fprintf(f, "%s%.2f,%.2f", m > i ? " " : "", px(p, pts[m].ip_mm[hx]), py(p, pts[m].ip_mm[2]));
    fputs("\"/>\n", f);
    i = k + 1;
  }
  /* where the teeth penetrate (a kinematic-only border over a model's teeth) */
  for (int i = 0; i < n - 1; ++i)
    if (pts[i].penetrating)
      fprintf(f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"1.6\" fill=\"#b00020\"/>\n",
              px(p, pts[i].ip_mm[hx]), py(p, pts[i].ip_mm[2]));
}

static void dot(FILE *f, double x, double y, double r, const char *fill) {
  fprintf(f,
          "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.1f\" fill=\"%s\" stroke=\"#222\" "
          "stroke-width=\"1.2\"/>\n",
          x, y, r, fill);
}

static void legend(FILE *f, double x, double y, const int *segs, int n, int top_line,
                   int penetrating) {
  for (int i = 0; i < n; ++i, y += 18) {
    fprintf(f,
            "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
            "stroke-width=\"2.4\"/>\n",
            x, y - 4, x + 22, y - 4, k_seg_color[segs[i]]);
    label(f, x + 28, y, "start", 12, NULL, k_seg_label[segs[i]]);
  }
  if (top_line) {
    fprintf(f,
            "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#777\" "
            "stroke-width=\"1.4\" stroke-dasharray=\"5 4\"/>\n",
            x, y - 4, x + 22, y - 4);
    label(f, x + 28, y, "start", 12, NULL, "kinematic upper border (no teeth)");
    y += 18;
  }
  if (penetrating) {
    fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"2.5\" fill=\"#b00020\"/>\n", x + 11, y - 4);
    label(f, x + 28, y, "start", 12, NULL, "teeth penetrate");
  }
}

static void write_svg(FILE *f, const env_out *o) {
  const double W = 1180, H = 760;
  const jaw_envelope_summary *s = &o->sum;
  env_panel p[2];
  memset(p, 0, sizeof(p));
  for (int i = 0; i < 2; ++i) {
    p[i].L = 80 + i * 580;
    p[i].T = 96;
    p[i].W = 500;
    p[i].H = 420;
    p[i].bx[0] = p[i].by[0] = INFINITY;
    p[i].bx[1] = p[i].by[1] = -INFINITY;
    for (int k = 0; k < o->n[i]; ++k)
      bound(&p[i], o->pts[i][k].ip_mm[i ? 1 : 0], o->pts[i][k].ip_mm[2]);
  }
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < o->n[i]; ++k)
      if (o->top_ok[i][k]) bound(&p[i], o->top[i][k][i ? 1 : 0], o->top[i][k][2]);
  fit(p, 2);
  fprintf(f,
          "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 "
          "0 %.0f %.0f\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n"
          "<title>Posselt envelope of the incisal point</title>\n"
          "<rect width=\"%.0f\" height=\"%.0f\" fill=\"#fff\"/>\n",
          W, H, W, H, W, H);
  label(f, 0.5 * W, 30, "middle", 19, "bold", "Posselt envelope of the incisal point");
  char b[1400];
  snprintf(b, sizeof b, "%s%s \xc2\xb7 condylar paths %s / %s \xc2\xb7 upper border: %s",
           o->model_path ? "model " : "kinematic model of Jehn 2021",
           o->model_path ? o->model_path : "",
           o->kin.path[0].name[0] ? o->kin.path[0].name : "custom",
           o->kin.path[1].name[0] ? o->kin.path[1].name : "custom",
           o->def.teeth ? "tooth contact" : "kinematic bounds only");
  fputs("<g fill=\"#444\">\n", f);
  label(f, 0.5 * W, 54, "middle", 13, NULL, b);
  fputs("</g>\n", f);
  axes(f, &p[0], "Sagittal view (x\xe2\x80\x93z)", "x, anterior (mm)", "z, superior (mm)");
  axes(f, &p[1], "Frontal view (y\xe2\x80\x93z)", "y, subject\xe2\x80\x99s left (mm)",
       "z, superior (mm)");
  for (int i = 0; i < 2; ++i) {
    fprintf(f,
            "<clipPath id=\"panel%d\"><rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" "
            "height=\"%.1f\"/></clipPath>\n<g clip-path=\"url(#panel%d)\">\n",
            i, p[i].L, p[i].T, p[i].W, p[i].H, i);
    if (o->limited[i]) /* the kinematic upper border where the teeth hold the mandible lower */
      for (int k = 0; k < o->n[i]; ++k) {
        if (!o->top_ok[i][k] || (k > 0 && o->top_ok[i][k - 1])) continue;
        fputs("<polyline fill=\"none\" stroke=\"#777\" stroke-width=\"1.4\" "
              "stroke-dasharray=\"5 4\" points=\"",
              f);
        for (int m = k; m < o->n[i] && o->top_ok[i][m]; ++m)
          fprintf(f, "%s%.2f,%.2f", m > k ? " " : "", px(&p[i], o->top[i][m][i ? 1 : 0]),
                  py(&p[i], o->top[i][m][2]));
        fputs("\"/>\n", f);
      }
    draw_view(f, &p[i], o->pts[i], o->n[i], i ? 1 : 0);
    fputs("</g>\n", f);
  }
  /* corners of the sagittal view, the rest and maximal opening of the frontal one, labelled
   * away from the middle of their envelope */
  for (int i = 0; i < 2; ++i) {
    double mx = 0, mz = 0;
    for (int k = 0; k < o->n[i] - 1; ++k) {
      mx += o->pts[i][k].ip_mm[i ? 1 : 0];
      mz += o->pts[i][k].ip_mm[2];
    }
    mx /= o->n[i] > 1 ? o->n[i] - 1 : 1;
    mz /= o->n[i] > 1 ? o->n[i] - 1 : 1;
    const jaw_envelope_point *marks[JAW_ENVELOPE_CORNER_COUNT];
    static const char *const front_names[2] = {"rest", "C"};
    int nm = i ? 2 : JAW_ENVELOPE_CORNER_COUNT;
    for (int c = 0; c < nm; ++c)
      marks[c] = i ? (c ? &s->corner[JAW_ENVELOPE_CORNER_C] : NULL) : &s->corner[c];
    for (int c = 0; c < nm; ++c) {
      double h = marks[c] ? marks[c]->ip_mm[i ? 1 : 0] : s->rest_ip_mm[1];
      double v = marks[c] ? marks[c]->ip_mm[2] : s->rest_ip_mm[2];
      double x = px(&p[i], h), y = py(&p[i], v);
      double dx = x - px(&p[i], mx), dy = y - py(&p[i], mz), r = hypot(dx, dy);
      if (!(r > 0)) dx = 0, dy = -1, r = 1;
      if (i) dx = 0, dy = dy < 0 ? -1 : 1, r = 1; /* the frontal marks lie on the midline */
      dot(f, x, y, 5, "#ffd54f");
      label(f, x + 15 * dx / r, y + 15 * dy / r + 5,
            fabs(dx / r) < 0.3 ? "middle"
            : dx < 0           ? "end"
                               : "start",
            15, "bold", i ? front_names[c] : k_corner_names[c]);
    }
  }
  /* the corners' numbers */
  fputs("<g fill=\"#222\">\n", f);
  for (int c = 0; c < JAW_ENVELOPE_CORNER_COUNT; ++c) {
    const jaw_envelope_point *q = &s->corner[c];
    snprintf(b, sizeof b,
             "%s: X %.2f mm, \xce\xb2 %.2f\xc2\xb0 \xe2\x86\x92 incisal point x %.2f, z %.2f mm",
             k_corner_names[c], q->q.X + 0.0, q->q.beta + 0.0, q->ip_mm[0], q->ip_mm[2]);
    label(f, p[c / 2].L + 10, p[0].T + p[0].H + 180 + 18 * (c % 2), "start", 12, NULL, b);
  }
  fputs("</g>\n", f);
  /* legends and the measured extents */
  int pen[2] = {0, 0};
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < o->n[i]; ++k)
      pen[i] |= o->pts[i][k].penetrating;
  static const int sag_segs[4] = {JAW_ENVELOPE_SEGMENT_HINGE, JAW_ENVELOPE_SEGMENT_OPENING,
                                  JAW_ENVELOPE_SEGMENT_ANTERIOR, JAW_ENVELOPE_SEGMENT_UPPER};
  static const int front_segs[3] = {JAW_ENVELOPE_SEGMENT_LATERAL,
                                    JAW_ENVELOPE_SEGMENT_LATERAL_OPENING,
                                    JAW_ENVELOPE_SEGMENT_RETURN};
  legend(f, p[0].L, p[0].T + p[0].H + 66, sag_segs, 4, o->limited[0] > 0, pen[0]);
  legend(f, p[1].L, p[1].T + p[1].H + 66, front_segs, 3, o->limited[1] > 0, pen[1]);
  snprintf(b, sizeof b,
           "maximal opening %.1f mm \xc2\xb7 protrusion %.1f mm \xc2\xb7 laterotrusion left %.1f "
           "mm, right %.1f mm (incisal point from its rest)",
           s->max_opening_mm, s->max_protrusion_mm, s->laterotrusion_left_mm,
           s->laterotrusion_right_mm);
  fputs("<g fill=\"#222\">\n", f);
  label(f, 0.5 * W, H - 14, "middle", 13, NULL, b);
  fputs("</g>\n</svg>\n", f);
}

/* ---------------------------------------------------------------- the set */

/* The kinematic upper border (beta on the line from the rest to D) at the X, Y and gamma of
 * each upper-border point of view i, into o->top[i]. */
static void kinematic_top(env_out *o, int i) {
  const jaw_envelope_def *d = &o->def;
  for (int k = 0; k < o->n[i]; ++k) {
    const jaw_envelope_point *pt = &o->pts[i][k];
    o->top_ok[i][k] = 0;
    if (pt->segment != JAW_ENVELOPE_SEGMENT_UPPER && pt->segment != JAW_ENVELOPE_SEGMENT_LATERAL)
      continue;
    jaw_kin_pose q = pt->q;
    q.beta = d->lo.beta * (q.X - d->lo.X) / (d->hi.X - d->lo.X);
    q.alpha = q.Z = 0;
    jaw_error e2;
    o->top_ok[i][k] = jaw_kin_forward(&o->kin, &q, o->top[i][k], &e2) == JAW_STATUS_OK;
    o->limited[i] += pt->tooth_limited;
  }
}

jaw_status jaw_envelope_write(const jaw_envelope *e, const char *dir, const char *model_path,
                              jaw_error *err) {
  if (!e || !dir)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "envelope: no envelope or directory");
  env_out o;
  memset(&o, 0, sizeof(o));
  jaw_envelope_get_def(e, &o.def);
  jaw_envelope_get_kin(e, &o.kin);
  jaw_envelope_get_summary(e, &o.sum);
  o.model_path = model_path;
  if (o.sum.num_sagittal == 0)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, dir, -1, -1, NULL, -1,
                         "envelope '%s': nothing traced", dir);
  o.n[0] = o.sum.num_sagittal;
  o.n[1] = o.sum.num_frontal;
  int ok = 1;
  for (int i = 0; i < 2; ++i) {
    size_t n = (size_t)(o.n[i] > 0 ? o.n[i] : 1);
    o.pts[i] = malloc(sizeof(jaw_envelope_point) * n);
    o.top[i] = malloc(sizeof(*o.top[i]) * n);
    o.top_ok[i] = malloc(n);
    ok &= o.pts[i] && o.top[i] && o.top_ok[i];
  }
  jaw_status st = JAW_STATUS_OK;
  if (!ok) st = jaw_error_set(err, JAW_STATUS_ERR_NOMEM, dir, -1, -1, NULL, -1, "out of memory");
  jaw_result_dir rd;
  memset(&rd, 0, sizeof(rd));
  jaw_atomic_file af[ENV_FILES];
  memset(af, 0, sizeof(af));
  if (st == JAW_STATUS_OK) {
    jaw_envelope_get_sagittal(e, o.pts[0], o.n[0]);
    jaw_envelope_get_frontal(e, o.pts[1], o.n[1]);
    kinematic_top(&o, 0);
    kinematic_top(&o, 1);
    st = jaw_result_dir_begin(&rd, dir, err);
  }
  for (int i = 0; i < ENV_FILES && st == JAW_STATUS_OK; ++i) {
    char path[JAW_ATOMIC_PATH_LEN];
    if ((size_t)snprintf(path, sizeof(path), "%s/%s", rd.stage, k_names[i]) >= sizeof(path)) {
      st = jaw_error_set(err, JAW_STATUS_ERR_INVALID, dir, -1, -1, NULL, -1,
                         "output directory '%s': path too long", dir);
      break;
    }
    if ((st = jaw_atomic_open(&af[i], path, err)) != JAW_STATUS_OK) break;
    switch (i) {
    case 0:
    case 1: write_csv(af[i].f, &o, i); break;
    case 2: write_svg(af[i].f, &o); break;
    default: write_json(af[i].f, &o);
    }
    st = jaw_atomic_commit(&af[i], err);
  }
  if (st == JAW_STATUS_OK) st = jaw_result_dir_commit(&rd, err);
  for (int i = 0; i < ENV_FILES; ++i)
    jaw_atomic_abort(&af[i]);
  jaw_result_dir_abort(&rd);
  for (int i = 0; i < 2; ++i) {
    free(o.pts[i]);
    free(o.top[i]);
    free(o.top_ok[i]);
  }
  return st;
}
