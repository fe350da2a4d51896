/* libFuzzer target: the model loader. Each input is a model YAML file in a
 * directory that also holds the default jaw (examples/jaw_default.yaml) as
 * jaw_default.yaml, so `include:` and its merges are reached. A def that
 * loads is validated, and its CSV/EMG channels are read as the compile
 * would. Any crash, hang, leak or sanitizer report is a finding. */
#include <stddef.h>
#include <stdint.h>

#include "fuzz_util.h"
#include "jawsim/model.h"
#include "model/inputs.h"
#include "model/model_internal.h"

static jaw_model_def *def;
static jaw_warnings *problems;

static void jaw_fuzz_model_init(void) {
  char src[512];
  snprintf(src, sizeof src, "%s/examples/jaw_default.yaml", JAW_SOURCE_DIR);
  FILE *f = fopen(src, "rb");
  if (!f) abort();
  static unsigned char buf[1 << 20];
  size_t n = fread(buf, 1, sizeof buf, f);
  fclose(f);
  /* The include's own mesh paths stay relative (../meshes): they are not read here. */
  jaw_fuzz_write("jaw_default.yaml", buf, n);
  if (jaw_model_def_create(&def, NULL) != JAW_STATUS_OK) abort();
  problems = calloc(1, sizeof *problems);
  if (!problems) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (!def) jaw_fuzz_model_init();
  const char *path = jaw_fuzz_write("model.yaml", data, size);
  jaw_model_def_init(def);
  memset(problems, 0, sizeof *problems);
  jaw_error err;
  if (jaw_model_def_load(path, def, problems, &err) != JAW_STATUS_OK) return 0;
  if (jaw_model_def_validate(def, &err) != JAW_STATUS_OK) return 0;
  jaw_inputs *in = NULL;
  if (jaw_inputs_load(def, &in, problems, &err) == JAW_STATUS_OK) jaw_inputs_destroy(in);
  return 0;
}
