/* Private: ligaments of the model layer (defaults, validation, compile). */
#ifndef JAW_MODEL_LIGAMENT_SPEC_H
#define JAW_MODEL_LIGAMENT_SPEC_H

#include "jawsim/model.h"

/* Every ligament rule that needs no meshes (count, names, bodies, points,
 * slack, ranges); the first violation goes to err with err->key and index. */
jaw_status jaw_model_def_validate_ligaments(const jaw_model_def *def, jaw_error *err);

/* Compile the ligaments of m->def into m->ligaments: body indices, points
 * snapped onto their bones when m->def.snap_attachments, rest path length,
 * slack length. Warns (m->warnings) about points off their bone's surface
 * (tolerance mm), about paths that never touch the dynamic body or a static
 * body, and about ligaments already taut in the rest pose. */
jaw_status jaw_model_compile_ligaments(jaw_model *m, double tolerance_mm, jaw_error *err);

#endif
