/* The checks a mesh file passes before assimp reads it (see mesh_gate.h). assimp's PLY
 * reader loops forever on a header without `end_header` and its PLY and OFF readers can
 * crash the process on counts that the file cannot hold, so the header is read here first
 * and the counts are held against the file's size. */
#include "mesh/mesh_gate.h"

#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/file_open.h"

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

/* Size in bytes of a PLY scalar type, 0 if unknown. */
static int ply_type_size(const char *t) {
  static const struct {
    const char *name;
    int size;
  } types[] = {{"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},
               {"short", 2}, {"ushort", 2},  {"int16", 2},  {"uint16", 2},
               {"int", 4},   {"uint", 4},    {"int32", 4},  {"uint32", 4},
               {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  for (size_t i = 0; i < sizeof(types) / sizeof(types[0]); ++i)
    if (strcmp(t, types[i].name) == 0) return types[i].size;
  return 0;
}

/* Parse an unsigned decimal count; 0 on failure (*ok = 0). */
static unsigned long long parse_count(const char *s, int *ok) {
  char *end;
  if (!isdigit((unsigned char)*s)) {
    *ok = 0;
    return 0;
  }
  unsigned long long v = strtoull(s, &end, 10);
  *ok = (*end == 0 || isspace((unsigned char)*end));
  return v;
}

/* PLY: the header up to end_header, its elements, and the least the body can take. */
static jaw_status gate_ply(const char *path, const char *head, size_t n, unsigned long long size,
                           unsigned long long max_triangles, jaw_error *err) {
  const char *end_tag = NULL;
  int binary = 0, format_seen = 0;
  unsigned long long min_body = 0; /* bytes the declared elements take at least */
  unsigned long long faces = 0;
  /* the current element: count, and the least size of one (binary: bytes; ascii: values) */
  unsigned long long count = 0, one = 0;
  int in_element = 0;
  long line = 0;
  size_t pos = 0;
  char buf[256];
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
    if (memchr(buf, 0, len)) return gate_error(err, path, line, "the PLY header holds a NUL byte");
    char w0[64] = "", w1[64] = "", w2[64] = "", w3[64] = "", w4[64] = "";
    int nw = sscanf(buf, "%63s %63s %63s %63s %63s", w0, w1, w2, w3, w4);
    if (line == 1) {
      if (strcmp(w0, "ply") != 0)
        return gate_error(err, path, line, "a PLY file starts with the line 'ply'");
      continue;
    }
    if (nw <= 0 || strcmp(w0, "comment") == 0 || strcmp(w0, "obj_info") == 0) continue;
    if (strcmp(w0, "end_header") == 0) {
      end_tag = head + pos;
      break;
    }
    if (strcmp(w0, "format") == 0) {
      if (strcmp(w1, "ascii") == 0)
        binary = 0;
      else if (strcmp(w1, "binary_little_endian") == 0 || strcmp(w1, "binary_big_endian") == 0)
        binary = 1;
      else
        return gate_error(err, path, line, "unknown PLY format '%s'", w1);
      format_seen = 1;
      continue;
    }
    if (strcmp(w0, "element") == 0) {
      if (in_element) min_body += count * one;
      int ok = nw >= 3;
      count = ok ? parse_count(w2, &ok) : 0;
      if (!ok) return gate_error(err, path, line, "PLY element '%s' without a count", w1);
      if (strcmp(w1, "face") == 0) faces = count;
      one = 0;
      in_element = 1;
      continue;
    }
    if (strcmp(w0, "property") == 0) {
      if (!in_element)
        return gate_error(err, path, line, "PLY property '%s' before any element",
                          nw >= 3 ? w2 : w1);
      if (strcmp(w1, "list") == 0) {
        int cs = ply_type_size(w2), is = ply_type_size(w3);
        if (nw < 5 || !cs || !is)
          return gate_error(err, path, line, "PLY list property with unknown types: '%s'", buf);
        /* a face list holds at least 3 indices; other lists at least their count */
        unsigned long long least =
            strcmp(w4, "vertex_indices") == 0 || strcmp(w4, "vertex_index") == 0 ? 3 : 0;
        one += binary ? (unsigned long long)cs + least * (unsigned long long)is : 1 + least;
      } else {
        int ts = ply_type_size(w1);
        if (nw < 3 || !ts)
          return gate_error(err, path, line, "PLY property of unknown type '%s'", w1);
        one += binary ? (unsigned long long)ts : 1;
      }
      continue;
    }
    return gate_error(err, path, line, "unknown PLY header line '%s'", buf);
  }
  if (!end_tag)
    return gate_error(
        err, path, 0,
        "the PLY header has no 'end_header' line within its first %zu bytes (the file has %llu)", n,
        size);
  if (!format_seen) return gate_error(err, path, 0, "the PLY header has no 'format' line");
  if (in_element) min_body += count * one;
  unsigned long long header = (unsigned long long)(end_tag - head);
  /* ascii: every value takes at least one character and one separator */
  unsigned long long need = binary ? min_body : 2 * min_body;
  if (header + need > size)
    return gate_error(err, path, 0,
                      "the PLY header declares elements that need at least %llu bytes, the file "
                      "has %llu (truncated, or the counts are wrong)",
                      header + need, size);
  if (max_triangles > 0 && faces > max_triangles)
    return gate_error(err, path, 0, "%llu faces, more than the limit of %llu triangles", faces,
                      max_triangles);
  return JAW_STATUS_OK;
}

/* Binary STL: 80-byte header, a 32-bit little-endian count, 50 bytes per triangle. ASCII STL
 * (starting "solid" with no binary size match) is left to assimp. */
static jaw_status gate_stl(const char *path, const unsigned char *head, size_t n,
                           unsigned long long size, unsigned long long max_triangles,
                           jaw_error *err) {
  if (n < 84) {
    if (n >= 5 && memcmp(head, "solid", 5) == 0) return JAW_STATUS_OK; /* a tiny ASCII file */
    return gate_error(err, path, 0, "a binary STL file needs at least 84 bytes, it has %llu", size);
  }
  unsigned long long tris = (unsigned long long)head[80] | (unsigned long long)head[81] << 8 |
                            (unsigned long long)head[82] << 16 | (unsigned long long)head[83] << 24;
  int ascii = memcmp(head, "solid", 5) == 0 && 84 + 50 * tris != size;
  if (ascii) return JAW_STATUS_OK;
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

/* OFF: "OFF", then vertex, face and edge counts; a vertex takes at least 6 characters
 * ("0 0 0\n"), a face at least 8 ("3 0 1 2\n"). */
static jaw_status gate_off(const char *path, const char *head, size_t n, unsigned long long size,
                           unsigned long long max_triangles, jaw_error *err) {
  char buf[512];
  size_t len = n < sizeof(buf) - 1 ? n : sizeof(buf) - 1;
  memcpy(buf, head, len);
  buf[len] = 0;
  const char *p = buf + 3;
  /* skip comments and blank lines to the counts */
  for (;;) {
    while (*p && isspace((unsigned char)*p))
      ++p;
    if (*p != '#') break;
    while (*p && *p != '\n')
      ++p;
  }
  unsigned long long nv, nf;
  if (sscanf(p, "%llu %llu", &nv, &nf) != 2)
    return gate_error(err, path, 0, "an OFF file needs its vertex and face counts");
  if (6 * nv + 8 * nf > size)
    return gate_error(err, path, 0,
                      "the OFF header declares %llu vertices and %llu faces, more than its %llu "
                      "bytes can hold (truncated, or the counts are wrong)",
                      nv, nf, size);
  if (max_triangles > 0 && nf > max_triangles)
    return gate_error(err, path, 0, "%llu faces, more than the limit of %llu triangles", nf,
                      max_triangles);
  return JAW_STATUS_OK;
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
  if (n >= 4 && memcmp(head, "ply", 3) == 0 && (head[3] == '\n' || head[3] == '\r'))
    st = gate_ply(path, head, n, size, max_triangles, err);
  else if (n >= 3 && memcmp(head, "OFF", 3) == 0)
    st = gate_off(path, head, n, size, max_triangles, err);
  else if (is_stl)
    st = gate_stl(path, (const unsigned char *)head, n, size, max_triangles, err);
  else if (dot && (strcmp(dot, ".ply") == 0 || strcmp(dot, ".PLY") == 0))
    st = gate_error(err, path, 1, "a PLY file starts with the line 'ply'");
  free(head);
  return st;
}
