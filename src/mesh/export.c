/* Mesh export: binary PLY, binary STL, OBJ; written atomically (core/atomic_file.h). */
#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/atomic_file.h"
#include "core/vec.h"
#include "jawsim/mesh.h"

/* Output formats chosen by extension. */
typedef enum jaw_export_format {
  JAW_EXPORT_NONE,
  JAW_EXPORT_PLY,
  JAW_EXPORT_STL,
  JAW_EXPORT_OBJ
} jaw_export_format;

/* Format from the file name's extension (case-insensitive). */
static jaw_export_format export_format(const char *path) {
  const char *dot = strrchr(path, '.');
  const char *slash = strrchr(path, '/');
  if (!dot || (slash && dot < slash)) return JAW_EXPORT_NONE;
  char ext[8] = {0};
  size_t n = strlen(dot + 1);
  if (n == 0 || n >= sizeof(ext)) return JAW_EXPORT_NONE;
  for (size_t i = 0; i < n && i < sizeof(ext) - 1; ++i)
    ext[i] = (char)tolower((unsigned char)dot[1 + i]);
  if (!strcmp(ext, "ply")) return JAW_EXPORT_PLY;
  if (!strcmp(ext, "stl")) return JAW_EXPORT_STL;
  if (!strcmp(ext, "obj")) return JAW_EXPORT_OBJ;
  return JAW_EXPORT_NONE;
}

/* A buffered writer that remembers the first I/O failure. */
typedef struct jaw_writer {
  FILE *f;
  unsigned char buf[1 << 16];
  size_t used;
  int failed;
} jaw_writer;

static void writer_flush(jaw_writer *w) {
  if (w->used && !w->failed && fwrite(w->buf, 1, w->used, w->f) != w->used) w->failed = 1;
  w->used = 0;
}

static void writer_bytes(jaw_writer *w, const void *p, size_t n) {
  const unsigned char *c = p;
  while (n) {
    if (w->used == sizeof(w->buf)) writer_flush(w);
    size_t k = sizeof(w->buf) - w->used;
    if (k > n) k = n;
    memcpy(w->buf + w->used, c, k);
    w->used += k;
    c += k;
    n -= k;
  }
}

/* Little-endian scalars, independent of the host byte order. */
static void writer_u32(jaw_writer *w, uint32_t v) {
  unsigned char b[4] = {(unsigned char)v, (unsigned char)(v >> 8), (unsigned char)(v >> 16),
                        (unsigned char)(v >> 24)};
  writer_bytes(w, b, 4);
}
static void writer_u16(jaw_writer *w, uint16_t v) {
  unsigned char b[2] = {(unsigned char)v, (unsigned char)(v >> 8)};
  writer_bytes(w, b, 2);
}
static void writer_f32(jaw_writer *w, double v) {
  float f = (float)v;
  uint32_t u;
  memcpy(&u, &f, 4);
  writer_u32(w, u);
}

/* Big-endian scalars (PLY; see write_ply). */
static void writer_u32_be(jaw_writer *w, uint32_t v) {
  unsigned char b[4] = {(unsigned char)(v >> 24), (unsigned char)(v >> 16), (unsigned char)(v >> 8),
                        (unsigned char)v};
  writer_bytes(w, b, 4);
}
static void writer_f32_be(jaw_writer *w, double v) {
  float f = (float)v;
  uint32_t u;
  memcpy(&u, &f, 4);
  writer_u32_be(w, u);
}

static void writer_str(jaw_writer *w, const char *s) { writer_bytes(w, s, strlen(s)); }

/* Binary big-endian PLY; labels become an extra face property "label". Big-endian because
 * assimp (5.2) skips whitespace bytes after end_header, so a little-endian file whose first
 * float starts with 0x0a, 0x0d, 0x20 or 0x09 is read shifted by a byte; a big-endian float's
 * first byte is its sign and exponent, which are never whitespace for coordinates between
 * 1e-18 and 1e38 mm in size (or 0). */
static void write_ply(jaw_writer *w, const jaw_mesh *m, int dbl) {
  char head[512];
  const char *ty = dbl ? "double" : "float";
  snprintf(head, sizeof(head),
           "ply\nformat binary_big_endian 1.0\ncomment jawsim\nelement vertex %d\n"
           "property %s x\nproperty %s y\nproperty %s z\nelement face %d\n"
           "property list uchar int vertex_indices\n%send_header\n",
           m->num_vertices, ty, ty, ty, m->num_triangles, m->labels ? "property int label\n" : "");
  writer_str(w, head);
  for (int i = 0; i < 3 * m->num_vertices; ++i) {
    if (!dbl) {
      writer_f32_be(w, m->vertices[i]);
      continue;
    }
    uint64_t u;
    memcpy(&u, &m->vertices[i], sizeof(u));
    writer_u32_be(w, (uint32_t)(u >> 32));
    writer_u32_be(w, (uint32_t)u);
  }
  for (int t = 0; t < m->num_triangles; ++t) {
    unsigned char three = 3;
    writer_bytes(w, &three, 1);
    for (int k = 0; k < 3; ++k)
      writer_u32_be(w, (uint32_t)m->triangles[3 * t + k]);
    if (m->labels) writer_u32_be(w, (uint32_t)m->labels[t]);
  }
}

