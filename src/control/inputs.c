/* CSV and EMG input series: reading CSV tables, the EMG envelope (demean,
 * rectify, zero-phase Butterworth low-pass, normalise) and the per-channel
 * series the activation program interpolates. */
#include "control/inputs.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define JAW_INPUTS_PI 3.14159265358979323846
/* Default EMG envelope cutoff, Hz (a common linear-envelope choice). */
#define JAW_EMG_DEFAULT_CUTOFF_HZ 6.0
/* EMG sample intervals may differ from their mean by this fraction (printed times). */
#define JAW_EMG_DT_TOLERANCE 0.01
/* Fewest samples of an EMG recording. */
#define JAW_EMG_MIN_SAMPLES 4

struct jaw_inputs {
  int is_input[JAW_MAX_CHANNELS];
  jaw_input_series series[JAW_MAX_CHANNELS];
};

/* ---- CSV tables ---- */

/* Whole file into a NUL-terminated buffer; NULL with errno on failure. */
static char *jaw_csv_slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 1 << 16, n = 0;
  char *buf = malloc(cap);
  while (buf) {
    if (n + 1 >= cap) {
      char *nb = realloc(buf, cap * 2);
      if (!nb) {
        free(buf);
        buf = NULL;
        errno = ENOMEM;
        break;
      }
      buf = nb;
      cap *= 2;
    }
    size_t got = fread(buf + n, 1, cap - 1 - n, f);
    n += got;
    if (got == 0) {
      if (ferror(f)) {
        free(buf);
        buf = NULL;
        errno = EIO;
      }
      break;
    }
  }
  fclose(f);
  if (!buf) return NULL;
  buf[n] = 0;
  *len = n;
  return buf;
}

/* Trim spaces and tabs in place; returns the start. */
static char *jaw_csv_trim(char *s) {
  while (*s == ' ' || *s == '\t')
    ++s;
  size_t n = strlen(s);
  while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
    s[--n] = 0;
  return s;
}

/* Split a line at commas into at most max fields (pointers into line); returns the count. */
static int jaw_csv_split(char *line, char **fields, int max) {
  int n = 0;
  char *p = line;
  for (;;) {
    char *comma = strchr(p, ',');
    if (comma) *comma = 0;
    if (n < max) fields[n] = jaw_csv_trim(p);
    ++n;
    if (!comma) break;
    p = comma + 1;
  }
  return n;
}

/* Is the line empty after trimming? */
static int jaw_csv_blank(const char *s) {
  for (; *s; ++s)
    if (*s != ' ' && *s != '\t') return 0;
  return 1;
}

void jaw_csv_free(jaw_csv_table *t) {
  if (!t) return;
  free(t->names);
  free(t->row_line);
  free(t->data);
  memset(t, 0, sizeof(*t));
}

/* Header names: non-empty, shorter than JAW_NAME_LEN, unique. */
static jaw_status jaw_csv_header(const char *path, int line, char **fields, int n, jaw_csv_table *t,
                                 jaw_error *err) {
  t->names = calloc((size_t)n, sizeof(*t->names));
  if (!t->names) return jaw_error_set(err, JAW_ERR_NOMEM, path, line, -1, "out of memory");
  t->num_columns = n;
  for (int c = 0; c < n; ++c) {
    char *f = fields[c];
    size_t len = strlen(f);
    if (len >= 2 && f[0] == '"' && f[len - 1] == '"') {
      f[len - 1] = 0;
      ++f;
      len -= 2;
    }
    if (len == 0)
      return jaw_error_set(err, JAW_ERR_INVALID, path, line, c + 1,
                           "column %d has an empty name in the header", c + 1);
    if (len >= JAW_NAME_LEN)
      return jaw_error_set(err, JAW_ERR_INVALID, path, line, c + 1,
                           "column %d name '%.60s' is too long (limit %d characters)", c + 1, f,
                           JAW_NAME_LEN - 1);
    memcpy(t->names[c], f, len + 1);
    for (int k = 0; k < c; ++k)
      if (strcmp(t->names[k], t->names[c]) == 0)
        return jaw_error_set(err, JAW_ERR_INVALID, path, line, c + 1,
                             "column %d name '%s' repeats column %d", c + 1, t->names[c], k + 1);
  }
  return JAW_OK;
}

