/* The checks a mesh file passes before assimp reads it (see mesh_gate.h). assimp's PLY
 * reader loops forever on a header without `end_header` and its PLY and OFF readers can
 * crash the process on counts that the file cannot hold, so the header is read here first
 * and the counts are held against the file's size. */
#include "mesh/mesh_gate.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/file_open.h"
#include "core/number.h"

/* Bytes of the header read at most (a PLY or OFF header is a few lines). */
#define GATE_HEAD_BYTES 65536

/* A format error in mesh file `path` (at header line `line` when > 0). */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static jaw_status
gate_error(jaw_error *err, const char *path, long line, const char *fmt, ...) {
  char msg[400];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof(msg), fmt, ap);
  va_end(ap);
  if (line > 0)
    return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, (int)line, -1, NULL, -1,
                         "mesh file '%s', line %ld: %s", path, line, msg);
  return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, -1, -1, NULL, -1, "mesh file '%s': %s",
                       path, msg);
}

/* A PLY scalar type: its size in bytes (0: unknown) and kind. */
typedef struct ply_type {
  int size;
  char kind; /* 'i' signed, 'u' unsigned, 'f' floating */
} ply_type;

static ply_type ply_type_of(const char *t) {
  static const struct {
    const char *name;
    ply_type type;
  } types[] = {
      {"char", {1, 'i'}},  {"uchar", {1, 'u'}},   {"int8", {1, 'i'}},   {"uint8", {1, 'u'}},
      {"short", {2, 'i'}}, {"ushort", {2, 'u'}},  {"int16", {2, 'i'}},  {"uint16", {2, 'u'}},
      {"int", {4, 'i'}},   {"uint", {4, 'u'}},    {"int32", {4, 'i'}},  {"uint32", {4, 'u'}},
      {"float", {4, 'f'}}, {"float32", {4, 'f'}}, {"double", {8, 'f'}}, {"float64", {8, 'f'}}};
  for (size_t i = 0; i < sizeof(types) / sizeof(types[0]); ++i)
    if (strcmp(t, types[i].name) == 0) return types[i].type;
  return (ply_type){0, 0};
}

/* Parse an unsigned decimal count; 0 on failure (*ok = 0). */
static unsigned long long parse_count(const char *s, int *ok) {
  char *end;
  if (!isdigit((unsigned char)*s)) {
    *ok = 0;
    return 0;
  }
  errno = 0;
  unsigned long long v = strtoull(s, &end, 10);
  *ok = (*end == 0 || isspace((unsigned char)*end)) && errno != ERANGE;
  return v;
}

/* a + b * c, saturating at the largest unsigned long long (counts may be anything). */
static unsigned long long sat_add_mul(unsigned long long a, unsigned long long b,
                                      unsigned long long c) {
  if (c && b > (ULLONG_MAX - a) / c) return ULLONG_MAX;
  return a + b * c;
}

/* Elements and properties of a PLY header that the body walk checks. */
#define PLY_MAX_ELEMENTS 16
#define PLY_MAX_PROPERTIES 32

typedef struct ply_property {
  int list;             /* 1: a list (count, then items) */
  ply_type count, item; /* list: count and item types; scalar: item */
  int is_index;         /* a face's vertex_indices / vertex_index list */
  char name[64];
} ply_property;

typedef struct ply_element {
  char name[64];
  unsigned long long count;
  int num_properties;
  ply_property prop[PLY_MAX_PROPERTIES];
} ply_element;

typedef struct ply_schema {
  int binary, big_endian;
  int num_elements;
  ply_element el[PLY_MAX_ELEMENTS];
  unsigned long long vertices, faces; /* counts of the vertex and face elements */
} ply_schema;

/* A forward reader over a mesh file's body with its byte offset and line. */
typedef struct gate_reader {
  FILE *f;
  unsigned long long offset; /* bytes read from the file's start */
  long line;                 /* ascii: 1-based line of the next byte */
} gate_reader;

/* Value of a binary scalar of type t at b in the file's byte order. */
static double ply_binary_value(const unsigned char *b, ply_type t, int big_endian) {
  unsigned long long u = 0;
  for (int i = 0; i < t.size; ++i)
    u |= (unsigned long long)b[big_endian ? i : t.size - 1 - i] << (8 * (t.size - 1 - i));
  if (t.kind == 'u') return (double)u;
  if (t.kind == 'i') {
    unsigned long long sign = 1ull << (8 * t.size - 1);
    return u & sign ? -(double)((~u & (sign - 1)) + 1) : (double)u;
  }
  if (t.size == 4) {
    uint32_t w = (uint32_t)u;
    float f;
    memcpy(&f, &w, 4);
    return f;
  }
  double d;
  memcpy(&d, &u, 8);
  return d;
}

