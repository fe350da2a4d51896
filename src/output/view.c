/* The viewer page of a run (jawsim/view.h): the template of src/output/view/ with three.js,
 * its OrbitControls, the viewer's script and style and one JSON blob of the run's data
 * inlined. Meshes and contact points go in as base64 (little-endian float32 / uint32),
 * per-frame numbers as JSON arrays. */
#include "jawsim/view.h"

#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/fmt.h"
#include "output/assets.h"
#include "output/display_mesh.h"
#include "output/fs.h"
#include "output/run_track.h"
#include "output/svg.h"

jaw_view_def jaw_view_def_default(void) {
  jaw_view_def d;
  memset(&d, 0, sizeof(d));
  d.max_triangles = 20000;
  d.max_contact_points = 250000;
  d.max_points_per_frame = 1000;
  d.title = NULL;
  return d;
}

/* ---- the run's tables ---- */

/* One contact point of contact_points.csv: where (world frame, mm), its force (N), the
 * trace frame of its output step. */
typedef struct view_point {
  float x, y, z, force_N;
  int frame;
} view_point;

/* Everything read from the result directory. */
typedef struct view_data {
  jaw_run_track track;
  int has_muscles;
  double *activation; /* [num_muscles][num_frames] */
  double *muscle_force_N;
  int has_contacts;
  double *tmj_left_N, *tmj_right_N, *occlusal_N; /* [num_frames] magnitudes, N */
  double *region_N;                              /* [num_regions][num_frames], N */
  long num_points, cap_points;
  view_point *points;
  long points_read;
  int stride;
  long *frame_start; /* [num_frames + 1] into the kept points (sorted by frame) */
  long num_kept;
  double max_point_force_N;
  char muscles_path[JAW_ATOMIC_PATH_LEN], contacts_path[JAW_ATOMIC_PATH_LEN];
  char points_path[JAW_ATOMIC_PATH_LEN];
} view_data;

static void view_data_free(view_data *d) {
  jaw_run_track_free(&d->track);
  free(d->activation);
  free(d->muscle_force_N);
  free(d->tmj_left_N);
  free(d->tmj_right_N);
  free(d->occlusal_N);
  free(d->region_N);
  free(d->points);
  free(d->frame_start);
  memset(d, 0, sizeof(*d));
}

static jaw_status nomem(jaw_error *err, const char *file) {
  return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, file, -1, -1, NULL, -1, "out of memory");
}

/* A table of `ncol` named columns, which must have a row per trace frame. */
static jaw_status read_table(const char *path, char (*names)[JAW_NAME_LEN + 24], int ncol,
                             int num_frames, jaw_csv_table *tab, jaw_error *err) {
  const char **cols = calloc((size_t)ncol, sizeof(*cols));
  if (!cols) return nomem(err, path);
  for (int i = 0; i < ncol; ++i)
    cols[i] = names[i];
  memset(tab, 0, sizeof(*tab));
  jaw_status st = jaw_csv_read(path, cols, ncol, tab, err);
  free(cols);
  if (st != JAW_STATUS_OK) return st;
  if (tab->num_rows != num_frames) {
    int rows = tab->num_rows;
    jaw_csv_free(tab);
    return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, -1, -1, NULL, -1,
                         "%d rows, but the trace has %d frames (a file of another run?)", rows,
                         num_frames);
  }
  return JAW_STATUS_OK;
}

