/* Meshes simplified for display (display_mesh.h). */
#include "output/display_mesh.h"

#include <math.h>
#include <meshoptimizer.h>
#include <stdlib.h>
#include <string.h>

jaw_display_kind jaw_display_mesh_kind(const jaw_model *model, int i) {
  const char *name = model->meshes[i].name;
  for (int c = 0; c < model->def.num_contacts; ++c) {
    const jaw_contact_def *cd = &model->def.contacts[c];
    if (cd->kind == JAW_CONTACT_KIND_OCCLUSION &&
        (!strcmp(cd->moving_mesh, name) || !strcmp(cd->fixed_mesh, name)))
      return JAW_DISPLAY_TEETH;
    if ((cd->kind == JAW_CONTACT_KIND_TMJ_LEFT || cd->kind == JAW_CONTACT_KIND_TMJ_RIGHT) &&
        !strcmp(cd->fixed_mesh, name))
      return JAW_DISPLAY_FOSSA;
  }
  if (strstr(name, "teeth") || strstr(name, "tooth")) return JAW_DISPLAY_TEETH;
  if (strstr(name, "fossa")) return JAW_DISPLAY_FOSSA;
  return JAW_DISPLAY_BONE;
}

const char *jaw_display_kind_name(jaw_display_kind k) {
  static const char *const names[JAW_DISPLAY_KIND_COUNT] = {"bone", "teeth", "fossa"};
  return k >= 0 && k < JAW_DISPLAY_KIND_COUNT ? names[k] : "bone";
}

void jaw_display_mesh_free(jaw_display_mesh *d) {
  if (!d) return;
  free(d->positions);
  free(d->normals);
  free(d->indices);
  free(d->source_vertex);
  memset(d, 0, sizeof(*d));
}

jaw_status jaw_display_mesh_build(const jaw_mesh *m, int max_triangles, jaw_display_mesh *out,
                                  jaw_error *err) {
  memset(out, 0, sizeof(*out));
  if (!m || m->num_triangles <= 0 || m->num_vertices <= 0)
    return jaw_error_set(err, JAW_STATUS_ERR_MESH, NULL, -1, -1, NULL, -1,
                         "display mesh: a mesh without triangles");
  size_t nv = (size_t)m->num_vertices, ni = 3 * (size_t)m->num_triangles;
  float *pos = malloc(nv * 3 * sizeof(float));
  unsigned *idx = malloc(ni * sizeof(unsigned));
  unsigned *dst = malloc(ni * sizeof(unsigned));
  unsigned *remap = malloc(nv * sizeof(unsigned));
  if (!pos || !idx || !dst || !remap) goto nomem;
  for (size_t i = 0; i < 3 * nv; ++i)
    pos[i] = (float)m->vertices[i];
  for (size_t i = 0; i < ni; ++i)
    idx[i] = (unsigned)m->triangles[i];
  size_t nd = ni;
  if (max_triangles > 0 && (size_t)max_triangles < (size_t)m->num_triangles) {
    float rel = 0.0f;
    /* error bound 1 (the whole extent): the triangle budget alone decides */
    nd = meshopt_simplify(dst, idx, ni, pos, nv, 3 * sizeof(float), 3 * (size_t)max_triangles, 1.0f,
                          0, &rel);
    out->error_mm = (double)rel * (double)meshopt_simplifyScale(pos, nv, 3 * sizeof(float));
  } else {
    memcpy(dst, idx, ni * sizeof(unsigned));
  }
  /* drop triangles of zero area (repeated or collinear corners): they draw nothing and would
   * leave their vertices without a normal */
  size_t kept = 0;
  for (size_t t = 0; t < nd / 3; ++t) {
    const double *a = m->vertices + 3 * (size_t)dst[3 * t];
    const double *b = m->vertices + 3 * (size_t)dst[3 * t + 1];
    const double *c = m->vertices + 3 * (size_t)dst[3 * t + 2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    if (n[0] * n[0] + n[1] * n[1] + n[2] * n[2] > 0) {
      memmove(dst + 3 * kept, dst + 3 * t, 3 * sizeof(unsigned));
      ++kept;
    }
  }
  nd = 3 * kept;
  if (nd == 0) {
    free(pos);
    free(idx);
    free(dst);
    free(remap);
    return jaw_error_set(err, JAW_STATUS_ERR_MESH, NULL, -1, -1, NULL, -1,
                         "display mesh: no triangle of non-zero area");
  }
  /* keep the vertices the triangles use, in first-use order */
  for (size_t v = 0; v < nv; ++v)
    remap[v] = ~0u;
  unsigned used = 0;
  for (size_t i = 0; i < nd; ++i)
    if (remap[dst[i]] == ~0u) remap[dst[i]] = used++;
  out->num_vertices = (int)used;
  out->num_triangles = (int)(nd / 3);
  out->positions = malloc((size_t)used * 3 * sizeof(float));
  out->normals = calloc((size_t)used * 3, sizeof(float));
  out->indices = malloc(nd * sizeof(unsigned));
  out->source_vertex = malloc((size_t)used * sizeof(int));
  if (!out->positions || !out->normals || !out->indices || !out->source_vertex) goto nomem;
  for (size_t v = 0; v < nv; ++v) {
    if (remap[v] == ~0u) continue;
    memcpy(out->positions + 3 * remap[v], pos + 3 * v, 3 * sizeof(float));
    out->source_vertex[remap[v]] = (int)v;
  }
  for (size_t i = 0; i < nd; ++i)
    out->indices[i] = remap[dst[i]];
  /* area-weighted normals, summed in double from the source coordinates */
  double *acc = calloc((size_t)used * 3, sizeof(double));
  if (!acc) goto nomem;
  for (size_t t = 0; t < nd / 3; ++t) {
    const unsigned *tri = out->indices + 3 * t;
    const double *a = m->vertices + 3 * (size_t)out->source_vertex[tri[0]];
    const double *b = m->vertices + 3 * (size_t)out->source_vertex[tri[1]];
    const double *c = m->vertices + 3 * (size_t)out->source_vertex[tri[2]];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i)
        acc[3 * tri[k] + i] += n[i];
  }
  for (unsigned v = 0; v < used; ++v) {
    double *n = acc + 3 * v;
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int i = 0; i < 3; ++i)
      out->normals[3 * v + i] = len > 0 ? (float)(n[i] / len) : 0.0f;
  }
  free(acc);
  for (int i = 0; i < 3; ++i) {
    out->bbox_min[i] = INFINITY;
    out->bbox_max[i] = -INFINITY;
  }
  for (unsigned v = 0; v < used; ++v)
    for (int i = 0; i < 3; ++i) {
      float x = out->positions[3 * v + i];
      if (x < out->bbox_min[i]) out->bbox_min[i] = x;
      if (x > out->bbox_max[i]) out->bbox_max[i] = x;
    }
  free(pos);
  free(idx);
  free(dst);
  free(remap);
  return JAW_STATUS_OK;
nomem:
  free(pos);
  free(idx);
  free(dst);
  free(remap);
  jaw_display_mesh_free(out);
  return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1,
                       "display mesh: out of memory");
}
