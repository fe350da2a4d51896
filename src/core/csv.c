/* Numeric CSV tables (see csv.h). */
#include "core/csv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/file_open.h"
#include "core/number.h"

/* Trim spaces and tabs in place; returns the start. */
static char *csv_trim(char *s) {
  while (*s == ' ' || *s == '\t')
    ++s;
  size_t n = strlen(s);
  while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
    s[--n] = 0;
  return s;
}

/* Split a line at commas into at most max trimmed fields (pointers into line);
 * returns the number of fields on the line. */
static int csv_split(char *line, char **fields, int max) {
  int n = 0;
  for (char *p = line;;) {
    char *comma = strchr(p, ',');
    if (comma) *comma = 0;
    if (n < max) fields[n] = csv_trim(p);
    ++n;
    if (!comma) break;
    p = comma + 1;
  }
  return n;
}

/* Is the line empty after trimming? */
static int csv_blank(const char *s) {
  for (; *s; ++s)
    if (*s != ' ' && *s != '\t') return 0;
  return 1;
}

/* A header field without its quotes. */
static char *csv_unquote(char *f) {
  size_t len = strlen(f);
  if (len >= 2 && f[0] == '"' && f[len - 1] == '"') {
    f[len - 1] = 0;
    ++f;
  }
  return f;
}

void jaw_csv_free(jaw_csv_table *t) {
  if (!t) return;
  free(t->names);
  free(t->field);
  free(t->row_line);
  free(t->data);
  memset(t, 0, sizeof(*t));
}

/* Every header field becomes a column: names non-empty, short enough, unique. */
static jaw_status csv_all_columns(const char *path, int line, char **fields, int n,
                                  jaw_csv_table *t, jaw_error *err) {
  for (int c = 0; c < n; ++c) {
    const char *f = csv_unquote(fields[c]);
    size_t len = strlen(f);
    if (len == 0)
      return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, c + 1, NULL, -1,
                           "column %d has an empty name in the header", c + 1);
    if (len >= JAW_CSV_NAME_LEN)
      return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, c + 1, NULL, -1,
                           "column %d name '%.60s' is too long (limit %d characters)", c + 1, f,
                           JAW_CSV_NAME_LEN - 1);
    memcpy(t->names[c], f, len + 1);
    t->field[c] = c + 1;
    for (int k = 0; k < c; ++k)
      if (strcmp(t->names[k], t->names[c]) == 0)
        return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, c + 1, NULL, -1,
                             "column %d name '%s' repeats column %d", c + 1, t->names[c], k + 1);
  }
  return JAW_STATUS_OK;
}

/* The requested columns: the first header field of each name. */
static jaw_status csv_named_columns(const char *path, int line, char **fields, int n,
                                    const char *const *columns, jaw_csv_table *t, jaw_error *err) {
  for (int c = 0; c < t->num_columns; ++c) {
    snprintf(t->names[c], JAW_CSV_NAME_LEN, "%s", columns[c]);
    t->field[c] = 0;
    for (int i = 0; i < n && !t->field[c]; ++i)
      if (strcmp(csv_unquote(fields[i]), columns[c]) == 0) t->field[c] = i + 1;
    if (!t->field[c]) {
      return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, columns[c], -1,
                           "the header has no column '%s'", columns[c]);
    }
  }
  return JAW_STATUS_OK;
}

/* The header line: the table's columns. */
static jaw_status csv_header(const char *path, int line, char **fields, int n,
                             const char *const *columns, int num_columns, jaw_csv_table *t,
                             jaw_error *err) {
  t->header_line = line;
  t->num_columns = columns ? num_columns : n;
  size_t nc = t->num_columns > 0 ? (size_t)t->num_columns : 1;
  t->names = calloc(nc, sizeof(*t->names));
  t->field = calloc(nc, sizeof(*t->field));
  if (!t->names || !t->field)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, line, -1, NULL, -1, "out of memory");
  return columns ? csv_named_columns(path, line, fields, n, columns, t, err)
                 : csv_all_columns(path, line, fields, n, t, err);
}

/* One data line (n fields): append its kept values. The leftmost field that
 * is not a number is reported before a wrong field count. */
