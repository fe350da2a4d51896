/* jaw_plot_results: read trace.csv and contacts.csv of a results directory
 * and write self-contained SVG plots (incisal_path.svg, forces.svg);
 * jaw_plot_compare: the sagittal paths of several runs in one SVG. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/vec.h"
#include "jawsim/output.h"
#include "output/svg.h"

/* Polylines with more points than this are decimated in pixel space. */
#define PLOT_MAX_POINTS 2000
#define PLOT_MAX_SERIES 8
#define PLOT_PATH_LEN 1200

/* ---------------------------------------------------------------- text */

/* Fixed-point decimal text of v with dec (0..6) decimals, independent of
 * the C locale. `minus` is the sign text for negative values. */
static void fmt_fixed(char *buf, size_t size, double v, int dec, const char *minus) {
  static const double p10[] = {1, 10, 100, 1e3, 1e4, 1e5, 1e6};
  if (dec < 0) dec = 0;
  if (dec > 6) dec = 6;
  double s = v * p10[dec];
  if (!isfinite(s) || fabs(s) > 9e15) {
    snprintf(buf, size, "%.6e", v);
    return;
  }
  long long q = llround(s);
  int neg = q < 0;
  unsigned long long a = (unsigned long long)(neg ? -q : q);
  unsigned long long div = (unsigned long long)p10[dec];
  if (dec > 0)
    snprintf(buf, size, "%s%llu.%0*llu", neg ? minus : "", a / div, dec, a % div);
  else
    snprintf(buf, size, "%s%llu", neg ? minus : "", a);
}

/* Write a pixel coordinate (2 decimals). */
static void put_px(FILE *f, double v) {
  char b[40];
  fmt_fixed(b, sizeof(b), v, 2, "-");
  fputs(b, f);
}

/* Approximate rendered width of UTF-8 text in px at a font size. */
static double text_width(const char *s, double size) {
  int n = 0;
  for (; *s; ++s)
    if (((unsigned char)*s & 0xC0) != 0x80) ++n;
  return 0.58 * size * n;
}

/* <text> element; anchor is "start", "middle" or "end"; rot in degrees. */
static void put_label(FILE *f, double x, double y, const char *anchor, double size, int bold,
                      double rot, const char *s) {
  fputs("<text x=\"", f);
  put_px(f, x);
  fputs("\" y=\"", f);
  put_px(f, y);
  fprintf(f, "\" text-anchor=\"%s\" font-size=\"%d\"%s", anchor, (int)size,
          bold ? " font-weight=\"bold\"" : "");
  if (rot != 0) {
    fprintf(f, " transform=\"rotate(%d ", (int)rot);
    put_px(f, x);
    fputc(' ', f);
    put_px(f, y);
    fputs(")\"", f);
  }
  fputc('>', f);
  jaw_svg_put_text(f, s);
  fputs("</text>\n", f);
}

/* ---------------------------------------------------------------- axes */

/* 1-2-5 step near range/target. */
static double nice_step(double range, double target) {
  if (!(range > 0)) return 1;
  double raw = range / target;
  double mag = pow(10, floor(log10(raw)));
  double fr = raw / mag;
  double m = fr < 1.5 ? 1 : fr < 3.5 ? 2 : fr < 7.5 ? 5 : 10;
  return m * mag;
}

/* Decimals needed to print multiples of step exactly. */
static int step_decimals(double step) {
  int d = (int)-floor(log10(step) + 1e-9);
  return d < 0 ? 0 : d > 6 ? 6 : d;
}

/* One data series: points (x[i], y[i]), drawn as a polyline. */
typedef struct plot_series {
  const char *label;
  const char *color;
  const char *dash; /* stroke-dasharray or NULL */
  const double *x, *y;
  long n;
  double width; /* stroke width, px; 0 = 1.8 */
} plot_series;

/* One panel: plot area in px, data window, ticks, labels, series. */
typedef struct plot_panel {
  double left, top, width, height;
  double x0, x1, y0, y1;
  double xstep, ystep;
  const char *title, *xlabel, *ylabel;
  int mark_start;  /* mark the first (dot) and last (square) point of each series */
  int mark_points; /* a dot at every point (few points: a sweep's runs) */
  int no_lines;    /* dots only (with mark_points): points in no order, a scatter plot */
  int nseries;
  plot_series s[PLOT_MAX_SERIES];
} plot_panel;

static double panel_px(const plot_panel *p, double x) {
  return p->left + (x - p->x0) / (p->x1 - p->x0) * p->width;
}
static double panel_py(const plot_panel *p, double y) {
  return p->top + (p->y1 - y) / (p->y1 - p->y0) * p->height;
}

/* Data bounds of all series of a panel. */
static void panel_bounds(const plot_panel *p, double b[4]) {
  b[0] = b[2] = INFINITY;
  b[1] = b[3] = -INFINITY;
  for (int k = 0; k < p->nseries; ++k)
    for (long i = 0; i < p->s[k].n; ++i) {
      double x = p->s[k].x[i], y = p->s[k].y[i];
      if (x < b[0]) b[0] = x;
      if (x > b[1]) b[1] = x;
      if (y < b[2]) b[2] = y;
      if (y > b[3]) b[3] = y;
    }
}

/* Window of a time-series panel: x = [t0, t1] snapped to ticks; y from
 * min(0, data) to the data maximum plus headroom, snapped to ticks. */
static void panel_fit_timeseries(plot_panel *p, double t0, double t1) {
  double b[4];
  panel_bounds(p, b);
  if (!(t1 > t0)) t1 = t0 + 1;
  p->xstep = nice_step(t1 - t0, 8);
  p->x0 = floor(t0 / p->xstep + 1e-9) * p->xstep;
  p->x1 = ceil(t1 / p->xstep - 1e-9) * p->xstep;
  double lo = b[2] < 0 ? b[2] : 0, hi = b[3] > 0 ? b[3] : 0;
  if (hi - lo < 1e-9) hi = lo + 1;
  if (hi > 0) hi += 0.04 * (hi - lo);
  if (b[2] < 0) lo -= 0.04 * (hi - lo);
  p->ystep = nice_step(hi - lo, 6);
  p->y0 = floor(lo / p->ystep + 1e-9) * p->ystep;
  p->y1 = ceil(hi / p->ystep - 1e-9) * p->ystep;
}

/* Windows of equal-scale panels (mm per px the same on both axes of all
 * panels), each centred on its data with a margin of 6 % of its extent, at least
 * min_pad (mm). */
static void panels_fit_equal(plot_panel *p, int np, double min_pad) {
  double scale = 0, c[8][2];
  for (int i = 0; i < np; ++i) {
    double b[4];
    panel_bounds(&p[i], b);
    double pad = 0.06 * fmax(b[1] - b[0], b[3] - b[2]);
    if (pad < min_pad) pad = min_pad;
    c[i][0] = 0.5 * (b[0] + b[1]);
    c[i][1] = 0.5 * (b[2] + b[3]);
    scale = fmax(scale, (b[1] - b[0] + 2 * pad) / p[i].width);
    scale = fmax(scale, (b[3] - b[2] + 2 * pad) / p[i].height);
  }
  /* a tick about every 70 px */
  double side = fmax(p[0].width, p[0].height);
  double step = nice_step(scale * side, side / 70);
  for (int i = 0; i < np; ++i) {
    p[i].x0 = c[i][0] - 0.5 * scale * p[i].width;
    p[i].x1 = c[i][0] + 0.5 * scale * p[i].width;
    p[i].y0 = c[i][1] - 0.5 * scale * p[i].height;
    p[i].y1 = c[i][1] + 0.5 * scale * p[i].height;
    p[i].xstep = p[i].ystep = step;
  }
}

