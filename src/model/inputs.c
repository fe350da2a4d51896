/* CSV and EMG input series of activation programs: each CSV or EMG
 * channel's file read once (core/csv.h), EMG turned into excitations
 * (envelope of core/filter.h, then normalised), checked against the model's
 * muscles and groups; the program interpolates the series. */
#include "model/inputs.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/csv.h"
#include "core/filter.h"

/* Default EMG envelope cutoff, Hz (a common linear-envelope choice). */
#define JAW_EMG_DEFAULT_CUTOFF_HZ 6.0
/* EMG sample intervals may differ from their mean by this fraction (printed times). */
#define JAW_EMG_DT_TOLERANCE 0.01
/* Largest raw EMG magnitude accepted (any unit: V, mV, counts): the envelope filter's sums
 * stay finite far beyond any recording. */
#define JAW_EMG_MAX_ABS 1e100
/* Fewest samples of an EMG recording. */
#define JAW_EMG_MIN_SAMPLES 4

/* Column names go from the CSV table into the series unchanged. */
_Static_assert(JAW_CSV_NAME_LEN == JAW_NAME_LEN, "CSV column names are model names");

struct jaw_inputs {
  int is_input[JAW_MAX_CHANNELS];
  jaw_input_series series[JAW_MAX_CHANNELS];
};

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
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, L, -1, NULL, -1,
                         "program channel %d: no time column '%s' in the header", ci, time_col);
  if (t->num_columns < 2)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, L, -1, NULL, -1,
                         "program channel %d: no data column besides '%s'", ci, time_col);
  if (t->num_columns - 1 > JAW_MAX_CHANNEL_COLUMNS)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, L, -1, NULL, -1,
                         "program channel %d: %d data columns (limit "
                         "JAW_MAX_CHANNEL_COLUMNS = %d)",
                         ci, t->num_columns - 1, JAW_MAX_CHANNEL_COLUMNS);
  for (int c = 0; c < t->num_columns; ++c)
    if (c != *tcol && !jaw_inputs_known(def, t->names[c]))
      return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, L, c + 1, NULL, -1,
                           "column %d ('%s') is neither a muscle nor a group of the model", c + 1,
                           t->names[c]);
  for (int r = 0; r < t->num_rows; ++r) {
    double tr = t->data[(size_t)r * (size_t)t->num_columns + (size_t)*tcol];
    double tp = r ? t->data[(size_t)(r - 1) * (size_t)t->num_columns + (size_t)*tcol] : 0.0;
    if (r > 0 && !(tr > tp))
      return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, t->row_line[r], *tcol + 1, NULL, -1,
                           "column %d ('%s'): time %g s does not increase (previous %g s)",
                           *tcol + 1, time_col, tr, tp);
  }
  return JAW_STATUS_OK;
}

/* EMG columns -> envelopes -> excitations (in s->values). */
static jaw_status jaw_series_emg(const jaw_channel_def *ch, int ci, const char *path,
                                 const jaw_csv_table *t, int tcol, jaw_input_series *s,
                                 jaw_warnings *warnings, jaw_error *err) {
  int n = s->num_samples;
  const int L = t->header_line;
  if (n < JAW_EMG_MIN_SAMPLES)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, L, -1, NULL, -1,
                         "program channel %d: EMG needs at least %d samples, has %d", ci,
                         JAW_EMG_MIN_SAMPLES, n);
  /* Even spacing against the first interval; the rate from the mean interval. */
  double dt0 = s->time_s[1] - s->time_s[0];
  for (int r = 2; r < n; ++r)
    if (fabs(s->time_s[r] - s->time_s[r - 1] - dt0) > JAW_EMG_DT_TOLERANCE * dt0)
      return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, t->row_line[r], tcol + 1, NULL, -1,
                           "column %d: EMG samples must be evenly spaced (interval %g s, "
                           "the first is %g s)",
                           tcol + 1, s->time_s[r] - s->time_s[r - 1], dt0);
  double fs = (double)(n - 1) / (s->time_s[n - 1] - s->time_s[0]);
  double fc = ch->cutoff_hz > 0.0 ? ch->cutoff_hz : JAW_EMG_DEFAULT_CUTOFF_HZ;
  if (!(fc < 0.5 * fs))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, NULL, -1,
                         "program channel %d: cutoff_hz %g must be below half the sampling "
                         "rate (%g Hz at %g Hz sampling)",
                         ci, fc, 0.5 * fs, fs);
  int used[JAW_MAX_CHANNEL_COLUMNS] = {0};
  for (int c = 0; c < s->num_columns; ++c) {
    double *x = s->values + (size_t)c * (size_t)n;
    int col = c < tcol ? c + 1 : c + 2; /* 1-based file column */
    double ref = 0.0;
    if (ch->normalise == JAW_EMG_NORMALISE_MVC) {
      int k = -1;
      for (int j = 0; j < ch->num_mvc && j < JAW_MAX_CHANNEL_COLUMNS; ++j)
        if (strcmp(ch->mvc[j].target, s->names[c]) == 0) k = j;
      if (k < 0)
        return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, L, col, NULL, -1,
                             "column %d ('%s') has no 'mvc' value in program channel %d", col,
                             s->names[c], ci);
      used[k] = 1;
      ref = ch->mvc[k].value;
    }
    jaw_status st = jaw_emg_envelope(x, n, fs, fc);
    if (st != JAW_STATUS_OK)
      return jaw_error_set(err, st, path, -1, -1, NULL, -1, "program channel %d: EMG filter failed",
                           ci);
    if (ch->normalise != JAW_EMG_NORMALISE_MVC)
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
    if (ch->normalise == JAW_EMG_NORMALISE_MVC && !used[j])
      return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, L, -1, NULL, -1,
                           "program channel %d: 'mvc' entry '%s' names no column of the file", ci,
                           ch->mvc[j].target);
  return JAW_STATUS_OK;
}