/* Check a list count (corners of a face) or an index read from the body. */
static jaw_status ply_check_list(const char *path, const gate_reader *r, const ply_schema *sc,
                                 const ply_element *e, const ply_property *p,
                                 unsigned long long inst, double v, int is_count, jaw_error *err) {
  if (is_count) {
    if (!(v >= 0) || v != floor(v) || v > 1e6)
      return gate_error(err, path, sc->binary ? 0 : r->line,
                        "%s %llu, property '%s': list count %g is not a count (byte %llu)", e->name,
                        inst, p->name, v, r->offset);
    if (p->is_index && v < 3)
      return gate_error(err, path, sc->binary ? 0 : r->line,
                        "face %llu has %g corners (3 or more needed; byte %llu)", inst, v,
                        r->offset);
    return JAW_STATUS_OK;
  }
  if (p->is_index && (!(v >= 0) || v != floor(v) || v >= (double)sc->vertices))
    return gate_error(err, path, sc->binary ? 0 : r->line,
                      "face %llu: vertex index %g is outside 0..%llu (byte %llu)", inst, v,
                      sc->vertices ? sc->vertices - 1 : 0, r->offset);
  return JAW_STATUS_OK;
}

/* Binary body: every element instance's bytes present, list counts and face indices valid. */
static jaw_status ply_walk_binary(const char *path, gate_reader *r, const ply_schema *sc,
                                  jaw_error *err) {
  unsigned char b[8];
  for (int ei = 0; ei < sc->num_elements; ++ei) {
    const ply_element *e = &sc->el[ei];
    for (unsigned long long k = 0; k < e->count; ++k)
      for (int pi = 0; pi < e->num_properties; ++pi) {
        const ply_property *p = &e->prop[pi];
        unsigned long long items = 1;
        if (p->list) {
          if (fread(b, 1, (size_t)p->count.size, r->f) != (size_t)p->count.size) goto cut;
          double c = ply_binary_value(b, p->count, sc->big_endian);
          jaw_status st = ply_check_list(path, r, sc, e, p, k, c, 1, err);
          if (st != JAW_STATUS_OK) return st;
          r->offset += (unsigned long long)p->count.size;
          items = (unsigned long long)c;
        }
        for (unsigned long long i = 0; i < items; ++i) {
          if (fread(b, 1, (size_t)p->item.size, r->f) != (size_t)p->item.size) goto cut;
          if (p->is_index) {
            jaw_status st = ply_check_list(path, r, sc, e, p, k,
                                           ply_binary_value(b, p->item, sc->big_endian), 0, err);
            if (st != JAW_STATUS_OK) return st;
          }
          r->offset += (unsigned long long)p->item.size;
        }
        continue;
      cut:
        if (ferror(r->f))
          return jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1,
                               "cannot read mesh file '%s'", path);
        return gate_error(err, path, 0,
                          "the file ends inside %s %llu of %llu (byte %llu; truncated, or the "
                          "counts are wrong)",
                          e->name, k, e->count, r->offset);
      }
  }
  return JAW_STATUS_OK;
}

/* A floating value of an ascii PLY body: a decimal number (out of range included) or nan /
 * inf, which the loader then reports with the vertex; hexadecimal is refused. */
static int ply_float_token(const char *tok, double *v) {
  const char *p = tok + (*tok == '+' || *tok == '-');
  if (p[0] == '0' && (p[1] == 'x' || p[1] == 'X')) return 0;
  char *end = NULL;
  *v = strtod(tok, &end);
  return end != tok && *end == 0;
}

/* Longest ascii PLY line read, bytes. */
#define PLY_LINE_MAX 65536

/* Read ascii line into buf (NUL-terminated, end of line dropped); 0 at the end of the file,
 * -1 for a line too long or holding a NUL byte, -2 for a read error. */
static int gate_read_line(gate_reader *r, char *buf, size_t cap) {
  size_t n = 0;
  int c;
  while ((c = getc(r->f)) != EOF) {
    ++r->offset;
    if (c == '\n') break;
    if (c == 0 || n + 1 >= cap) return -1;
    buf[n++] = (char)c;
  }
  if (c == EOF && ferror(r->f)) return -2;
  if (c == EOF && n == 0) return 0;
  if (n > 0 && buf[n - 1] == '\r') --n;
  buf[n] = 0;
  ++r->line;
  return 1;
}

/* Ascii body: one line per element instance with the properties' values (lists: a count,
 * then that many items), decimal numbers (integers for integer types), valid face lists. */