/* muscles.csv: every muscle's activation and force. */
static jaw_status read_muscles(const jaw_model *model, const char *dir, view_data *d,
                               jaw_error *err) {
  snprintf(d->muscles_path, sizeof(d->muscles_path), "%s/muscles.csv", dir);
  int nm = model->def.num_muscles, nf = d->track.num_frames;
  if (nm == 0 || !jaw_is_file(d->muscles_path)) return JAW_STATUS_OK;
  int ncol = 2 * nm;
  char(*names)[JAW_NAME_LEN + 24] = calloc((size_t)ncol, sizeof(*names));
  if (!names) return nomem(err, d->muscles_path);
  for (int m = 0; m < nm; ++m) {
    snprintf(names[2 * m], sizeof(names[0]), "%s_activation", model->def.muscles[m].name);
    snprintf(names[2 * m + 1], sizeof(names[0]), "%s_force_N", model->def.muscles[m].name);
  }
  jaw_csv_table tab;
  jaw_status st = read_table(d->muscles_path, names, ncol, nf, &tab, err);
  free(names);
  if (st != JAW_STATUS_OK) return st;
  d->activation = malloc((size_t)nm * (size_t)nf * sizeof(double));
  d->muscle_force_N = malloc((size_t)nm * (size_t)nf * sizeof(double));
  if (!d->activation || !d->muscle_force_N) {
    jaw_csv_free(&tab);
    return nomem(err, d->muscles_path);
  }
  for (int m = 0; m < nm; ++m)
    for (int r = 0; r < nf; ++r) {
      d->activation[(size_t)m * nf + r] = jaw_csv_at(&tab, r, 2 * m);
      d->muscle_force_N[(size_t)m * nf + r] = jaw_csv_at(&tab, r, 2 * m + 1);
    }
  jaw_csv_free(&tab);
  d->has_muscles = 1;
  return JAW_STATUS_OK;
}

/* contacts.csv: the magnitudes of the TMJ, occlusal and region forces. */
static jaw_status read_contacts(const jaw_model *model, const char *dir, view_data *d,
                                jaw_error *err) {
  snprintf(d->contacts_path, sizeof(d->contacts_path), "%s/contacts.csv", dir);
  if (!jaw_is_file(d->contacts_path)) return JAW_STATUS_OK;
  int nr = model->def.num_regions, nf = d->track.num_frames;
  int nv = 3 + nr, ncol = 3 * nv;
  char(*names)[JAW_NAME_LEN + 24] = calloc((size_t)ncol, sizeof(*names));
  if (!names) return nomem(err, d->contacts_path);
  static const char *const fixed[3] = {"tmj_left", "tmj_right", "occlusal"};
  static const char axes[3] = {'x', 'y', 'z'};
  for (int v = 0; v < nv; ++v)
    for (int a = 0; a < 3; ++a) {
      if (v < 3)
        snprintf(names[3 * v + a], sizeof(names[0]), "%s_f%c_N", fixed[v], axes[a]);
      else
        snprintf(names[3 * v + a], sizeof(names[0]), "region_%s_f%c_N",
                 model->def.regions[v - 3].name, axes[a]);
    }
  jaw_csv_table tab;
  jaw_status st = read_table(d->contacts_path, names, ncol, nf, &tab, err);
  free(names);
  if (st != JAW_STATUS_OK) return st;
  d->tmj_left_N = malloc((size_t)nf * sizeof(double));
  d->tmj_right_N = malloc((size_t)nf * sizeof(double));
  d->occlusal_N = malloc((size_t)nf * sizeof(double));
  d->region_N = malloc(((size_t)nr + 1) * (size_t)nf * sizeof(double));
  if (!d->tmj_left_N || !d->tmj_right_N || !d->occlusal_N || !d->region_N) {
    jaw_csv_free(&tab);
    return nomem(err, d->contacts_path);
  }
  for (int r = 0; r < nf; ++r)
    for (int v = 0; v < nv; ++v) {
      double fx = jaw_csv_at(&tab, r, 3 * v), fy = jaw_csv_at(&tab, r, 3 * v + 1);
      double fz = jaw_csv_at(&tab, r, 3 * v + 2);
      double mag = sqrt(fx * fx + fy * fy + fz * fz);
      double *dst = v == 0   ? d->tmj_left_N
                    : v == 1 ? d->tmj_right_N
                    : v == 2 ? d->occlusal_N
                             : d->region_N + (size_t)(v - 3) * nf;
      dst[r] = mag;
    }
  jaw_csv_free(&tab);
  d->has_contacts = 1;
  return JAW_STATUS_OK;
}

/* The trace frame nearest to time t (s). */
static int nearest_frame(const jaw_run_track *t, double s) {
  int lo = 0, hi = t->num_frames - 1;
  while (lo < hi) { /* first frame with time >= s */
    int mid = (lo + hi) / 2;
    if (t->time_s[mid] < s)
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo > 0 && s - t->time_s[lo - 1] < t->time_s[lo] - s) --lo;
  return lo;
}

