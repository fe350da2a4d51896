/* Mesh containers: create, clone, destroy, bounds, transform, units. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "jawsim/mesh.h"

jaw_status jaw_length_unit_parse(const char *s, jaw_length_unit *out, jaw_error *err) {
  if (!s || !out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "length unit: NULL argument");
  if (strcmp(s, "mm") == 0)
    *out = JAW_LENGTH_UNIT_MM;
  else if (strcmp(s, "cm") == 0)
    *out = JAW_LENGTH_UNIT_CM;
  else if (strcmp(s, "m") == 0)
    *out = JAW_LENGTH_UNIT_M;
  else
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "unknown length unit '%s' (known: mm, cm, m)", s);
  return JAW_STATUS_OK;
}

double jaw_length_unit_scale(jaw_length_unit u) {
  switch (u) {
  case JAW_LENGTH_UNIT_MM: return 1.0;
  case JAW_LENGTH_UNIT_CM: return 10.0;
  case JAW_LENGTH_UNIT_M: return 1000.0;
  default: break;
  }
  return 1.0;
}

jaw_status jaw_mesh_create(int num_vertices, const double *vertices, int num_triangles,
                           const int *triangles, jaw_mesh **out, jaw_error *err) {
  *out = NULL;
  if (num_vertices < 0 || num_triangles < 0 || (num_vertices && !vertices) ||
      (num_triangles && !triangles))
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "mesh: invalid array sizes");
  for (int i = 0; i < 3 * num_triangles; ++i) {
    if (triangles[i] < 0 || triangles[i] >= num_vertices) {
      jaw_error_set(err, JAW_STATUS_ERR_MESH, NULL, -1, -1, NULL, i / 3,
                    "mesh: triangle %d refers to vertex %d, but there are %d vertices", i / 3,
                    triangles[i], num_vertices);
      return JAW_STATUS_ERR_MESH;
    }
  }
  jaw_mesh *m = calloc(1, sizeof(*m));
  if (!m)
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "mesh: out of memory");
  m->num_vertices = num_vertices;
  m->num_triangles = num_triangles;
  m->vertices = malloc(sizeof(double) * 3 * (size_t)(num_vertices ? num_vertices : 1));
  m->triangles = malloc(sizeof(int) * 3 * (size_t)(num_triangles ? num_triangles : 1));
  if (!m->vertices || !m->triangles) {
    jaw_mesh_destroy(m);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "mesh: out of memory");
  }
  if (num_vertices) memcpy(m->vertices, vertices, sizeof(double) * 3 * (size_t)num_vertices);
  if (num_triangles) memcpy(m->triangles, triangles, sizeof(int) * 3 * (size_t)num_triangles);
  *out = m;
  return JAW_STATUS_OK;
}

jaw_status jaw_mesh_clone(const jaw_mesh *src, jaw_mesh **out, jaw_error *err) {
  if (!out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "mesh clone: NULL output");
  *out = NULL;
  if (!src)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "mesh clone: NULL mesh");
  jaw_mesh *m = NULL;
  jaw_status st = jaw_mesh_create(src->num_vertices, src->vertices, src->num_triangles,
                                  src->triangles, &m, err);
  if (st != JAW_STATUS_OK) return st;
  if (src->labels) {
    m->labels = malloc(sizeof(int) * (size_t)(src->num_triangles ? src->num_triangles : 1));
    if (!m->labels) {
      jaw_mesh_destroy(m);
      return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                           "mesh clone: out of memory");
    }
    memcpy(m->labels, src->labels, sizeof(int) * (size_t)src->num_triangles);
  }
  *out = m;
  return JAW_STATUS_OK;
}

void jaw_mesh_destroy(jaw_mesh *m) {
  if (!m) return;
  free(m->vertices);
  free(m->triangles);
  free(m->labels);
  free(m);
}

void jaw_mesh_bounds(const jaw_mesh *m, double lo[3], double hi[3]) {
  for (int k = 0; k < 3; ++k) {
    lo[k] = INFINITY;
    hi[k] = -INFINITY;
  }
  if (!m) return;
  for (int i = 0; i < m->num_vertices; ++i)
    for (int k = 0; k < 3; ++k) {
      double v = m->vertices[3 * i + k];
      if (v < lo[k]) lo[k] = v;
      if (v > hi[k]) hi[k] = v;
    }
}

int jaw_mesh_crop_sphere(jaw_mesh *m, const double c[3], double radius_mm) {
  if (!m || m->num_vertices <= 0) return 0;
  int *map = malloc(sizeof(int) * (size_t)m->num_vertices);
  if (!map) return -1;
  double r2 = radius_mm * radius_mm;
  for (int v = 0; v < m->num_vertices; ++v) {
    const double *p = &m->vertices[3 * v];
    double d2 = (p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) +
                (p[2] - c[2]) * (p[2] - c[2]);
    map[v] = d2 <= r2 ? 1 : 0; /* 1: near; then: used */
  }
  int nt = 0;
  for (int t = 0; t < m->num_triangles; ++t) {
    const int *T = &m->triangles[3 * t];
    if (!(map[T[0]] & 1) && !(map[T[1]] & 1) && !(map[T[2]] & 1)) continue;
    for (int k = 0; k < 3; ++k)
      m->triangles[3 * nt + k] = T[k];
    if (m->labels) m->labels[nt] = m->labels[t];
    for (int k = 0; k < 3; ++k)
      map[m->triangles[3 * nt + k]] |= 2;
    ++nt;
  }
  int nv = 0;
  for (int v = 0; v < m->num_vertices; ++v) {
    if (!(map[v] & 2)) {
      map[v] = -1;
      continue;
    }
    memmove(&m->vertices[3 * nv], &m->vertices[3 * v], 3 * sizeof(double));
    map[v] = nv++;
  }
  for (int i = 0; i < 3 * nt; ++i)
    m->triangles[i] = map[m->triangles[i]];
  m->num_vertices = nv;
  m->num_triangles = nt;
  free(map);
  return nt;
}

void jaw_mesh_transform(jaw_mesh *m, const double R[9], const double t[3]) {
  if (!m) return;
  for (int i = 0; i < m->num_vertices; ++i) {
    double *v = &m->vertices[3 * i];
    double x = v[0], y = v[1], z = v[2];
    for (int k = 0; k < 3; ++k)
      v[k] = R[3 * k] * x + R[3 * k + 1] * y + R[3 * k + 2] * z + t[k];
  }
}