/* Grid lines, frame, tick labels, axis titles and panel title. */
static void panel_axes(FILE *f, const plot_panel *p) {
  char b[64];
  double L = p->left, T = p->top, R = L + p->width, B = T + p->height;
  fputs("<g stroke=\"#e3e3e3\" stroke-width=\"1\">\n", f);
  int xd = step_decimals(p->xstep), yd = step_decimals(p->ystep);
  long i0 = (long)ceil(p->x0 / p->xstep - 1e-6), i1 = (long)floor(p->x1 / p->xstep + 1e-6);
  for (long i = i0; i <= i1; ++i) {
    double x = panel_px(p, (double)i * p->xstep);
    fputs("<line x1=\"", f);
    put_px(f, x);
    fputs("\" y1=\"", f);
    put_px(f, T);
    fputs("\" x2=\"", f);
    put_px(f, x);
    fputs("\" y2=\"", f);
    put_px(f, B);
    fputs("\"/>\n", f);
  }
  long j0 = (long)ceil(p->y0 / p->ystep - 1e-6), j1 = (long)floor(p->y1 / p->ystep + 1e-6);
  for (long j = j0; j <= j1; ++j) {
    double y = panel_py(p, (double)j * p->ystep);
    fputs("<line x1=\"", f);
    put_px(f, L);
    fputs("\" y1=\"", f);
    put_px(f, y);
    fputs("\" x2=\"", f);
    put_px(f, R);
    fputs("\" y2=\"", f);
    put_px(f, y);
    fputs("\"/>\n", f);
  }
  fputs("</g>\n<rect x=\"", f);
  put_px(f, L);
  fputs("\" y=\"", f);
  put_px(f, T);
  fputs("\" width=\"", f);
  put_px(f, p->width);
  fputs("\" height=\"", f);
  put_px(f, p->height);
  fputs("\" fill=\"none\" stroke=\"#444\" stroke-width=\"1\"/>\n", f);
  /* tick marks and labels */
  fputs("<g stroke=\"#444\" stroke-width=\"1\">\n", f);
  for (long i = i0; i <= i1; ++i) {
    double x = panel_px(p, (double)i * p->xstep);
    fputs("<line x1=\"", f);
    put_px(f, x);
    fputs("\" y1=\"", f);
    put_px(f, B);
    fputs("\" x2=\"", f);
    put_px(f, x);
    fputs("\" y2=\"", f);
    put_px(f, B + 5);
    fputs("\"/>\n", f);
  }
  for (long j = j0; j <= j1; ++j) {
    double y = panel_py(p, (double)j * p->ystep);
    fputs("<line x1=\"", f);
    put_px(f, L - 5);
    fputs("\" y1=\"", f);
    put_px(f, y);
    fputs("\" x2=\"", f);
    put_px(f, L);
    fputs("\" y2=\"", f);
    put_px(f, y);
    fputs("\"/>\n", f);
  }
  fputs("</g>\n<g fill=\"#222\">\n", f);
  for (long i = i0; i <= i1; ++i) {
    fmt_fixed(b, sizeof(b), (double)i * p->xstep, xd, "\xe2\x88\x92");
    put_label(f, panel_px(p, (double)i * p->xstep), B + 19, "middle", 12, 0, 0, b);
  }
  double ylab_w = 0;
  for (long j = j0; j <= j1; ++j) {
    fmt_fixed(b, sizeof(b), (double)j * p->ystep, yd, "\xe2\x88\x92");
    ylab_w = fmax(ylab_w, text_width(b, 12));
    put_label(f, L - 8, panel_py(p, (double)j * p->ystep) + 4, "end", 12, 0, 0, b);
  }
  put_label(f, L + 0.5 * p->width, B + 40, "middle", 13, 0, 0, p->xlabel);
  put_label(f, L - 16 - ylab_w, T + 0.5 * p->height, "middle", 13, 0, -90, p->ylabel);
  put_label(f, L + 0.5 * p->width, T - 10, "middle", 14, 1, 0, p->title);
  fputs("</g>\n", f);
}

/* Pixel points of a series; when there are more than PLOT_MAX_POINTS,
 * points closer than a tolerance to the last kept point are dropped
 * (tolerance doubling from 0.25 px until the count fits; first and last
 * points always kept). Returns the number of points in (px, py). */
static long series_pixels(const plot_panel *p, const plot_series *s, double *px, double *py) {
  for (long i = 0; i < s->n; ++i) {
    px[i] = panel_px(p, s->x[i]);
    py[i] = panel_py(p, s->y[i]);
  }
  long n = s->n;
  for (double tol = 0.25; n > PLOT_MAX_POINTS; tol *= 2) {
    long m = 1;
    for (long i = 1; i < n - 1; ++i) {
      double dx = px[i] - px[m - 1], dy = py[i] - py[m - 1];
      if (dx * dx + dy * dy >= tol * tol) {
        px[m] = px[i];
        py[m] = py[i];
        ++m;
      }
    }
    px[m] = px[n - 1];
    py[m] = py[n - 1];
    n = m + 1;
  }
  return n;
}