static jaw_status ply_walk_ascii(const char *path, gate_reader *r, const ply_schema *sc,
                                 jaw_error *err) {
  char *line = malloc(PLY_LINE_MAX);
  if (!line)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, -1, -1, NULL, -1,
                         "mesh file '%s': out of memory", path);
  jaw_status st = JAW_STATUS_OK;
  for (int ei = 0; st == JAW_STATUS_OK && ei < sc->num_elements; ++ei) {
    const ply_element *e = &sc->el[ei];
    for (unsigned long long k = 0; st == JAW_STATUS_OK && k < e->count; ++k) {
      int got = gate_read_line(r, line, PLY_LINE_MAX);
      if (got == -2) {
        st = jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1,
                           "cannot read mesh file '%s'", path);
        break;
      }
      if (got == -1) {
        st = gate_error(err, path, r->line + 1, "a NUL byte or a line longer than %d bytes",
                        PLY_LINE_MAX);
        break;
      }
      if (got == 0) {
        st = gate_error(err, path, 0,
                        "the file ends before %s %llu of %llu (truncated, or the counts are "
                        "wrong)",
                        e->name, k, e->count);
        break;
      }
      char *p = line;
      for (int pi = 0; st == JAW_STATUS_OK && pi < e->num_properties; ++pi) {
        const ply_property *pr = &e->prop[pi];
        unsigned long long items = 1;
        for (unsigned long long i = 0; st == JAW_STATUS_OK && i < items + (pr->list ? 1 : 0); ++i) {
          int is_count = pr->list && i == 0;
          ply_type t = is_count ? pr->count : pr->item;
          while (*p == ' ' || *p == '\t')
            ++p;
          char *tok = p;
          while (*p && *p != ' ' && *p != '\t')
            ++p;
          char save = *p;
          *p = 0;
          double v = 0;
          int ok = tok[0] && (t.kind == 'f' ? ply_float_token(tok, &v)
                                            : jaw_number_parse(tok, &v) && v == floor(v));
          *p = save;
          if (!ok) {
            st = gate_error(err, path, r->line, "%s %llu, property '%s': '%.*s' is not %s", e->name,
                            k, pr->name, (int)(p - tok > 40 ? 40 : p - tok), tok,
                            t.kind == 'f' ? "a decimal number" : "a whole number");
            break;
          }
          if (is_count || pr->is_index)
            st = ply_check_list(path, r, sc, e, pr, k, v, is_count, err);
          if (is_count && st == JAW_STATUS_OK) items = (unsigned long long)v;
        }
      }
      while (st == JAW_STATUS_OK && (*p == ' ' || *p == '\t'))
        ++p;
      if (st == JAW_STATUS_OK && *p)
        st = gate_error(err, path, r->line, "%s %llu: more values than its properties ('%.20s')",
                        e->name, k, p);
    }
  }
  free(line);
  return st;
}

/* PLY: the header up to end_header (its elements and properties), then the body walked
 * against it: assimp's PLY reader loops on a header without end_header and crashes or leaks
 * on bodies that do not match their header. */
static jaw_status gate_ply(const char *path, const char *head, size_t n, unsigned long long size,
                           unsigned long long max_bytes, unsigned long long max_triangles,
                           jaw_error *err) {
  ply_schema *sc = calloc(1, sizeof(*sc));
  if (!sc)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, -1, -1, NULL, -1,
                         "mesh file '%s': out of memory", path);
  jaw_status st = JAW_STATUS_OK;
  const char *end_tag = NULL;
  int format_seen = 0;
  unsigned long long min_body = 0; /* bytes the declared elements take at least */
  unsigned long long one = 0;      /* least size of one instance of the current element */
  long line = 0;
  size_t pos = 0;
  char buf[256];
