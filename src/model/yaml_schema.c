/* Model file schema: bodies, landmarks, muscles, groups, contact,
 * simulation and program sections (see notes/model_reference.md). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/model_internal.h"
#include "model/yaml_schema.h"

/* Array kinds for one "too many" report each. */
enum { LIM_BODIES = 0, LIM_LANDMARKS, LIM_MUSCLES, LIM_GROUPS, LIM_CONTACTS, LIM_CHANNELS };

/* Allowed keys and enumerations. */
static const char *const body_keys[] = {"name", "type", "meshes", "mass", "damping", NULL};
static const char *const mesh_keys[] = {"name", "file", "unit", NULL};
static const char *const mass_keys[] = {"mesh",   "density_kg_mm3", "mass_kg",
                                        "com_mm", "inertia_kg_mm2", NULL};
static const char *const damping_keys[] = {"linear", "angular", NULL};
static const char *const landmark_keys[] = {"body", "point_mm", NULL};
static const char *const muscle_keys[] = {"name",
                                          "side",
                                          "group",
                                          "model",
                                          "max_force_N",
                                          "opt_length_mm",
                                          "max_length_mm",
                                          "tendon_ratio",
                                          "passive_fraction",
                                          "damping_N_s_mm",
                                          "fibres",
                                          "origin",
                                          "insertion",
                                          NULL};
static const char *const curve_keys[] = {"body", "curve", "points_mm", NULL};
static const char *const contact_keys[] = {
    "grid_cell_mm", "max_penetration_mm", "solver_iterations", "erp", "pairs", NULL};
static const char *const pair_keys[] = {"name",   "kind",     "moving",    "fixed",
                                        "region", "friction", "margin_mm", NULL};
static const char *const region_keys[] = {"landmark", "radius_mm", NULL};
static const char *const sim_keys[] = {"step_s",        "substeps",       "duration_s",
                                       "gravity_mm_s2", "max_speed_mm_s", NULL};
static const char *const channel_keys[] = {"target", "keyframes", "bspline",
                                           "repeat", "period_s",  NULL};
static const char *const bspline_keys[] = {"degree", "start_s", "end_s", "points", NULL};

static const char *const body_types[] = {"static", "dynamic", NULL};
static const char *const unit_names[] = {"mm", "cm", "m", NULL};
static const char *const side_names[] = {"left", "right", "midline", NULL};
static const char *const model_names[] = {"peck", NULL};
static const char *const curve_names[] = {"polyline", "catmull_rom", NULL};
static const char *const contact_kinds[] = {"tmj_left", "tmj_right", "occlusion", "other", NULL};

/* Ranges of numbers. */
typedef enum yrange { R_ANY, R_POS, R_NONNEG, R_UNIT, R_UNIT_HALFOPEN, R_UNIT_POS } yrange;

/* Is v in range r? */
static int range_ok(yrange r, double v) {
  switch (r) {
  case R_ANY: return 1;
  case R_POS: return v > 0.0;
  case R_NONNEG: return v >= 0.0;
  case R_UNIT: return v >= 0.0 && v <= 1.0;
  case R_UNIT_HALFOPEN: return v >= 0.0 && v < 1.0;
  case R_UNIT_POS: return v > 0.0 && v <= 1.0;
  }
  return 0;
}

/* The requirement of r, for messages. */
static const char *range_text(yrange r) {
  switch (r) {
  case R_ANY: return "a number";
  case R_POS: return "> 0";
  case R_NONNEG: return ">= 0";
  case R_UNIT: return "in [0, 1]";
  case R_UNIT_HALFOPEN: return "in [0, 1)";
  case R_UNIT_POS: return "in (0, 1]";
  }
  return "?";
}

/* Read an optional (or required) number in a range; 1 if stored. */
static int get_num(jaw_yctx *c, const jaw_ymap *m, const char *key, const char *what, int required,
                   yrange r, double *dst) {
  yaml_node_t *v = required ? jaw_ymap_need(c, m, key, what) : jaw_ymap_get(m, key);
  double x;
  if (!v || !jaw_y_double(c, v, key, &x)) return 0;
  if (!jaw_y_check(c, v, key, range_ok(r, x), range_text(r))) return 0;
  *dst = x;
  return 1;
}

/* Read an optional (or required) integer >= min; 1 if stored. */
static int get_int(jaw_yctx *c, const jaw_ymap *m, const char *key, const char *what, int required,
                   int min, int *dst) {
  yaml_node_t *v = required ? jaw_ymap_need(c, m, key, what) : jaw_ymap_get(m, key);
  int x;
  char req[32];
  if (!v || !jaw_y_int(c, v, key, &x)) return 0;
  snprintf(req, sizeof(req), "an integer >= %d", min);
  if (!jaw_y_check(c, v, key, x >= min, req)) return 0;
  *dst = x;
  return 1;
}

