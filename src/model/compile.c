/* jaw_model_compile: def -> immutable model (meshes, mass properties,
 * landmarks, fibres, groups, references); load, destroy. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/mat3.h"
#include "core/vec.h"
#include "jawsim/curve.h"
#include "model/attach.h"
#include "model/bolus_spec.h"
#include "model/contact_data.h"
#include "model/dynamics.h"
#include "model/inputs.h"
#include "model/ligament_spec.h"
#include "model/model_internal.h"
#include "model/tmj.h"

/* Set err (file: the model file, if any); returns status. */
static jaw_status fail(const jaw_model *m, jaw_error *err, jaw_status st, const char *key,
                       long index, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;
static jaw_status fail(const jaw_model *m, jaw_error *err, jaw_status st, const char *key,
                       long index, const char *fmt, ...) {
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof(msg), fmt, ap);
  va_end(ap);
  const char *file = m->def.source_file[0] ? m->def.source_file : NULL;
  return jaw_error_set(err, st, file, -1, -1, key, index, "model: %s", msg);
}

/* The dynamic bodies, the mandible first: the body of the landmark incisal_point when it is
 * dynamic, else the first dynamic body. */
static jaw_status find_dynamic(jaw_model *m, jaw_error *err) {
  m->dynamic_body = -1;
  m->num_dynamic = 0;
  for (int b = 0; b < JAW_MAX_BODIES; ++b)
    m->dynamic_slot[b] = -1;
  int li = jaw_model_def_find_landmark(&m->def, "incisal_point");
  int ib = li >= 0 ? jaw_model_def_find_body(&m->def, m->def.landmarks[li].body) : -1;
  if (ib >= 0 && m->def.bodies[ib].type == JAW_BODY_TYPE_DYNAMIC) m->dynamic_body = ib;
  for (int b = 0; b < m->def.num_bodies && m->dynamic_body < 0; ++b)
    if (m->def.bodies[b].type == JAW_BODY_TYPE_DYNAMIC) m->dynamic_body = b;
  if (m->dynamic_body < 0)
    return fail(m, err, JAW_STATUS_ERR_INVALID, "bodies.type", -1,
                "no dynamic body: at least one body must be dynamic (the mandible)");
  m->dynamic[m->num_dynamic++] = m->dynamic_body;
  for (int b = 0; b < m->def.num_bodies; ++b)
    if (m->def.bodies[b].type == JAW_BODY_TYPE_DYNAMIC && b != m->dynamic_body)
      m->dynamic[m->num_dynamic++] = b;
  for (int k = 0; k < m->num_dynamic; ++k)
    m->dynamic_slot[m->dynamic[k]] = k;
  return JAW_STATUS_OK;
}

/* What a compile warned while loading the meshes and building the contact data, for the
 * models that borrow them (jaw_model_compile_shared). */
struct jaw_model_geometry {
  jaw_warnings mesh_warnings;
  jaw_warnings contact_warnings;
};

/* The warnings of `now` that `before` lacks (those added since), into *out. */
static void warnings_since(jaw_warnings *out, const jaw_warnings *before, const jaw_warnings *now) {
  memset(out, 0, sizeof(*out));
  for (int i = before->count; i < now->count; ++i)
    jaw_warnings_add(out, "%s", now->msg[i]);
  out->dropped = now->dropped - before->dropped;
}

/* Do def and base's def describe the same meshes (the bodies' names and mesh references,
 * and the base directory where a mesh path is relative)? Mass and damping may differ. */
static int same_meshes(const jaw_model_def *d, const jaw_model *base) {
  const jaw_model_def *b = &base->def;
  if (d->num_bodies != b->num_bodies) return 0;
  int relative = 0; /* a relative mesh path is read from the base directory */
  for (int i = 0; i < d->num_bodies; ++i) {
    const jaw_body_def *x = &d->bodies[i], *y = &b->bodies[i];
    if (strcmp(x->name, y->name) || x->num_meshes != y->num_meshes ||
        memcmp(x->meshes, y->meshes, (size_t)x->num_meshes * sizeof(x->meshes[0])))
      return 0;
    for (int k = 0; k < x->num_meshes; ++k)
      relative |= x->meshes[k].path[0] != '/';
  }
  return !relative || !strcmp(d->base_dir, b->base_dir);
}

/* Borrow base's meshes (same_meshes): the same mesh objects, reports and warnings. */
static void borrow_meshes(jaw_model *m, const jaw_model *base) {
  for (int b = 0; b < m->def.num_bodies; ++b) {
    m->bodies[b].def = m->def.bodies[b];
    memcpy(m->bodies[b].mesh_index, base->bodies[b].mesh_index, sizeof(m->bodies[b].mesh_index));
  }
  m->num_meshes = base->num_meshes;
  memcpy(m->meshes, base->meshes, (size_t)base->num_meshes * sizeof(m->meshes[0]));
  jaw_warnings_merge(&m->warnings, &base->geometry->mesh_warnings);
  m->shares_meshes = 1;
}