#define PLY_FAIL(...)                                                                              \
  do {                                                                                             \
    st = gate_error(err, path, line, __VA_ARGS__);                                                 \
    goto done;                                                                                     \
  } while (0)
  while (pos < n) {
    size_t e = pos;
    while (e < n && head[e] != '\n')
      ++e;
    if (e >= n) break; /* the header's last line is cut off */
    ++line;
    size_t len = e - pos;
    if (len > 0 && head[pos + len - 1] == '\r') --len;
    if (len >= sizeof(buf)) len = sizeof(buf) - 1;
    memcpy(buf, head + pos, len);
    buf[len] = 0;
    pos = e + 1;
    if (memchr(buf, 0, len)) PLY_FAIL("the PLY header holds a NUL byte");
    char w0[64] = "", w1[64] = "", w2[64] = "", w3[64] = "", w4[64] = "";
    int nw = sscanf(buf, "%63s %63s %63s %63s %63s", w0, w1, w2, w3, w4);
    if (line == 1) {
      if (strcmp(w0, "ply") != 0) PLY_FAIL("a PLY file starts with the line 'ply'");
      continue;
    }
    if (nw <= 0 || strcmp(w0, "comment") == 0 || strcmp(w0, "obj_info") == 0) continue;
    if (strcmp(w0, "end_header") == 0) {
      end_tag = head + pos;
      break;
    }
    ply_element *el = sc->num_elements ? &sc->el[sc->num_elements - 1] : NULL;
    if (strcmp(w0, "format") == 0) {
      if (strcmp(w1, "ascii") == 0)
        sc->binary = 0;
      else if (strcmp(w1, "binary_little_endian") == 0)
        sc->binary = 1, sc->big_endian = 0;
      else if (strcmp(w1, "binary_big_endian") == 0)
        sc->binary = 1, sc->big_endian = 1;
      else
        PLY_FAIL("unknown PLY format '%s'", w1);
      format_seen = 1;
      continue;
    }
    if (strcmp(w0, "element") == 0) {
      if (el) min_body = sat_add_mul(min_body, el->count, one);
      if (sc->num_elements == PLY_MAX_ELEMENTS)
        PLY_FAIL("more than %d PLY elements", PLY_MAX_ELEMENTS);
      el = &sc->el[sc->num_elements++];
      int ok = nw >= 3;
      el->count = ok ? parse_count(w2, &ok) : 0;
      if (!ok || nw > 3) PLY_FAIL("PLY element '%s' needs one count", w1);
      snprintf(el->name, sizeof(el->name), "%s", w1);
      if (strcmp(w1, "vertex") == 0) sc->vertices = el->count;
      if (strcmp(w1, "face") == 0) sc->faces = el->count;
      one = 0;
      continue;
    }
    if (strcmp(w0, "property") == 0) {
      if (!el) PLY_FAIL("PLY property '%s' before any element", nw >= 3 ? w2 : w1);
      if (el->num_properties == PLY_MAX_PROPERTIES)
        PLY_FAIL("PLY element '%s' has more than %d properties", el->name, PLY_MAX_PROPERTIES);
      ply_property *pr = &el->prop[el->num_properties++];
      if (strcmp(w1, "list") == 0) {
        pr->list = 1;
        pr->count = ply_type_of(w2);
        pr->item = ply_type_of(w3);
        if (nw != 5 || !pr->count.size || !pr->item.size)
          PLY_FAIL("PLY list property with unknown types: '%s'", buf);
        if (pr->count.kind == 'f') PLY_FAIL("PLY list '%s' counted by a floating type", w4);
        snprintf(pr->name, sizeof(pr->name), "%s", w4);
        pr->is_index = strcmp(el->name, "face") == 0 &&
                       (strcmp(w4, "vertex_indices") == 0 || strcmp(w4, "vertex_index") == 0);
        if (pr->is_index && pr->item.kind == 'f')
          PLY_FAIL("PLY face indices of a floating type '%s'", w3);
        /* a face list holds at least 3 indices; other lists at least their count */
        unsigned long long least = pr->is_index ? 3 : 0;
        one += sc->binary
                   ? (unsigned long long)pr->count.size + least * (unsigned long long)pr->item.size
                   : 1 + least;
      } else {
        pr->item = ply_type_of(w1);
        if (nw != 3 || !pr->item.size) PLY_FAIL("PLY property of unknown type '%s'", w1);
        snprintf(pr->name, sizeof(pr->name), "%s", w2);
        one += sc->binary ? (unsigned long long)pr->item.size : 1;
      }
      continue;
    }
    PLY_FAIL("unknown PLY header line '%s'", buf);
  }
  line = 0;
  if (!end_tag)
    PLY_FAIL("the PLY header has no 'end_header' line within its first %zu bytes (the file has "
             "%llu)",
             n, size);
  if (!format_seen) PLY_FAIL("the PLY header has no 'format' line");
  if (sc->num_elements) min_body = sat_add_mul(min_body, sc->el[sc->num_elements - 1].count, one);
  unsigned long long header = (unsigned long long)(end_tag - head);
  /* ascii: every value takes at least one character and one separator */
  unsigned long long need = sc->binary ? min_body : sat_add_mul(0, 2, min_body);
  if (need > size || header + need > size)
    PLY_FAIL("the PLY header declares elements that need at least %llu bytes, the file has "
             "%llu (truncated, or the counts are wrong)",
             header + need, size);
  if (max_triangles > 0 && sc->faces > max_triangles)
    PLY_FAIL("%llu faces, more than the limit of %llu triangles", sc->faces, max_triangles);
  {
    FILE *f = NULL;
    unsigned long long sz = 0;
    st = jaw_file_open(path, "mesh file", max_bytes, &f, &sz, err);
    if (st != JAW_STATUS_OK) goto done;
    gate_reader r = {f, header, line};
    for (const char *c = head; c < end_tag; ++c)
      if (*c == '\n') ++r.line;
    if (fseek(f, (long)header, SEEK_SET) != 0)
      st = jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1,
                         "cannot read mesh file '%s'", path);
    else
      st = sc->binary ? ply_walk_binary(path, &r, sc, err) : ply_walk_ascii(path, &r, sc, err);
    fclose(f);
  }
#undef PLY_FAIL
done:
  free(sc);
  return st;
}

/* Split line `s` into at most `cap` blank-separated tokens (see off_tokens below). */
static int off_tokens(char *s, char **tok, int cap);

/* A text mesh body read line by line: the next line split into tokens; 0 at the end of the
 * file, -1 (error set) for a NUL byte, a line too long or a read error. */
static int text_line(const char *path, gate_reader *r, char *buf, char **tok, int cap, int *nt,
                     jaw_error *err) {
  int got = gate_read_line(r, buf, PLY_LINE_MAX);
  if (got == -2) {
    jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1, "cannot read mesh file '%s'",
                  path);
    return -1;
  }
  if (got == -1) {
    gate_error(err, path, r->line + 1, "a NUL byte or a line longer than %d bytes", PLY_LINE_MAX);
    return -1;
  }
  if (got == 0) return 0;
  *nt = off_tokens(buf, tok, cap);
  return 1;
}