/* Split a CSV line in place at commas (no quoting: pair and region names are plain);
 * returns the field count (at most cap). */
static int split_fields(char *line, char **fields, int cap) {
  int n = 0;
  char *p = line;
  size_t len = strlen(p);
  while (len && (p[len - 1] == '\n' || p[len - 1] == '\r'))
    p[--len] = 0;
  while (n < cap) {
    fields[n++] = p;
    char *c = strchr(p, ',');
    if (!c) break;
    *c = 0;
    p = c + 1;
  }
  return n;
}

static int field_number(const char *s, double *out) {
  while (*s == ' ' || *s == '\t')
    ++s;
  char *end;
  double v = strtod(s, &end);
  if (end == s) return 0;
  while (*end == ' ' || *end == '\t')
    ++end;
  if (*end || !isfinite(v)) return 0;
  *out = v;
  return 1;
}

static int cmp_point(const void *a, const void *b) {
  const view_point *p = a, *q = b;
  if (p->frame != q->frame) return p->frame < q->frame ? -1 : 1;
  if (p->force_N != q->force_N) return p->force_N > q->force_N ? -1 : 1; /* strongest first */
  return 0;
}

/* contact_points.csv: every point of every output step, then the selection for the page. */
static jaw_status read_points(const char *dir, const jaw_view_def *def, view_data *d,
                              jaw_error *err) {
  snprintf(d->points_path, sizeof(d->points_path), "%s/contact_points.csv", dir);
  int nf = d->track.num_frames;
  d->stride = 1;
  d->frame_start = calloc((size_t)nf + 1, sizeof(long));
  if (!d->frame_start) return nomem(err, d->points_path);
  FILE *f = fopen(d->points_path, "r");
  if (!f) return JAW_STATUS_OK; /* no file: no points */
  char *line = NULL;
  size_t cap = 0;
  enum { NF = 64 };
  char *fields[NF];
  /* header: the columns wanted (time_s, x_mm, y_mm, z_mm, force_N) */
  int col[5] = {-1, -1, -1, -1, -1}, nh = 0;
  static const char *const want[5] = {"time_s", "x_mm", "y_mm", "z_mm", "force_N"};
  if (getline(&line, &cap, f) > 0) {
    char *h = line;
    if ((unsigned char)h[0] == 0xEF && (unsigned char)h[1] == 0xBB && (unsigned char)h[2] == 0xBF)
      h += 3;
    nh = split_fields(h, fields, NF);
    for (int i = 0; i < nh; ++i)
      for (int k = 0; k < 5; ++k)
        if (col[k] < 0 && !strcmp(fields[i], want[k])) col[k] = i;
  }
  /* a file without forces (jawsim articulate's gaps) has no points to show */
  if (col[0] < 0 || col[1] < 0 || col[2] < 0 || col[3] < 0 || col[4] < 0) {
    free(line);
    fclose(f);
    return JAW_STATUS_OK;
  }
  jaw_status st = JAW_STATUS_OK;
  int lineno = 1;
  ssize_t got;
  while ((got = getline(&line, &cap, f)) > 0) {
    ++lineno;
    if (line[0] == '\n' || line[0] == '\r') continue;
    int n = split_fields(line, fields, NF);
    if (n != nh) {
      st = jaw_error_set(err, JAW_STATUS_ERR_FORMAT, d->points_path, lineno, -1, NULL, -1,
                         "%d fields, the header has %d", n, nh);
      break;
    }
    double v[5];
    int bad = -1;
    for (int k = 0; k < 5 && bad < 0; ++k)
      if (!field_number(fields[col[k]], &v[k])) bad = k;
    if (bad >= 0) {
      st = jaw_error_set(err, JAW_STATUS_ERR_FORMAT, d->points_path, lineno, col[bad] + 1,
                         want[bad], -1, "not a finite number: '%s'", fields[col[bad]]);
      break;
    }
    if (d->num_points == d->cap_points) {
      long nc = d->cap_points ? 2 * d->cap_points : 4096;
      view_point *np = realloc(d->points, (size_t)nc * sizeof(*np));
      if (!np) {
        st = nomem(err, d->points_path);
        break;
      }
      d->points = np;
      d->cap_points = nc;
    }
    view_point *p = &d->points[d->num_points++];
    p->x = (float)v[1];
    p->y = (float)v[2];
    p->z = (float)v[3];
    p->force_N = (float)v[4];
    p->frame = nearest_frame(&d->track, v[0]);
  }
  if (st == JAW_STATUS_OK && ferror(f))
    st = jaw_error_set(err, JAW_STATUS_ERR_IO, d->points_path, -1, -1, NULL, -1, "read error");
  free(line);
  fclose(f);
  if (st != JAW_STATUS_OK) return st;
  d->points_read = d->num_points;
  if (d->num_points == 0) return JAW_STATUS_OK;
  /* by frame, strongest first; at most max_points_per_frame of each frame */
  qsort(d->points, (size_t)d->num_points, sizeof(*d->points), cmp_point);
  long *count = calloc((size_t)nf, sizeof(long));
  if (!count) return nomem(err, d->points_path);
  for (long i = 0; i < d->num_points; ++i)
    ++count[d->points[i].frame];
  for (int fr = 0; fr < nf; ++fr)
    if (count[fr] > def->max_points_per_frame) count[fr] = def->max_points_per_frame;
  /* the smallest stride of output steps whose points fit */
  for (int k = 1;; ++k) {
    long total = 0;
    for (int fr = 0; fr < nf; fr += k)
      total += count[fr];
    if (total <= def->max_contact_points || k >= nf) {
      d->stride = k;
      break;
    }
  }
  /* keep, in place (frames ascending), the first count[fr] of kept frames */
  long w = 0, i = 0;
  for (int fr = 0; fr < nf; ++fr) {
    d->frame_start[fr] = w;
    long seen = 0;
    while (i < d->num_points && d->points[i].frame == fr) {
      if (fr % d->stride == 0 && seen < count[fr] && w < def->max_contact_points) {
        d->points[w++] = d->points[i];
        ++seen;
      }
      ++i;
    }
  }
  d->frame_start[nf] = w;
  d->num_kept = w;
  free(count);
  d->max_point_force_N = 0;
  for (long k = 0; k < w; ++k)
    if (d->points[k].force_N > d->max_point_force_N) d->max_point_force_N = d->points[k].force_N;
  return JAW_STATUS_OK;
}