/* Read a required name that refers to something (queued reference). */
static int get_ref(jaw_yctx *c, const jaw_ymap *m, const char *key, const char *what,
                   jaw_yref_kind kind, const char *who, char out[JAW_NAME_LEN]) {
  yaml_node_t *v = jaw_ymap_need(c, m, key, what);
  if (!v || !jaw_y_name(c, v, key, out)) return 0;
  jaw_y_refer(c, kind, out, jaw_y_loc(c, v), key, who);
  return 1;
}

/* Room for one more element of a def array? Reports the limit once. */
static int room(jaw_yctx *c, int count, int max, int kind, const char *what, const char *limit,
                yaml_node_t *at) {
  if (count < max) return 1;
  if (!c->limit_reported[kind])
    jaw_y_error(c, at, NULL, "too many %s: at most %d (limit %s)", what, max, limit);
  c->limit_reported[kind] = 1;
  return 0;
}

/* ---- bodies ---- */

/* Resolve a mesh file name against the directory of the current file. */
static int resolve_path(jaw_yctx *c, yaml_node_t *v, const char *file, char out[JAW_PATH_LEN]) {
  int n;
  if (file[0] == '/')
    n = snprintf(out, JAW_PATH_LEN, "%s", file);
  else
    n = snprintf(out, JAW_PATH_LEN, "%s/%s", c->dirs[c->cur], file);
  if (n < 0 || n >= JAW_PATH_LEN) {
    jaw_y_error(c, v, "file", "resolved path of '%s' is too long (limit JAW_PATH_LEN = %d)", file,
                JAW_PATH_LEN);
    return 0;
  }
  return 1;
}

/* One mesh of a body. */
static int load_mesh(jaw_yctx *c, yaml_node_t *node, jaw_mesh_ref_def *r, yaml_node_t **name_at) {
  jaw_ymap m;
  memset(r, 0, sizeof(*r));
  r->unit = JAW_UNIT_MM;
  *name_at = node;
  if (!jaw_ymap_open(c, node, "mesh", mesh_keys, &m)) return 0;
  int ok = 1;
  char file[JAW_PATH_LEN] = "";
  yaml_node_t *vf = jaw_ymap_need(c, &m, "file", "mesh");
  if (vf && jaw_y_string(c, vf, "file", file, sizeof(file), "JAW_PATH_LEN")) {
    if (!file[0])
      ok = jaw_y_check(c, vf, "file", 0, "a non-empty file name");
    else
      ok &= resolve_path(c, vf, file, r->path);
  } else {
    ok = 0;
  }
  yaml_node_t *vn = jaw_ymap_get(&m, "name");
  if (vn) {
    *name_at = vn;
    ok &= jaw_y_name(c, vn, "name", r->name);
  } else if (file[0]) {
    /* Default name: the file name without directory and extension. */
    const char *base = strrchr(file, '/');
    base = base ? base + 1 : file;
    char stem[JAW_NAME_LEN] = "";
    snprintf(stem, sizeof(stem), "%s", base);
    char *dot = strrchr(stem, '.');
    if (dot && dot != stem) *dot = 0;
    *name_at = vf;
    if (jaw_model_name_valid(stem) && strlen(base) < JAW_NAME_LEN) {
      memcpy(r->name, stem, sizeof(stem));
    } else {
      jaw_y_error(c, vf, "name",
                  "cannot use the file name '%s' as mesh name (letters, digits, '_', '-', '.'; at "
                  "most %d characters): give 'name'",
                  base, JAW_NAME_LEN - 1);
      ok = 0;
    }
  }
  yaml_node_t *vu = jaw_ymap_get(&m, "unit");
  int u;
  if (vu) {
    if (jaw_y_enum(c, vu, "unit", unit_names, &u))
      r->unit = (jaw_length_unit)u;
    else
      ok = 0;
  }
  return ok && r->name[0];
}

/* Explicit inertia: principal moments must be positive and obey the triangle inequality. */
static void load_inertia(jaw_yctx *c, yaml_node_t *vi, jaw_body_def *b) {
  double I[3];
  if (!jaw_y_vec3(c, vi, "inertia_kg_mm2", I)) return;
  if (!jaw_y_check(c, vi, "inertia_kg_mm2", I[0] > 0 && I[1] > 0 && I[2] > 0,
                   "three positive moments [Ixx, Iyy, Izz]"))
    return;
  for (int k = 0; k < 3; ++k) {
    double other = I[(k + 1) % 3] + I[(k + 2) % 3];
    if (I[k] > other * (1.0 + 1e-9)) {
      jaw_y_error(c, vi, "inertia_kg_mm2",
                  "'inertia_kg_mm2' [%g, %g, %g] is impossible for a rigid body: each principal "
                  "moment must be at most the sum of the other two",
                  I[0], I[1], I[2]);
      return;
    }
  }
  memcpy(b->inertia_kg_mm2, I, sizeof(I));
}

