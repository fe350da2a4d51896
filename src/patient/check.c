/* What looks wrong in a model of a patient's anatomy (jaw_patient_check). */
#define _XOPEN_SOURCE 700
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/geom.h"
#include "core/vec.h"
#include "jawsim/contact.h"
#include "jawsim/patient.h"

/* A straight piece of a muscle's path crosses bone when it passes through a mesh (not a
 * joint's fossa) farther than this from both of its ends, mm (an attachment sits on the bone
 * it leaves from). */
#define END_ZONE_MM 1.5
/* A projection onto bone longer than this is listed, mm. */
#define FAR_MOVE_MM 2.0
/* A condyle's fossa is looked for this far above it, mm. */
#define FOSSA_REACH_MM 30.0

/* Is mesh i the fixed side of a joint (a fossa: a solid standing for the joint's surface, not
 * a whole bone, which muscles pass beside)? */
static int joint_surface(const jaw_model *m, int i) {
  for (int p = 0; p < m->def.num_contacts; ++p) {
    const jaw_contact_def *cd = &m->def.contacts[p];
    if ((cd->kind == JAW_CONTACT_KIND_TMJ_LEFT || cd->kind == JAW_CONTACT_KIND_TMJ_RIGHT) &&
        strcmp(cd->fixed_mesh, m->meshes[i].name) == 0)
      return 1;
  }
  return 0;
}

/* The first crossing of segment pq with any mesh farther than END_ZONE_MM from p and q. */
static int segment_through(const jaw_model *m, jaw_v3 p, jaw_v3 q, int *mesh, jaw_v3 *at) {
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = fmin((&p.x)[k], (&q.x)[k]);
    hi[k] = fmax((&p.x)[k], (&q.x)[k]);
  }
  for (int i = 0; i < m->num_meshes; ++i) {
    const jaw_mesh *me = m->meshes[i].mesh;
    if (!me || joint_surface(m, i)) continue;
    for (int t = 0; t < me->num_triangles; ++t) {
      const int *T = &me->triangles[3 * t];
      jaw_v3 a = jaw_v3_load(&me->vertices[3 * T[0]]), b = jaw_v3_load(&me->vertices[3 * T[1]]),
             c = jaw_v3_load(&me->vertices[3 * T[2]]);
      int out = 0;
      for (int k = 0; k < 3 && !out; ++k) {
        double tl = fmin(fmin((&a.x)[k], (&b.x)[k]), (&c.x)[k]);
        double th = fmax(fmax((&a.x)[k], (&b.x)[k]), (&c.x)[k]);
        out = th < lo[k] || tl > hi[k];
      }
      jaw_v3 h;
      if (out || !jaw_segment_hits_triangle(p, q, a, b, c, &h)) continue;
      if (jaw_v3_dist(h, p) < END_ZONE_MM || jaw_v3_dist(h, q) < END_ZONE_MM) continue;
      *mesh = i;
      *at = h;
      return 1;
    }
  }
  return 0;
}

/* Muscle lines through bone: each fibre's straight pieces (origin, via points, insertion). */
static void check_lines(const jaw_model *m, jaw_warnings *out, int *n) {
  for (int mu = 0; mu < m->def.num_muscles; ++mu) {
    const jaw_muscle_def *md = &m->def.muscles[mu];
    for (int f = m->fibre_start[mu]; f < m->fibre_start[mu + 1]; ++f) {
      jaw_v3 pts[2 + JAW_MAX_VIA];
      int np = 0;
      pts[np++] = jaw_v3_load(m->fibres[f].origin_mm);
      for (int k = 0; k < md->num_via; ++k)
        pts[np++] = jaw_v3_load(md->via[k].point_mm);
      pts[np++] = jaw_v3_load(m->fibres[f].insertion_mm);
      int mesh;
      jaw_v3 at;
      int hit = 0;
      for (int s = 0; s + 1 < np && !hit; ++s)
        hit = segment_through(m, pts[s], pts[s + 1], &mesh, &at);
      if (!hit) continue;
      jaw_warnings_add(out,
                       "muscle '%s': fibre %d passes through '%s' at (%.2f, %.2f, %.2f) mm: its "
                       "line of action runs inside bone (give it a via point, or check its "
                       "origin and insertion)",
                       md->name, f - m->fibre_start[mu] + 1, m->meshes[mesh].name, at.x, at.y,
                       at.z);
      ++*n;
      break; /* one report per muscle */
    }
  }
}

/* The rest pose's interpenetration, pair by pair. */
static jaw_status check_rest(const jaw_model *m, jaw_warnings *out, int *n, jaw_error *err) {
  if (m->def.num_contacts == 0) return JAW_STATUS_OK;
  jaw_query *q = NULL;
  jaw_query_def qd = jaw_query_def_default();
  jaw_status st = jaw_query_create(m, &qd, &q, err);
  jaw_pose pose = jaw_pose_identity();
  if (st == JAW_STATUS_OK) st = jaw_query_pose(q, &pose, err);
  if (st == JAW_STATUS_OK) {
    jaw_query_pair pairs[JAW_MAX_CONTACTS];
    int np = jaw_query_get_pairs(q, pairs, JAW_MAX_CONTACTS);
    for (int p = 0; p < np && p < m->def.num_contacts; ++p)
      if (pairs[p].penetrating && pairs[p].max_penetration_mm > 0) {
        jaw_warnings_add(out,
                         "contact '%s': at rest the surfaces interpenetrate by %.3f mm at (%.2f, "
                         "%.2f, %.2f) mm (jawsim patient moves the mandible out of it)",
                         m->def.contacts[p].name, pairs[p].max_penetration_mm,
                         pairs[p].point_mandible_mm[0], pairs[p].point_mandible_mm[1],
                         pairs[p].point_mandible_mm[2]);
        ++*n;
      }
  }
  jaw_query_destroy(q);
  return st;
}