/* Binary STL with a fixed 80-byte header and per-facet unit normals. */
static void write_stl(jaw_writer *w, const jaw_mesh *m) {
  unsigned char head[80];
  memset(head, 0, sizeof(head));
  memcpy(head, "jawsim", 6);
  writer_bytes(w, head, sizeof(head));
  writer_u32(w, (uint32_t)m->num_triangles);
  for (int t = 0; t < m->num_triangles; ++t) {
    const double *p[3];
    for (int k = 0; k < 3; ++k)
      p[k] = &m->vertices[3 * m->triangles[3 * t + k]];
    jaw_v3 a = jaw_v3_load(p[0]);
    jaw_v3 n = jaw_v3_cross(jaw_v3_sub(jaw_v3_load(p[1]), a), jaw_v3_sub(jaw_v3_load(p[2]), a));
    double len = jaw_v3_norm(n), nk[3] = {n.x, n.y, n.z};
    for (int k = 0; k < 3; ++k)
      writer_f32(w, len > 0 ? nk[k] / len : 0.0);
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        writer_f32(w, p[j][k]);
    writer_u16(w, 0);
  }
}

/* Wavefront OBJ text, 9 significant digits (17 in double precision), 1-based indices. */
static void write_obj(jaw_writer *w, const jaw_mesh *m, int dbl) {
  char line[128];
  writer_str(w, "# jawsim\n");
  for (int i = 0; i < m->num_vertices; ++i) {
    const double *v = &m->vertices[3 * i];
    snprintf(line, sizeof(line), "v %.*g %.*g %.*g\n", dbl ? 17 : 9, v[0], dbl ? 17 : 9, v[1],
             dbl ? 17 : 9, v[2]);
    writer_str(w, line);
  }
  for (int t = 0; t < m->num_triangles; ++t) {
    const int *f = &m->triangles[3 * t];
    snprintf(line, sizeof(line), "f %d %d %d\n", f[0] + 1, f[1] + 1, f[2] + 1);
    writer_str(w, line);
  }
}

jaw_mesh_write_def jaw_mesh_write_def_default(void) {
  jaw_mesh_write_def d = {0};
  return d;
}

jaw_status jaw_mesh_write(const jaw_mesh *m, const char *path, jaw_error *err) {
  jaw_mesh_write_def d = jaw_mesh_write_def_default();
  return jaw_mesh_write_as(m, path, &d, err);
}

jaw_status jaw_mesh_write_as(const jaw_mesh *m, const char *path, const jaw_mesh_write_def *def,
                             jaw_error *err) {
  int dbl = def && def->double_precision;
  if (!m || !path || !path[0])
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, NULL, -1,
                         "mesh write: no mesh or no path");
  if (m->num_vertices < 0 || m->num_triangles < 0 || (m->num_vertices && !m->vertices) ||
      (m->num_triangles && !m->triangles))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, NULL, -1,
                         "mesh write: invalid mesh arrays");
  jaw_export_format fmt = export_format(path);
  if (fmt == JAW_EXPORT_NONE)
    return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, -1, -1, NULL, -1,
                         "mesh write: unknown extension of '%s' (use .ply, .stl or .obj)", path);
  jaw_writer *w = calloc(1, sizeof(*w));
  if (!w)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, -1, -1, NULL, -1,
                         "mesh write: out of memory");
  jaw_atomic_file af;
  jaw_status st = jaw_atomic_open(&af, path, err);
  if (st != JAW_STATUS_OK) {
    free(w);
    return st;
  }
  w->f = af.f;
  switch (fmt) {
  case JAW_EXPORT_PLY: write_ply(w, m, dbl); break;
  case JAW_EXPORT_STL: write_stl(w, m); break;
  case JAW_EXPORT_OBJ: write_obj(w, m, dbl); break;
  case JAW_EXPORT_NONE: break;
  }
  writer_flush(w); /* a failed fwrite leaves the stream's error flag for the commit */
  st = jaw_atomic_commit(&af, err);
  free(w);
  return st;
}
