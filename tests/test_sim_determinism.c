/* Two runs of the same model give bit-identical trace.csv, muscles.csv and
 * contacts.csv; and a run that blows up leaves no result files. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "jawsim/jawsim.h"
#include "sim_util.h"

static void run_into(const char *model_path, const char *dir) {
  jaw_model *m = NULL;
  jaw_error err;
  assert_int_equal(jaw_model_load(model_path, &m, &err), JAW_STATUS_OK);
  jaw_run_def rd = jaw_run_def_default();
  rd.out_dir = dir;
  jaw_run_summary s;
  assert_int_equal(jaw_run(m, &rd, &s, &err), JAW_STATUS_OK);
  jaw_model_destroy(m);
}

static void test_bit_identical(void **state) {
  (void)state;
#ifdef JAW_TEST_SANITIZED
  /* bit identity is a property of the optimised build; here the sanitizers check memory on
   * the same runs as the other simulation tests */
  printf("bit identity: checked in the Release build\n");
  skip();
#endif
  char a[] = "/tmp/jawsim-det-a-XXXXXX", b[] = "/tmp/jawsim-det-b-XXXXXX";
  assert_non_null(mkdtemp(a));
  assert_non_null(mkdtemp(b));
  run_into(JAW_SOURCE_DIR "/examples/open_close.yaml", a);
  run_into(JAW_SOURCE_DIR "/examples/open_close.yaml", b);
  const char *files[] = {"trace.csv", "muscles.csv", "contacts.csv"};
  for (int i = 0; i < 3; ++i) {
    char pa[256], pb[256];
    snprintf(pa, sizeof(pa), "%s/%s", a, files[i]);
    snprintf(pb, sizeof(pb), "%s/%s", b, files[i]);
    long la = 0, lb = 0;
    char *da = read_all(pa, &la), *db = read_all(pb, &lb);
    assert_non_null(da);
    assert_non_null(db);
    assert_true(la > 1000);
    assert_int_equal(la, lb);
    assert_memory_equal(da, db, (size_t)la);
    free(da);
    free(db);
  }
  rm_rf(a);
  rm_rf(b);
}

/* A model whose openers are absurdly strong throws the jaw open: the run stops with a
 * numerical diagnosis and writes nothing. Its distance grids are coarse (1 mm cells): the
 * blow-up does not depend on them, and the model compiles at once. */
static void test_blowup_writes_nothing(void **state) {
  (void)state;
  char dir[] = "/tmp/jawsim-blow-XXXXXX";
  assert_non_null(mkdtemp(dir));
  char model[300];
  snprintf(model, sizeof(model), "%s/blow.yaml", dir);
  FILE *f = fopen(model, "w");
  assert_non_null(f);
  fprintf(f,
          "include: %s/examples/jaw_default.yaml\n"
          "name: blowup\n"
          "simulation: {step_s: 0.004, substeps: 1, duration_s: 0.5, max_speed_mm_s: 2000}\n"
          "contact: {grid_cell_mm: 1}\n"
          "program:\n"
          "  - {target: digastrics, keyframes: [[0, 1], [0.5, 1]]}\n"
          "  - {target: lateral_pterygoids, keyframes: [[0, 1], [0.5, 1]]}\n",
          JAW_SOURCE_DIR);
  fclose(f);
  jaw_model_def *def = NULL;
  assert_int_equal(jaw_model_def_create(&def, NULL), JAW_STATUS_OK);
  jaw_error err;
  assert_int_equal(jaw_model_def_load(model, def, NULL, &err), JAW_STATUS_OK);
  /* scale the openers a thousandfold: forces of tens of kN on a 0.1 kg jaw */
  for (int i = 0; i < def->num_muscles; ++i)
    def->muscles[i].hill.max_force_N *= 1000;
  jaw_model *m = NULL;
  assert_int_equal(jaw_model_compile(def, &m, &err), JAW_STATUS_OK);
  jaw_model_def_destroy(def);
  char out[300];
  snprintf(out, sizeof(out), "%s/out", dir);
  jaw_run_def rd = jaw_run_def_default();
  rd.out_dir = out;
  jaw_run_summary s;
  jaw_status st = jaw_run(m, &rd, &s, &err);
  print_message("blow-up: %s\n", err.message);
  assert_int_equal(st, JAW_STATUS_ERR_NUMERIC);
  assert_true(strstr(err.message, "t = ") != NULL);
  const char *files[] = {"trace.csv", "muscles.csv", "contacts.csv", "summary.json"};
  for (int i = 0; i < 4; ++i) {
    char p[400];
    snprintf(p, sizeof(p), "%s/%s", out, files[i]);
    assert_false(file_exists(p));
  }
  /* no temporary files left either */
  char cmd[400];
  snprintf(cmd, sizeof(cmd), "test -z \"$(ls -A %s)\"", out);
  assert_int_equal(system(cmd), 0);
  jaw_model_destroy(m);
  rm_rf(dir);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bit_identical),
      cmocka_unit_test(test_blowup_writes_nothing),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
