/* Model file sections `boluses` (food boluses) and `loads` (external forces
 * on the mandible). */
#include <stdio.h>
#include <string.h>

#include "core/vec.h"
#include "model/yaml_schema.h"

static const char *const load_keys[] = {"name", "point_mm", "force_N", "keyframes", NULL};

static const char *const bolus_keys[] = {
    "name",        "model",        "bite_point",     "molar_line",     "direction",   "frame",
    "force_N",     "onset_mm",     "release_mm",     "thickness_mm",   "edge_mm",     "max_force_N",
    "diameter_mm", "resistance_N", "stiffness_N_mm", "damping_N_s_mm", "residual_mm", NULL};
/* Direction frames after "auto". */
static const char *const bolus_frames[] = {"auto", "mandible", "skull", NULL};

/* ---- boluses ---- */

/* One bolus {name, model, bite_point, ...}: the model's parameters only. */
static void load_bolus(jaw_yctx *c, yaml_node_t *node, jaw_bolus_def *b) {
  jaw_ymap m;
  if (!jaw_ymap_open(c, node, "bolus", bolus_keys, &m)) return;
  yaml_node_t *v = jaw_ymap_need(c, &m, "name", "bolus");
  if (v) jaw_y_name(c, v, "name", b->name);
  int k;
  if ((v = jaw_ymap_get(&m, "model")) && jaw_y_enum(c, v, "model", jaw_rules_bolus.kind_names, &k))
    b->kind = (jaw_bolus_kind)k;
  jaw_yload_rule_kinds(c, &m, &jaw_rules_bolus, (int)b->kind, jaw_bolus_kind_name(b->kind));
  char who[96];
  snprintf(who, sizeof(who), "bolus '%s'", b->name);
  jaw_yload_ref(c, &m, "bite_point", "bolus", JAW_YREF_LANDMARK, who, b->bite_point);
  yaml_node_t *vl = jaw_ymap_get(&m, "molar_line"), *vd = jaw_ymap_get(&m, "direction");
  if (vl && jaw_y_name(c, vl, "molar_line", b->molar_line))
    jaw_y_refer(c, JAW_YREF_LANDMARK, b->molar_line, jaw_y_loc(c, vl), "molar_line", who);
  if (vd && vl)
    jaw_y_error(c, vd, "direction", "give either 'direction' or 'molar_line', not both");
  if (vd && jaw_y_vec3(c, vd, "direction", b->direction)) {
    double n2 = jaw_v3_dot(jaw_v3_load(b->direction), jaw_v3_load(b->direction));
    if (jaw_y_check(c, vd, "direction", n2 > 1e-18, "a non-zero vector [x, y, z]"))
      b->has_direction = 1;
  }
  if ((v = jaw_ymap_get(&m, "frame")) && jaw_y_enum(c, v, "frame", bolus_frames, &k))
    b->frame = (jaw_bolus_frame)k;
  jaw_yload_rules(c, &m, "bolus", &jaw_rules_bolus, (int)b->kind, b);
}

/* boluses: list of boluses; names unique; appended across files. */
void jaw_yload_boluses(jaw_yctx *c, yaml_node_t *node) {
  yaml_node_item_t *items;
  int n;
  int too_many = 0;
  size_t p0 = jaw_y_push(c, "boluses");
  if (jaw_y_seq(c, node, "boluses", &items, &n)) {
    for (int i = 0; i < n; ++i) {
      size_t p1 = jaw_y_push(c, "[%d]", i);
      yaml_node_t *item = jaw_y_node(c, items[i]);
      jaw_bolus_def b = jaw_bolus_def_default();
      load_bolus(c, item, &b);
      for (int j = 0; j < c->def->num_boluses && b.name[0]; ++j)
        if (!strcmp(c->def->boluses[j].name, b.name))
          jaw_y_error(c, item, "name", "duplicate bolus name '%s'", b.name);
      if (c->def->num_boluses < JAW_MAX_BOLUSES)
        c->def->boluses[c->def->num_boluses++] = b;
      else if (!too_many++)
        jaw_y_error(c, item, NULL, "too many boluses: at most %d (limit JAW_MAX_BOLUSES)",
                    JAW_MAX_BOLUSES);
      jaw_y_pop(c, p1);
    }
  }
  jaw_y_pop(c, p0);
}

/* ---- loads ---- */

/* keyframes of a load: [[t, scale], ...], t >= 0 strictly increasing, scale finite. */
static void load_load_keys(jaw_yctx *c, yaml_node_t *v, jaw_load_def *l) {
  l->num_keys = jaw_yload_time_pairs(c, v, "keyframes", "keyframe", "scale", 0, 0,
                                     JAW_MAX_LOAD_KEYS, "JAW_MAX_LOAD_KEYS", l->keys);
}

/* One load: {name, point_mm, force_N, keyframes}. */
static void load_load(jaw_yctx *c, yaml_node_t *node, jaw_load_def *l) {
  jaw_ymap m;
  if (!jaw_ymap_open(c, node, "load", load_keys, &m)) return;
  yaml_node_t *v = jaw_ymap_need(c, &m, "name", "load");
  if (v && jaw_y_name(c, v, "name", l->name))
    for (int i = 0; i < c->def->num_loads; ++i)
      if (!strcmp(c->def->loads[i].name, l->name))
        jaw_y_error(c, v, "name", "duplicate load name '%s'", l->name);
  if ((v = jaw_ymap_need(c, &m, "point_mm", "load"))) jaw_y_vec3(c, v, "point_mm", l->point_mm);
  if ((v = jaw_ymap_need(c, &m, "force_N", "load"))) jaw_y_vec3(c, v, "force_N", l->force_N);
  if ((v = jaw_ymap_get(&m, "keyframes"))) load_load_keys(c, v, l);
}

/* loads: list of external forces on the mandible (appends). */
void jaw_yload_loads(jaw_yctx *c, yaml_node_t *node) {
  yaml_node_item_t *items;
  int n;
  size_t p0 = jaw_y_push(c, "loads");
  if (jaw_y_seq(c, node, "loads", &items, &n)) {
    for (int i = 0; i < n; ++i) {
      size_t p1 = jaw_y_push(c, "[%d]", i);
      yaml_node_t *item = jaw_y_node(c, items[i]);
      jaw_load_def l = jaw_load_def_default();
      load_load(c, item, &l);
      if (jaw_yload_room(c, c->def->num_loads, JAW_MAX_LOADS, JAW_YLIM_LOADS, "loads",
                         "JAW_MAX_LOADS", item))
        c->def->loads[c->def->num_loads++] = l;
      jaw_y_pop(c, p1);
    }
  }
  jaw_y_pop(c, p0);
}