static jaw_status csv_row(const char *path, int line, char **fields, int n, int nfields,
                          jaw_csv_table *t, int *cap, jaw_error *err) {
  if (t->num_rows == *cap) {
    int nc = *cap ? 2 * *cap : 1024;
    double *nd = realloc(t->data, sizeof(double) * (size_t)nc * (size_t)t->num_columns);
    if (nd) t->data = nd;
    int *nl = nd ? realloc(t->row_line, sizeof(int) * (size_t)nc) : NULL;
    if (nl) t->row_line = nl;
    if (!nd || !nl)
      return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, line, -1, NULL, -1, "out of memory");
    *cap = nc;
  }
  double *row = t->data + (size_t)t->num_rows * (size_t)t->num_columns;
  int bad = -1; /* kept column of the leftmost bad field */
  for (int c = 0; c < t->num_columns; ++c) {
    if (t->field[c] > n || t->field[c] > nfields) continue;
    const char *f = fields[t->field[c] - 1];
    if (!jaw_number_parse(f, &row[c]) && (bad < 0 || t->field[c] < t->field[bad])) bad = c;
  }
  if (bad >= 0) {
    return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, t->field[bad], t->names[bad], -1,
                         "column %d ('%s'): '%.40s' is not a finite number (a plain decimal)",
                         t->field[bad], t->names[bad], fields[t->field[bad] - 1]);
  }
  if (n != nfields)
    return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, NULL, -1,
                         "%d fields, but the header (line %d) has %d columns", n, t->header_line,
                         nfields);
  t->row_line[t->num_rows++] = line;
  return JAW_STATUS_OK;
}

/* Header, then rows, line by line. */
static jaw_status csv_parse(const char *path, FILE *f, const char *const *columns, int num_columns,
                            jaw_csv_table *t, jaw_error *err) {
  char *buf = NULL, **fields = NULL;
  size_t bcap = 0;
  int nfields = 0, cap = 0, line = 0;
  jaw_status st = JAW_STATUS_OK;
  ssize_t got;
  while (st == JAW_STATUS_OK && (got = getline(&buf, &bcap, f)) >= 0) {
    ++line;
    size_t len = (size_t)got;
    while (len > 0 && (buf[len - 1] == '\n' || buf[len - 1] == '\r'))
      buf[--len] = 0;
    if (strlen(buf) != len) {
      st = jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, line, -1, NULL, -1, "NUL byte in line");
      break;
    }
    char *text = buf;
    if (line == 1 && (unsigned char)text[0] == 0xEF && (unsigned char)text[1] == 0xBB &&
        (unsigned char)text[2] == 0xBF)
      text += 3;
    if (csv_blank(text)) continue;
    if (fields) {
      int n = csv_split(text, fields, nfields);
      st = csv_row(path, line, fields, n, nfields, t, &cap, err);
      continue;
    }
    nfields = 1;
    for (const char *q = text; *q; ++q)
      nfields += *q == ',';
    fields = malloc(sizeof(char *) * (size_t)nfields);
    if (!fields) {
      st = jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, line, -1, NULL, -1, "out of memory");
      break;
    }
    csv_split(text, fields, nfields);
    st = csv_header(path, line, fields, nfields, columns, num_columns, t, err);
  }
  if (st == JAW_STATUS_OK && ferror(f))
    st = jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1,
                       "cannot read CSV file '%s': %s", path, strerror(errno ? errno : EIO));
  if (st == JAW_STATUS_OK && !fields)
    st = jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, 1, -1, NULL, -1,
                       "empty CSV file (no header)");
  else if (st == JAW_STATUS_OK && t->num_rows == 0)
    st = jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, t->header_line, -1, NULL, -1,
                       "no data rows after the header");
  free(fields);
  free(buf);
  return st;
}

jaw_status jaw_csv_read(const char *path, const char *const *columns, int num_columns,
                        jaw_csv_table *t, jaw_error *err) {
  if (!t)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, NULL, -1,
                         "CSV: no output table");
  memset(t, 0, sizeof(*t));
  if (!path)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1, "CSV: no file name");
  if (columns && num_columns < 1)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, NULL, -1,
                         "CSV: no columns requested");
  FILE *f = NULL;
  jaw_status st = jaw_file_open(path, "CSV file", JAW_FILE_MAX_CSV_BYTES, &f, NULL, err);
  if (st != JAW_STATUS_OK) return st;
  st = csv_parse(path, f, columns, num_columns, t, err);
  fclose(f);
  if (st != JAW_STATUS_OK) jaw_csv_free(t);
  return st;
}