/* mass: {mesh, density_kg_mm3} | {mesh, mass_kg} | {mass_kg, com_mm, inertia_kg_mm2}. */
static void load_mass(jaw_yctx *c, yaml_node_t *node, jaw_body_def *b) {
  jaw_ymap m;
  size_t p = jaw_y_push(c, "mass");
  if (!jaw_ymap_open(c, node, "mass", mass_keys, &m)) {
    jaw_y_pop(c, p);
    return;
  }
  yaml_node_t *vm = jaw_ymap_get(&m, "mesh"), *vd = jaw_ymap_get(&m, "density_kg_mm3");
  yaml_node_t *vk = jaw_ymap_get(&m, "mass_kg"), *vc = jaw_ymap_get(&m, "com_mm");
  yaml_node_t *vi = jaw_ymap_get(&m, "inertia_kg_mm2");
  get_num(c, &m, "density_kg_mm3", "mass", 0, R_POS, &b->density_kg_mm3);
  get_num(c, &m, "mass_kg", "mass", 0, R_POS, &b->mass_kg);
  if (vc || vi) {
    if (!vc || !vi) {
      jaw_y_error(c, vc ? vc : vi, vc ? "inertia_kg_mm2" : "com_mm",
                  "'com_mm' and 'inertia_kg_mm2' go together: give both (with 'mass_kg') or "
                  "neither");
    } else {
      jaw_y_vec3(c, vc, "com_mm", b->com_mm);
      load_inertia(c, vi, b);
      b->has_inertia = 1;
    }
    if (!vk) jaw_ymap_need(c, &m, "mass_kg", "mass (required with explicit inertia)");
    if (vm)
      jaw_y_error(c, vm, "mesh",
                  "'mesh' cannot be combined with explicit 'com_mm' and 'inertia_kg_mm2'");
    if (vd)
      jaw_y_error(c, vd, "density_kg_mm3",
                  "'density_kg_mm3' cannot be combined with explicit 'com_mm' and "
                  "'inertia_kg_mm2'");
  } else {
    if (vk && vd)
      jaw_y_error(c, vd, "density_kg_mm3",
                  "give either 'density_kg_mm3' or 'mass_kg' (mass_kg overrides the density)");
    if (vm) {
      if (jaw_y_name(c, vm, "mesh", b->mass_mesh)) {
        int found = 0;
        char list[256] = "";
        size_t len = 0;
        for (int k = 0; k < b->num_meshes; ++k) {
          if (strcmp(b->meshes[k].name, b->mass_mesh) == 0) found = 1;
          if (len < sizeof(list))
            len += (size_t)snprintf(list + len, sizeof(list) - len, "%s%s", k ? ", " : "",
                                    b->meshes[k].name);
        }
        if (!found)
          jaw_y_error(c, vm, "mesh", "mass mesh '%s' is not a mesh of body '%s'; its meshes: %s",
                      b->mass_mesh, b->name, b->num_meshes ? list : "(none)");
      }
    } else if (b->num_meshes == 0) {
      jaw_y_error(c, node, "mesh",
                  "body '%s' has no meshes: give 'mass_kg', 'com_mm' and 'inertia_kg_mm2'",
                  b->name);
    }
  }
  jaw_y_pop(c, p);
}

/* One body. */
static void load_body(jaw_yctx *c, yaml_node_t *node, jaw_body_def *b) {
  jaw_ymap m;
  if (!jaw_ymap_open(c, node, "body", body_keys, &m)) return;
  yaml_node_t *vn = jaw_ymap_need(c, &m, "name", "body"), *v;
  int named = vn && jaw_y_name(c, vn, "name", b->name);
  int t;
  if ((v = jaw_ymap_get(&m, "type")) && jaw_y_enum(c, v, "type", body_types, &t))
    b->type = (jaw_body_type)t;
  if (named) jaw_y_define(c, JAW_YCAT_BODY, b->name, jaw_y_loc(c, vn), (int)b->type);
  /* Meshes first: the mass section refers to them. */
  yaml_node_item_t *items;
  int n;
  if ((v = jaw_ymap_get(&m, "meshes")) && jaw_y_seq(c, v, "meshes", &items, &n)) {
    for (int k = 0; k < n; ++k) {
      size_t p = jaw_y_push(c, "meshes[%d]", k);
      jaw_mesh_ref_def r;
      yaml_node_t *item = jaw_y_node(c, items[k]), *name_at;
      int ok = load_mesh(c, item, &r, &name_at);
      if (ok) jaw_y_define(c, JAW_YCAT_MESH, r.name, jaw_y_loc(c, name_at), (int)b->type);
      if (b->num_meshes < JAW_MAX_BODY_MESHES)
        b->meshes[b->num_meshes++] = r;
      else if (k == JAW_MAX_BODY_MESHES)
        jaw_y_error(c, item, NULL, "too many meshes in body '%s': at most %d (limit %s)", b->name,
                    JAW_MAX_BODY_MESHES, "JAW_MAX_BODY_MESHES");
      jaw_y_pop(c, p);
    }
  }
  if ((v = jaw_ymap_get(&m, "mass"))) {
    if (b->type != JAW_BODY_DYNAMIC)
      jaw_y_error(c, v, "mass", "'mass' is only allowed on a dynamic body ('type: dynamic')");
    else
      load_mass(c, v, b);
  } else if (b->type == JAW_BODY_DYNAMIC && b->num_meshes == 0 && named) {
    jaw_y_error(c, node, "mass",
                "dynamic body '%s' has no meshes: give 'meshes' or 'mass' with 'mass_kg', "
                "'com_mm' and 'inertia_kg_mm2'",
                b->name);
  }
  if ((v = jaw_ymap_get(&m, "damping"))) {
    jaw_ymap dm;
    size_t p = jaw_y_push(c, "damping");
    if (jaw_ymap_open(c, v, "damping", damping_keys, &dm)) {
      get_num(c, &dm, "linear", "damping", 0, R_UNIT, &b->linear_damping);
      get_num(c, &dm, "angular", "damping", 0, R_UNIT, &b->angular_damping);
    }
    jaw_y_pop(c, p);
  }
}

