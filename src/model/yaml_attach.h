/* YAML: the top-level `attachments:` section. */
#ifndef JAW_MODEL_YAML_ATTACH_H
#define JAW_MODEL_YAML_ATTACH_H

#include "model/yaml_doc.h"

/* attachments: {snap: true|false, tolerance_mm: 2} */
void jaw_yload_attachments(jaw_yctx *c, yaml_node_t *node);

#endif