/* Series polylines (clipped to the plot area) and start markers. */
static jaw_status panel_series(FILE *f, const plot_panel *p, int clip_id) {
  long nmax = 1;
  for (int k = 0; k < p->nseries; ++k)
    if (p->s[k].n > nmax) nmax = p->s[k].n;
  double *px = malloc((size_t)nmax * 2 * sizeof(double));
  if (!px) return JAW_STATUS_ERR_NOMEM;
  double *py = px + nmax;
  fprintf(f, "<clipPath id=\"clip%d\"><rect x=\"", clip_id);
  put_px(f, p->left);
  fputs("\" y=\"", f);
  put_px(f, p->top);
  fputs("\" width=\"", f);
  put_px(f, p->width);
  fputs("\" height=\"", f);
  put_px(f, p->height);
  fprintf(f,
          "\"/></clipPath>\n<g clip-path=\"url(#clip%d)\" fill=\"none\" stroke-width=\"1.8\" "
          "stroke-linejoin=\"round\" stroke-linecap=\"round\">\n",
          clip_id);
  for (int k = 0; k < p->nseries && !p->no_lines; ++k) {
    const plot_series *s = &p->s[k];
    long n = series_pixels(p, s, px, py);
    fprintf(f, "<polyline stroke=\"%s\"", s->color);
    if (s->width > 0) {
      fputs(" stroke-width=\"", f);
      put_px(f, s->width);
      fputc('"', f);
    }
    if (s->dash) fprintf(f, " stroke-dasharray=\"%s\" stroke-linecap=\"butt\"", s->dash);
    fputs(" points=\"", f);
    for (long i = 0; i < n; ++i) {
      if (i > 0) fputc(i % 12 == 0 ? '\n' : ' ', f);
      put_px(f, px[i]);
      fputc(',', f);
      put_px(f, py[i]);
    }
    fputs("\"/>\n", f);
  }
  if (p->mark_points)
    for (int k = 0; k < p->nseries; ++k)
      for (long i = 0; i < p->s[k].n; ++i) {
        fputs("<circle cx=\"", f);
        put_px(f, panel_px(p, p->s[k].x[i]));
        fputs("\" cy=\"", f);
        put_px(f, panel_py(p, p->s[k].y[i]));
        fprintf(f, "\" r=\"4\" fill=\"%s\" stroke=\"#fff\" stroke-width=\"1\"/>\n", p->s[k].color);
      }
  if (p->mark_start)
    for (int k = 0; k < p->nseries; ++k) {
      if (p->s[k].n < 1) continue;
      fputs("<rect x=\"", f);
      put_px(f, panel_px(p, p->s[k].x[p->s[k].n - 1]) - 4);
      fputs("\" y=\"", f);
      put_px(f, panel_py(p, p->s[k].y[p->s[k].n - 1]) - 4);
      fprintf(f, "\" width=\"8\" height=\"8\" fill=\"#fff\" stroke=\"%s\" stroke-width=\"1.8\"/>\n",
              p->s[k].color);
    }
  if (p->mark_start)
    for (int k = 0; k < p->nseries; ++k) {
      if (p->s[k].n < 1) continue;
      fputs("<circle cx=\"", f);
      put_px(f, panel_px(p, p->s[k].x[0]));
      fputs("\" cy=\"", f);
      put_px(f, panel_py(p, p->s[k].y[0]));
      fprintf(f, "\" r=\"4.5\" fill=\"%s\" stroke=\"#fff\" stroke-width=\"1.2\"/>\n",
              p->s[k].color);
    }
  fputs("</g>\n", f);
  free(px);
  return JAW_STATUS_OK;
}

/* Legend size and the corner of the plot area where it covers the fewest
 * points (top right, top left, bottom right, bottom left on ties). Returns
 * the number of covered points. */
static long legend_place(const plot_panel *p, double *lx, double *ly, double *lw, double *lh) {
  const double fs = 12, row = 18, pad = 8, sample = 26;
  double w = 0;
  int rows = p->nseries + (p->mark_start ? 2 : 0);
  for (int k = 0; k < p->nseries; ++k)
    w = fmax(w, text_width(p->s[k].label, fs));
  if (p->mark_start) w = fmax(w, text_width("start", fs));
  w += 2 * pad + sample + 6;
  double h = rows * row + pad;
  double corner[4][2] = {{p->left + p->width - w - 8, p->top + 8},
                         {p->left + 8, p->top + 8},
                         {p->left + p->width - w - 8, p->top + p->height - h - 8},
                         {p->left + 8, p->top + p->height - h - 8}};
  long best = -1;
  int bi = 0;
  for (int c = 0; c < 4; ++c) {
    long cnt = 0;
    for (int k = 0; k < p->nseries; ++k)
      for (long i = 0; i < p->s[k].n; ++i) {
        double x = panel_px(p, p->s[k].x[i]), y = panel_py(p, p->s[k].y[i]);
        if (x >= corner[c][0] - 4 && x <= corner[c][0] + w + 4 && y >= corner[c][1] - 4 &&
            y <= corner[c][1] + h + 4)
          ++cnt;
      }
    if (best < 0 || cnt < best) {
      best = cnt;
      bi = c;
    }
  }
  *lx = corner[bi][0];
  *ly = corner[bi][1];
  *lw = w;
  *lh = h;
  return best;
}

/* Time-series panel: if the legend would cover data in every corner, raise
 * the top of the y window so that a strip above the data holds it. */
static void panel_room_for_legend(plot_panel *p) {
  double x, y, w, h, b[4];
  if (legend_place(p, &x, &y, &w, &h) == 0) return;
  panel_bounds(p, b);
  double f = (h + 20) / p->height;
  if (f > 0.5) return;
  double need = (b[3] - f * p->y0) / (1 - f);
  p->ystep = nice_step(need - p->y0, 6);
  p->y0 = floor(p->y0 / p->ystep + 1e-9) * p->ystep;
  p->y1 = ceil(need / p->ystep - 1e-9) * p->ystep;
}

/* Legend box: a line sample per series, then the start/end markers. */
static void panel_legend(FILE *f, const plot_panel *p) {
  const double fs = 12, row = 18, pad = 8, sample = 26;
  int rows = p->nseries + (p->mark_start ? 2 : 0);
  double x, y, w, h;
  legend_place(p, &x, &y, &w, &h);
  fputs("<g>\n<rect x=\"", f);
  put_px(f, x);
  fputs("\" y=\"", f);
  put_px(f, y);
  fputs("\" width=\"", f);
  put_px(f, w);
  fputs("\" height=\"", f);
  put_px(f, h);
  fputs("\" rx=\"3\" fill=\"#fff\" fill-opacity=\"0.9\" stroke=\"#bbb\"/>\n", f);
  for (int r = 0; r < rows; ++r) {
    double cy = y + pad + row * r + 0.5 * row - 4;
    double sx = x + pad;
    if (r < p->nseries) {
      const plot_series *s = &p->s[r];
      fputs("<line x1=\"", f);
      put_px(f, sx);
      fputs("\" y1=\"", f);
      put_px(f, cy);
      fputs("\" x2=\"", f);
      put_px(f, sx + sample);
      fputs("\" y2=\"", f);
      put_px(f, cy);
      fprintf(f, "\" stroke=\"%s\" stroke-width=\"", s->color);
      put_px(f, s->width > 0 ? fmin(s->width, 3.5) : 2.2);
      fputc('"', f);
      if (s->dash) fprintf(f, " stroke-dasharray=\"%s\"", s->dash);
      fputs("/>\n", f);
      put_label(f, sx + sample + 6, cy + 4, "start", fs, 0, 0, s->label);
    } else if (r == p->nseries) {
      fputs("<circle cx=\"", f);
      put_px(f, sx + 0.5 * sample);
      fputs("\" cy=\"", f);
      put_px(f, cy);
      fputs("\" r=\"4.5\" fill=\"#777\" stroke=\"#fff\" stroke-width=\"1.2\"/>\n", f);
      put_label(f, sx + sample + 6, cy + 4, "start", fs, 0, 0, "start");
    } else {
      fputs("<rect x=\"", f);
      put_px(f, sx + 0.5 * sample - 4);
      fputs("\" y=\"", f);
      put_px(f, cy - 4);
      fputs("\" width=\"8\" height=\"8\" fill=\"#fff\" stroke=\"#777\" stroke-width=\"1.8\"/>\n",
            f);
      put_label(f, sx + sample + 6, cy + 4, "start", fs, 0, 0, "end");
    }
  }
  fputs("</g>\n", f);
}