/* Open mesh file `path` for a text walk: the reader at its start, a line buffer of
 * PLY_LINE_MAX bytes (free it and close r->f after) and the file's size in bytes. */
static jaw_status text_open(const char *path, unsigned long long max_bytes, gate_reader *r,
                            char **line, unsigned long long *size, jaw_error *err) {
  *r = (gate_reader){NULL, 0, 0};
  jaw_status st = jaw_file_open(path, "mesh file", max_bytes, &r->f, size, err);
  if (st != JAW_STATUS_OK) return st;
  if (!(*line = malloc(PLY_LINE_MAX))) {
    fclose(r->f);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, -1, -1, NULL, -1,
                         "mesh file '%s': out of memory", path);
  }
  return JAW_STATUS_OK;
}

/* ASCII STL, whole file: assimp's reader leaks, and can misread, on facets that do not
 * follow the grammar, so it is checked here line by line: "solid [name]", then facets of
 * "facet normal nx ny nz", "outer loop", three "vertex x y z", "endloop", "endfacet", and
 * "endsolid [name]" (several solids may follow each other). */
static jaw_status gate_stl_ascii(const char *path, unsigned long long max_bytes,
                                 unsigned long long max_triangles, jaw_error *err) {
  gate_reader r;
  char *line = NULL;
  unsigned long long size = 0;
  jaw_status st = text_open(path, max_bytes, &r, &line, &size, err);
  if (st != JAW_STATUS_OK) return st;
  /* what the next line must be */
  enum { SOLID, FACET_OR_END, OUTER, VERTEX, ENDLOOP, ENDFACET, AFTER } want = SOLID;
  static const char *const wanted[] = {
      "solid", "facet normal or endsolid", "outer loop", "vertex", "endloop", "endfacet", "solid"};
  int corners = 0, solids = 0;
  unsigned long long facets = 0;
  char *tok[16];
  int nt = 0;
  for (;;) {
    int got = text_line(path, &r, line, tok, 15, &nt, err);
    if (got < 0) {
      st = err ? err->status : JAW_STATUS_ERR_FORMAT;
      break;
    }
    if (got == 0) {
      if (want != AFTER)
        st = gate_error(err, path, r.line, "the file ends where '%s' is expected (truncated?)",
                        wanted[want]);
      break;
    }
    if (nt == 0) continue;
    double v;
    int ok = 0;
    switch (want) {
    case SOLID:
    case AFTER:
      ok = strcmp(tok[0], "solid") == 0;
      if (ok) want = FACET_OR_END, ++solids;
      break;
    case FACET_OR_END:
      if (strcmp(tok[0], "endsolid") == 0) {
        ok = 1, want = AFTER;
        break;
      }
      ok = nt == 5 && strcmp(tok[0], "facet") == 0 && strcmp(tok[1], "normal") == 0 &&
           ply_float_token(tok[2], &v) && ply_float_token(tok[3], &v) &&
           ply_float_token(tok[4], &v);
      if (ok) want = OUTER;
      break;
    case OUTER:
      ok = nt == 2 && strcmp(tok[0], "outer") == 0 && strcmp(tok[1], "loop") == 0;
      if (ok) want = VERTEX, corners = 0;
      break;
    case VERTEX:
      ok = nt == 4 && strcmp(tok[0], "vertex") == 0 && ply_float_token(tok[1], &v) &&
           ply_float_token(tok[2], &v) && ply_float_token(tok[3], &v);
      if (ok && ++corners == 3) want = ENDLOOP;
      break;
    case ENDLOOP:
      ok = nt == 1 && strcmp(tok[0], "endloop") == 0;
      if (ok) want = ENDFACET;
      break;
    case ENDFACET:
      ok = nt == 1 && strcmp(tok[0], "endfacet") == 0;
      if (ok) want = FACET_OR_END, ++facets;
      break;
    }
    if (!ok) {
      st = gate_error(err, path, r.line,
                      "'%s' expected in this ASCII STL file%s (a facet is 'facet normal nx ny "
                      "nz', 'outer loop', three 'vertex x y z', 'endloop', 'endfacet')",
                      wanted[want], want == VERTEX ? " with three decimal coordinates" : "");
      break;
    }
    if (max_triangles > 0 && facets > max_triangles) {
      st = gate_error(err, path, r.line, "more than the limit of %llu triangles", max_triangles);
      break;
    }
  }
  (void)solids;
  free(line);
  fclose(r.f);
  return st;
}

/* Binary STL: 80-byte header, a 32-bit little-endian count, 50 bytes per triangle. A file
 * starting "solid" whose size does not match its count as binary is ASCII (as assimp decides)
 * and is checked by gate_stl_ascii. */