/* bodies: list of bodies. */
void jaw_yload_bodies(jaw_yctx *c, yaml_node_t *node) {
  yaml_node_item_t *items;
  int n;
  size_t p0 = jaw_y_push(c, "bodies");
  if (jaw_y_seq(c, node, "bodies", &items, &n)) {
    for (int i = 0; i < n; ++i) {
      size_t p1 = jaw_y_push(c, "[%d]", i);
      yaml_node_t *item = jaw_y_node(c, items[i]);
      jaw_body_def b = jaw_body_def_default();
      load_body(c, item, &b);
      if (room(c, c->def->num_bodies, JAW_MAX_BODIES, LIM_BODIES, "bodies", "JAW_MAX_BODIES", item))
        c->def->bodies[c->def->num_bodies++] = b;
      jaw_y_pop(c, p1);
    }
  }
  jaw_y_pop(c, p0);
}

/* ---- landmarks ---- */

/* landmarks: mapping name -> {body, point_mm}. */
void jaw_yload_landmarks(jaw_yctx *c, yaml_node_t *node) {
  jaw_ymap m;
  size_t p0 = jaw_y_push(c, "landmarks");
  if (jaw_y_is_null(node) || !jaw_ymap_open(c, node, "landmarks", NULL, &m)) {
    jaw_y_pop(c, p0);
    return;
  }
  for (int i = 0; i < m.n; ++i) {
    jaw_landmark_def l;
    memset(&l, 0, sizeof(l));
    size_t p1 = jaw_y_push(c, "%s", jaw_y_text(m.key[i]));
    if (jaw_y_name(c, m.key[i], "landmark name", l.name))
      jaw_y_define(c, JAW_YCAT_LANDMARK, l.name, jaw_y_loc(c, m.key[i]), 0);
    jaw_ymap lm;
    if (jaw_ymap_open(c, m.val[i], "landmark", landmark_keys, &lm)) {
      char who[96];
      snprintf(who, sizeof(who), "landmark '%s'", l.name);
      get_ref(c, &lm, "body", "landmark", JAW_YREF_BODY, who, l.body);
      yaml_node_t *v = jaw_ymap_need(c, &lm, "point_mm", "landmark");
      if (v) jaw_y_vec3(c, v, "point_mm", l.point_mm);
    }
    if (room(c, c->def->num_landmarks, JAW_MAX_LANDMARKS, LIM_LANDMARKS, "landmarks",
             "JAW_MAX_LANDMARKS", m.key[i]))
      c->def->landmarks[c->def->num_landmarks++] = l;
    jaw_y_pop(c, p1);
  }
  jaw_y_pop(c, p0);
}

/* ---- muscles ---- */