/* ---- writing ---- */

/* Text inlined into a <script> or <style> element: "</script", "</style" and "<!--" would
 * end the element or switch the parser's state, so their '/' or '!' is escaped with a
 * backslash ("<\/script" is "</script" in a JavaScript string or regular expression). */
static void put_inline(FILE *f, const unsigned char *s, unsigned long n) {
  unsigned long start = 0;
  for (unsigned long i = 0; i + 1 < n; ++i) {
    if (s[i] != '<') continue;
    int esc = 0;
    if (s[i + 1] == '!' && i + 3 < n && s[i + 2] == '-' && s[i + 3] == '-') esc = 1;
    if (s[i + 1] == '/') {
      static const char *const tags[2] = {"script", "style"};
      for (int t = 0; t < 2 && !esc; ++t) {
        size_t L = strlen(tags[t]);
        if (i + 1 + L < n) {
          size_t k = 0;
          while (k < L && tolower(s[i + 2 + k]) == tags[t][k])
            ++k;
          esc = k == L;
        }
      }
    }
    if (esc) {
      fwrite(s + start, 1, i + 1 - start, f); /* up to and including '<' */
      fputc('\\', f);
      start = i + 1;
    }
  }
  fwrite(s + start, 1, n - start, f);
}

/* A JSON string: quotes, backslashes and control characters escaped, and '<', '>', '&' as
 * \u escapes so that no "</script" can appear in the data element. */