/* Load every mesh of every body; warnings go to the model. */
static jaw_status load_meshes(jaw_model *m, jaw_error *err) {
  for (int b = 0; b < m->def.num_bodies; ++b) {
    jaw_model_body *mb = &m->bodies[b];
    mb->def = m->def.bodies[b];
    for (int k = 0; k < mb->def.num_meshes; ++k) {
      const jaw_mesh_ref_def *r = &mb->def.meshes[k];
      char path[2 * JAW_PATH_LEN];
      if (r->path[0] != '/' && m->def.base_dir[0])
        snprintf(path, sizeof(path), "%s/%s", m->def.base_dir, r->path);
      else
        snprintf(path, sizeof(path), "%s", r->path);
      jaw_model_mesh *mm = &m->meshes[m->num_meshes];
      snprintf(mm->name, sizeof(mm->name), "%s", r->name);
      mm->body = b;
      jaw_mesh_load_def ld = jaw_mesh_load_def_default();
      ld.unit = r->unit;
      ld.label = r->name;
      if (r->max_triangles > 0) ld.max_triangles = r->max_triangles;
      if (r->max_file_mb > 0) ld.max_file_mb = r->max_file_mb;
      jaw_error e;
      jaw_error_clear(&e);
      jaw_status st = jaw_mesh_load(path, &ld, &mm->mesh, &mm->report, &m->warnings, &e);
      if (st != JAW_STATUS_OK) {
        char key[64];
        snprintf(key, sizeof(key), "bodies.meshes.%s", r->name);
        fail(m, err, st, key, b, "mesh '%s' of body '%s' (%s): %s", r->name, mb->def.name, path,
             e.message);
        if (err) snprintf(err->file, sizeof(err->file), "%s", path);
        return st;
      }
      if (r->has_transform) { /* placed into the model frame: x' = scale R x + t */
        double M[9];
        for (int i = 0; i < 9; ++i)
          M[i] = r->scale * r->rotation[i];
        jaw_mesh_transform(mm->mesh, M, r->translation_mm);
        jaw_mesh_bounds(mm->mesh, mm->report.bbox_min, mm->report.bbox_max);
        for (int a = 0; a < 3; ++a)
          if (!(fabs(mm->report.bbox_min[a]) <= JAW_MAX_COORD_MM) ||
              !(fabs(mm->report.bbox_max[a]) <= JAW_MAX_COORD_MM)) {
            char key[64];
            snprintf(key, sizeof(key), "bodies.meshes.%s", r->name);
            jaw_mesh_destroy(mm->mesh);
            mm->mesh = NULL;
            return fail(m, err, JAW_STATUS_ERR_INVALID, key, b,
                        "mesh '%s': its transform places it beyond %g mm of the origin", r->name,
                        JAW_MAX_COORD_MM);
          }
      }
      if (r->has_crop) {
        int before = mm->mesh->num_triangles;
        int kept = jaw_mesh_crop_sphere(mm->mesh, r->crop_center_mm, r->crop_radius_mm);
        char key[64];
        snprintf(key, sizeof(key), "bodies.meshes.%s.crop", r->name);
        if (kept <= 0) {
          jaw_mesh_destroy(mm->mesh);
          mm->mesh = NULL;
          return fail(m, err, kept < 0 ? JAW_STATUS_ERR_NOMEM : JAW_STATUS_ERR_INVALID, key, b,
                      "mesh '%s' (%s): no triangle within %g mm of (%g, %g, %g) mm", r->name, path,
                      r->crop_radius_mm, r->crop_center_mm[0], r->crop_center_mm[1],
                      r->crop_center_mm[2]);
        }
        jaw_log(JAW_LOG_LEVEL_INFO,
                "mesh '%s': %d of %d triangles within %g mm of (%.2f, %.2f, %.2f) mm kept", r->name,
                kept, before, r->crop_radius_mm, r->crop_center_mm[0], r->crop_center_mm[1],
                r->crop_center_mm[2]);
        jaw_mesh_analyze(mm->mesh, &mm->report, NULL);
      }
      mb->mesh_index[k] = m->num_meshes++;
    }
  }
  return JAW_STATUS_OK;
}

