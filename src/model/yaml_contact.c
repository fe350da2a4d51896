/* Model file section `contact`: solver settings, pairs, force probes and
 * regions. */
#include <stdio.h>
#include <string.h>

#include "model/yaml_schema.h"

static const char *const contact_keys[] = {"grid_cell_mm",
                                           "max_penetration_mm",
                                           "solver_iterations",
                                           "erp",
                                           "pairs",
                                           "probes",
                                           "regions",
                                           "region_max_distance_mm",
                                           "solver",
                                           "rigid_stiffness_N_mm3",
                                           "pressure_maps_s",
                                           "sample_spacing_mm",
                                           "max_grid_nodes",
                                           NULL};
static const char *const contact_region_keys[] = {"name", "pair", "landmark", NULL};
static const char *const probe_keys[] = {"name", "pair", "landmark", "radius_mm", NULL};
static const char *const pair_keys[] = {
    "name",     "kind",        "moving",   "fixed",           "region",
    "friction", "margin_mm",   "law",      "stiffness_N_mm3", "damping_s",
    "force_N",  "at_depth_mm", "area_mm2", "shape",           NULL};
static const char *const solver_names[] = {"implicit", "bullet", NULL};
static const char *const region_keys[] = {"landmark", "radius_mm", NULL};
static const char *const contact_kinds[] = {"tmj_left", "tmj_right", "occlusion", "other", NULL};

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
  jaw_yload_ref(c, &m, "moving", "contact pair", JAW_YREF_MESH_MOVING, who, cd->moving_mesh);
  jaw_yload_ref(c, &m, "fixed", "contact pair", JAW_YREF_MESH_FIXED, who, cd->fixed_mesh);
  if ((v = jaw_ymap_get(&m, "region"))) {
    jaw_ymap rm;
    size_t p = jaw_y_push(c, "region");
    if (jaw_ymap_open(c, v, "region", region_keys, &rm)) {
      jaw_yload_ref(c, &rm, "landmark", "region", JAW_YREF_LANDMARK, who, cd->region_landmark);
      jaw_yload_rule(c, &rm, "region", 1, &jaw_rules_pair_region, "radius_mm", cd);
    }
    jaw_y_pop(c, p);
  }
  jaw_yload_rule(c, &m, "contact pair", 0, &jaw_rules_pair, "friction", cd);
  jaw_yload_rule(c, &m, "contact pair", 0, &jaw_rules_pair, "margin_mm", cd);
  if ((v = jaw_ymap_get(&m, "law")) && jaw_y_enum(c, v, "law", jaw_rules_pair.kind_names, &k))
    cd->law = (jaw_contact_law)k;
  int has_k = jaw_yload_rule(c, &m, "contact pair", 0, &jaw_rules_pair, "stiffness_N_mm3", cd);
  jaw_yload_rule(c, &m, "contact pair", 0, &jaw_rules_pair, "damping_s", cd);
  if (cd->law == JAW_CONTACT_LAW_FOUNDATION && !has_k)
    jaw_y_error(c, node, "stiffness_N_mm3",
                "contact '%s': law foundation needs stiffness_N_mm3 (pressure per depth, "
                "N/mm^3; cartilage about 10-50)",
                cd->name);
  if (cd->law == JAW_CONTACT_LAW_EXPONENTIAL) {
    int need = 0;
    need += !jaw_yload_rule(c, &m, "contact pair", 0, &jaw_rules_pair, "force_N", cd);
    need += !jaw_yload_rule(c, &m, "contact pair", 0, &jaw_rules_pair, "at_depth_mm", cd);
    need += !jaw_yload_rule(c, &m, "contact pair", 0, &jaw_rules_pair, "area_mm2", cd);
    jaw_yload_rule(c, &m, "contact pair", 0, &jaw_rules_pair, "shape", cd);
    if (need)
      jaw_y_error(c, node, "force_N",
                  "contact '%s': law exponential needs force_N, at_depth_mm and area_mm2 (pig "
                  "mastication model: 1000 N at 0.25 mm for a condyle)",
                  cd->name);
  } else {
    const char *ek[] = {"force_N", "at_depth_mm", "area_mm2", "shape"};
    for (int e = 0; e < 4; ++e)
      if (jaw_ymap_get(&m, ek[e]))
        jaw_y_error(c, jaw_ymap_get(&m, ek[e]), ek[e],
                    "contact '%s': %s applies to law exponential", cd->name, ek[e]);
  }
  if (cd->law != JAW_CONTACT_LAW_FOUNDATION && has_k)
    jaw_y_error(c, jaw_ymap_get(&m, "stiffness_N_mm3"), "stiffness_N_mm3",
                "contact '%s': stiffness_N_mm3 applies to law foundation (rigid pairs use "
                "contact.rigid_stiffness_N_mm3)",
                cd->name);
}

/* contact: solver settings (override) and pairs (append). */
/* The {name, pair, landmark} part of a probe or a region. */
static void load_pair_landmark(jaw_yctx *c, const jaw_ymap *m, const char *what, char *name,
                               char *pair, char *landmark) {
  yaml_node_t *vn = jaw_ymap_need(c, m, "name", what);
  if (vn) jaw_y_name(c, vn, "name", name);
  yaml_node_t *vp = jaw_ymap_need(c, m, "pair", what);
  if (vp) jaw_y_name(c, vp, "pair", pair);
  char who[96];
  snprintf(who, sizeof(who), "%s '%s'", what, name);
  jaw_yload_ref(c, m, "landmark", what, JAW_YREF_LANDMARK, who, landmark);
}