static void put_json_string(FILE *f, const char *s) {
  fputc('"', f);
  for (const unsigned char *p = (const unsigned char *)s; *p; ++p) {
    unsigned c = *p;
    if (c == '"' || c == '\\')
      fprintf(f, "\\%c", c);
    else if (c < 0x20 || c == '<' || c == '>' || c == '&')
      fprintf(f, "\\u%04x", c);
    else
      fputc((int)c, f);
  }
  fputc('"', f);
}

/* A number with `decimals` decimals (-1: 17 significant digits, enough to read back the
 * same double), trailing zeros dropped; non-finite values as null. */
static void put_num(FILE *f, double x, int decimals) {
  if (!isfinite(x)) {
    fputs("null", f);
    return;
  }
  char buf[JAW_FMT_MAX];
  int n = decimals < 0 ? jaw_fmt_g17(buf, x) : jaw_fmt_fixed(buf, x, decimals);
  if (decimals > 0 && memchr(buf, '.', (size_t)n)) {
    while (n > 1 && buf[n - 1] == '0')
      --n;
    if (buf[n - 1] == '.') --n;
    if (n == 2 && buf[0] == '-' && buf[1] == '0') { /* "-0" */
      buf[0] = '0';
      n = 1;
    }
  }
  fwrite(buf, 1, (size_t)n, f);
}

/* A JSON array of n numbers, every `step`-th of `v`. */
static void put_array(FILE *f, const double *v, long n, long step, int decimals) {
  fputc('[', f);
  for (long i = 0; i < n; ++i) {
    if (i) fputc(',', f);
    put_num(f, v[i * step], decimals);
  }
  fputc(']', f);
}

/* Base64 of bytes, streamed. */
typedef struct b64 {
  FILE *f;
  unsigned char in[3];
  int n;
} b64;