/* Mass properties of dynamic body b (from a mesh or given). */
static jaw_status compute_mass(jaw_model *m, int b, jaw_error *err) {
  jaw_model_body *mb = &m->bodies[b];
  const jaw_body_def *bd = &mb->def;
  jaw_mass_props *mp = &mb->mass;
  memset(mp, 0, sizeof(*mp));
  if (bd->has_inertia) {
    mp->mass_kg = bd->mass_kg;
    for (int a = 0; a < 3; ++a) {
      mp->com_mm[a] = bd->com_mm[a];
      mp->inertia_kg_mm2[a][a] = bd->inertia_kg_mm2[a];
    }
    return JAW_STATUS_OK;
  }
  if (bd->num_meshes == 0)
    return fail(m, err, JAW_STATUS_ERR_INVALID, "bodies.mass", b,
                "dynamic body '%s' has no meshes and no explicit mass_kg, com_mm and "
                "inertia_kg_mm2",
                bd->name);
  const char *name = bd->mass_mesh[0] ? bd->mass_mesh : bd->meshes[0].name;
  int k = -1;
  for (int i = 0; i < bd->num_meshes; ++i)
    if (strcmp(bd->meshes[i].name, name) == 0) k = i;
  if (k < 0)
    return fail(m, err, JAW_STATUS_ERR_INVALID, "bodies.mass.mesh", b,
                "mass mesh '%s' is not a mesh of body '%s'", name, bd->name);
  const jaw_model_mesh *mm = &m->meshes[mb->mesh_index[k]];
  if (!mm->report.closed)
    return fail(m, err, JAW_STATUS_ERR_MESH, "bodies.mass.mesh", b,
                "mass mesh '%s' of body '%s' is not closed (%d boundary edges, %d non-manifold "
                "edges): its volume and inertia are undefined; give mass_kg, com_mm and "
                "inertia_kg_mm2 explicitly",
                name, bd->name, mm->report.boundary_edges, mm->report.nonmanifold_edges);
  jaw_error e;
  jaw_error_clear(&e);
  jaw_status st = jaw_mesh_mass_properties(mm->mesh, bd->density_kg_mm3, mp, &e);
  if (st != JAW_STATUS_OK)
    return fail(m, err, st, "bodies.mass.mesh", b, "mass mesh '%s' of body '%s': %s", name,
                bd->name, e.message);
  if (!(mp->mass_kg > 0) || !isfinite(mp->mass_kg))
    return fail(m, err, JAW_STATUS_ERR_MESH, "bodies.mass.mesh", b,
                "mass mesh '%s' of body '%s' gives mass %g kg (volume %g mm^3)", name, bd->name,
                mp->mass_kg, mp->volume_mm3);
  if (bd->mass_kg > 0) {
    /* Same shape, given mass: inertia scales with mass. */
    double s = bd->mass_kg / mp->mass_kg;
    mp->mass_kg = bd->mass_kg;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        mp->inertia_kg_mm2[i][j] *= s;
  }
  return JAW_STATUS_OK;
}

/* Principal frame of dynamic body `slot`: the eigenvectors of its inertia tensor about the
 * centre of mass, the frame the rigid body is integrated in. */