/* Read channel ci's file into s. */
static jaw_status jaw_series_load(const jaw_model_def *def, int ci, jaw_input_series *s,
                                  jaw_warnings *warnings, jaw_error *err) {
  const jaw_channel_def *ch = &def->channels[ci];
  char path[2 * JAW_PATH_LEN + 2];
  if (!ch->file[0] || !memchr(ch->file, 0, JAW_PATH_LEN))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "program channel %d: no file", ci);
  if (ch->file[0] != '/' && def->base_dir[0])
    snprintf(path, sizeof(path), "%s/%s", def->base_dir, ch->file);
  else
    snprintf(path, sizeof(path), "%s", ch->file);
  const char *time_col = ch->time_column[0] ? ch->time_column : "time_s";
  jaw_csv_table t;
  jaw_status st = jaw_csv_read(path, NULL, 0, &t, err);
  if (st == JAW_STATUS_ERR_FORMAT) { /* a bad input file is an invalid model (inputs.h) */
    st = JAW_STATUS_ERR_INVALID;
    if (err) err->status = st;
  }
  int tcol = -1;
  if (st == JAW_STATUS_OK) st = jaw_series_columns(def, ci, path, &t, time_col, &tcol, err);
  if (st == JAW_STATUS_OK) {
    int n = t.num_rows, nc = t.num_columns - 1;
    s->num_samples = n;
    s->num_columns = nc;
    s->time_s = malloc(sizeof(double) * (size_t)n);
    s->names = calloc((size_t)nc, sizeof(*s->names));
    s->values = malloc(sizeof(double) * (size_t)n * (size_t)nc);
    if (!s->time_s || !s->names || !s->values)
      st = jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, -1, -1, NULL, -1,
                         "out of memory for %d samples", n);
    for (int c = 0, k = 0; st == JAW_STATUS_OK && c < t.num_columns; ++c) {
      if (c == tcol) continue;
      memcpy(s->names[k], t.names[c], JAW_NAME_LEN);
      for (int r = 0; r < n; ++r) {
        double v = t.data[(size_t)r * (size_t)t.num_columns + (size_t)c];
        if (ch->kind == JAW_CHANNEL_KIND_EMG && !(fabs(v) <= JAW_EMG_MAX_ABS)) {
          st = jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, t.row_line[r], c + 1, NULL, -1,
                             "column %d ('%s'): EMG value %g is beyond the largest accepted "
                             "magnitude %g (its envelope would overflow)",
                             c + 1, t.names[c], v, JAW_EMG_MAX_ABS);
          break;
        }
        if (ch->kind == JAW_CHANNEL_KIND_CSV && !(v >= 0.0 && v <= 1.0)) {
          st = jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, t.row_line[r], c + 1, NULL, -1,
                             "column %d ('%s'): excitation %g is outside [0, 1]", c + 1, t.names[c],
                             v);
          break;
        }
        s->values[(size_t)k * (size_t)n + (size_t)r] = v;
      }
      ++k;
    }
    for (int r = 0; st == JAW_STATUS_OK && r < n; ++r)
      s->time_s[r] = t.data[(size_t)r * (size_t)t.num_columns + (size_t)tcol];
    if (st == JAW_STATUS_OK && ch->kind == JAW_CHANNEL_KIND_EMG)
      st = jaw_series_emg(ch, ci, path, &t, tcol, s, warnings, err);
  }
  jaw_csv_free(&t);
  if (st != JAW_STATUS_OK) {
    jaw_series_free(s);
    if (err) {
      snprintf(err->key, sizeof(err->key), "program[%d].%s", ci,
               ch->kind == JAW_CHANNEL_KIND_EMG ? "emg" : "csv");
      err->index = ci;
    }
  }
  return st;
}

jaw_status jaw_inputs_load(const jaw_model_def *def, jaw_inputs **out, jaw_warnings *warnings,
                           jaw_error *err) {
  if (!out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1, "inputs: no output");
  *out = NULL;
  if (!def)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1, "inputs: no def");
  int nc = def->num_channels < JAW_MAX_CHANNELS ? def->num_channels : JAW_MAX_CHANNELS;
  jaw_inputs *in = NULL;
  for (int i = 0; i < nc; ++i) {
    jaw_channel_kind k = def->channels[i].kind;
    if (k != JAW_CHANNEL_KIND_CSV && k != JAW_CHANNEL_KIND_EMG) continue;
    if (!in && !(in = calloc(1, sizeof(*in))))
      return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                           "inputs: out of memory");
    jaw_status st = jaw_series_load(def, i, &in->series[i], warnings, err);
    if (st != JAW_STATUS_OK) {
      jaw_inputs_destroy(in);
      return st;
    }
    in->is_input[i] = 1;
  }
  *out = in;
  return JAW_STATUS_OK;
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
