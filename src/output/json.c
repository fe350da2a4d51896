/* Minimal streaming JSON writer. */
#include <math.h>

#include "output/json.h"

static void indent(jaw_json *j) {
  for (int i = 0; i < j->depth; ++i)
    fputs("  ", j->f);
}

static void put_escaped(FILE *f, const char *s) {
  fputc('"', f);
  for (const unsigned char *p = (const unsigned char *)s; *p; ++p) {
    if (*p == '"' || *p == '\\')
      fprintf(f, "\\%c", *p);
    else if (*p == '\n')
      fputs("\\n", f);
    else if (*p < 0x20)
      fprintf(f, "\\u%04x", *p);
    else
      fputc(*p, f);
  }
  fputc('"', f);
}

static void member(jaw_json *j, const char *key) {
  if (j->depth > 0) {
    if (!j->first[j->depth]) fputc(',', j->f);
    fputc('\n', j->f);
    j->first[j->depth] = 0;
    indent(j);
  }
  if (key) {
    put_escaped(j->f, key);
    fputs(": ", j->f);
  }
}

void jaw_json_begin(jaw_json *j, FILE *f) {
  j->f = f;
  j->depth = 0;
  for (int i = 0; i < 32; ++i)
    j->first[i] = 1;
}

void jaw_json_end(jaw_json *j) { fputc('\n', j->f); }

void jaw_json_object_open(jaw_json *j, const char *key) {
  member(j, key);
  fputc('{', j->f);
  j->first[++j->depth] = 1;
}

void jaw_json_object_close(jaw_json *j) {
  int empty = j->first[j->depth];
  j->depth--;
  if (!empty) {
    fputc('\n', j->f);
    indent(j);
  }
  fputc('}', j->f);
}

void jaw_json_array_open(jaw_json *j, const char *key) {
  member(j, key);
  fputc('[', j->f);
  j->first[++j->depth] = 1;
}

void jaw_json_array_close(jaw_json *j) {
  int empty = j->first[j->depth];
  j->depth--;
  if (!empty) {
    fputc('\n', j->f);
    indent(j);
  }
  fputc(']', j->f);
}

void jaw_json_string(jaw_json *j, const char *key, const char *value) {
  member(j, key);
  put_escaped(j->f, value ? value : "");
}

void jaw_json_number(jaw_json *j, const char *key, double value) {
  member(j, key);
  if (isfinite(value))
    fprintf(j->f, "%.10g", value);
  else
    fputs("null", j->f);
}

void jaw_json_int(jaw_json *j, const char *key, long value) {
  member(j, key);
  fprintf(j->f, "%ld", value);
}