/* Parse the buffer: header, then rows of numbers. */
static jaw_status jaw_csv_parse(const char *path, char *buf, jaw_csv_table *t, jaw_error *err) {
  char *p = buf;
  if ((unsigned char)p[0] == 0xEF && (unsigned char)p[1] == 0xBB && (unsigned char)p[2] == 0xBF)
    p += 3;
  char **fields = NULL;
  int max_fields = 0, cap_rows = 0, line = 0;
  jaw_status st = JAW_OK;
  while (*p && st == JAW_OK) {
    char *nl = strchr(p, '\n');
    if (nl) *nl = 0;
    size_t len = strlen(p);
    if (len > 0 && p[len - 1] == '\r') p[len - 1] = 0;
    ++line;
    char *text = p;
    p = nl ? nl + 1 : p + len;
    if (jaw_csv_blank(text)) continue;
    if (!fields) {
      /* Header: count the fields first. */
      int n = 1;
      for (const char *q = text; *q; ++q)
        n += *q == ',';
      max_fields = n;
      fields = malloc(sizeof(char *) * (size_t)n);
      if (!fields) return jaw_error_set(err, JAW_ERR_NOMEM, path, line, -1, "out of memory");
      jaw_csv_split(text, fields, n);
      t->header_line = line;
      st = jaw_csv_header(path, line, fields, n, t, err);
      continue;
    }
    int n = jaw_csv_split(text, fields, max_fields);
    if (n != t->num_columns) {
      st = jaw_error_set(err, JAW_ERR_INVALID, path, line, -1,
                         "%d fields, but the header (line %d) has %d columns", n, t->header_line,
                         t->num_columns);
      break;
    }
    if (t->num_rows == cap_rows) {
      int nc = cap_rows ? 2 * cap_rows : 1024;
      double *nd = realloc(t->data, sizeof(double) * (size_t)nc * (size_t)t->num_columns);
      if (nd) t->data = nd;
      int *nl2 = nd ? realloc(t->row_line, sizeof(int) * (size_t)nc) : NULL;
      if (nl2) t->row_line = nl2;
      if (!nd || !nl2) {
        st = jaw_error_set(err, JAW_ERR_NOMEM, path, line, -1, "out of memory");
        break;
      }
      cap_rows = nc;
    }
    double *row = t->data + (size_t)t->num_rows * (size_t)t->num_columns;
    for (int c = 0; c < n; ++c) {
      char *end = NULL;
      errno = 0;
      double v = strtod(fields[c], &end);
      if (!fields[c][0] || *end || !isfinite(v) || errno == ERANGE) {
        st = jaw_error_set(err, JAW_ERR_INVALID, path, line, c + 1,
                           "column %d ('%s'): '%.40s' is not a finite number", c + 1, t->names[c],
                           fields[c]);
        break;
      }
      row[c] = v;
    }
    t->row_line[t->num_rows++] = line;
  }
  free(fields);
  if (st == JAW_OK && !t->num_columns)
    st = jaw_error_set(err, JAW_ERR_INVALID, path, 1, -1, "empty CSV file (no header)");
  return st;
}

jaw_status jaw_csv_read(const char *path, jaw_csv_table *t, jaw_error *err) {
  if (!t) return jaw_error_set(err, JAW_ERR_INVALID, path, -1, -1, "CSV: no output table");
  memset(t, 0, sizeof(*t));
  if (!path) return jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1, "CSV: no file name");
  size_t len = 0;
  char *buf = jaw_csv_slurp(path, &len);
  if (!buf)
    return jaw_error_set(err, JAW_ERR_IO, path, -1, -1, "cannot read CSV file '%s': %s", path,
                         strerror(errno));
  jaw_status st = jaw_csv_parse(path, buf, t, err);
  free(buf);
  if (st != JAW_OK) jaw_csv_free(t);
  return st;
}

/* ---- EMG envelope ---- */

void jaw_butter2_coeffs(double fs_hz, double cutoff_hz, double b[3], double a[3]) {
  double k = tan(JAW_INPUTS_PI * cutoff_hz / fs_hz);
  double q = sqrt(2.0); /* 1/Q of the Butterworth pole pair */
  double norm = 1.0 / (1.0 + q * k + k * k);
  b[0] = k * k * norm;
  b[1] = 2.0 * b[0];
  b[2] = b[0];
  a[0] = 1.0;
  a[1] = 2.0 * (k * k - 1.0) * norm;
  a[2] = (1.0 - q * k + k * k) * norm;
}

/* One pass of the biquad (direct form II transposed), starting in the
 * steady state of x[0] (unit DC gain: output x[0] for constant input). */
static void jaw_biquad_pass(const double b[3], const double a[3], double *x, int n) {
  double z1 = (b[1] + b[2] - a[1] - a[2]) * x[0], z2 = (b[2] - a[2]) * x[0];
  for (int i = 0; i < n; ++i) {
    double in = x[i], y = b[0] * in + z1;
    z1 = b[1] * in - a[1] * y + z2;
    z2 = b[2] * in - a[2] * y;
    x[i] = y;
  }
}