/* Whole SVG document: background, title, panels. */
static jaw_status svg_write(FILE *f, double width, double height, const char *title,
                            const plot_panel *p, int np) {
  fprintf(f,
          "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" "
          "viewBox=\"0 0 %d %d\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n",
          (int)width, (int)height, (int)width, (int)height);
  fputs("<title>", f);
  jaw_svg_put_text(f, title);
  fprintf(f, "</title>\n<rect width=\"%d\" height=\"%d\" fill=\"#fff\"/>\n", (int)width,
          (int)height);
  put_label(f, 0.5 * width, 28, "middle", 18, 1, 0, title);
  for (int i = 0; i < np; ++i) {
    panel_axes(f, &p[i]);
    if (panel_series(f, &p[i], i) != JAW_STATUS_OK) return JAW_STATUS_ERR_NOMEM;
    panel_legend(f, &p[i]);
  }
  fputs("</svg>\n", f);
  return JAW_STATUS_OK;
}

/* ---------------------------------------------------------------- plots */

static const char *const k_trace_cols[] = {"time_s",
                                           "incisal_x_mm",
                                           "incisal_y_mm",
                                           "incisal_z_mm",
                                           "condyle_left_x_mm",
                                           "condyle_left_y_mm",
                                           "condyle_left_z_mm",
                                           "condyle_right_x_mm",
                                           "condyle_right_y_mm",
                                           "condyle_right_z_mm",
                                           "opening_mm"};
/* TR_OPEN, the inter-incisal opening, is there when the model has an upper incisal point */
enum { TR_T, TR_IX, TR_IY, TR_IZ, TR_LX, TR_LY, TR_LZ, TR_RX, TR_RY, TR_RZ, TR_N, TR_OPEN = TR_N };

static const char *const k_contact_cols[] = {
    "time_s",         "tmj_left_fx_N",  "tmj_left_fy_N", "tmj_left_fz_N", "tmj_right_fx_N",
    "tmj_right_fy_N", "tmj_right_fz_N", "occlusal_fx_N", "occlusal_fy_N", "occlusal_fz_N"};
enum { CT_T, CT_LX, CT_LY, CT_LZ, CT_RX, CT_RY, CT_RZ, CT_OX, CT_OY, CT_OZ, CT_N };

#define C_INCISAL "#0072B2"
#define C_LEFT "#D55E00"
#define C_RIGHT "#009E73"
#define C_OPEN "#6A3D9A"

/* Column c of a table copied into a new array (NULL on no memory). */
static double *table_column(const jaw_csv_table *t, int c) {
  double *v = malloc((size_t)t->num_rows * sizeof(*v));
  if (v)
    for (long r = 0; r < t->num_rows; ++r)
      v[r] = jaw_csv_at(t, r, c);
  return v;
}

/* The 3-vector in columns c, c+1, c+2 of row r. */
static jaw_v3 table_v3(const jaw_csv_table *t, long r, int c) {
  return jaw_v3_make(jaw_csv_at(t, r, c), jaw_csv_at(t, r, c + 1), jaw_csv_at(t, r, c + 2));
}

/* Per-row magnitude of the 3-vector in columns c, c+1, c+2; *peak gets the max. */
static double *table_norm(const jaw_csv_table *t, int c, double *peak) {
  double *v = malloc((size_t)t->num_rows * sizeof(*v));
  *peak = 0;
  if (v)
    for (long r = 0; r < t->num_rows; ++r) {
      v[r] = jaw_v3_norm(table_v3(t, r, c));
      if (v[r] > *peak) *peak = v[r];
    }
  return v;
}

/* Two side-by-side panels (457 px wide, 80 px margins) of an SVG H px high, cleared. */
static void panels_side_by_side(plot_panel p[2], double H) {
  memset(p, 0, 2 * sizeof(*p));
  for (int i = 0; i < 2; ++i) {
    p[i].left = 80 + i * (457 + 80);
    p[i].top = 76;
    p[i].width = 457;
    p[i].height = H - 76 - 64;
  }
}

/* A grid of rows x cols panels in an SVG W x H px, cleared: 84 px left margin and column gap,
 * 76 px above each row (title), 64 px below (axis labels). */
static void panels_grid(plot_panel *p, int rows, int cols, double W, double H) {
  memset(p, 0, (size_t)(rows * cols) * sizeof(*p));
  double pw = (W - 84.0 * cols - 30) / cols, ph = (H - 20) / rows - 76 - 64;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      plot_panel *q = &p[r * cols + c];
      q->left = 84 + c * (pw + 84);
      q->top = 20 + r * (ph + 140) + 56;
      q->width = pw;
      q->height = ph;
    }
}

/* Panels of incisal_path.svg: the incisal point's and the condyles' displacements from their
 * start in the sagittal (x-z), frontal (y-z) and horizontal (x-y) planes, each row at its own
 * equal scale so that a clench's tenths of a millimetre are as readable as a 40 mm opening. */
static jaw_status plot_paths(FILE *f, const jaw_csv_table *tr) {
  enum { NCOL = 9 };
  double *col[NCOL];
  int ok = 1;
  for (int i = 0; i < NCOL; ++i) {
    ok &= (col[i] = table_column(tr, TR_IX + i)) != NULL;
    if (col[i]) /* displacement from the start */
      for (long r = tr->num_rows - 1; r >= 0; --r)
        col[i][r] -= col[i][0];
  }
  jaw_status st = JAW_STATUS_ERR_NOMEM;
  if (ok) {
    const double W = 1200, H = 900;
    plot_panel p[6];
    panels_grid(p, 2, 3, W, H);
    static const char *names[3] = {"incisal point", "left condyle", "right condyle"};
    static const char *colors[3] = {C_INCISAL, C_LEFT, C_RIGHT};
    static const char *dashes[3] = {NULL, NULL, "8 5"};
    /* a wide left and a narrow right condyle stay visible where they overlap */
    static const double widths[3] = {0, 4.2, 1.6};
    /* per view: the axes (0 x, 1 y, 2 z) across and up, titles and labels */
    static const int ax[3][2] = {{0, 2}, {1, 2}, {0, 1}};
    static const char *views[3] = {"sagittal (x\xe2\x80\x93z)", "frontal (y\xe2\x80\x93z)",
                                   "horizontal (x\xe2\x80\x93y)"};
    static const char *labels[3] = {"\xce\x94x, anterior (mm)",
                                    "\xce\x94y, subject\xe2\x80\x99s left (mm)",
                                    "\xce\x94z, superior (mm)"};
    char titles[6][96];
    for (int row = 0; row < 2; ++row)
      for (int v = 0; v < 3; ++v) {
        plot_panel *q = &p[3 * row + v];
        snprintf(titles[3 * row + v], sizeof(titles[0]), "%s, %s",
                 row == 0 ? "Incisal point" : "Condyles", views[v]);
        q->title = titles[3 * row + v];
        q->xlabel = labels[ax[v][0]];
        q->ylabel = labels[ax[v][1]];
        q->mark_start = 1;
        int k0 = row == 0 ? 0 : 1, k1 = row == 0 ? 1 : 3;
        for (int k = k0; k < k1; ++k) {
          plot_series *sr = &q->s[q->nseries++];
          sr->label = names[k];
          sr->color = colors[k];
          sr->dash = dashes[k];
          sr->width = widths[k];
          sr->x = col[3 * k + ax[v][0]];
          sr->y = col[3 * k + ax[v][1]];
          sr->n = tr->num_rows;
        }
      }
    /* each row at one scale, margins down to 0.01 mm */
    panels_fit_equal(p, 3, 0.01);
    panels_fit_equal(p + 3, 3, 0.01);
    st = svg_write(f, W, H, "Incisal point and condyle paths (displacement from the start)", p, 6);
  }
  for (int i = 0; i < NCOL; ++i)
    free(col[i]);
  return st;
}

