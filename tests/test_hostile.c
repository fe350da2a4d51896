/* Hostile input: files that are not regular files, mesh files assimp cannot survive, grids
 * and runs too large to represent. Each must end at once with a located error, never a
 * crash or a hang (ctest's timeout would catch a hang). The broken meshes are made here from
 * the shipped ones, byte for byte the cases that crashed or hung assimp. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "core/csv.h"
#include "jawsim/jawsim.h"
#include "mesh/sdf.h"
#include "model/model_internal.h"

static char g_dir[256];

static int setup(void **state) {
  (void)state;
  snprintf(g_dir, sizeof(g_dir), "/tmp/jaw_test_hostile_XXXXXX");
  return mkdtemp(g_dir) ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  char cmd[512];
  snprintf(cmd, sizeof(cmd), "rm -rf '%s'", g_dir);
  return system(cmd) == 0 ? 0 : -1;
}

/* g_dir/name. */
static const char *at(const char *name) {
  static char path[8][512];
  static int k;
  k = (k + 1) % 8;
  snprintf(path[k], sizeof(path[k]), "%s/%s", g_dir, name);
  return path[k];
}

static void write_bytes(const char *path, const void *data, size_t n) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(data, 1, n, f), n);
  assert_int_equal(fclose(f), 0);
}

/* A shipped mesh's bytes. */
static char *read_mesh(const char *name, size_t *n) {
  char path[512];
  snprintf(path, sizeof(path), "%s/meshes/%s", JAW_SOURCE_DIR, name);
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  fseek(f, 0, SEEK_END);
  long len = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *d = malloc((size_t)len + 1);
  assert_non_null(d);
  assert_int_equal(fread(d, 1, (size_t)len, f), (size_t)len);
  fclose(f);
  d[len] = 0;
  *n = (size_t)len;
  return d;
}

/* jaw_mesh_load of path fails with status st and a message holding `want`. */
static void mesh_fails(const char *path, jaw_status st, const char *want) {
  jaw_error err;
  jaw_error_clear(&err);
  jaw_mesh *m = NULL;
  jaw_mesh_load_def d = jaw_mesh_load_def_default();
  jaw_status got = jaw_mesh_load(path, &d, &m, NULL, NULL, &err);
  if (got == JAW_STATUS_OK || !strstr(err.message, want))
    fail_msg("%s: status %d, message '%s' (wanted %d with '%s')", path, (int)got, err.message,
             (int)st, want);
  assert_int_equal(got, st);
  assert_null(m);
  assert_string_equal(err.file, path);
}

/* The shipped fossa with `end_header` misspelt: assimp crashed on it. */
static void test_ply_misspelt_end_header(void **state) {
  (void)state;
  size_t n;
  char *d = read_mesh("fossa_left.ply", &n);
  char *e = strstr(d, "end_header");
  assert_non_null(e);
  /* "end_heade": one letter short, the newline kept */
  memmove(e + 9, e + 10, n - (size_t)(e + 10 - d));
  write_bytes(at("misspelt.ply"), d, n - 1);
  mesh_fails(at("misspelt.ply"), JAW_STATUS_ERR_FORMAT, "line 10: unknown PLY header line");
  free(d);
}

/* Headers that stop before end_header: assimp's reader looped forever on them. */
static void test_ply_header_cut(void **state) {
  (void)state;
  size_t n;
  char *d = read_mesh("mandible.ply", &n);
  write_bytes(at("cut180.ply"), d, 180);
  mesh_fails(at("cut180.ply"), JAW_STATUS_ERR_FORMAT, "no 'end_header' line");
  write_bytes(at("cut153.ply"), d, 153);
  mesh_fails(at("cut153.ply"), JAW_STATUS_ERR_FORMAT, "no 'end_header' line");
  const char *four = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n";
  write_bytes(at("four.ply"), four, strlen(four));
  mesh_fails(at("four.ply"), JAW_STATUS_ERR_FORMAT, "no 'end_header' line");
  free(d);
}