/* Each joint's condyle under its fossa: the fossa mesh crosses the vertical above it. */
static void check_condyles(const jaw_model *m, jaw_warnings *out, int *n) {
  for (int p = 0; p < m->def.num_contacts; ++p) {
    const jaw_contact_def *cd = &m->def.contacts[p];
    if (cd->kind != JAW_CONTACT_KIND_TMJ_LEFT && cd->kind != JAW_CONTACT_KIND_TMJ_RIGHT) continue;
    int l = cd->kind == JAW_CONTACT_KIND_TMJ_LEFT ? m->landmark_condyle_left
                                                  : m->landmark_condyle_right;
    int fm = jaw_model_find_mesh(m, cd->fixed_mesh);
    if (l < 0 || fm < 0 || !m->meshes[fm].mesh) continue;
    const double *c = m->def.landmarks[l].point_mm;
    jaw_v3 p0 = jaw_v3_load(c), p1 = jaw_v3_make(c[0], c[1], c[2] + FOSSA_REACH_MM);
    const jaw_mesh *me = m->meshes[fm].mesh;
    int under = 0;
    double best = INFINITY;
    for (int t = 0; t < me->num_triangles && !under; ++t) {
      const int *T = &me->triangles[3 * t];
      jaw_v3 a = jaw_v3_load(&me->vertices[3 * T[0]]), b = jaw_v3_load(&me->vertices[3 * T[1]]),
             cc = jaw_v3_load(&me->vertices[3 * T[2]]);
      under = jaw_segment_hits_triangle(p0, p1, a, b, cc, NULL);
      for (int k = 0; k < 3; ++k) {
        const double *v = &me->vertices[3 * T[k]];
        best = fmin(best, hypot(v[0] - c[0], v[1] - c[1]));
      }
    }
    if (under) continue;
    jaw_warnings_add(out,
                     "contact '%s': the condyle %s (%.2f, %.2f, %.2f) mm is not under its fossa "
                     "'%s' (nothing of it within %.0f mm above; its nearest vertex is %.1f mm "
                     "aside): check the landmark and the fossa's placement",
                     cd->name, m->def.landmarks[l].name, c[0], c[1], c[2], cd->fixed_mesh,
                     FOSSA_REACH_MM, best);
    ++*n;
  }
}

/* Long projections listed in the registration report beside the model file. */
static void check_report(const char *model_file, jaw_warnings *out, int *n) {
  if (!model_file) return;
  char path[2048];
  const char *slash = strrchr(model_file, '/');
  int dl = slash ? (int)(slash - model_file) : 0;
  snprintf(path, sizeof(path), "%.*s%sregistration.json", dl, model_file, slash ? "/" : "");
  FILE *f = fopen(path, "rb");
  if (!f) return;
  char *text = NULL;
  long len = -1;
  if (fseek(f, 0, SEEK_END) == 0) len = ftell(f);
  if (len > 0 && len < (64L << 20) && fseek(f, 0, SEEK_SET) == 0 &&
      (text = malloc((size_t)len + 1)) && fread(text, 1, (size_t)len, f) == (size_t)len)
    text[len] = 0;
  else {
    free(text);
    text = NULL;
  }
  fclose(f);
  if (!text) return;
  cJSON *root = cJSON_Parse(text);
  free(text);
  const cJSON *pts = root ? cJSON_GetObjectItemCaseSensitive(root, "points") : NULL;
  const cJSON *p;
  cJSON_ArrayForEach(p, pts) {
    const cJSON *mv = cJSON_GetObjectItemCaseSensitive(p, "projection_mm");
    const cJSON *st = cJSON_GetObjectItemCaseSensitive(p, "status");
    const cJSON *ow = cJSON_GetObjectItemCaseSensitive(p, "owner");
    const cJSON *pt = cJSON_GetObjectItemCaseSensitive(p, "point");
    if (!cJSON_IsString(ow) || !cJSON_IsString(pt) || !cJSON_IsString(st)) continue;
    if (cJSON_IsNumber(mv) && mv->valuedouble > FAR_MOVE_MM) {
      jaw_warnings_add(out, "%s: '%s' %s was projected %.2f mm onto its bone", path,
                       ow->valuestring, pt->valuestring, mv->valuedouble);
      ++*n;
    } else if (strncmp(st->valuestring, "refused", 7) == 0) {
      jaw_warnings_add(out, "%s: '%s' %s was not projected onto its bone (%s)", path,
                       ow->valuestring, pt->valuestring, st->valuestring);
      ++*n;
    }
  }
  cJSON_Delete(root);
}

jaw_status jaw_patient_check(const jaw_model *m, const char *model_file, jaw_warnings *out,
                             int *count, jaw_error *err) {
  int n = 0;
  if (count) *count = 0;
  if (!m || !out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "check: no model or output");
  check_report(model_file, out, &n);
  check_lines(m, out, &n);
  check_condyles(m, out, &n);
  jaw_status st = check_rest(m, out, &n, err);
  if (count) *count = n;
  return st;
}