/* Column index of `name` in a table read with all its columns, or -1. */
static int table_find(const jaw_csv_table *t, const char *name) {
  for (int c = 0; c < t->num_columns; ++c)
    if (!strcmp(t->names[c], name)) return c;
  return -1;
}

/* Colours of ranked series (teeth, muscles): the Okabe-Ito palette, then greys. */
static const char *const k_rank_colors[PLOT_MAX_SERIES] = {
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#999999"};

/* Up to `max` series of force magnitudes from a table, the largest peaks first: every column
 * named <prefix><name><suffix>, a scalar (vec 0) or the x of a 3-vector whose y and z follow
 * it (vec 1). Those past the `max - 1` largest are summed into one series "others" when there
 * are more than `max`. The arrays go to `data` (freed by the caller, NULL on no memory);
 * returns the number of series, -1 on no memory. */
typedef struct ranked {
  double peak;
  int col;
  char name[64];
} ranked;

static int cmp_ranked(const void *a, const void *b) {
  const ranked *x = a, *y = b;
  if (x->peak != y->peak) return x->peak < y->peak ? 1 : -1;
  return x->col - y->col; /* ties in column order: the same plot every time */
}

static int ranked_series(const jaw_csv_table *t, const char *prefix, const char *suffix, int vec,
                         int max, plot_panel *q, double **data, char (*labels)[96],
                         const char *unit) {
  int n = 0;
  ranked *rk = calloc((size_t)t->num_columns + 1, sizeof(*rk));
  if (!rk) return -1;
  size_t lp = strlen(prefix), ls = strlen(suffix);
  for (int c = 1; c < t->num_columns; ++c) {
    const char *nm = t->names[c];
    size_t l = strlen(nm);
    if (l <= lp + ls || strncmp(nm, prefix, lp)) continue;
    const char *end = nm + l - ls;
    if (strcmp(end, suffix) || (vec && c + 2 >= t->num_columns)) continue;
    ranked *r = &rk[n++];
    r->col = c;
    snprintf(r->name, sizeof(r->name), "%.*s", (int)(end - nm - lp), nm + lp);
    for (long i = 0; i < t->num_rows; ++i) {
      double v = vec ? jaw_v3_norm(table_v3(t, i, c)) : fabs(jaw_csv_at(t, i, c));
      if (v > r->peak) r->peak = v;
    }
  }
  qsort(rk, (size_t)n, sizeof(*rk), cmp_ranked);
  int shown = n <= max ? n : max - 1;
  for (int k = 0; k < shown + (n > shown ? 1 : 0); ++k) {
    double *v = calloc((size_t)t->num_rows, sizeof(double));
    if (!v) {
      free(rk);
      return -1;
    }
    data[k] = v;
    double peak = 0;
    for (int j = k; j < (k < shown ? k + 1 : n); ++j)
      for (long i = 0; i < t->num_rows; ++i)
        v[i] += vec ? jaw_v3_norm(table_v3(t, i, rk[j].col)) : fabs(jaw_csv_at(t, i, rk[j].col));
    for (long i = 0; i < t->num_rows; ++i)
      peak = fmax(peak, v[i]);
    char num[48];
    fmt_fixed(num, sizeof(num), peak, 1, "-");
    if (k < shown)
      snprintf(labels[k], 96, "%s (peak %s %s)", rk[k].name, num, unit);
    else
      snprintf(labels[k], 96, "%d others (peak of the sum %s %s)", n - shown, num, unit);
    q->s[q->nseries++] = (plot_series){
        labels[k], k_rank_colors[k % PLOT_MAX_SERIES], k % 2 ? "8 5" : NULL, NULL, v, t->num_rows,
        0};
  }
  free(rk);
  return q->nseries;
}

/* Panels of forces.svg: joint and occlusal force magnitudes, the opening, the per-tooth
 * (contact region) forces, and the food bolus, probe and external load forces (or, in a
 * run without them, the largest muscle forces) against time. */
static jaw_status plot_forces(FILE *f, const jaw_csv_table *tr, const jaw_csv_table *ct,
                              const jaw_csv_table *mu) {
  double pl, pr, po, pmax = 0;
  int cl = table_find(ct, "tmj_left_fx_N"), cr = table_find(ct, "tmj_right_fx_N");
  int co = table_find(ct, "occlusal_fx_N");
  if (cl < 0 || cr < 0 || co < 0) return JAW_STATUS_ERR_FORMAT;
  double *tc = table_column(ct, 0), *tt = table_column(tr, TR_T);
  double *tm = mu ? table_column(mu, 0) : NULL;
  double *fl = table_norm(ct, cl, &pl), *fr = table_norm(ct, cr, &pr);
  double *fo = table_norm(ct, co, &po);
  double *open = malloc((size_t)tr->num_rows * sizeof(*open));
  double *series[2][PLOT_MAX_SERIES] = {{NULL}};
  char slab[2][PLOT_MAX_SERIES][96];
  jaw_status st = JAW_STATUS_ERR_NOMEM;
  /* the inter-incisal opening, or without an upper incisal point the incisal point's
   * displacement from its start */
  const int inter = tr->num_columns > TR_OPEN;
  if (tc && tt && fl && fr && fo && open && (!mu || tm)) {
    for (long r = 0; r < tr->num_rows; ++r) {
      open[r] = inter ? jaw_csv_at(tr, r, TR_OPEN)
                      : jaw_v3_dist(table_v3(tr, r, TR_IX), table_v3(tr, 0, TR_IX));
      if (open[r] > pmax) pmax = open[r];
    }
    double t0 = fmin(tc[0], tt[0]), t1 = fmax(tc[0], tt[0]);
    for (long r = 0; r < ct->num_rows; ++r)
      t0 = fmin(t0, tc[r]), t1 = fmax(t1, tc[r]);
    for (long r = 0; r < tr->num_rows; ++r)
      t0 = fmin(t0, tt[r]), t1 = fmax(t1, tt[r]);
    char lab[4][96], num[48];
    fmt_fixed(num, sizeof(num), pl, 1, "-");
    snprintf(lab[0], sizeof(lab[0]), "TMJ left (peak %s N)", num);
    fmt_fixed(num, sizeof(num), pr, 1, "-");
    snprintf(lab[1], sizeof(lab[1]), "TMJ right (peak %s N)", num);
    fmt_fixed(num, sizeof(num), po, 1, "-");
    snprintf(lab[2], sizeof(lab[2]), "occlusal (peak %s N)", num);
    fmt_fixed(num, sizeof(num), pmax, pmax < 1 ? 3 : 1, "-");
    snprintf(lab[3], sizeof(lab[3]), "%s (max %s mm)",
             inter ? "inter-incisal opening" : "incisal displacement", num);
    const double W = 1200, H = 1000;
    plot_panel p[4];
    panels_grid(p, 2, 2, W, H);
    for (int i = 0; i < 4; ++i)
      p[i].xlabel = "time (s)";
    p[0].title = "Contact force magnitudes";
    p[0].ylabel = "force (N)";
    p[0].nseries = 3;
    p[0].s[0] = (plot_series){lab[0], C_LEFT, NULL, tc, fl, ct->num_rows, 3.6};
    p[0].s[1] = (plot_series){lab[1], C_RIGHT, "8 5", tc, fr, ct->num_rows, 1.5};
    p[0].s[2] = (plot_series){lab[2], C_INCISAL, NULL, tc, fo, ct->num_rows, 0};
    p[1].title = inter ? "Inter-incisal opening (sagittal)"
                       : "Incisal point displacement (distance from start)";
    p[1].ylabel = inter ? "opening (mm)" : "displacement (mm)";
    p[1].nseries = 1;
    p[1].s[0] = (plot_series){lab[3], C_OPEN, NULL, tt, open, tr->num_rows, 0};
    /* per tooth: the contact regions, the largest first */
    p[2].title = "Per-tooth (contact region) force magnitudes";
    p[2].ylabel = "force (N)";
    int ok = ranked_series(ct, "region_", "_fx_N", 1, PLOT_MAX_SERIES, &p[2], series[0], slab[0],
                           "N") >= 0;
    for (int k = 0; k < p[2].nseries; ++k)
      p[2].s[k].x = tc;
    /* boluses (<name>_fx_N), probes and loads (load_<name>_fx_N): every 3-vector column
     * group that is none of the above */
    p[3].ylabel = "force (N)";
    int nextra = 0;
    for (int c = 1; ok && c + 2 < ct->num_columns; ++c) {
      const char *nm = ct->names[c];
      size_t l = strlen(nm);
      if (l < 6 || strcmp(nm + l - 5, "_fx_N") || !strncmp(nm, "region_", 7) ||
          !strncmp(nm, "tmj_", 4) || !strncmp(nm, "occlusal_", 9) || !strncmp(nm, "other_", 6) ||
          !strncmp(nm, "residual_", 9) || nextra >= PLOT_MAX_SERIES)
        continue;
      double peak;
      double *v = table_norm(ct, c, &peak);
      if (!v) {
        ok = 0;
        break;
      }
      series[1][nextra] = v;
      fmt_fixed(num, sizeof(num), peak, 1, "-");
      snprintf(slab[1][nextra], 96, "%.*s (peak %s N)", (int)(l - 5), nm, num);
      p[3].s[p[3].nseries++] = (plot_series){slab[1][nextra],
                                             k_rank_colors[nextra],
                                             nextra % 2 ? "8 5" : NULL,
                                             tc,
                                             v,
                                             ct->num_rows,
                                             0};
      nextra++;
    }
    if (ok && nextra > 0) {
      p[3].title = "Food bolus, probe and external load forces";
    } else if (ok && mu) {
      p[3].title = "Muscle forces (the largest)";
      ok = ranked_series(mu, "", "_force_N", 0, 6, &p[3], series[1], slab[1], "N") >= 0;
      for (int k = 0; k < p[3].nseries; ++k)
        p[3].s[k].x = tm;
    } else {
      p[3].title = "No bolus, probe, load or muscle forces";
    }
    for (int i = 0; ok && i < 4; ++i) {
      panel_fit_timeseries(&p[i], t0, t1);
      panel_room_for_legend(&p[i]);
    }
    if (ok)
      st = svg_write(f, W, H,
                     inter ? "Joint, occlusal, per-tooth and other forces, inter-incisal opening"
                           : "Joint, occlusal, per-tooth and other forces, incisal displacement",
                     p, 4);
  }
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < PLOT_MAX_SERIES; ++k)
      free(series[j][k]);
  free(tc);
  free(tt);
  free(tm);
  free(fl);
  free(fr);
  free(fo);
  free(open);
  return st;
}