/* Reverse x[0..n) in place. */
static void jaw_reverse(double *x, int n) {
  for (int i = 0, j = n - 1; i < j; ++i, --j) {
    double t = x[i];
    x[i] = x[j];
    x[j] = t;
  }
}

jaw_status jaw_butter2_filtfilt(double *x, int n, double fs_hz, double cutoff_hz) {
  if (!x || n < 2 || !(fs_hz > 0.0) || !(cutoff_hz > 0.0) || !(cutoff_hz < 0.5 * fs_hz) ||
      !isfinite(fs_hz))
    return JAW_ERR_INVALID;
  double per = ceil(fs_hz / cutoff_hz);
  int pad = per > (double)(n - 1) ? n - 1 : (int)per;
  if (pad < 9 && n - 1 >= 9) pad = 9;
  if (pad > n - 1) pad = n - 1;
  int m = n + 2 * pad;
  double *buf = malloc(sizeof(double) * (size_t)m);
  if (!buf) return JAW_ERR_NOMEM;
  /* Even extension: mirror images about the first and last samples. */
  for (int k = 1; k <= pad; ++k) {
    buf[pad - k] = x[k];
    buf[pad + n - 1 + k] = x[n - 1 - k];
  }
  memcpy(buf + pad, x, sizeof(double) * (size_t)n);
  double b[3], a[3];
  jaw_butter2_coeffs(fs_hz, cutoff_hz, b, a);
  jaw_biquad_pass(b, a, buf, m);
  jaw_reverse(buf, m);
  jaw_biquad_pass(b, a, buf, m);
  jaw_reverse(buf, m);
  memcpy(x, buf + pad, sizeof(double) * (size_t)n);
  free(buf);
  return JAW_OK;
}

jaw_status jaw_emg_envelope(double *x, int n, double fs_hz, double cutoff_hz) {
  if (!x || n < 2) return JAW_ERR_INVALID;
  double mean = 0.0;
  for (int i = 0; i < n; ++i)
    mean += x[i];
  mean /= (double)n;
  for (int i = 0; i < n; ++i)
    x[i] = fabs(x[i] - mean);
  return jaw_butter2_filtfilt(x, n, fs_hz, cutoff_hz);
}

/* ---- series of one channel ---- */

/* Is name a muscle or group of def? */
static int jaw_inputs_known(const jaw_model_def *def, const char *name) {
  for (int i = 0; i < def->num_muscles && i < JAW_MAX_MUSCLES; ++i)
    if (strcmp(def->muscles[i].name, name) == 0) return 1;
  for (int i = 0; i < def->num_groups && i < JAW_MAX_GROUPS; ++i)
    if (strcmp(def->groups[i].name, name) == 0) return 1;
  return 0;
}

static void jaw_series_free(jaw_input_series *s) {
  free(s->time_s);
  free(s->names);
  free(s->values);
  memset(s, 0, sizeof(*s));
}

/* Header checks: the time column exists, the others name muscles or groups. */
static jaw_status jaw_series_columns(const jaw_model_def *def, int ci, const char *path,
                                     const jaw_csv_table *t, const char *time_col, int *tcol,
                                     jaw_error *err) {
  const int L = t->header_line;
  *tcol = -1;
  for (int c = 0; c < t->num_columns; ++c)
    if (strcmp(t->names[c], time_col) == 0) *tcol = c;
  if (*tcol < 0)
    return jaw_error_set(err, JAW_ERR_INVALID, path, L, -1,
                         "program channel %d: no time column '%s' in the header", ci, time_col);
  if (t->num_columns < 2)
    return jaw_error_set(err, JAW_ERR_INVALID, path, L, -1,
                         "program channel %d: no data column besides '%s'", ci, time_col);
  if (t->num_columns - 1 > JAW_MAX_CHANNEL_COLUMNS)
    return jaw_error_set(err, JAW_ERR_INVALID, path, L, -1,
                         "program channel %d: %d data columns (limit "
                         "JAW_MAX_CHANNEL_COLUMNS = %d)",
                         ci, t->num_columns - 1, JAW_MAX_CHANNEL_COLUMNS);
  for (int c = 0; c < t->num_columns; ++c)
    if (c != *tcol && !jaw_inputs_known(def, t->names[c]))
      return jaw_error_set(err, JAW_ERR_INVALID, path, L, c + 1,
                           "column %d ('%s') is neither a muscle nor a group of the model", c + 1,
                           t->names[c]);
  if (t->num_rows < 1)
    return jaw_error_set(err, JAW_ERR_INVALID, path, L, -1, "no data rows after the header");
  for (int r = 0; r < t->num_rows; ++r) {
    double tr = t->data[(size_t)r * (size_t)t->num_columns + (size_t)*tcol];
    double tp = r ? t->data[(size_t)(r - 1) * (size_t)t->num_columns + (size_t)*tcol] : 0.0;
    if (r > 0 && !(tr > tp))
      return jaw_error_set(err, JAW_ERR_INVALID, path, t->row_line[r], *tcol + 1,
                           "column %d ('%s'): time %g s does not increase (previous %g s)",
                           *tcol + 1, time_col, tr, tp);
  }
  return JAW_OK;
}