static jaw_status gate_stl(const char *path, const unsigned char *head, size_t n,
                           unsigned long long size, unsigned long long max_bytes,
                           unsigned long long max_triangles, jaw_error *err) {
  int solid = n >= 5 && memcmp(head, "solid", 5) == 0;
  if (n < 84) {
    if (solid) return gate_stl_ascii(path, max_bytes, max_triangles, err);
    return gate_error(err, path, 0, "a binary STL file needs at least 84 bytes, it has %llu", size);
  }
  unsigned long long tris = (unsigned long long)head[80] | (unsigned long long)head[81] << 8 |
                            (unsigned long long)head[82] << 16 | (unsigned long long)head[83] << 24;
  if (solid && 84 + 50 * tris != size) return gate_stl_ascii(path, max_bytes, max_triangles, err);
  if (84 + 50 * tris > size)
    return gate_error(err, path, 0,
                      "the binary STL header declares %llu triangles, which need %llu bytes; the "
                      "file has %llu (truncated?)",
                      tris, 84 + 50 * tris, size);
  if (max_triangles > 0 && tris > max_triangles)
    return gate_error(err, path, 0, "%llu triangles, more than the limit of %llu", tris,
                      max_triangles);
  return JAW_STATUS_OK;
}

/* An OBJ reference "i", "i/j", "i//k" or "i/j/k": each index a non-zero integer within the
 * counts read so far (negative: relative to the end). */
static int obj_ref_ok(const char *t, const unsigned long long count[3]) {
  for (int part = 0; part < 3; ++part) {
    if (*t == 0) return part > 0;
    if (*t == '/') {
      if (part == 0) return 0;
      ++t;
      continue;
    }
    const char *p = t + (*t == '-');
    if (!isdigit((unsigned char)*p)) return 0;
    errno = 0;
    char *end;
    long long i = strtoll(t, &end, 10);
    if (errno == ERANGE || i == 0) return 0;
    unsigned long long mag = i < 0 ? (unsigned long long)(-(i + 1)) + 1 : (unsigned long long)i;
    if (mag > count[part]) return 0;
    t = end;
    if (*t == '/')
      ++t;
    else if (*t)
      return 0;
  }
  return *t == 0;
}

/* OBJ, whole file: assimp's OBJ reader leaks on malformed statements and opens the files
 * that mtllib names, so the file is checked here line by line: comments and blank lines,
 * v (3 to 7 numbers), vn (3), vt (1 to 3), f (3 or more references), l (2 or more), p (1 or
 * more), o, g, s, usemtl, and mtllib whose files must be regular files if they exist;
 * every index within the vertices (texture coordinates, normals) defined before it. */
static jaw_status gate_obj(const char *path, unsigned long long max_bytes,
                           unsigned long long max_triangles, jaw_error *err) {
  gate_reader r;
  char *line = NULL;
  unsigned long long size = 0;
  jaw_status st = text_open(path, max_bytes, &r, &line, &size, err);
  if (st != JAW_STATUS_OK) return st;
  unsigned long long count[3] = {0, 0, 0}, tris = 0; /* v, vt, vn */
  char *tok[1024];
  int nt = 0;
  for (;;) {
    int got = text_line(path, &r, line, tok, 1023, &nt, err);
    if (got < 0) {
      st = err ? err->status : JAW_STATUS_ERR_FORMAT;
      break;
    }
    if (got == 0) break;
    if (nt == 0 || tok[0][0] == '#') continue;
    if (nt > 1023) {
      st = gate_error(err, path, r.line, "more than 1022 values on one line");
      break;
    }
    const char *k = tok[0];
    double v;
    int ok = 1, nums = 0;
    if (strcmp(k, "v") == 0 || strcmp(k, "vn") == 0 || strcmp(k, "vt") == 0) {
      int lo = k[1] == 0 ? 3 : k[1] == 'n' ? 3 : 1, hi = k[1] == 0 ? 7 : 3;
      nums = nt - 1;
      ok = nums >= lo && nums <= hi;
      for (int i = 1; ok && i < nt; ++i)
        ok = ply_float_token(tok[i], &v);
      if (!ok) {
        st = gate_error(err, path, r.line, "'%s' needs %d to %d decimal numbers", k, lo, hi);
        break;
      }
      ++count[k[1] == 0 ? 0 : k[1] == 't' ? 1 : 2];
    } else if (strcmp(k, "f") == 0 || strcmp(k, "l") == 0 || strcmp(k, "p") == 0) {
      int least = k[0] == 'f' ? 3 : k[0] == 'l' ? 2 : 1;
      if (nt - 1 < least) {
        st = gate_error(err, path, r.line, "'%s' needs at least %d vertex references", k, least);
        break;
      }
      for (int i = 1; ok && i < nt; ++i)
        if (!(ok = obj_ref_ok(tok[i], count)))
          st = gate_error(err, path, r.line,
                          "'%s' is not a reference to a vertex defined before it (%llu "
                          "vertices, %llu texture coordinates, %llu normals so far)",
                          tok[i], count[0], count[1], count[2]);
      if (!ok) break;
      if (k[0] == 'f') tris += (unsigned long long)(nt - 3);
      if (max_triangles > 0 && tris > max_triangles) {
        st = gate_error(err, path, r.line, "more than the limit of %llu triangles", max_triangles);
        break;
      }
    } else if (strcmp(k, "mtllib") == 0) {
      /* assimp opens these: a FIFO or device would block it */
      char dir[1024];
      const char *slash = strrchr(path, '/');
      snprintf(dir, sizeof(dir), "%.*s", slash ? (int)(slash - path) : 1, slash ? path : ".");
      for (int i = 1; ok && i < nt; ++i) {
        char lib[2048];
        struct stat sb;
        snprintf(lib, sizeof(lib), "%s/%s", dir, tok[i]);
        if (stat(lib, &sb) == 0 && !S_ISREG(sb.st_mode)) {
          st = gate_error(err, path, r.line, "material library '%s' is not a regular file", lib);
          ok = 0;
        }
      }
      if (!ok) break;
    } else if (strcmp(k, "o") && strcmp(k, "g") && strcmp(k, "s") && strcmp(k, "usemtl")) {
      st = gate_error(err, path, r.line,
                      "unsupported OBJ statement '%.40s' (jawsim reads v, vn, vt, f, l, p, o, g, "
                      "s, usemtl and mtllib)",
                      k);
      break;
    }
  }
  free(line);
  fclose(r.f);
  return st;
}