/* ---------------------------------------------------------------- entry */

/* Largest magnitude plotted (mm, N, s): beyond it a value is no result of a run and the
 * axes' arithmetic would overflow. */
#define PLOT_MAX_ABS 1e12

/* Every value of table t (read from path) within PLOT_MAX_ABS; else an error at its line and
 * column. */
static jaw_status plot_check_values(const char *path, const jaw_csv_table *t, jaw_error *err) {
  for (int r = 0; r < t->num_rows; ++r)
    for (int c = 0; c < t->num_columns; ++c) {
      double v = jaw_csv_at(t, r, c);
      if (!(fabs(v) <= PLOT_MAX_ABS))
        return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, t->row_line[r], t->field[c],
                             t->names[c], -1,
                             "plot: '%s' line %d, column %d ('%s'): %g is beyond the largest "
                             "value plotted (%g); not a result of a run",
                             path, t->row_line[r], t->field[c], t->names[c], v, PLOT_MAX_ABS);
    }
  return JAW_STATUS_OK;
}

jaw_status jaw_plot_results(const char *dir, jaw_error *err) {
  if (!dir || !dir[0])
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "plot: no results directory");
  char in_trace[PLOT_PATH_LEN], in_contacts[PLOT_PATH_LEN], out[PLOT_PATH_LEN];
  static const char *names[2] = {"incisal_path.svg", "forces.svg"};
  int n = snprintf(in_trace, sizeof(in_trace), "%s/trace.csv", dir);
  if (n < 0 || n >= (int)sizeof(in_trace) - 32)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, dir, -1, -1, NULL, -1,
                         "plot: directory path too long");
  snprintf(in_contacts, sizeof(in_contacts), "%s/contacts.csv", dir);
  jaw_csv_table tr, ct;
  /* with the opening column when the trace has one */
  jaw_error e1;
  jaw_status st = jaw_csv_read(in_trace, k_trace_cols, TR_N + 1, &tr, &e1);
  if (st == JAW_STATUS_ERR_FORMAT && e1.column < 0 && !strcmp(e1.key, "opening_mm"))
    st = jaw_csv_read(in_trace, k_trace_cols, TR_N, &tr, err);
  else if (st != JAW_STATUS_OK && err)
    *err = e1;
  if (st != JAW_STATUS_OK) return st;
  if ((st = plot_check_values(in_trace, &tr, err)) != JAW_STATUS_OK) {
    jaw_csv_free(&tr);
    return st;
  }
  st = jaw_csv_read(in_contacts, k_contact_cols, CT_N, &ct, err); /* the columns needed */
  if (st == JAW_STATUS_OK) {
    jaw_csv_free(&ct);
    st = jaw_csv_read(in_contacts, NULL, 0, &ct, err);
  }
  if (st == JAW_STATUS_OK && (st = plot_check_values(in_contacts, &ct, err)) != JAW_STATUS_OK)
    jaw_csv_free(&ct);
  if (st != JAW_STATUS_OK) {
    jaw_csv_free(&tr);
    return st;
  }
  /* muscles.csv, when there is one: the muscle forces of a run without boluses or probes */
  char in_muscles[PLOT_PATH_LEN];
  snprintf(in_muscles, sizeof(in_muscles), "%s/muscles.csv", dir);
  jaw_csv_table mt;
  jaw_error e2;
  int have_mu = jaw_csv_read(in_muscles, NULL, 0, &mt, &e2) == JAW_STATUS_OK;
  if (have_mu && plot_check_values(in_muscles, &mt, &e2) != JAW_STATUS_OK) {
    jaw_csv_free(&mt);
    have_mu = 0;
  }
  /* both plots are written before either is renamed into place */
  jaw_atomic_file af[2];
  memset(af, 0, sizeof(af));
  for (int i = 0; i < 2 && st == JAW_STATUS_OK; ++i) {
    snprintf(out, sizeof(out), "%s/%s", dir, names[i]);
    if ((st = jaw_atomic_open(&af[i], out, err)) != JAW_STATUS_OK) break;
    st = i == 0 ? plot_paths(af[i].f, &tr) : plot_forces(af[i].f, &tr, &ct, have_mu ? &mt : NULL);
    if (st != JAW_STATUS_OK) jaw_error_set(err, st, out, -1, -1, NULL, -1, "plot: out of memory");
    if (st == JAW_STATUS_OK) st = jaw_atomic_close(&af[i], err);
  }
  for (int i = 0; i < 2 && st == JAW_STATUS_OK; ++i)
    st = jaw_atomic_commit(&af[i], err);
  if (st != JAW_STATUS_OK)
    for (int i = 0; i < 2; ++i)
      jaw_atomic_abort(&af[i]);
  jaw_csv_free(&tr);
  jaw_csv_free(&ct);
  if (have_mu) jaw_csv_free(&mt);
  return st;
}

