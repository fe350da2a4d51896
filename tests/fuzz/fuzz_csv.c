/* libFuzzer target: the CSV reader and the program's CSV and EMG inputs.
 * Each input is one file, read by the plain table reader (every column, as
 * `jawsim plot` reads a trace), then as a CSV program channel and as an EMG
 * channel, normalised to each column's maximum (inputs of even size) or to
 * MVC values (odd size). Columns name the default jaw's muscles and groups
 * (examples/jaw_default.yaml), so valid files reach the series code. */
#include <stddef.h>
#include <stdint.h>

#include "core/csv.h"
#include "fuzz_util.h"
#include "jawsim/model.h"
#include "model/inputs.h"

static jaw_model_def *def;
static jaw_warnings *warnings;

static void jaw_fuzz_csv_init(void) {
  char src[512];
  snprintf(src, sizeof src, "%s/examples/jaw_default.yaml", JAW_SOURCE_DIR);
  if (jaw_model_def_create(&def, NULL) != JAW_STATUS_OK) abort();
  if (jaw_model_def_load(src, def, NULL, NULL) != JAW_STATUS_OK) abort();
  warnings = calloc(1, sizeof *warnings);
  if (!warnings) abort();
}

static void jaw_fuzz_channel(const char *path, jaw_channel_kind kind, int mvc) {
  static const char *const cols[] = {"masseters", "temporalis", "digastrics", "medial_pterygoids"};
  jaw_channel_def *ch = &def->channels[0];
  *ch = jaw_channel_def_default();
  ch->kind = kind;
  snprintf(ch->file, sizeof ch->file, "%s", path);
  if (mvc) {
    ch->normalise = JAW_EMG_NORMALISE_MVC;
    ch->num_mvc = 4;
    for (int i = 0; i < 4; i++) {
      ch->mvc[i] = jaw_emg_mvc_def_default();
      snprintf(ch->mvc[i].target, sizeof ch->mvc[i].target, "%s", cols[i]);
      ch->mvc[i].value = 0.5;
    }
  }
  def->num_channels = 1;
  memset(warnings, 0, sizeof *warnings);
  jaw_inputs *in = NULL;
  jaw_error err;
  if (jaw_inputs_load(def, &in, warnings, &err) == JAW_STATUS_OK) jaw_inputs_destroy(in);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (!def) jaw_fuzz_csv_init();
  const char *path = jaw_fuzz_write("input.csv", data, size);
  jaw_csv_table t;
  jaw_error err;
  if (jaw_csv_read(path, NULL, 0, &t, &err) == JAW_STATUS_OK) jaw_csv_free(&t);
  jaw_fuzz_channel(path, JAW_CHANNEL_KIND_CSV, 0);
  jaw_fuzz_channel(path, JAW_CHANNEL_KIND_EMG, (int)(size & 1));
  return 0;
}