static jaw_status compute_frame(jaw_model *m, int slot, jaw_error *err) {
  const jaw_model_body *b = &m->bodies[m->dynamic[slot]];
  jaw_body_frame *f = &m->frames[slot];
  double I[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      I[3 * i + j] = b->mass.inertia_kg_mm2[i][j];
  jaw_mat3_sym_eigen(I, f->moments_kg_mm2, f->R);
  memcpy(f->com_mm, b->mass.com_mm, sizeof(f->com_mm));
  f->mass_kg = b->mass.mass_kg;
  if (!(f->mass_kg > 0) || !(f->moments_kg_mm2[0] > 0))
    return fail(m, err, JAW_STATUS_ERR_INVALID, "bodies.mass", m->dynamic[slot],
                "body '%s': mass %g kg and inertia (%g, %g, %g) kg mm^2 must be positive",
                b->def.name, f->mass_kg, f->moments_kg_mm2[0], f->moments_kg_mm2[1],
                f->moments_kg_mm2[2]);
  return JAW_STATUS_OK;
}

/* Landmark bodies and the well-known landmarks. */
static jaw_status resolve_landmarks(jaw_model *m, jaw_error *err) {
  m->landmark_incisal = m->landmark_condyle_left = m->landmark_condyle_right = -1;
  m->landmark_upper_incisal = -1;
  for (int i = 0; i < m->def.num_landmarks; ++i) {
    const jaw_landmark_def *l = &m->def.landmarks[i];
    if (jaw_model_def_find_body(&m->def, l->body) < 0)
      return fail(m, err, JAW_STATUS_ERR_INVALID, "landmarks.body", i,
                  "landmark '%s' refers to unknown body '%s'", l->name, l->body);
    if (!strcmp(l->name, "incisal_point")) m->landmark_incisal = i;
    if (!strcmp(l->name, "condyle_left")) m->landmark_condyle_left = i;
    if (!strcmp(l->name, "condyle_right")) m->landmark_condyle_right = i;
    if (!strcmp(l->name, "upper_incisal_point")) {
      int b = jaw_model_def_find_body(&m->def, l->body);
      if (m->def.bodies[b].type == JAW_BODY_TYPE_STATIC)
        m->landmark_upper_incisal = i;
      else
        jaw_warnings_add(&m->warnings,
                         "landmark 'upper_incisal_point' is on the moving body '%s': the "
                         "inter-incisal opening is not measured",
                         l->body);
    }
  }
  return JAW_STATUS_OK;
}

/* Fibres of every muscle by arc length along its curves. */
static jaw_status build_fibres(jaw_model *m, jaw_error *err) {
  long total = 0;
  int most = 1;
  for (int i = 0; i < m->def.num_muscles; ++i) {
    total += m->def.muscles[i].num_fibres;
    if (m->def.muscles[i].num_fibres > most) most = m->def.muscles[i].num_fibres;
  }
  if (total > 1000000)
    return fail(m, err, JAW_STATUS_ERR_INVALID, "muscles.fibres", -1,
                "%ld fibres in total (limit 1000000)", total);
  m->fibres = calloc((size_t)(total ? total : 1), sizeof(jaw_fibre));
  double *o = malloc(sizeof(double) * 3 * (size_t)most);
  double *in = malloc(sizeof(double) * 3 * (size_t)most);
  if (!m->fibres || !o || !in) {
    free(o);
    free(in);
    return fail(m, err, JAW_STATUS_ERR_NOMEM, NULL, -1, "out of memory for %ld fibres", total);
  }
  jaw_status st = JAW_STATUS_OK;
  int f = 0;
  for (int i = 0; i < m->def.num_muscles && st == JAW_STATUS_OK; ++i) {
    const jaw_muscle_def *mu = &m->def.muscles[i];
    int ob = jaw_model_def_find_body(&m->def, mu->origin.body);
    int ib = jaw_model_def_find_body(&m->def, mu->insertion.body);
    if (ob < 0 || ib < 0) {
      st = fail(m, err, JAW_STATUS_ERR_INVALID,
                ob < 0 ? "muscles.origin.body" : "muscles.insertion.body", i,
                "muscle '%s' %s refers to unknown body '%s'", mu->name,
                ob < 0 ? "origin" : "insertion", ob < 0 ? mu->origin.body : mu->insertion.body);
      break;
    }
    for (int k = 0; k < mu->num_via && st == JAW_STATUS_OK; ++k)
      if (jaw_model_def_find_body(&m->def, mu->via[k].body) < 0)
        st = fail(m, err, JAW_STATUS_ERR_INVALID, "muscles.via.body", i,
                  "muscle '%s' via point %d refers to unknown body '%s'", mu->name, k + 1,
                  mu->via[k].body);
    if (st != JAW_STATUS_OK) break;
    if (ob == ib)
      jaw_warnings_add(&m->warnings,
                       "muscle '%s': origin and insertion are on the same body '%s' (no effect)",
                       mu->name, mu->origin.body);
    int n = mu->num_fibres;
    jaw_curve_sample_by_arclength(mu->origin.kind, mu->origin.num_points,
                                  (const double(*)[3])mu->origin.points_mm, n, o);
    jaw_curve_sample_by_arclength(mu->insertion.kind, mu->insertion.num_points,
                                  (const double(*)[3])mu->insertion.points_mm, n, in);
    m->fibre_start[i] = f;
    double lmin = INFINITY, lmax = 0.0;
    for (int k = 0; k < n; ++k, ++f) {
      jaw_fibre *fb = &m->fibres[f];
      fb->origin_body = ob;
      fb->insertion_body = ib;
      memcpy(fb->origin_mm, o + 3 * k, sizeof(fb->origin_mm));
      memcpy(fb->insertion_mm, in + 3 * k, sizeof(fb->insertion_mm));
      /* path length: origin -> via points -> insertion */
      jaw_v3 prev = jaw_v3_load(fb->origin_mm);
      fb->rest_length_mm = 0.0;
      for (int v = 0; v < mu->num_via; ++v) {
        jaw_v3 p = jaw_v3_load(mu->via[v].point_mm);
        fb->rest_length_mm += jaw_v3_dist(prev, p);
        prev = p;
      }
      fb->rest_length_mm += jaw_v3_dist(prev, jaw_v3_load(fb->insertion_mm));
      fb->force_share = 1.0 / (double)n;
      if (!(fb->rest_length_mm > 1e-9) || !isfinite(fb->rest_length_mm)) {
        st = fail(m, err, JAW_STATUS_ERR_INVALID, "muscles.origin", i,
                  "muscle '%s' fibre %d has zero length (origin and insertion meet at %g, %g, %g "
                  "mm)",
                  mu->name, k, fb->origin_mm[0], fb->origin_mm[1], fb->origin_mm[2]);
        break;
      }
      if (fb->rest_length_mm < lmin) lmin = fb->rest_length_mm;
      if (fb->rest_length_mm > lmax) lmax = fb->rest_length_mm;
    }
    if (st != JAW_STATUS_OK) break;
    /* Rest lengths outside the Peck active window usually mean a unit or point mistake. */
    const jaw_hill_params *h = &mu->hill;
    double lt = h->tendon_ratio * h->opt_length_mm, lf0 = h->opt_length_mm - lt;
    /* only the Peck and Zajac families have these lengths (others: 0) */
    if (h->kind != JAW_HILL_KIND_PECK && h->kind != JAW_HILL_KIND_ZAJAC) continue;
    if (h->max_length_mm > 0 && lmax > h->max_length_mm)
      jaw_warnings_add(&m->warnings,
                       "muscle '%s': rest length %.1f mm exceeds max_length_mm %.1f (stretched "
                       "beyond its passive limit at rest)",
                       mu->name, lmax, h->max_length_mm);
    else if (lmin <= lt + 0.5 * lf0)
      jaw_warnings_add(&m->warnings,
                       "muscle '%s': rest length %.1f mm is below the active range (> %.1f mm): "
                       "it cannot pull at rest",
                       mu->name, lmin, lt + 0.5 * lf0);
  }
  free(o);
  free(in);
  if (st != JAW_STATUS_OK) return st;
  for (int i = m->def.num_muscles; i <= JAW_MAX_MUSCLES; ++i)
    m->fibre_start[i] = f;
  m->num_fibres = f;
  return JAW_STATUS_OK;
}

/* Groups resolved to muscles; channel targets; default channel periods. */
static jaw_status resolve_groups(jaw_model *m, jaw_error *err) {
  for (int g = 0; g < m->def.num_groups; ++g) {
    int bg, bm;
    jaw_group_resolve r = jaw_model_def_resolve_group(&m->def, g, m->group_muscles[g], &bg, &bm);
    if (r == JAW_GROUP_UNKNOWN_MEMBER)
      return fail(m, err, JAW_STATUS_ERR_INVALID, "groups", bg,
                  "group '%s' member '%s' is neither a muscle nor a group", m->def.groups[bg].name,
                  m->def.groups[bg].members[bm]);
    if (r == JAW_GROUP_CYCLE)
      return fail(m, err, JAW_STATUS_ERR_INVALID, "groups", bg,
                  "group '%s' contains itself through member '%s'", m->def.groups[bg].name,
                  m->def.groups[bg].members[bm]);
  }
  for (int i = 0; i < m->def.num_channels; ++i) {
    jaw_channel_def *ch = &m->def.channels[i];
    if (ch->kind == JAW_CHANNEL_KIND_CSV || ch->kind == JAW_CHANNEL_KIND_EMG)
      continue; /* see load_inputs */
    if (jaw_model_def_find_muscle(&m->def, ch->target) < 0 &&
        jaw_model_def_find_group(&m->def, ch->target) < 0)
      return fail(m, err, JAW_STATUS_ERR_INVALID, "program.target", i,
                  "program channel %d target '%s' is neither a muscle nor a group", i, ch->target);
    if (ch->period_s > 0.0) continue;
    if (ch->kind == JAW_CHANNEL_KIND_BSPLINE && ch->num_segments > 0)
      ch->period_s = ch->segments[ch->num_segments - 1].end_s - ch->segments[0].start_s;
    else if (ch->kind == JAW_CHANNEL_KIND_BSPLINE)
      ch->period_s = ch->end_s - ch->start_s;
    else
      ch->period_s = ch->points[ch->num_points - 1][0];
  }
  return JAW_STATUS_OK;
}

/* CSV and EMG series of the program, read once; their default period is the last sample time. */
static jaw_status load_inputs(jaw_model *m, jaw_error *err) {
  jaw_status st = jaw_inputs_load(&m->def, &m->inputs, &m->warnings, err);
  if (st != JAW_STATUS_OK) return st;
  for (int i = 0; i < m->def.num_channels; ++i) {
    const jaw_input_series *s = jaw_inputs_get(m->inputs, i);
    if (s && m->def.channels[i].period_s <= 0.0)
      m->def.channels[i].period_s = s->time_s[s->num_samples - 1];
  }
  return JAW_STATUS_OK;
}

/* Strength factors: max_force_N of each target's muscles times the factor
 * (products when several entries reach a muscle); applied once. */
static jaw_status apply_strength(jaw_model *m, jaw_error *err) {
  jaw_model_def *d = &m->def;
  if (d->strength_applied) return JAW_STATUS_OK;
  double scale[JAW_MAX_MUSCLES];
  for (int k = 0; k < JAW_MAX_MUSCLES; ++k)
    scale[k] = 1.0;
  for (int i = 0; i < d->num_strength; ++i) {
    const jaw_strength_def *s = &d->strength[i];
    int mu = jaw_model_def_find_muscle(d, s->target);
    int g = mu < 0 ? jaw_model_def_find_group(d, s->target) : -1;
    if (mu < 0 && g < 0)
      return fail(m, err, JAW_STATUS_ERR_INVALID, "strength", i,
                  "strength entry %d: '%s' is neither a muscle nor a group", i, s->target);
    for (int k = 0; k < d->num_muscles; ++k)
      if (k == mu || (g >= 0 && m->group_muscles[g][k])) scale[k] *= s->factor;
    if (s->factor > JAW_PLAUSIBLE_STRENGTH_FACTOR)
      jaw_warnings_add(&m->warnings,
                       "strength '%s': factor %g makes its muscles %g times as strong as the "
                       "model's: forces beyond physiology (weakness studies use 0 to 1)",
                       s->target, s->factor, s->factor);
  }
  for (int k = 0; k < d->num_muscles; ++k)
    d->muscles[k].hill.max_force_N *= scale[k];
  d->strength_applied = 1;
  return JAW_STATUS_OK;
}

/* Contact pairs: moving mesh on a dynamic body, fixed mesh on a static body. Pairs moving with
 * another body than the mandible take the implicit solver and carry no regions or probes
 * (those report forces on the mandible). */
static jaw_status resolve_contacts(jaw_model *m, jaw_error *err) {
  for (int i = 0; i < m->def.num_contacts; ++i) {
    const jaw_contact_def *c = &m->def.contacts[i];
    int mb = jaw_model_def_find_mesh(&m->def, c->moving_mesh, NULL);
    int fb = jaw_model_def_find_mesh(&m->def, c->fixed_mesh, NULL);
    if (mb < 0 || fb < 0)
      return fail(m, err, JAW_STATUS_ERR_INVALID,
                  mb < 0 ? "contact.pairs.moving" : "contact.pairs.fixed", i,
                  "contact '%s' refers to unknown mesh '%s'", c->name,
                  mb < 0 ? c->moving_mesh : c->fixed_mesh);
    if (m->dynamic_slot[mb] < 0)
      return fail(m, err, JAW_STATUS_ERR_INVALID, "contact.pairs.moving", i,
                  "contact '%s': moving mesh '%s' belongs to the static body '%s': the moving "
                  "side of a pair must be on a dynamic body",
                  c->name, c->moving_mesh, m->def.bodies[mb].name);
    if (mb != m->dynamic_body) {
      if (m->def.contact.solver == JAW_CONTACT_SOLVER_BULLET)
        return fail(m, err, JAW_STATUS_ERR_INVALID, "contact.solver", -1,
                    "contact '%s' moves with body '%s', not the mandible: such pairs take the "
                    "implicit contact solver (contact.solver: implicit)",
                    c->name, m->def.bodies[mb].name);
      /* regions, then probes: each reports forces on the mandible */
      for (int kind = 0; kind < 2; ++kind) {
        int n = kind ? m->def.num_probes : m->def.num_regions;
        for (int r = 0; r < n; ++r) {
          const char *pair = kind ? m->def.probes[r].pair : m->def.regions[r].pair;
          const char *name = kind ? m->def.probes[r].name : m->def.regions[r].name;
          if (strcmp(pair, c->name)) continue;
          return fail(m, err, JAW_STATUS_ERR_INVALID,
                      kind ? "contact.probes.pair" : "contact.regions.pair", r,
                      "%s '%s': pair '%s' moves with body '%s', not the mandible; %ss report "
                      "forces on the mandible",
                      kind ? "probe" : "region", name, c->name, m->def.bodies[mb].name,
                      kind ? "probe" : "region");
        }
      }
    }
    if (m->def.bodies[fb].type != JAW_BODY_TYPE_STATIC)
      return fail(m, err, JAW_STATUS_ERR_INVALID, "contact.pairs.fixed", i,
                  "contact '%s': fixed mesh '%s' must belong to a static body", c->name,
                  c->fixed_mesh);
    if (c->region_landmark[0] && jaw_model_def_find_landmark(&m->def, c->region_landmark) < 0)
      return fail(m, err, JAW_STATUS_ERR_INVALID, "contact.pairs.region.landmark", i,
                  "contact '%s': unknown region landmark '%s'", c->name, c->region_landmark);
  }
  return JAW_STATUS_OK;
}

/* Bolus landmarks are landmarks of the dynamic body. */
static jaw_status resolve_boluses(jaw_model *m, jaw_error *err) {
  for (int i = 0; i < m->def.num_boluses; ++i) {
    const jaw_bolus_def *b = &m->def.boluses[i];
    const char *keys[2] = {"boluses.bite_point", "boluses.molar_line"};
    const char *names[2] = {b->bite_point, b->molar_line};
    for (int k = 0; k < 2; ++k) {
      if (!names[k][0]) continue;
      int l = jaw_model_def_find_landmark(&m->def, names[k]);
      if (l < 0)
        return fail(m, err, JAW_STATUS_ERR_INVALID, keys[k], i, "bolus '%s': unknown landmark '%s'",
                    b->name, names[k]);
      if (jaw_model_def_find_body(&m->def, m->def.landmarks[l].body) != m->dynamic_body)
        return fail(m, err, JAW_STATUS_ERR_INVALID, keys[k], i,
                    "bolus '%s': landmark '%s' is on body '%s', not on the dynamic body '%s'",
                    b->name, names[k], m->def.landmarks[l].body,
                    m->def.bodies[m->dynamic_body].name);
    }
    if (b->molar_line[0] && b->has_direction)
      return fail(m, err, JAW_STATUS_ERR_INVALID, "boluses.direction", i,
                  "bolus '%s': give either direction or molar_line, not both", b->name);
    int lb = jaw_model_def_find_landmark(&m->def, b->bite_point);
    int ll = b->molar_line[0] ? jaw_model_def_find_landmark(&m->def, b->molar_line) : -1;
    double dir[3];
    if (!jaw_bolus_direction(b, m->def.landmarks[lb].point_mm,
                             ll >= 0 ? m->def.landmarks[ll].point_mm : NULL, dir))
      return fail(m, err, JAW_STATUS_ERR_INVALID,
                  b->molar_line[0] ? "boluses.molar_line" : "boluses", i,
                  "bolus '%s': no force direction: the molar line from '%s' to '%s' has zero "
                  "length or runs along z",
                  b->name, b->bite_point, b->molar_line);
  }
  return JAW_STATUS_OK;
}

/* Would base's contact data come out of m's compile (same_meshes and, besides, the same
 * contact pairs and settings, probes, regions, landmarks, TMJ models and principal frames)? */
static int same_contact(const jaw_model *m, const jaw_model *base) {
  const jaw_model_def *d = &m->def, *b = &base->def;
#define SAME_N(arr, n) (d->n == b->n && !memcmp(d->arr, b->arr, (size_t)d->n * sizeof(d->arr[0])))
  return m->shares_meshes && SAME_N(contacts, num_contacts) && SAME_N(probes, num_probes) &&
         SAME_N(regions, num_regions) && SAME_N(landmarks, num_landmarks) &&
         !memcmp(&d->contact, &b->contact, sizeof(d->contact)) &&
         !memcmp(d->tmj, b->tmj, sizeof(d->tmj)) &&
         d->region_max_distance_mm == b->region_max_distance_mm &&
         m->num_dynamic == base->num_dynamic &&
         !memcmp(m->dynamic, base->dynamic, sizeof(m->dynamic)) &&
         !memcmp(m->dynamic_slot, base->dynamic_slot, sizeof(m->dynamic_slot)) &&
         !memcmp(m->frames, base->frames, (size_t)m->num_dynamic * sizeof(m->frames[0]));
#undef SAME_N
}

static jaw_status compile(const jaw_model_def *def, const jaw_model *base, jaw_model **out,
                          jaw_error *err);

/* Public: compile a def. */
jaw_status jaw_model_compile(const jaw_model_def *def, jaw_model **out, jaw_error *err) {
  return compile(def, NULL, out, err);
}

jaw_status jaw_model_compile_shared(const jaw_model_def *def, const jaw_model *base,
                                    jaw_model **out, jaw_error *err) {
  return compile(def, base, out, err);
}

static jaw_status compile(const jaw_model_def *def, const jaw_model *base, jaw_model **out,
                          jaw_error *err) {
  jaw_error_clear(err);
  if (!out)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1, "model: NULL output");
  *out = NULL;
  if (!def)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1, "model: NULL def");
  jaw_model *m = calloc(1, sizeof(*m));
  if (m) m->geometry = calloc(1, sizeof(*m->geometry));
  if (!m || !m->geometry) {
    free(m);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "model: out of memory");
  }
  m->def = *def;
  if (base && !base->geometry) base = NULL; /* not a compiled model's */
  m->def.source_file[JAW_PATH_LEN - 1] = 0;
  m->def.base_dir[JAW_PATH_LEN - 1] = 0;
  m->dynamic_body = -1;
  m->landmark_incisal = m->landmark_condyle_left = m->landmark_condyle_right = -1;
  m->landmark_upper_incisal = -1;
  jaw_status st = jaw_model_def_validate(&m->def, err);
  if (st == JAW_STATUS_OK) st = find_dynamic(m, err);
  m->num_bodies = st == JAW_STATUS_OK ? m->def.num_bodies : 0;
  if (st == JAW_STATUS_OK && base && same_meshes(&m->def, base)) {
    m->shared_from = base;
    borrow_meshes(m, base);
  } else if (st == JAW_STATUS_OK) {
    jaw_warnings before = m->warnings;
    st = load_meshes(m, err);
    warnings_since(&m->geometry->mesh_warnings, &before, &m->warnings);
  }
  for (int k = 0; k < m->num_dynamic && st == JAW_STATUS_OK; ++k) {
    st = compute_mass(m, m->dynamic[k], err);
    if (st == JAW_STATUS_OK) st = compute_frame(m, k, err);
  }
  if (st == JAW_STATUS_OK) m->frame = m->frames[0];
  if (st == JAW_STATUS_OK) st = resolve_landmarks(m, err);
  if (st == JAW_STATUS_OK && m->def.snap_attachments) jaw_attach_snap(m);
  if (st == JAW_STATUS_OK) st = build_fibres(m, err);
  if (st == JAW_STATUS_OK)
    jaw_attach_check(m, m->def.attachment_tolerance_mm > 0 ? m->def.attachment_tolerance_mm
                                                           : JAW_ATTACH_TOLERANCE_MM);
  if (st == JAW_STATUS_OK)
    st = jaw_model_compile_ligaments(m,
                                     m->def.attachment_tolerance_mm > 0
                                         ? m->def.attachment_tolerance_mm
                                         : JAW_ATTACH_TOLERANCE_MM,
                                     err);
  if (st == JAW_STATUS_OK) st = resolve_groups(m, err);
  if (st == JAW_STATUS_OK) st = resolve_contacts(m, err);
  if (st == JAW_STATUS_OK) st = resolve_boluses(m, err);
  if (st == JAW_STATUS_OK) st = jaw_tmj_compile(m, err);
  if (st == JAW_STATUS_OK) st = load_inputs(m, err);
  if (st == JAW_STATUS_OK) st = apply_strength(m, err);
  jaw_contact_data *cd = NULL;
  jaw_model_dynamics *dy = NULL;
  if (st == JAW_STATUS_OK && base && same_contact(m, base)) {
    m->contact_data = base->contact_data;
    m->shares_contact = 1;
    m->geometry->contact_warnings = base->geometry->contact_warnings;
    jaw_warnings_merge(&m->warnings, &base->geometry->contact_warnings);
  } else {
    jaw_warnings before = m->warnings;
    if (st == JAW_STATUS_OK) st = jaw_contact_data_build(m, &cd, &m->warnings, err);
    m->contact_data = cd;
    warnings_since(&m->geometry->contact_warnings, &before, &m->warnings);
  }
  if (st == JAW_STATUS_OK) st = jaw_model_dynamics_build(m, &dy, err);
  m->dynamics = dy;
  if (st != JAW_STATUS_OK) {
    jaw_model_destroy(m);
    return st;
  }
  *out = m;
  return JAW_STATUS_OK;
}