/* ---------------------------------------------------------------- comparison */

#if JAW_PLOT_MAX_COMPARE > PLOT_MAX_SERIES
#error "a comparison panel holds one series per run"
#endif

/* Series colours of compared runs. */
static const char *const k_compare_colors[JAW_PLOT_MAX_COMPARE] = {C_LEFT, C_INCISAL, C_RIGHT,
                                                                   C_OPEN};

/* Panels of a comparison: incisal and left-condyle sagittal paths of every run. */
static jaw_status plot_compare(FILE *f, int n, const jaw_csv_table *tr, const char *const *labels,
                               const char *title) {
  double *col[JAW_PLOT_MAX_COMPARE][4];
  int ok = 1;
  static const int cols[4] = {TR_IX, TR_IZ, TR_LX, TR_LZ};
  for (int r = 0; r < n; ++r)
    for (int k = 0; k < 4; ++k)
      ok &= (col[r][k] = table_column(&tr[r], cols[k])) != NULL;
  jaw_status st = JAW_STATUS_ERR_NOMEM;
  if (ok) {
    const double W = 1100, H = 560;
    plot_panel p[2];
    panels_side_by_side(p, H);
    for (int i = 0; i < 2; ++i) {
      p[i].mark_start = 1;
      p[i].nseries = n;
      p[i].xlabel = "x, anterior (mm)";
      p[i].ylabel = "z, superior (mm)";
      for (int r = 0; r < n; ++r)
        p[i].s[r] = (plot_series){labels[r],
                                  k_compare_colors[r],
                                  r % 2 ? "8 5" : NULL,
                                  col[r][2 * i],
                                  col[r][2 * i + 1],
                                  tr[r].num_rows,
                                  0};
    }
    p[0].title = "Incisal point, sagittal (x\xe2\x80\x93z)";
    p[1].title = "Left condyle, sagittal (x\xe2\x80\x93z)";
    panels_fit_equal(p, 2, 1.0);
    st = svg_write(f, W, H, title ? title : "Sagittal paths of the compared runs", p, 2);
  }
  for (int r = 0; r < n; ++r)
    for (int k = 0; k < 4; ++k)
      free(col[r][k]);
  return st;
}

jaw_status jaw_plot_compare(const char *svg_path, int n, const char *const *dirs,
                            const char *const *labels, const char *title, jaw_error *err) {
  if (!svg_path || !dirs || n < 1 || n > JAW_PLOT_MAX_COMPARE)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "plot compare: 1..%d results directories and an output file",
                         JAW_PLOT_MAX_COMPARE);
  if (strlen(svg_path) >= JAW_ATOMIC_PATH_LEN - 32)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, svg_path, -1, -1, NULL, -1,
                         "plot: output path too long");
  jaw_csv_table tr[JAW_PLOT_MAX_COMPARE];
  const char *lab[JAW_PLOT_MAX_COMPARE];
  jaw_status st = JAW_STATUS_OK;
  int nread = 0;
  for (int r = 0; r < n && st == JAW_STATUS_OK; ++r) {
    char in[PLOT_PATH_LEN];
    snprintf(in, sizeof(in), "%s/trace.csv", dirs[r]);
    st = jaw_csv_read(in, k_trace_cols, TR_N, &tr[r], err);
    if (st == JAW_STATUS_OK) nread++;
    if (st == JAW_STATUS_OK) st = plot_check_values(in, &tr[r], err);
    lab[r] = labels && labels[r] ? labels[r] : dirs[r];
  }
  jaw_atomic_file af;
  if (st == JAW_STATUS_OK && (st = jaw_atomic_open(&af, svg_path, err)) == JAW_STATUS_OK) {
    st = plot_compare(af.f, n, tr, lab, title);
    if (st != JAW_STATUS_OK) {
      jaw_error_set(err, st, svg_path, -1, -1, NULL, -1, "plot: out of memory");
      jaw_atomic_abort(&af);
    } else {
      st = jaw_atomic_commit(&af, err);
    }
  }
  for (int r = 0; r < nread; ++r)
    jaw_csv_free(&tr[r]);
  return st;
}

/* ---------------------------------------------------------------- sweeps */

/* svg_write into `path`, atomically. */
static jaw_status svg_file(const char *path, double W, double H, const char *title,
                           const plot_panel *p, int np, jaw_error *err) {
  jaw_atomic_file af;
  jaw_status st = jaw_atomic_open(&af, path, err);
  if (st != JAW_STATUS_OK) return st;
  st = svg_write(af.f, W, H, title, p, np);
  if (st != JAW_STATUS_OK) {
    jaw_error_set(err, st, path, -1, -1, NULL, -1, "plot: out of memory");
    jaw_atomic_abort(&af);
    return st;
  }
  return jaw_atomic_commit(&af, err);
}

