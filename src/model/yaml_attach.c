/* YAML: the top-level `attachments:` section (snapping and tolerance). */
#include <math.h>

#include "model/yaml_attach.h"

static const char *const attach_keys[] = {"snap", "tolerance_mm", "max_snap_mm", NULL};
static const char *const bool_names[] = {"false", "true", NULL};

void jaw_yload_attachments(jaw_yctx *c, yaml_node_t *node) {
  jaw_ymap m;
  size_t p0 = jaw_y_push(c, "attachments");
  if (jaw_y_is_null(node) || !jaw_ymap_open(c, node, "attachments", attach_keys, &m)) {
    jaw_y_pop(c, p0);
    return;
  }
  yaml_node_t *v;
  int b;
  if ((v = jaw_ymap_get(&m, "snap")) && jaw_y_enum(c, v, "snap", bool_names, &b))
    c->def->snap_attachments = b;
  double t;
  if ((v = jaw_ymap_get(&m, "tolerance_mm")) && jaw_y_double(c, v, "tolerance_mm", &t) &&
      jaw_y_check(c, v, "tolerance_mm", t > 0 && isfinite(t), "a number > 0"))
    c->def->attachment_tolerance_mm = t;
  if ((v = jaw_ymap_get(&m, "max_snap_mm")) && jaw_y_double(c, v, "max_snap_mm", &t) &&
      jaw_y_check(c, v, "max_snap_mm", t > 0 && t <= 1e4, "a length in (0, 1e4] mm"))
    c->def->attachment_max_snap_mm = t;
  jaw_y_pop(c, p0);
}
