/* Private: what the sweep runner (study.c) lends the optimiser (optimize.c). */
#ifndef JAW_OUTPUT_STUDY_INTERNAL_H
#define JAW_OUTPUT_STUDY_INTERNAL_H

#include <cjson/cJSON.h>
#include <signal.h>
#include <stddef.h>
#include <stdio.h>

#include "jawsim/study.h"

/* One run of def's base model with its parameters at `vals`, into run_dir (made if missing):
 * run_dir/run.yaml (the base included, the values set), compiled borrowing from `base`, and
 * jaw_run's result files. *summary gets the run's summary.json (free it with cJSON_Delete),
 * or NULL when the run failed: then msg says why (the loader's or the run's error, paths
 * relative to `top`). JAW_STATUS_ERR_CANCELLED when *cancel became non-zero; another error
 * when run_dir cannot be written. `id` is named in run.yaml's comment. */
jaw_status jaw_study_eval(const jaw_study_def *def, const jaw_model *base, const char *top,
                          const char *run_dir, int id, const double *vals,
                          const volatile sig_atomic_t *cancel, cJSON **summary, char *msg,
                          size_t msg_cap, jaw_error *err);

/* ",v" with v as the shortest decimal that reads back to the same double (15 to 17
 * significant digits): a CSV field. */
void jaw_study_put_number(FILE *f, double v);

/* The model file of a run at `vals`: `include:` of def's base model and the values set at
 * their paths (overrides for muscles., bodies., ligaments.); written atomically. `id` is
 * named in its first comment line. */
jaw_status jaw_study_write_model(const jaw_study_def *def, const double *vals, int id,
                                 const char *path, jaw_error *err);

/* The value at a dotted path of a JSON object (summary.json), or NULL. */
const cJSON *jaw_study_json_at(const cJSON *o, const char *path);

#endif