/* An origin or insertion curve. */
static void load_curve(jaw_yctx *c, yaml_node_t *node, const char *key, const char *muscle,
                       jaw_curve_def *cv) {
  jaw_ymap m;
  size_t p = jaw_y_push(c, "%s", key);
  if (!jaw_ymap_open(c, node, key, curve_keys, &m)) {
    jaw_y_pop(c, p);
    return;
  }
  char who[96];
  snprintf(who, sizeof(who), "muscle '%s' %s", muscle, key);
  get_ref(c, &m, "body", key, JAW_YREF_BODY, who, cv->body);
  yaml_node_t *v;
  int kind;
  if ((v = jaw_ymap_get(&m, "curve")) && jaw_y_enum(c, v, "curve", curve_names, &kind))
    cv->kind = (jaw_curve_kind)kind;
  yaml_node_item_t *items;
  int n;
  if ((v = jaw_ymap_need(c, &m, "points_mm", key)) && jaw_y_seq(c, v, "points_mm", &items, &n)) {
    if (n == 0) jaw_y_error(c, v, "points_mm", "'points_mm' needs at least one point [x, y, z]");
    if (n > JAW_MAX_CURVE_POINTS)
      jaw_y_error(c, v, "points_mm", "too many points in 'points_mm': %d (limit %s = %d)", n,
                  "JAW_MAX_CURVE_POINTS", JAW_MAX_CURVE_POINTS);
    cv->num_points = n < JAW_MAX_CURVE_POINTS ? n : JAW_MAX_CURVE_POINTS;
    for (int k = 0; k < cv->num_points; ++k) {
      yaml_node_t *pt = jaw_y_node(c, items[k]);
      if (pt && pt->type == YAML_SCALAR_NODE) {
        jaw_y_error(c, pt, "points_mm",
                    "'points_mm' must be a list of [x, y, z] points, e.g. [[1, 2, 3]]; got a "
                    "number");
        break;
      }
      jaw_y_vec3(c, pt, "points_mm", cv->points_mm[k]);
    }
  }
  jaw_y_pop(c, p);
}

/* Side from the name prefix when not given. */
static const char *side_from_name(const char *name) {
  if (strncmp(name, "left_", 5) == 0) return "left";
  if (strncmp(name, "right_", 6) == 0) return "right";
  return "midline";
}

/* One muscle. */
static void load_muscle(jaw_yctx *c, yaml_node_t *node, jaw_muscle_def *mu) {
  jaw_ymap m;
  if (!jaw_ymap_open(c, node, "muscle", muscle_keys, &m)) return;
  yaml_node_t *vn = jaw_ymap_need(c, &m, "name", "muscle"), *v;
  if (vn && jaw_y_name(c, vn, "name", mu->name))
    jaw_y_define(c, JAW_YCAT_MUSCLE, mu->name, jaw_y_loc(c, vn), 0);
  int k;
  if ((v = jaw_ymap_get(&m, "side"))) {
    if (jaw_y_enum(c, v, "side", side_names, &k))
      snprintf(mu->side, sizeof(mu->side), "%s", side_names[k]);
  } else {
    snprintf(mu->side, sizeof(mu->side), "%s", side_from_name(mu->name));
  }
  if ((v = jaw_ymap_get(&m, "group"))) jaw_y_name(c, v, "group", mu->group);
  if ((v = jaw_ymap_get(&m, "model")) && jaw_y_enum(c, v, "model", model_names, &k))
    mu->hill.kind = (jaw_hill_kind)k;
  jaw_hill_params *h = &mu->hill;
  get_num(c, &m, "max_force_N", "muscle", 1, R_POS, &h->max_force_N);
  int have_opt = get_num(c, &m, "opt_length_mm", "muscle", 1, R_POS, &h->opt_length_mm);
  int have_max = get_num(c, &m, "max_length_mm", "muscle", 1, R_POS, &h->max_length_mm);
  if (have_opt && have_max && !(h->max_length_mm > h->opt_length_mm)) {
    char req[64];
    snprintf(req, sizeof(req), "> opt_length_mm (%g)", h->opt_length_mm);
    jaw_y_check(c, jaw_ymap_get(&m, "max_length_mm"), "max_length_mm", 0, req);
  }
  get_num(c, &m, "tendon_ratio", "muscle", 0, R_UNIT_HALFOPEN, &h->tendon_ratio);
  get_num(c, &m, "passive_fraction", "muscle", 0, R_NONNEG, &h->passive_fraction);
  get_num(c, &m, "damping_N_s_mm", "muscle", 0, R_NONNEG, &h->damping_N_s_mm);
  get_int(c, &m, "fibres", "muscle", 0, 1, &mu->num_fibres);
  if ((v = jaw_ymap_need(c, &m, "origin", "muscle")))
    load_curve(c, v, "origin", mu->name, &mu->origin);
  if ((v = jaw_ymap_need(c, &m, "insertion", "muscle")))
    load_curve(c, v, "insertion", mu->name, &mu->insertion);
}

/* muscles: list of muscles. */
void jaw_yload_muscles(jaw_yctx *c, yaml_node_t *node) {
  yaml_node_item_t *items;
  int n;
  size_t p0 = jaw_y_push(c, "muscles");
  if (jaw_y_seq(c, node, "muscles", &items, &n)) {
    for (int i = 0; i < n; ++i) {
      size_t p1 = jaw_y_push(c, "[%d]", i);
      yaml_node_t *item = jaw_y_node(c, items[i]);
      jaw_muscle_def mu = jaw_muscle_def_default();
      load_muscle(c, item, &mu);
      if (room(c, c->def->num_muscles, JAW_MAX_MUSCLES, LIM_MUSCLES, "muscles", "JAW_MAX_MUSCLES",
               item))
        c->def->muscles[c->def->num_muscles++] = mu;
      jaw_y_pop(c, p1);
    }
  }
  jaw_y_pop(c, p0);
}