/* EMG columns -> envelopes -> excitations (in s->values). */
static jaw_status jaw_series_emg(const jaw_channel_def *ch, int ci, const char *path,
                                 const jaw_csv_table *t, int tcol, jaw_input_series *s,
                                 jaw_warnings *warnings, jaw_error *err) {
  int n = s->num_samples;
  const int L = t->header_line;
  if (n < JAW_EMG_MIN_SAMPLES)
    return jaw_error_set(err, JAW_ERR_INVALID, path, L, -1,
                         "program channel %d: EMG needs at least %d samples, has %d", ci,
                         JAW_EMG_MIN_SAMPLES, n);
  /* Even spacing against the first interval; the rate from the mean interval. */
  double dt0 = s->time_s[1] - s->time_s[0];
  for (int r = 2; r < n; ++r)
    if (fabs(s->time_s[r] - s->time_s[r - 1] - dt0) > JAW_EMG_DT_TOLERANCE * dt0)
      return jaw_error_set(err, JAW_ERR_INVALID, path, t->row_line[r], tcol + 1,
                           "column %d: EMG samples must be evenly spaced (interval %g s, "
                           "the first is %g s)",
                           tcol + 1, s->time_s[r] - s->time_s[r - 1], dt0);
  double fs = (double)(n - 1) / (s->time_s[n - 1] - s->time_s[0]);
  double fc = ch->cutoff_hz > 0.0 ? ch->cutoff_hz : JAW_EMG_DEFAULT_CUTOFF_HZ;
  if (!(fc < 0.5 * fs))
    return jaw_error_set(err, JAW_ERR_INVALID, path, -1, -1,
                         "program channel %d: cutoff_hz %g must be below half the sampling "
                         "rate (%g Hz at %g Hz sampling)",
                         ci, fc, 0.5 * fs, fs);
  int used[JAW_MAX_CHANNEL_COLUMNS] = {0};
  for (int c = 0; c < s->num_columns; ++c) {
    double *x = s->values + (size_t)c * (size_t)n;
    int col = c < tcol ? c + 1 : c + 2; /* 1-based file column */
    double ref = 0.0;
    if (ch->normalise == JAW_EMG_MVC) {
      int k = -1;
      for (int j = 0; j < ch->num_mvc && j < JAW_MAX_CHANNEL_COLUMNS; ++j)
        if (strcmp(ch->mvc[j].target, s->names[c]) == 0) k = j;
      if (k < 0)
        return jaw_error_set(err, JAW_ERR_INVALID, path, L, col,
                             "column %d ('%s') has no 'mvc' value in program channel %d", col,
                             s->names[c], ci);
      used[k] = 1;
      ref = ch->mvc[k].value;
    }
    jaw_status st = jaw_emg_envelope(x, n, fs, fc);
    if (st != JAW_OK)
      return jaw_error_set(err, st, path, -1, -1, "program channel %d: EMG filter failed", ci);
    if (ch->normalise != JAW_EMG_MVC)
      for (int r = 0; r < n; ++r)
        if (x[r] > ref) ref = x[r];
    if (!(ref > 0.0)) {
      jaw_warnings_add(warnings, "%s: EMG column '%s' is flat: its excitation is 0", path,
                       s->names[c]);
      ref = 1.0;
    }
    for (int r = 0; r < n; ++r) {
      double e = x[r] / ref;
      x[r] = e > 1.0 ? 1.0 : (e > 0.0 ? e : 0.0);
    }
  }
  for (int j = 0; j < ch->num_mvc && j < JAW_MAX_CHANNEL_COLUMNS; ++j)
    if (ch->normalise == JAW_EMG_MVC && !used[j])
      return jaw_error_set(err, JAW_ERR_INVALID, path, L, -1,
                           "program channel %d: 'mvc' entry '%s' names no column of the file", ci,
                           ch->mvc[j].target);
  return JAW_OK;
}