/* Split line `s` (NUL-terminated, modified) into at most `cap` blank-separated tokens; the
 * count, or cap + 1 when there are more. */
static int off_tokens(char *s, char **tok, int cap) {
  int n = 0;
  for (char *p = s;;) {
    while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
      *p++ = 0;
    if (!*p) return n;
    if (n == cap) return cap + 1;
    tok[n++] = p;
    while (*p && *p != ' ' && *p != '\t' && *p != '\r' && *p != '\n')
      ++p;
  }
}

/* Is token t an index of [0, n)? */
static int off_index(const char *t, unsigned long long n, unsigned long long *out) {
  int ok = 1;
  unsigned long long v = parse_count(t, &ok);
  if (!ok || v >= n) return 0;
  *out = v;
  return 1;
}

/* Most corners of one OFF face. */
#define GATE_OFF_MAX_CORNERS 64

/* OFF, whole file: assimp's OFF reader trusts the counts and the face indices (an index
 * past the vertices crashes it), so the body is read here line by line first: the keyword
 * "OFF" (the COFF, NOFF, 4OFF, nOFF and ST variants are refused), comments and blank lines
 * before the counts, the vertex, face and edge counts (on the keyword's line or the next),
 * then exactly `vertices` lines of three decimal coordinates (up to four colour values
 * after them), then `faces` lines of a corner count k (3..64) and k vertex indices (up to
 * four colour values after them). Errors give the line. */