/* ---- groups ---- */

/* groups: mapping name -> list of muscle or group names. */
void jaw_yload_groups(jaw_yctx *c, yaml_node_t *node) {
  jaw_ymap m;
  size_t p0 = jaw_y_push(c, "groups");
  if (jaw_y_is_null(node) || !jaw_ymap_open(c, node, "groups", NULL, &m)) {
    jaw_y_pop(c, p0);
    return;
  }
  for (int i = 0; i < m.n; ++i) {
    jaw_group_def *g = calloc(1, sizeof(*g));
    if (!g) {
      jaw_y_report(c, JAW_ERR_NOMEM, jaw_y_loc(c, m.key[i]), NULL, "out of memory");
      break;
    }
    size_t p1 = jaw_y_push(c, "%s", jaw_y_text(m.key[i]));
    if (jaw_y_name(c, m.key[i], "group name", g->name))
      jaw_y_define(c, JAW_YCAT_GROUP, g->name, jaw_y_loc(c, m.key[i]), 0);
    yaml_node_item_t *items;
    int n;
    if (jaw_y_seq(c, m.val[i], g->name, &items, &n)) {
      if (n == 0) jaw_y_error(c, m.val[i], NULL, "group '%s' has no members", g->name);
      if (n > JAW_MAX_GROUP_MEMBERS)
        jaw_y_error(c, m.val[i], NULL, "too many members in group '%s': %d (limit %s = %d)",
                    g->name, n, "JAW_MAX_GROUP_MEMBERS", JAW_MAX_GROUP_MEMBERS);
      char who[96];
      snprintf(who, sizeof(who), "group '%s'", g->name);
      for (int k = 0; k < n && k < JAW_MAX_GROUP_MEMBERS; ++k) {
        yaml_node_t *it = jaw_y_node(c, items[k]);
        if (jaw_y_name(c, it, "member", g->members[g->num_members])) {
          jaw_y_refer(c, JAW_YREF_MUSCLE_OR_GROUP, g->members[g->num_members], jaw_y_loc(c, it),
                      NULL, who);
          g->num_members++;
        }
      }
    }
    if (room(c, c->def->num_groups, JAW_MAX_GROUPS, LIM_GROUPS, "groups", "JAW_MAX_GROUPS",
             m.key[i]))
      c->def->groups[c->def->num_groups++] = *g;
    free(g);
    jaw_y_pop(c, p1);
  }
  jaw_y_pop(c, p0);
}

/* ---- contact ---- */

/* One contact pair. */
static void load_pair(jaw_yctx *c, yaml_node_t *node, jaw_contact_def *cd) {
  jaw_ymap m;
  if (!jaw_ymap_open(c, node, "contact pair", pair_keys, &m)) return;
  yaml_node_t *vn = jaw_ymap_need(c, &m, "name", "contact pair"), *v;
  if (vn && jaw_y_name(c, vn, "name", cd->name))
    jaw_y_define(c, JAW_YCAT_CONTACT, cd->name, jaw_y_loc(c, vn), 0);
  int k;
  if ((v = jaw_ymap_get(&m, "kind")) && jaw_y_enum(c, v, "kind", contact_kinds, &k))
    cd->kind = (jaw_contact_kind)k;
  char who[96];
  snprintf(who, sizeof(who), "contact '%s'", cd->name);
  get_ref(c, &m, "moving", "contact pair", JAW_YREF_MESH_MOVING, who, cd->moving_mesh);
  get_ref(c, &m, "fixed", "contact pair", JAW_YREF_MESH_FIXED, who, cd->fixed_mesh);
  if ((v = jaw_ymap_get(&m, "region"))) {
    jaw_ymap rm;
    size_t p = jaw_y_push(c, "region");
    if (jaw_ymap_open(c, v, "region", region_keys, &rm)) {
      get_ref(c, &rm, "landmark", "region", JAW_YREF_LANDMARK, who, cd->region_landmark);
      get_num(c, &rm, "radius_mm", "region", 1, R_POS, &cd->region_radius_mm);
    }
    jaw_y_pop(c, p);
  }
  get_num(c, &m, "friction", "contact pair", 0, R_NONNEG, &cd->friction);
  get_num(c, &m, "margin_mm", "contact pair", 0, R_NONNEG, &cd->margin_mm);
}

