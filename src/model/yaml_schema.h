/* Private: the model file schema, one loader per top-level section. Each
 * appends to (lists) or overrides (settings) ctx->def and reports problems. */
#ifndef JAW_MODEL_YAML_SCHEMA_H
#define JAW_MODEL_YAML_SCHEMA_H

#include "model/yaml_doc.h"

void jaw_yload_bodies(jaw_yctx *c, yaml_node_t *node);
void jaw_yload_landmarks(jaw_yctx *c, yaml_node_t *node);
void jaw_yload_muscles(jaw_yctx *c, yaml_node_t *node);
void jaw_yload_groups(jaw_yctx *c, yaml_node_t *node);
void jaw_yload_contact(jaw_yctx *c, yaml_node_t *node);
void jaw_yload_simulation(jaw_yctx *c, yaml_node_t *node);
void jaw_yload_program(jaw_yctx *c, yaml_node_t *node);

#endif