void jaw_yload_contact(jaw_yctx *c, yaml_node_t *node) {
  jaw_ymap m;
  size_t p0 = jaw_y_push(c, "contact");
  if (jaw_y_is_null(node) || !jaw_ymap_open(c, node, "contact", contact_keys, &m)) {
    jaw_y_pop(c, p0);
    return;
  }
  jaw_contact_settings *s = &c->def->contact;
  jaw_yload_rules(c, &m, "contact", &jaw_rules_contact, -1, s);
  int kk;
  yaml_node_t *vs = jaw_ymap_get(&m, "solver");
  if (vs && jaw_y_enum(c, vs, "solver", solver_names, &kk)) s->solver = (jaw_contact_solver)kk;
  /* pressure_maps_s: [t, ...], increasing, >= 0 */
  yaml_node_t *vp = jaw_ymap_get(&m, "pressure_maps_s");
  yaml_node_item_t *pit;
  int np;
  if (vp && jaw_y_seq(c, vp, "pressure_maps_s", &pit, &np)) {
    s->num_pressure_times = 0;
    for (int i = 0; i < np; ++i) {
      yaml_node_t *e = jaw_y_node(c, pit[i]);
      double t;
      if (!jaw_y_double(c, e, "pressure_maps_s", &t)) continue;
      if (!(t >= 0) ||
          (s->num_pressure_times > 0 && !(t > s->pressure_times_s[s->num_pressure_times - 1]))) {
        jaw_y_error(c, e, "pressure_maps_s", "times must be >= 0 and increasing, got %g", t);
        continue;
      }
      if (s->num_pressure_times == JAW_MAX_PRESSURE_TIMES) {
        jaw_y_error(c, e, "pressure_maps_s", "at most JAW_MAX_PRESSURE_TIMES = %d times",
                    JAW_MAX_PRESSURE_TIMES);
        break;
      }
      s->pressure_times_s[s->num_pressure_times++] = t;
    }
  }
  yaml_node_t *v = jaw_ymap_get(&m, "pairs");
  yaml_node_item_t *items;
  int n;
  if (v && jaw_y_seq(c, v, "pairs", &items, &n)) {
    for (int i = 0; i < n; ++i) {
      size_t p1 = jaw_y_push(c, "pairs[%d]", i);
      yaml_node_t *item = jaw_y_node(c, items[i]);
      jaw_contact_def cd = jaw_contact_def_default();
      load_pair(c, item, &cd);
      if (jaw_yload_room(c, c->def->num_contacts, JAW_MAX_CONTACTS, JAW_YLIM_CONTACTS,
                         "contact pairs", "JAW_MAX_CONTACTS", item))
        c->def->contacts[c->def->num_contacts++] = cd;
      jaw_y_pop(c, p1);
    }
  }
  /* force probes: {name, pair, landmark, radius_mm} */
  v = jaw_ymap_get(&m, "probes");
  if (v && jaw_y_seq(c, v, "probes", &items, &n)) {
    for (int i = 0; i < n; ++i) {
      size_t p1 = jaw_y_push(c, "probes[%d]", i);
      yaml_node_t *item = jaw_y_node(c, items[i]);
      jaw_ymap pm;
      jaw_force_probe_def pd = jaw_force_probe_def_default();
      if (jaw_ymap_open(c, item, "probe", probe_keys, &pm)) {
        load_pair_landmark(c, &pm, "probe", pd.name, pd.pair, pd.landmark);
        jaw_yload_rule(c, &pm, "probe", 1, &jaw_rules_probe, "radius_mm", &pd);
        if (jaw_yload_room(c, c->def->num_probes, JAW_MAX_PROBES, JAW_YLIM_PROBES, "probes",
                           "JAW_MAX_PROBES", item))
          c->def->probes[c->def->num_probes++] = pd;
      }
      jaw_y_pop(c, p1);
    }
  }
  /* contact regions: {name, pair, landmark}; a later file's list replaces an included one */
  jaw_yload_rule(c, &m, "contact", 0, &jaw_rules_contact_def, "region_max_distance_mm", c->def);
  v = jaw_ymap_get(&m, "regions");
  if (v && jaw_y_seq(c, v, "regions", &items, &n)) {
    c->def->num_regions = 0;
    for (int i = 0; i < n; ++i) {
      size_t p1 = jaw_y_push(c, "regions[%d]", i);
      yaml_node_t *item = jaw_y_node(c, items[i]);
      jaw_ymap rm;
      jaw_region_def rd = jaw_region_def_default();
      if (jaw_ymap_open(c, item, "contact region", contact_region_keys, &rm)) {
        if (!jaw_ymap_get(&rm, "landmark"))
          jaw_y_error(c, item, "landmark", "a region needs a 'landmark' (its seed)");
        load_pair_landmark(c, &rm, "region", rd.name, rd.pair, rd.landmark);
        for (int k = 0; k < c->def->num_regions; ++k)
          if (!strcmp(c->def->regions[k].name, rd.name))
            jaw_y_error(c, item, "name", "region '%s' is defined twice", rd.name);
        if (jaw_yload_room(c, c->def->num_regions, JAW_MAX_REGIONS, JAW_YLIM_REGIONS, "regions",
                           "JAW_MAX_REGIONS", item))
          c->def->regions[c->def->num_regions++] = rd;
      }
      jaw_y_pop(c, p1);
    }
  }
  jaw_y_pop(c, p0);
}