/* contact: solver settings (override) and pairs (append). */
void jaw_yload_contact(jaw_yctx *c, yaml_node_t *node) {
  jaw_ymap m;
  size_t p0 = jaw_y_push(c, "contact");
  if (jaw_y_is_null(node) || !jaw_ymap_open(c, node, "contact", contact_keys, &m)) {
    jaw_y_pop(c, p0);
    return;
  }
  jaw_contact_settings *s = &c->def->contact;
  get_num(c, &m, "grid_cell_mm", "contact", 0, R_POS, &s->grid_cell_mm);
  get_num(c, &m, "max_penetration_mm", "contact", 0, R_POS, &s->max_penetration_mm);
  get_int(c, &m, "solver_iterations", "contact", 0, 1, &s->solver_iterations);
  get_num(c, &m, "erp", "contact", 0, R_UNIT_POS, &s->erp);
  yaml_node_t *v = jaw_ymap_get(&m, "pairs");
  yaml_node_item_t *items;
  int n;
  if (v && jaw_y_seq(c, v, "pairs", &items, &n)) {
    for (int i = 0; i < n; ++i) {
      size_t p1 = jaw_y_push(c, "pairs[%d]", i);
      yaml_node_t *item = jaw_y_node(c, items[i]);
      jaw_contact_def cd = jaw_contact_def_default();
      load_pair(c, item, &cd);
      if (room(c, c->def->num_contacts, JAW_MAX_CONTACTS, LIM_CONTACTS, "contact pairs",
               "JAW_MAX_CONTACTS", item))
        c->def->contacts[c->def->num_contacts++] = cd;
      jaw_y_pop(c, p1);
    }
  }
  jaw_y_pop(c, p0);
}

/* ---- simulation ---- */

/* simulation: settings (each key overrides). */
void jaw_yload_simulation(jaw_yctx *c, yaml_node_t *node) {
  jaw_ymap m;
  size_t p0 = jaw_y_push(c, "simulation");
  if (!jaw_y_is_null(node) && jaw_ymap_open(c, node, "simulation", sim_keys, &m)) {
    jaw_sim_settings *s = &c->def->sim;
    get_num(c, &m, "step_s", "simulation", 0, R_POS, &s->step_s);
    get_int(c, &m, "substeps", "simulation", 0, 1, &s->substeps);
    get_num(c, &m, "duration_s", "simulation", 0, R_POS, &s->duration_s);
    get_num(c, &m, "max_speed_mm_s", "simulation", 0, R_POS, &s->max_speed_mm_s);
    yaml_node_t *v = jaw_ymap_get(&m, "gravity_mm_s2");
    double g[3];
    if (v && jaw_y_vec3(c, v, "gravity_mm_s2", g)) memcpy(s->gravity_mm_s2, g, sizeof(g));
  }
  jaw_y_pop(c, p0);
}

/* ---- program ---- */

/* keyframes: [[t, e], ...], strictly increasing t >= 0, e in [0, 1]. */
static void load_keyframes(jaw_yctx *c, yaml_node_t *v, jaw_channel_def *ch) {
  yaml_node_item_t *items;
  int n;
  if (!jaw_y_seq(c, v, "keyframes", &items, &n)) return;
  if (n == 0) jaw_y_error(c, v, "keyframes", "'keyframes' needs at least one [time_s, excitation]");
  if (n > JAW_MAX_CHANNEL_POINTS)
    jaw_y_error(c, v, "keyframes", "too many keyframes: %d (limit %s = %d)", n,
                "JAW_MAX_CHANNEL_POINTS", JAW_MAX_CHANNEL_POINTS);
  ch->kind = JAW_CHANNEL_KEYFRAMES;
  ch->num_points = n < JAW_MAX_CHANNEL_POINTS ? n : JAW_MAX_CHANNEL_POINTS;
  char d[64];
  for (int k = 0; k < ch->num_points; ++k) {
    yaml_node_t *it = jaw_y_node(c, items[k]);
    if (!it || it->type != YAML_SEQUENCE_NODE ||
        it->data.sequence.items.top - it->data.sequence.items.start != 2) {
      jaw_y_error(c, it, "keyframes", "each keyframe must be [time_s, excitation], got %s",
                  jaw_y_describe(it, d, sizeof(d)));
      continue;
    }
    yaml_node_t *vt = jaw_y_node(c, it->data.sequence.items.start[0]);
    yaml_node_t *ve = jaw_y_node(c, it->data.sequence.items.start[1]);
    double t, e;
    if (jaw_y_double(c, vt, "keyframes", &t) &&
        jaw_y_check(c, vt, "keyframes", t >= 0.0, "a time >= 0 s")) {
      if (k > 0 && !(t > ch->points[k - 1][0])) {
        char req[96];
        snprintf(req, sizeof(req), "a time after the previous keyframe (%g s)",
                 ch->points[k - 1][0]);
        jaw_y_check(c, vt, "keyframes", 0, req);
      }
      ch->points[k][0] = t;
    }
    if (jaw_y_double(c, ve, "keyframes", &e) &&
        jaw_y_check(c, ve, "keyframes", e >= 0.0 && e <= 1.0, "an excitation in [0, 1]"))
      ch->points[k][1] = e;
  }
}