static jaw_status gate_off(const char *path, unsigned long long max_bytes,
                           unsigned long long max_triangles, jaw_error *err) {
  gate_reader r;
  char *line = NULL;
  unsigned long long size = 0;
  jaw_status st = text_open(path, max_bytes, &r, &line, &size, err);
  if (st != JAW_STATUS_OK) return st;
  enum { KEYWORD, COUNTS, VERTICES, FACES, TAIL } stage = KEYWORD;
  unsigned long long nv = 0, nf = 0, done = 0;
  while (st == JAW_STATUS_OK && stage != TAIL) {
    char *tok[16];
    int nt = 0;
    int got = text_line(path, &r, line, tok, 15, &nt, err);
    if (got < 0) {
      st = err ? err->status : JAW_STATUS_ERR_FORMAT;
      break;
    }
    long ln = r.line;
    if (got == 0) {
      if (stage == KEYWORD || stage == COUNTS)
        st = gate_error(err, path, ln, "an OFF file needs its vertex and face counts");
      else
        st =
            gate_error(err, path, ln,
                       "the file ends after %llu of its %llu %s (truncated, or the counts are "
                       "wrong)",
                       done, stage == VERTICES ? nv : nf, stage == VERTICES ? "vertices" : "faces");
      break;
    }
    int comment = nt > 0 && tok[0][0] == '#';
    if (stage == KEYWORD) {
      if (nt == 0 || comment) continue;
      if (strcmp(tok[0], "OFF") != 0) {
        st = gate_error(err, path, ln,
                        "'%s': jawsim reads plain OFF files (the keyword OFF, then x y z "
                        "vertices)",
                        tok[0]);
        break;
      }
      stage = COUNTS;
      if (nt == 1) continue;
      for (int i = 1; i < nt && i < 16; ++i) /* the counts on the keyword's line */
        tok[i - 1] = tok[i];
      --nt;
    }
    if (stage == COUNTS) {
      if (nt == 0 || comment) continue;
      int ok1 = 1, ok2 = 1, ok3 = 1;
      if (nt > 3) ok3 = 0;
      nv = parse_count(tok[0], &ok1);
      nf = nt >= 2 ? parse_count(tok[1], &ok2) : (ok2 = 0);
      if (nt == 3) parse_count(tok[2], &ok3);
      if (!ok1 || !ok2 || !ok3) {
        st = gate_error(err, path, ln,
                        "an OFF file needs its vertex, face and edge counts (three whole "
                        "numbers) here");
        break;
      }
      if (sat_add_mul(sat_add_mul(0, 6, nv), 8, nf) > size) {
        st = gate_error(err, path, ln,
                        "the OFF header declares %llu vertices and %llu faces, more than the "
                        "file's %llu bytes can hold (truncated, or the counts are wrong)",
                        nv, nf, size);
        break;
      }
      if (max_triangles > 0 && nf > max_triangles) {
        st = gate_error(err, path, ln, "%llu faces, more than the limit of %llu triangles", nf,
                        max_triangles);
        break;
      }
      stage = nv > 0 ? VERTICES : nf > 0 ? FACES : TAIL;
      done = 0;
      continue;
    }
    if (nt == 0 || comment) {
      st = gate_error(err, path, ln, "a %s line inside the %s list", nt ? "comment" : "blank",
                      stage == VERTICES ? "vertex" : "face");
      break;
    }
    double v;
    if (stage == VERTICES) {
      int ok = nt >= 3 && nt <= 7;
      for (int i = 0; ok && i < nt; ++i)
        ok = jaw_number_parse(tok[i], &v);
      if (!ok) {
        st = gate_error(err, path, ln,
                        "vertex %llu: three decimal coordinates (and up to four colour "
                        "values) expected",
                        done);
        break;
      }
      if (++done == nv) {
        stage = nf > 0 ? FACES : TAIL;
        done = 0;
      }
      continue;
    }
    /* FACES */
    int okk = 1;
    unsigned long long k = parse_count(tok[0], &okk), idx;
    if (!okk || k < 3 || k > GATE_OFF_MAX_CORNERS || (unsigned long long)nt < 1 + k ||
        (unsigned long long)nt > 5 + k) {
      st = gate_error(err, path, ln,
                      "face %llu: a corner count (3 to %d), that many vertex indices and up to "
                      "four colour values expected",
                      done, GATE_OFF_MAX_CORNERS);
      break;
    }
    for (unsigned long long i = 1; st == JAW_STATUS_OK && i <= k; ++i)
      if (!off_index(tok[i], nv, &idx))
        st = gate_error(err, path, ln, "face %llu: '%s' is not a vertex index (0 to %llu)", done,
                        tok[i], nv - 1);
    for (int i = (int)k + 1; st == JAW_STATUS_OK && i < nt; ++i)
      if (!jaw_number_parse(tok[i], &v))
        st = gate_error(err, path, ln, "face %llu: '%s' is not a colour value", done, tok[i]);
    if (st == JAW_STATUS_OK && ++done == nf) stage = TAIL;
  }
  free(line);
  fclose(r.f);
  return st;
}

jaw_status jaw_mesh_gate(const char *path, unsigned long long max_bytes,
                         unsigned long long max_triangles, jaw_error *err) {
  FILE *f = NULL;
  unsigned long long size = 0;
  jaw_status st = jaw_file_open(path, "mesh file", max_bytes, &f, &size, err);
  if (st != JAW_STATUS_OK) return st;
  char *head = malloc(GATE_HEAD_BYTES);
  if (!head) {
    fclose(f);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, -1, -1, NULL, -1,
                         "mesh file '%s': out of memory", path);
  }
  size_t n = fread(head, 1, GATE_HEAD_BYTES, f);
  int rd_err = ferror(f);
  fclose(f);
  if (rd_err) {
    free(head);
    return jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1,
                         "cannot read mesh file '%s'", path);
  }
  if (n == 0) {
    free(head);
    return jaw_error_set(err, JAW_STATUS_ERR_MESH, path, -1, -1, NULL, -1,
                         "mesh file '%s' is empty (0 bytes, no triangles)", path);
  }
  const char *dot = strrchr(path, '.');
  int is_stl = dot && (strcmp(dot, ".stl") == 0 || strcmp(dot, ".STL") == 0);
  int is_off = dot && (strcmp(dot, ".off") == 0 || strcmp(dot, ".OFF") == 0);
  if (n >= 4 && memcmp(head, "ply", 3) == 0 && (head[3] == '\n' || head[3] == '\r'))
    st = gate_ply(path, head, n, size, max_bytes, max_triangles, err);
  else if (is_off || (n >= 3 && memcmp(head, "OFF", 3) == 0))
    st = gate_off(path, max_bytes, max_triangles, err);
  else if (is_stl)
    st = gate_stl(path, (const unsigned char *)head, n, size, max_bytes, max_triangles, err);
  else if (dot && (strcmp(dot, ".obj") == 0 || strcmp(dot, ".OBJ") == 0))
    st = gate_obj(path, max_bytes, max_triangles, err);
  else if (dot && (strcmp(dot, ".ply") == 0 || strcmp(dot, ".PLY") == 0))
    st = gate_error(err, path, 1, "a PLY file starts with the line 'ply'");
  free(head);
  return st;
}