/* Read channel ci's file into s. */
static jaw_status jaw_series_load(const jaw_model_def *def, int ci, jaw_input_series *s,
                                  jaw_warnings *warnings, jaw_error *err) {
  const jaw_channel_def *ch = &def->channels[ci];
  char path[2 * JAW_PATH_LEN + 2];
  if (!ch->file[0] || !memchr(ch->file, 0, JAW_PATH_LEN))
    return jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1, "program channel %d: no file", ci);
  if (ch->file[0] != '/' && def->base_dir[0])
    snprintf(path, sizeof(path), "%s/%s", def->base_dir, ch->file);
  else
    snprintf(path, sizeof(path), "%s", ch->file);
  const char *time_col = ch->time_column[0] ? ch->time_column : "time_s";
  jaw_csv_table t;
  jaw_status st = jaw_csv_read(path, &t, err);
  int tcol = -1;
  if (st == JAW_OK) st = jaw_series_columns(def, ci, path, &t, time_col, &tcol, err);
  if (st == JAW_OK) {
    int n = t.num_rows, nc = t.num_columns - 1;
    s->num_samples = n;
    s->num_columns = nc;
    s->time_s = malloc(sizeof(double) * (size_t)n);
    s->names = calloc((size_t)nc, sizeof(*s->names));
    s->values = malloc(sizeof(double) * (size_t)n * (size_t)nc);
    if (!s->time_s || !s->names || !s->values)
      st = jaw_error_set(err, JAW_ERR_NOMEM, path, -1, -1, "out of memory for %d samples", n);
    for (int c = 0, k = 0; st == JAW_OK && c < t.num_columns; ++c) {
      if (c == tcol) continue;
      memcpy(s->names[k], t.names[c], JAW_NAME_LEN);
      for (int r = 0; r < n; ++r) {
        double v = t.data[(size_t)r * (size_t)t.num_columns + (size_t)c];
        if (ch->kind == JAW_CHANNEL_CSV && !(v >= 0.0 && v <= 1.0)) {
          st = jaw_error_set(err, JAW_ERR_INVALID, path, t.row_line[r], c + 1,
                             "column %d ('%s'): excitation %g is outside [0, 1]", c + 1, t.names[c],
                             v);
          break;
        }
        s->values[(size_t)k * (size_t)n + (size_t)r] = v;
      }
      ++k;
    }
    for (int r = 0; st == JAW_OK && r < n; ++r)
      s->time_s[r] = t.data[(size_t)r * (size_t)t.num_columns + (size_t)tcol];
    if (st == JAW_OK && ch->kind == JAW_CHANNEL_EMG)
      st = jaw_series_emg(ch, ci, path, &t, tcol, s, warnings, err);
  }
  jaw_csv_free(&t);
  if (st != JAW_OK) {
    jaw_series_free(s);
    if (err) {
      snprintf(err->key, sizeof(err->key), "program[%d].%s", ci,
               ch->kind == JAW_CHANNEL_EMG ? "emg" : "csv");
      err->index = ci;
    }
  }
  return st;
}

jaw_status jaw_inputs_load(const jaw_model_def *def, jaw_inputs **out, jaw_warnings *warnings,
                           jaw_error *err) {
  if (!out) return jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1, "inputs: no output");
  *out = NULL;
  if (!def) return jaw_error_set(err, JAW_ERR_INVALID, NULL, -1, -1, "inputs: no def");
  int nc = def->num_channels < JAW_MAX_CHANNELS ? def->num_channels : JAW_MAX_CHANNELS;
  jaw_inputs *in = NULL;
  for (int i = 0; i < nc; ++i) {
    jaw_channel_kind k = def->channels[i].kind;
    if (k != JAW_CHANNEL_CSV && k != JAW_CHANNEL_EMG) continue;
    if (!in && !(in = calloc(1, sizeof(*in))))
      return jaw_error_set(err, JAW_ERR_NOMEM, NULL, -1, -1, "inputs: out of memory");
    jaw_status st = jaw_series_load(def, i, &in->series[i], warnings, err);
    if (st != JAW_OK) {
      jaw_inputs_destroy(in);
      return st;
    }
    in->is_input[i] = 1;
  }
  *out = in;
  return JAW_OK;
}

void jaw_inputs_destroy(jaw_inputs *in) {
  if (!in) return;
  for (int i = 0; i < JAW_MAX_CHANNELS; ++i)
    jaw_series_free(&in->series[i]);
  free(in);
}

const jaw_input_series *jaw_inputs_get(const jaw_inputs *in, int channel) {
  if (!in || channel < 0 || channel >= JAW_MAX_CHANNELS || !in->is_input[channel]) return NULL;
  return &in->series[channel];
}