static void b64_byte(b64 *b, unsigned char c) {
  static const char k[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  b->in[b->n++] = c;
  if (b->n < 3) return;
  char o[4] = {k[b->in[0] >> 2], k[((b->in[0] & 3) << 4) | (b->in[1] >> 4)],
               k[((b->in[1] & 15) << 2) | (b->in[2] >> 6)], k[b->in[2] & 63]};
  fwrite(o, 1, 4, b->f);
  b->n = 0;
}

static void b64_end(b64 *b) {
  static const char k[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  if (b->n == 0) return;
  unsigned char in1 = b->n > 1 ? b->in[1] : 0;
  char o[4] = {k[b->in[0] >> 2], k[((b->in[0] & 3) << 4) | (in1 >> 4)],
               b->n > 1 ? k[(in1 & 15) << 2] : '=', '='};
  fwrite(o, 1, 4, b->f);
  b->n = 0;
}

/* A 32-bit word, little-endian. */
static void b64_u32(b64 *b, uint32_t u) {
  for (int i = 0; i < 4; ++i)
    b64_byte(b, (unsigned char)(u >> (8 * i)));
}

static void b64_f32(b64 *b, float x) {
  uint32_t u;
  memcpy(&u, &x, sizeof(u));
  b64_u32(b, u);
}

/* The kind of mesh i: "teeth", "fossa" or "bone" (display_mesh.h). */
static const char *mesh_kind(const jaw_model *model, int i) {
  return jaw_display_kind_name(jaw_display_mesh_kind(model, i));
}

/* One fibre's path: origin, via points, insertion, each as (dynamic slot or -1, x, y, z). */
static void put_fibre(FILE *f, const jaw_model *model, int m, const jaw_fibre *fb) {
  const jaw_muscle_def *md = &model->def.muscles[m];
  fputc('[', f);
  for (int k = 0; k < md->num_via + 2; ++k) {
    int body;
    const double *p;
    if (k == 0) {
      body = fb->origin_body;
      p = fb->origin_mm;
    } else if (k == md->num_via + 1) {
      body = fb->insertion_body;
      p = fb->insertion_mm;
    } else {
      body = jaw_model_find_body(model, md->via[k - 1].body);
      p = md->via[k - 1].point_mm;
    }
    int slot = body >= 0 ? model->dynamic_slot[body] : -1;
    fprintf(f, "%s%d", k ? "," : "", slot);
    for (int a = 0; a < 3; ++a) {
      fputc(',', f);
      put_num(f, p[a], 4);
    }
  }
  fputc(']', f);
}

/* The data blob (JSON). */
static jaw_status put_data(FILE *f, const jaw_model *model, const char *run_dir, const char *title,
                           const jaw_view_def *def, const view_data *d, jaw_view_summary *sum,
                           jaw_error *err) {
  const jaw_run_track *t = &d->track;
  int nf = t->num_frames;
  fputs("{\"format\":\"jawsim-view-1\",\"title\":", f);
  put_json_string(f, title);
  fputs(",\"model\":", f);
  put_json_string(f, model->def.source_file);
  fputs(",\"run_dir\":", f);
  put_json_string(f, run_dir);
  fputs(",\"trace\":", f);
  put_json_string(f, t->path);
  fprintf(f, ",\"frames\":%d,\n\"time_s\":", nf);
  put_array(f, t->time_s, nf, 1, -1);
  /* bodies and their poses */
  fputs(",\n\"bodies\":[", f);
  for (int b = 0; b < model->num_bodies; ++b) {
    fputs(b ? ",{\"name\":" : "{\"name\":", f);
    put_json_string(f, model->bodies[b].def.name);
    fprintf(f, ",\"slot\":%d}", model->dynamic_slot[b]);
  }
  fprintf(f, "],\"mandible_body\":%d,\n\"poses\":[", model->dynamic_body);
  for (int k = 0; k < t->num_bodies; ++k) {
    fputs(k ? ",\n[" : "[", f);
    for (int fr = 0; fr < nf; ++fr) {
      const double *p = jaw_run_track_pose(t, k, fr);
      for (int i = 0; i < 7; ++i) {
        if (fr || i) fputc(',', f);
        put_num(f, p[i], -1);
      }
    }
    fputc(']', f);
  }
  fputs("],\n\"points\":{\"incisal\":", f);
  put_array(f, t->incisal_mm, 3L * nf, 1, 3);
  fputs(",\"condyle_left\":", f);
  put_array(f, t->condyle_left_mm, 3L * nf, 1, 3);
  fputs(",\"condyle_right\":", f);
  put_array(f, t->condyle_right_mm, 3L * nf, 1, 3);
  fputs("},\n\"opening_mm\":", f);
  if (t->opening_mm)
    put_array(f, t->opening_mm, nf, 1, 3);
  else
    fputs("null", f);
  /* meshes */
  fputs(",\n\"meshes\":[", f);
  for (int i = 0; i < model->num_meshes; ++i) {
    const jaw_mesh *m = model->meshes[i].mesh;
    jaw_display_mesh dm;
    jaw_status st = jaw_display_mesh_build(m, def->max_triangles, &dm, err);
    if (st != JAW_STATUS_OK) {
      if (err) {
        err->index = i;
        snprintf(err->key, sizeof(err->key), "%s", model->meshes[i].name);
      }
      return st;
    }
    fputs(i ? ",\n{\"name\":" : "{\"name\":", f);
    put_json_string(f, model->meshes[i].name);
    fprintf(f, ",\"body\":%d,\"kind\":\"%s\",\"vertices\":%d,\"triangles\":%d",
            model->meshes[i].body, mesh_kind(model, i), dm.num_vertices, dm.num_triangles);
    fprintf(f, ",\"source_triangles\":%d,\"error_mm\":", m->num_triangles);
    put_num(f, dm.error_mm, 4);
    fputs(",\"positions\":\"", f);
    b64 b = {f, {0}, 0};
    for (long v = 0; v < 3L * dm.num_vertices; ++v)
      b64_f32(&b, dm.positions[v]);
    b64_end(&b);
    fputs("\",\"indices\":\"", f);
    for (long v = 0; v < 3L * dm.num_triangles; ++v)
      b64_u32(&b, dm.indices[v]);
    b64_end(&b);
    fputs("\"}", f);
    sum->num_meshes++;
    sum->num_triangles += dm.num_triangles;
    if (dm.num_triangles < m->num_triangles) sum->num_simplified++;
    jaw_display_mesh_free(&dm);
  }
  /* muscles: fibre paths, activations, forces */
  fputs("],\n\"muscles\":[", f);
  for (int m = 0; m < model->def.num_muscles; ++m) {
    const jaw_muscle_def *md = &model->def.muscles[m];
    fputs(m ? ",\n{\"name\":" : "{\"name\":", f);
    put_json_string(f, md->name);
    fputs(",\"side\":", f);
    put_json_string(f, md->side);
    fputs(",\"group\":", f);
    put_json_string(f, md->group);
    fputs(",\"fibres\":[", f);
    for (int k = model->fibre_start[m]; k < model->fibre_start[m + 1]; ++k) {
      if (k > model->fibre_start[m]) fputc(',', f);
      put_fibre(f, model, m, &model->fibres[k]);
      sum->num_fibres++;
    }
    fputc(']', f);
    if (d->has_muscles) {
      fputs(",\"activation\":", f);
      put_array(f, d->activation + (size_t)m * nf, nf, 1, 4);
      fputs(",\"force_N\":", f);
      put_array(f, d->muscle_force_N + (size_t)m * nf, nf, 1, 2);
    }
    fputc('}', f);
  }
  fprintf(f, "],\"has_muscles\":%d", d->has_muscles);
  /* contact forces */
  fputs(",\n\"forces\":", f);
  if (d->has_contacts) {
    fputs("{\"tmj_left_N\":", f);
    put_array(f, d->tmj_left_N, nf, 1, 2);
    fputs(",\"tmj_right_N\":", f);
    put_array(f, d->tmj_right_N, nf, 1, 2);
    fputs(",\"occlusal_N\":", f);
    put_array(f, d->occlusal_N, nf, 1, 2);
    fputc('}', f);
  } else {
    fputs("null", f);
  }
  fputs(",\n\"regions\":[", f);
  for (int r = 0; r < model->def.num_regions; ++r) {
    fputs(r ? ",\n{\"name\":" : "{\"name\":", f);
    put_json_string(f, model->def.regions[r].name);
    fputs(",\"landmark\":", f);
    put_json_string(f, model->def.regions[r].landmark);
    if (d->has_contacts) {
      fputs(",\"force_N\":", f);
      put_array(f, d->region_N + (size_t)r * nf, nf, 1, 2);
    }
    fputc('}', f);
  }
  /* contact points: frame ranges and (x, y, z, force) float32 */
  fputs("],\n\"contacts\":", f);
  if (d->num_kept > 0) {
    fprintf(f, "{\"stride\":%d,\"read\":%ld,\"kept\":%ld,\"max_force_N\":", d->stride,
            d->points_read, d->num_kept);
    put_num(f, d->max_point_force_N, 3);
    fputs(",\"start\":[", f);
    for (int fr = 0; fr <= nf; ++fr)
      fprintf(f, fr ? ",%ld" : "%ld", d->frame_start[fr]);
    fputs("],\"xyzf\":\"", f);
    b64 b = {f, {0}, 0};
    for (long k = 0; k < d->num_kept; ++k) {
      b64_f32(&b, d->points[k].x);
      b64_f32(&b, d->points[k].y);
      b64_f32(&b, d->points[k].z);
      b64_f32(&b, d->points[k].force_N);
    }
    b64_end(&b);
    fputs("\"}", f);
  } else {
    fputs("null", f);
  }
  fputs("}", f);
  return JAW_STATUS_OK;
}

/* The page: the template with its markers @@JAWSIM_<NAME>@@ replaced. */
static jaw_status put_page(FILE *f, const jaw_model *model, const char *run_dir, const char *title,
                           const jaw_view_def *def, const view_data *d, jaw_view_summary *sum,
                           jaw_error *err) {
  const char *tpl = (const char *)jaw_asset_view_html;
  const char *p = tpl;
  for (;;) {
    const char *m = strstr(p, "@@JAWSIM_");
    if (!m) {
      fputs(p, f);
      break;
    }
    fwrite(p, 1, (size_t)(m - p), f);
    const char *name = m + 9;
    const char *end = strstr(name, "@@");
    if (!end)
      return jaw_error_set(err, JAW_STATUS_ERR_INTERNAL, NULL, -1, -1, NULL, -1,
                           "viewer template: unterminated marker");
    size_t len = (size_t)(end - name);
#define IS(s) (len == strlen(s) && !strncmp(name, s, len))
    if (IS("TITLE")) {
      jaw_svg_put_text(f, title);
    } else if (IS("CSS")) {
      put_inline(f, jaw_asset_view_css, jaw_asset_view_css_len);
    } else if (IS("THREE")) {
      put_inline(f, jaw_asset_three_js, jaw_asset_three_js_len);
    } else if (IS("ORBIT")) {
      put_inline(f, jaw_asset_orbit_js, jaw_asset_orbit_js_len);
    } else if (IS("JS")) {
      put_inline(f, jaw_asset_view_js, jaw_asset_view_js_len);
    } else if (IS("DATA")) {
      long before = ftell(f);
      jaw_status st = put_data(f, model, run_dir, title, def, d, sum, err);
      if (st != JAW_STATUS_OK) return st;
      sum->data_bytes = ftell(f) - before;
    } else {
      return jaw_error_set(err, JAW_STATUS_ERR_INTERNAL, NULL, -1, -1, NULL, -1,
                           "viewer template: unknown marker '%.*s'", (int)len, name);
    }
#undef IS
    p = end + 2;
  }
  return JAW_STATUS_OK;
}

jaw_status jaw_view_write(const jaw_model *model, const char *run_dir, const char *path,
                          const jaw_view_def *def_in, jaw_view_summary *summary, jaw_error *err) {
  jaw_view_summary local;
  jaw_view_summary *sum = summary ? summary : &local;
  memset(sum, 0, sizeof(*sum));
  if (!model || !run_dir)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "jaw_view_write: NULL model or result directory");
  jaw_view_def def = def_in ? *def_in : jaw_view_def_default();
  if (def.max_contact_points < 1)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "max_contact_points", -1,
                         "max_contact_points must be >= 1, not %ld", def.max_contact_points);
  if (def.max_points_per_frame < 1)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, "max_points_per_frame", -1,
                         "max_points_per_frame must be >= 1, not %d", def.max_points_per_frame);
  char out[JAW_ATOMIC_PATH_LEN];
  if (path)
    snprintf(out, sizeof(out), "%s", path);
  else if ((size_t)snprintf(out, sizeof(out), "%s/view.html", run_dir) >= sizeof(out))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, run_dir, -1, -1, NULL, -1,
                         "result directory path too long");
  const char *title = def.title ? def.title : model->def.name;
  view_data d;
  memset(&d, 0, sizeof(d));
  jaw_status st = jaw_run_track_read(model, run_dir, &d.track, err);
  if (st == JAW_STATUS_OK) st = read_muscles(model, run_dir, &d, err);
  if (st == JAW_STATUS_OK) st = read_contacts(model, run_dir, &d, err);
  if (st == JAW_STATUS_OK) st = read_points(run_dir, &def, &d, err);
  if (st != JAW_STATUS_OK) {
    view_data_free(&d);
    return st;
  }
  jaw_atomic_file af;
  memset(&af, 0, sizeof(af));
  st = jaw_atomic_open(&af, out, err);
  if (st == JAW_STATUS_OK) st = put_page(af.f, model, run_dir, title, &def, &d, sum, err);
  if (st == JAW_STATUS_OK) {
    sum->file_bytes = ftell(af.f);
    st = jaw_atomic_commit(&af, err);
  } else {
    jaw_atomic_abort(&af);
  }
  if (st == JAW_STATUS_OK) {
    snprintf(sum->path, sizeof(sum->path), "%s", out);
    snprintf(sum->trace_path, sizeof(sum->trace_path), "%s", d.track.path);
    sum->num_frames = d.track.num_frames;
    sum->duration_s = d.track.time_s[d.track.num_frames - 1] - d.track.time_s[0];
    sum->has_muscles = d.has_muscles;
    sum->has_contacts = d.has_contacts;
    sum->contact_points_read = d.points_read;
    sum->contact_points_kept = d.num_kept;
    sum->contact_stride = d.stride;
  } else {
    memset(sum, 0, sizeof(*sum));
  }
  view_data_free(&d);
  return st;
}