jaw_status jaw_plot_sweep(const char *svg_path, const char *target, int n, const double *factors,
                          const jaw_run_summary *s, jaw_error *err) {
  if (!svg_path || !target || !factors || !s || n < 1)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "plot sweep: a path, a target and at least one run");
  double *v = calloc((size_t)n * 8, sizeof(double));
  if (!v)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, svg_path, -1, -1, NULL, -1,
                         "plot: out of memory");
  double *open = v, *disp = v + n, *cfw = v + 2 * n, *lat = v + 3 * n;
  double *tl = v + 4 * n, *tr = v + 5 * n, *occ = v + 6 * n, *oth = v + 7 * n;
  int have_open = 1;
  for (int k = 0; k < n; ++k) {
    have_open &= isfinite(s[k].max_opening_mm);
    open[k] = s[k].max_opening_mm;
    disp[k] = s[k].max_incisal_displacement_mm;
    cfw[k] = s[k].max_condyle_forward_mm;
    lat[k] = s[k].max_lateral_mm;
    tl[k] = s[k].peak_tmj_force_left_N;
    tr[k] = s[k].peak_tmj_force_right_N;
    occ[k] = s[k].peak_occlusal_force_N;
    oth[k] = s[k].peak_other_force_N;
  }
  double x0 = factors[0], x1 = factors[0];
  for (int k = 0; k < n; ++k)
    x0 = fmin(x0, factors[k]), x1 = fmax(x1, factors[k]);
  char xlabel[96], title[160];
  snprintf(xlabel, sizeof(xlabel), "strength factor of %s", target);
  snprintf(title, sizeof(title), "Strength sweep of %s: %d runs", target, n);
  const double W = 1300, H = 520;
  plot_panel p[3];
  panels_grid(p, 1, 3, W, H);
  for (int i = 0; i < 3; ++i) {
    p[i].xlabel = xlabel;
    p[i].mark_points = 1;
  }
  p[0].title = "Opening";
  p[0].ylabel = "mm";
  if (have_open)
    p[0].s[p[0].nseries++] =
        (plot_series){"largest inter-incisal opening", C_OPEN, NULL, factors, open, n, 0};
  p[0].s[p[0].nseries++] =
      (plot_series){"largest incisal displacement", C_INCISAL, "8 5", factors, disp, n, 0};
  p[1].title = "Condyles and lateral excursion";
  p[1].ylabel = "mm";
  p[1].s[p[1].nseries++] =
      (plot_series){"largest forward condyle travel", C_LEFT, NULL, factors, cfw, n, 0};
  p[1].s[p[1].nseries++] =
      (plot_series){"largest lateral excursion", C_RIGHT, "8 5", factors, lat, n, 0};
  p[2].title = "Peak forces";
  p[2].ylabel = "N";
  p[2].s[p[2].nseries++] = (plot_series){"TMJ left", C_LEFT, NULL, factors, tl, n, 3.6};
  p[2].s[p[2].nseries++] = (plot_series){"TMJ right", C_RIGHT, "8 5", factors, tr, n, 1.5};
  p[2].s[p[2].nseries++] = (plot_series){"occlusal", C_INCISAL, NULL, factors, occ, n, 0};
  p[2].s[p[2].nseries++] = (plot_series){"other pairs (probes)", C_OPEN, "3 3", factors, oth, n, 0};
  for (int i = 0; i < 3; ++i) {
    panel_fit_timeseries(&p[i], x0, x1 > x0 ? x1 : x0 + 1);
    panel_room_for_legend(&p[i]);
  }
  jaw_status st = svg_file(svg_path, W, H, title, p, 3, err);
  free(v);
  return st;
}

/* ---------------------------------------------------------------- optimisation */

jaw_status jaw_plot_history(const char *svg_path, const char *title, int n, const double *f,
                            jaw_error *err) {
  if (!svg_path || !f || n < 1)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "plot history: a path and at least one evaluation");
  double *v = malloc((size_t)n * 4 * sizeof(double));
  if (!v)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, svg_path, -1, -1, NULL, -1,
                         "plot: out of memory");
  double *x = v, *y = v + n, *bx = v + 2 * n, *by = v + 3 * n;
  long m = 0, mb = 0;
  double best = INFINITY, best_f = INFINITY;
  for (int i = 0; i < n; ++i) {
    if (!(f[i] < 1e29) || !(f[i] >= 0)) continue; /* failed runs are not drawn */
    best_f = fmin(best_f, f[i]);
    /* log10 of the objective, floored at 1e-12 so that an exact fit stays on the plot */
    double l = log10(fmax(f[i], 1e-12));
    x[m] = i + 1;
    y[m++] = l;
    if (l < best) best = l;
    bx[mb] = i + 1;
    by[mb++] = best;
  }
  const double W = 1000, H = 520;
  plot_panel p[1];
  panels_grid(p, 1, 1, W, H);
  p[0].title = "Objective against evaluation (log10; failed runs left out)";
  p[0].xlabel = "evaluation";
  p[0].ylabel = "log10 objective";
  p[0].mark_points = 1;
  char lab[64];
  if (mb)
    snprintf(lab, sizeof(lab), "best so far (%.3g)", best_f);
  else
    snprintf(lab, sizeof(lab), "best so far (every run failed)");
  p[0].s[p[0].nseries++] = (plot_series){"each evaluation", C_INCISAL, NULL, x, y, m, 1.0};
  p[0].s[p[0].nseries++] = (plot_series){lab, C_LEFT, NULL, bx, by, mb, 3.0};
  panel_fit_timeseries(&p[0], 1, n > 1 ? n : 2);
  panel_room_for_legend(&p[0]);
  jaw_status st = svg_file(svg_path, W, H, title ? title : "Optimisation history", p, 1, err);
  free(v);
  return st;
}

/* ---------------------------------------------------------------- sweep files */

jaw_status jaw_plot_study(const char *svg_path, const char *title, int np,
                          const char *const *params, int nm, const char *const *metrics, int n,
                          const double *values, const double *results, jaw_error *err) {
  if (!svg_path || np < 1 || nm < 1 || n < 1 || !values || !results)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "plot sweep: a path, parameters, metrics and runs");
  int cols = np < 4 ? np : 4, rows = nm < 4 ? nm : 4;
  double *v = malloc((size_t)n * 2 * (size_t)(rows * cols) * sizeof(double));
  if (!v)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, svg_path, -1, -1, NULL, -1,
                         "plot: out of memory");
  const double W = 360.0 * cols + 60, H = 330.0 * rows + 40;
  plot_panel p[16];
  panels_grid(p, rows, cols, W, H);
  char titles[16][96];
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      plot_panel *q = &p[r * cols + c];
      double *x = v + (size_t)(r * cols + c) * 2 * n, *y = x + n;
      long m = 0;
      double x0 = INFINITY, x1 = -INFINITY;
      for (int k = 0; k < n; ++k) {
        double yk = results[(size_t)k * nm + r];
        if (!isfinite(yk)) continue; /* a failed run, or a metric not measured */
        x[m] = values[(size_t)k * np + c];
        y[m++] = yk;
        x0 = fmin(x0, x[m - 1]);
        x1 = fmax(x1, x[m - 1]);
      }
      snprintf(titles[r * cols + c], sizeof(titles[0]), "%s", metrics[r]);
      q->title = titles[r * cols + c];
      q->xlabel = params[c];
      q->ylabel = metrics[r];
      q->mark_points = 1;
      q->no_lines = 1;
      q->s[q->nseries++] =
          (plot_series){"run", k_rank_colors[r % PLOT_MAX_SERIES], NULL, x, y, m, 0};
      if (!(x1 > x0)) x0 -= 0.5, x1 = x0 + 1;
      double pad = 0.06 * (x1 - x0); /* dots at the ends of a range stay inside the frame */
      panel_fit_timeseries(q, x0 - pad, x1 + pad);
    }
  jaw_status st = svg_file(svg_path, W, H, title ? title : "Sweep", p, rows * cols, err);
  free(v);
  return st;
}
