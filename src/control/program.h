/* Private: compiled activation program (the model's channels), evaluated
 * every substep by the simulation. Times in s, excitations 0..1. */
#ifndef JAW_CONTROL_PROGRAM_H
#define JAW_CONTROL_PROGRAM_H

#include "jawsim/error.h"

struct jaw_model;

/* Compiled, read-only program; safe to share between threads once created. */
typedef struct jaw_program jaw_program;

/* Compile model->def.channels: resolve each target (muscle name first, then
 * group name, using model->group_muscles) and check the channel data.
 * Allocates once. Errors: JAW_ERR_INVALID with key "channels[i].<field>". */
jaw_status jaw_program_create(const struct jaw_model *model, jaw_program **out, jaw_error *err);
void jaw_program_destroy(jaw_program *p);

/* Fill excitation[m] for all model->def.num_muscles muscles at time t (s):
 * the sum of every channel touching muscle m, clamped to [0,1]. Non-finite
 * t gives 0. No allocation. */
void jaw_program_eval(const jaw_program *p, double t, double *excitation);

/* Value of channel `index` alone at time t (unclamped sum term), for probes
 * and tests; 0 for an out-of-range index. */
double jaw_program_channel_value(const jaw_program *p, int index, double t);

#endif