/* Counts the file cannot hold: a cut body, a face count raised a millionfold. */
static void test_ply_counts_beyond_size(void **state) {
  (void)state;
  size_t n;
  char *d = read_mesh("fossa_left.ply", &n);
  size_t body = (size_t)(strstr(d, "end_header\n") + 11 - d);
  write_bytes(at("cut_body.ply"), d, body + 100);
  mesh_fails(at("cut_body.ply"), JAW_STATUS_ERR_FORMAT, "truncated, or the counts are wrong");
  char *f = strstr(d, "element face ");
  assert_non_null(f);
  char big[200000];
  size_t pre = (size_t)(f - d) + strlen("element face ");
  memcpy(big, d, pre);
  size_t len = pre + (size_t)sprintf(big + pre, "3932000000");
  const char *rest = strchr(f, '\n');
  memcpy(big + len, rest, n - (size_t)(rest - d));
  len += n - (size_t)(rest - d);
  write_bytes(at("huge.ply"), big, len);
  mesh_fails(at("huge.ply"), JAW_STATUS_ERR_FORMAT, "truncated, or the counts are wrong");
  /* a format that does not exist, a property type that does not either */
  const char *fmt = "ply\nformat binary_middle_endian 1.0\nelement vertex 0\nend_header\n";
  write_bytes(at("fmt.ply"), fmt, strlen(fmt));
  mesh_fails(at("fmt.ply"), JAW_STATUS_ERR_FORMAT, "unknown PLY format 'binary_middle_endian'");
  const char *typ = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float96 x\nend_header\n1\n";
  write_bytes(at("type.ply"), typ, strlen(typ));
  mesh_fails(at("type.ply"), JAW_STATUS_ERR_FORMAT, "line 4: PLY property of unknown type");
  free(d);
}

/* A binary STL and an OFF file whose counts exceed their size. */
static void test_stl_off_counts(void **state) {
  (void)state;
  unsigned char stl[84 + 50] = {0};
  uint32_t count = 1000000;
  memcpy(stl + 80, &count, 4); /* little-endian on the machines we build for */
  write_bytes(at("short.stl"), stl, sizeof(stl));
  mesh_fails(at("short.stl"), JAW_STATUS_ERR_FORMAT, "declares 1000000 triangles");
  const char *off = "OFF\n100000 200000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  write_bytes(at("big.off"), off, strlen(off));
  mesh_fails(at("big.off"), JAW_STATUS_ERR_FORMAT, "declares 100000 vertices and 200000 faces");
}

/* FIFOs and directories where files are expected: refused at once, named for what they are. */
static void test_not_regular_files(void **state) {
  (void)state;
  assert_int_equal(mkfifo(at("pipe.ply"), 0600), 0);
  mesh_fails(at("pipe.ply"), JAW_STATUS_ERR_IO, "it is a FIFO (named pipe), not a regular file");
  assert_int_equal(mkdir(at("dir.ply"), 0700), 0);
  mesh_fails(at("dir.ply"), JAW_STATUS_ERR_IO, "it is a directory, not a regular file");
  /* as a CSV */
  assert_int_equal(mkfifo(at("pipe.csv"), 0600), 0);
  jaw_error err;
  jaw_error_clear(&err);
  jaw_csv_table t;
  assert_int_equal(jaw_csv_read(at("pipe.csv"), NULL, 0, &t, &err), JAW_STATUS_ERR_IO);
  assert_non_null(strstr(err.message, "FIFO"));
  jaw_error_clear(&err);
  assert_int_equal(jaw_csv_read("/dev/zero", NULL, 0, &t, &err), JAW_STATUS_ERR_IO);
  assert_non_null(strstr(err.message, "character device"));
  /* as the model file and as an include (the include's line and column named) */
  assert_int_equal(mkfifo(at("pipe.yaml"), 0600), 0);
  jaw_model_def *def = NULL;
  assert_int_equal(jaw_model_def_create(&def, &err), JAW_STATUS_OK);
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_load(at("pipe.yaml"), def, NULL, &err), JAW_STATUS_ERR_IO);
  assert_non_null(strstr(err.message, "FIFO"));
  char text[600];
  snprintf(text, sizeof(text), "include: %s\n", at("pipe.yaml"));
  write_bytes(at("inc.yaml"), text, strlen(text));
  jaw_model_def_init(def);
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_load(at("inc.yaml"), def, NULL, &err), JAW_STATUS_ERR_IO);
  assert_non_null(strstr(err.message, "cannot read included file"));
  assert_int_equal(err.line, 1);
  snprintf(text, sizeof(text), "include: %s\n", g_dir);
  write_bytes(at("incdir.yaml"), text, strlen(text));
  jaw_model_def_init(def);
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_load(at("incdir.yaml"), def, NULL, &err), JAW_STATUS_ERR_IO);
  assert_non_null(strstr(err.message, "it is a directory"));
  jaw_model_def_destroy(def);
}

