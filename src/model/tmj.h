/* Private: compile-time handling of the TMJ modes (model/tmj.c). */
#ifndef JAW_MODEL_TMJ_H
#define JAW_MODEL_TMJ_H

#include "jawsim/model.h"

/* Joint index (0 left, 1 right) of a contact kind, or -1 for other kinds. */
int jaw_tmj_side_of_kind(jaw_contact_kind kind);
/* 1 if the contact pair kind belongs to a joint in analytic mode (its mesh
 * contact is off). */
int jaw_tmj_pair_is_analytic(const jaw_model_def *def, jaw_contact_kind kind);
/* Check both joints' defs; for analytic joints require the condyle landmark;
 * for `fossa: generate` replace the fixed mesh of the joint's contact pairs
 * by a fossa following the path. Runs after the meshes are loaded and the
 * contact pairs resolved. */
jaw_status jaw_tmj_compile(jaw_model *m, jaw_error *err);

#endif