/* Public: load a model file and compile it. */
jaw_status jaw_model_load(const char *path, jaw_model **out, jaw_error *err) {
  if (out) *out = NULL;
  jaw_model_def *def = NULL;
  jaw_model_def_create(&def, NULL);
  jaw_warnings *w = calloc(1, sizeof(*w));
  if (!def || !w) {
    jaw_model_def_destroy(def);
    free(w);
    return jaw_error_set(err, JAW_STATUS_ERR_NOMEM, path, -1, -1, NULL, -1, "model: out of memory");
  }
  jaw_status st = jaw_model_def_load(path, def, w, err);
  if (st == JAW_STATUS_OK) st = jaw_model_compile(def, out, err);
  if (st == JAW_STATUS_OK && w->count) {
    jaw_warnings merged = *w;
    jaw_warnings_merge(&merged, &(*out)->warnings);
    (*out)->warnings = merged;
  }
  jaw_model_def_destroy(def);
  free(w);
  return st;
}

/* Public: free a model and its meshes (not those it borrows). */
void jaw_model_destroy(jaw_model *m) {
  if (!m) return;
  for (int i = 0; i < m->num_meshes && !m->shares_meshes; ++i)
    jaw_mesh_destroy(m->meshes[i].mesh);
  free(m->fibres);
  if (!m->shares_contact) jaw_contact_data_destroy((jaw_contact_data *)m->contact_data);
  free(m->geometry);
  jaw_model_dynamics_destroy((jaw_model_dynamics *)m->dynamics);
  jaw_inputs_destroy(m->inputs);
  free(m);
}
