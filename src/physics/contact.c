/* Contact data: distance grids of fixed meshes, sample points of moving meshes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/vec.h"
#include "physics/contact.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void jaw_contact_data_destroy(jaw_contact_data *c) {
  if (!c) return;
  for (int i = 0; i < c->num_pairs; ++i) {
    jaw_sdf_destroy(c->pairs[i].sdf);
    free(c->pairs[i].points_mm);
  }
  free(c);
}

jaw_status jaw_contact_data_build(const jaw_model *model, jaw_contact_data **out, jaw_error *err) {
  double t0 = now_s();
  *out = NULL;
  jaw_contact_data *c = calloc(1, sizeof(*c));
  if (!c) return jaw_error_set(err, JAW_ERR_NOMEM, NULL, -1, -1, "contact: out of memory");
  const jaw_contact_settings *cs = &model->def.contact;
  for (int i = 0; i < model->def.num_contacts; ++i) {
    const jaw_contact_def *cd = &model->def.contacts[i];
    jaw_contact_pair_data *p = &c->pairs[i];
    c->num_pairs = i + 1;
    p->kind = cd->kind;
    p->friction = cd->friction;
    p->margin_mm = cd->margin_mm;
    int mi = jaw_model_find_mesh(model, cd->moving_mesh);
    int fi = jaw_model_find_mesh(model, cd->fixed_mesh);
    if (mi < 0 || fi < 0) {
      jaw_contact_data_destroy(c);
      return jaw_error_set(err, JAW_ERR_INVALID, model->def.source_file, -1, -1,
                           "contact '%s': mesh '%s' not found", cd->name,
                           mi < 0 ? cd->moving_mesh : cd->fixed_mesh);
    }
    /* band covers the contact margin and the deepest penetration we diagnose */
    double band = cs->max_penetration_mm + 1.0;
    if (band < cd->margin_mm + 2 * cs->grid_cell_mm) band = cd->margin_mm + 2 * cs->grid_cell_mm;
    jaw_status st = jaw_sdf_build(model->meshes[fi].mesh, cs->grid_cell_mm, band, &p->sdf, err);
    if (st != JAW_OK) {
      char msg[sizeof(err->message)];
      snprintf(msg, sizeof(msg), "contact '%s' (fixed mesh '%s'): %s", cd->name, cd->fixed_mesh,
               err ? err->message : "");
      jaw_contact_data_destroy(c);
      jaw_error_set(err, st, model->def.source_file, -1, -1, "%s", msg);
      return st;
    }
    /* sample points: moving-mesh vertices inside the region */
    const jaw_mesh *mm = model->meshes[mi].mesh;
    jaw_v3 centre = {0, 0, 0};
    double r2 = INFINITY;
    if (cd->region_landmark[0] && cd->region_radius_mm > 0) {
      int li = jaw_model_find_landmark(model, cd->region_landmark);
      if (li >= 0) {
        centre = jaw_v3_load(model->def.landmarks[li].point_mm);
        r2 = cd->region_radius_mm * cd->region_radius_mm;
      }
    }
    p->points_mm = malloc(sizeof(double) * 3 * (size_t)(mm->num_vertices ? mm->num_vertices : 1));
    if (!p->points_mm) {
      jaw_contact_data_destroy(c);
      return jaw_error_set(err, JAW_ERR_NOMEM, NULL, -1, -1, "contact: out of memory");
    }
    for (int v = 0; v < mm->num_vertices; ++v) {
      jaw_v3 q = jaw_v3_load(&mm->vertices[3 * v]);
      jaw_v3 d = jaw_v3_sub(q, centre);
      if (isfinite(r2) && jaw_v3_dot(d, d) > r2) continue;
      memcpy(&p->points_mm[3 * p->num_points], &mm->vertices[3 * v], sizeof(double) * 3);
      p->num_points++;
    }
    if (p->num_points == 0) {
      jaw_contact_data_destroy(c);
      return jaw_error_set(err, JAW_ERR_INVALID, model->def.source_file, -1, -1,
                           "contact '%s': no vertex of mesh '%s' lies within %g mm of '%s'",
                           cd->name, cd->moving_mesh, cd->region_radius_mm, cd->region_landmark);
    }
  }
  c->build_seconds = now_s() - t0;
  *out = c;
  return JAW_OK;
}