/* bspline: {degree, start_s, end_s, points}. */
static void load_bspline(jaw_yctx *c, yaml_node_t *v, jaw_channel_def *ch) {
  jaw_ymap m;
  size_t p = jaw_y_push(c, "bspline");
  ch->kind = JAW_CHANNEL_BSPLINE;
  if (!jaw_ymap_open(c, v, "bspline", bspline_keys, &m)) {
    jaw_y_pop(c, p);
    return;
  }
  int have_deg = 1;
  if (jaw_ymap_get(&m, "degree")) have_deg = get_int(c, &m, "degree", "bspline", 0, 1, &ch->degree);
  int have_start = get_num(c, &m, "start_s", "bspline", 1, R_NONNEG, &ch->start_s);
  if (get_num(c, &m, "end_s", "bspline", 1, R_POS, &ch->end_s) && have_start &&
      !(ch->end_s > ch->start_s)) {
    char req[64];
    snprintf(req, sizeof(req), "> start_s (%g)", ch->start_s);
    jaw_y_check(c, jaw_ymap_get(&m, "end_s"), "end_s", 0, req);
  }
  yaml_node_t *vp = jaw_ymap_need(c, &m, "points", "bspline");
  yaml_node_item_t *items;
  int n;
  if (vp && jaw_y_seq(c, vp, "points", &items, &n)) {
    if (n > JAW_MAX_CHANNEL_POINTS)
      jaw_y_error(c, vp, "points", "too many B-spline points: %d (limit %s = %d)", n,
                  "JAW_MAX_CHANNEL_POINTS", JAW_MAX_CHANNEL_POINTS);
    else if (have_deg && n <= ch->degree)
      jaw_y_error(c, vp, "points", "a degree-%d B-spline needs more than %d points, got %d",
                  ch->degree, ch->degree, n);
    ch->num_points = n < JAW_MAX_CHANNEL_POINTS ? n : JAW_MAX_CHANNEL_POINTS;
    for (int k = 0; k < ch->num_points; ++k) {
      yaml_node_t *it = jaw_y_node(c, items[k]);
      double e;
      ch->points[k][0] = 0.0;
      if (jaw_y_double(c, it, "points", &e) &&
          jaw_y_check(c, it, "points", e >= 0.0 && e <= 1.0, "an excitation in [0, 1]"))
        ch->points[k][1] = e;
    }
  }
  jaw_y_pop(c, p);
}

/* One channel. */
static void load_channel(jaw_yctx *c, yaml_node_t *node, int index, jaw_channel_def *ch) {
  jaw_ymap m;
  if (!jaw_ymap_open(c, node, "program channel", channel_keys, &m)) return;
  char who[96];
  snprintf(who, sizeof(who), "program channel %d", index);
  get_ref(c, &m, "target", "program channel", JAW_YREF_MUSCLE_OR_GROUP, who, ch->target);
  yaml_node_t *vk = jaw_ymap_get(&m, "keyframes"), *vb = jaw_ymap_get(&m, "bspline");
  if (vk && vb)
    jaw_y_error(c, vb, "bspline", "a channel has either 'keyframes' or 'bspline', not both");
  else if (!vk && !vb)
    jaw_y_error(c, node, "keyframes", "a channel needs 'keyframes' or 'bspline'");
  else if (vk)
    load_keyframes(c, vk, ch);
  else
    load_bspline(c, vb, ch);
  get_int(c, &m, "repeat", "program channel", 0, 1, &ch->repeat);
  get_num(c, &m, "period_s", "program channel", 0, R_NONNEG, &ch->period_s);
}

/* program: list of channels. */
void jaw_yload_program(jaw_yctx *c, yaml_node_t *node) {
  yaml_node_item_t *items;
  int n;
  size_t p0 = jaw_y_push(c, "program");
  if (jaw_y_seq(c, node, "program", &items, &n)) {
    for (int i = 0; i < n; ++i) {
      size_t p1 = jaw_y_push(c, "[%d]", i);
      yaml_node_t *item = jaw_y_node(c, items[i]);
      jaw_channel_def *ch = malloc(sizeof(*ch));
      if (!ch) {
        jaw_y_report(c, JAW_ERR_NOMEM, jaw_y_loc(c, item), NULL, "out of memory");
        jaw_y_pop(c, p1);
        break;
      }
      *ch = jaw_channel_def_default();
      load_channel(c, item, i, ch);
      if (room(c, c->def->num_channels, JAW_MAX_CHANNELS, LIM_CHANNELS, "program channels",
               "JAW_MAX_CHANNELS", item))
        c->def->channels[c->def->num_channels++] = *ch;
      free(ch);
      jaw_y_pop(c, p1);
    }
  }
  jaw_y_pop(c, p0);
}