/* Distance grids too large to represent fail before any allocation: the int dimensions
 * overflowed before, and a node count of malloc(0) was written past. */
static void test_sdf_limits(void **state) {
  (void)state;
  double v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  int tri[3] = {0, 1, 2};
  jaw_mesh m;
  memset(&m, 0, sizeof(m));
  m.num_vertices = 3;
  m.num_triangles = 1;
  m.vertices = v;
  m.triangles = tri;
  jaw_sdf *s = NULL;
  jaw_error err;
  jaw_error_clear(&err);
  assert_int_equal(jaw_sdf_build(&m, 0.25, 3e8, &s, &err), JAW_STATUS_ERR_INVALID);
  assert_null(s);
  assert_non_null(strstr(err.message, "exceeds the limit"));
  assert_int_equal(jaw_sdf_build(&m, 1e308, INFINITY, &s, &err), JAW_STATUS_ERR_INVALID);
  assert_int_equal(jaw_sdf_build(&m, 1e308, 1e308, &s, &err), JAW_STATUS_ERR_INVALID);
  v[3] = 1e9; /* a mesh 1e9 mm wide: in metres read as mm, many times over */
  v[7] = -1e9;
  assert_int_equal(jaw_sdf_build(&m, 0.25, 2.0, &s, &err), JAW_STATUS_ERR_INVALID);
  assert_non_null(strstr(err.message, "check the mesh's units"));
  v[3] = NAN;
  assert_int_equal(jaw_sdf_build(&m, 0.25, 2.0, &s, &err), JAW_STATUS_ERR_INVALID);
  assert_null(s);
}

/* A run of no output step, or of more substeps than max_substeps, is refused at validation
 * with the keys named; raising max_substeps admits it. */
static void test_run_length(void **state) {
  (void)state;
  jaw_model_def *def = NULL;
  jaw_error err;
  assert_int_equal(jaw_model_def_create(&def, &err), JAW_STATUS_OK);
  def->sim.duration_s = 0.04;
  def->sim.step_s = 0.1;
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_validate(def, &err), JAW_STATUS_ERR_INVALID);
  assert_non_null(strstr(err.message, "makes no output step"));
  assert_string_equal(err.key, "simulation.duration_s");
  def->sim.duration_s = 1e20; /* 1e20 / 0.1 steps would overflow a long */
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_validate(def, &err), JAW_STATUS_ERR_INVALID);
  assert_non_null(strstr(err.message, "more than max_substeps"));
  def->sim.duration_s = 1;
  def->sim.step_s = 1e-9;
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_validate(def, &err), JAW_STATUS_ERR_INVALID);
  def->sim.step_s = 0.001;
  def->sim.substeps = 1000000000;
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_validate(def, &err), JAW_STATUS_ERR_INVALID);
  assert_non_null(strstr(err.message, "substeps 1000000000"));
  def->sim.substeps = 2;
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_validate(def, &err), JAW_STATUS_OK);
  def->sim.duration_s = 100000; /* 2e8 substeps: over the default, admitted when raised */
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_validate(def, &err), JAW_STATUS_ERR_INVALID);
  def->sim.max_substeps = 200000000;
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_validate(def, &err), JAW_STATUS_OK);
  jaw_model_def_destroy(def);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ply_misspelt_end_header),
      cmocka_unit_test(test_ply_header_cut),
      cmocka_unit_test(test_ply_counts_beyond_size),
      cmocka_unit_test(test_stl_off_counts),
      cmocka_unit_test(test_not_regular_files),
      cmocka_unit_test(test_sdf_limits),
      cmocka_unit_test(test_run_length),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
