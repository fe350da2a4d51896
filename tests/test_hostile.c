/* Hostile input: files that are not regular files, mesh files assimp cannot survive, grids
 * and runs too large to represent. Each must end at once with a located error, never a
 * crash or a hang (ctest's timeout would catch a hang). The broken meshes are made here from
 * the shipped ones, byte for byte the cases that crashed or hung assimp. */
#include <dirent.h>
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "core/csv.h"
#include "jawsim/jawsim.h"
#include "mesh/sdf.h"
#include "model/model_internal.h"
#include "model/yaml_doc.h"
#include "output/run_summary.h"
#include "sim_util.h"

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

/* The def of examples/clench.yaml (free with jaw_model_def_destroy). */
static jaw_model_def *clench_def(void) {
  char path[600];
  snprintf(path, sizeof(path), "%s/examples/clench.yaml", JAW_SOURCE_DIR);
  jaw_error err;
  jaw_model_def *def = NULL;
  assert_int_equal(jaw_model_def_create(&def, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_model_def_load(path, def, NULL, &err), JAW_STATUS_OK);
  return def;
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

/* A shipped mesh's bytes (read_all of sim_util.h). */
static char *read_mesh(const char *name, size_t *n) {
  char path[512];
  snprintf(path, sizeof(path), "%s/meshes/%s", JAW_SOURCE_DIR, name);
  long len = 0;
  char *d = read_all(path, &len);
  assert_non_null(d);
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
  def->sim.duration_s = 1e20; /* beyond the largest duration */
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_validate(def, &err), JAW_STATUS_ERR_INVALID);
  assert_string_equal(err.key, "simulation.duration_s");
  def->sim.duration_s = 1e6; /* 1e6 / 1e-300 steps would overflow a long */
  def->sim.step_s = 1e-300;
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_validate(def, &err), JAW_STATUS_ERR_INVALID);
  assert_non_null(strstr(err.message, "more than max_substeps"));
  def->sim.step_s = 0.1;
  def->sim.duration_s = 1;
  def->sim.step_s = 1e-9;
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_validate(def, &err), JAW_STATUS_ERR_INVALID);
  def->sim.step_s = 0.001;
  def->sim.substeps = 1000000000;
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_validate(def, &err), JAW_STATUS_ERR_INVALID);
  assert_string_equal(err.key, "simulation.substeps");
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

/* Writes `text` to g_dir/name and loads it as a model; returns the status, err and problems
 * filled. */
static jaw_status load_text(const char *name, const char *text, jaw_error *err,
                            jaw_warnings *problems) {
  write_bytes(at(name), text, strlen(text));
  jaw_model_def *def = NULL;
  assert_int_equal(jaw_model_def_create(&def, err), JAW_STATUS_OK);
  jaw_error_clear(err);
  memset(problems, 0, sizeof(*problems));
  jaw_status st = jaw_model_def_load(at(name), def, problems, err);
  jaw_model_def_destroy(def);
  return st;
}

/* Merge keys through repeated aliases are flattened once each (16 levels of
 * '<<: [*a, *a, *a]' grew to 24 GB); deep nests and alias floods stop at their place. */
static void test_yaml_budgets(void **state) {
  (void)state;
  static char text[400000];
  jaw_error err;
  jaw_warnings *probs = malloc(sizeof(*probs));
  assert_non_null(probs);
  size_t n = (size_t)sprintf(text, "templates:\n  a0: &a0 {step_s: 0.001, bogus: 1}\n");
  for (int i = 1; i <= 15; ++i)
    n += (size_t)sprintf(text + n, "  a%d: &a%d\n    <<: [*a%d, *a%d, *a%d]\n", i, i, i - 1, i - 1,
                         i - 1);
  sprintf(text + n, "simulation:\n  <<: *a15\n");
  assert_int_not_equal(load_text("merge.yaml", text, &err, probs), JAW_STATUS_OK);
  int bogus = 0;
  for (int i = 0; i < probs->count; ++i)
    bogus += strstr(probs->msg[i], "unknown key 'bogus'") != NULL;
  assert_int_equal(bogus, 1); /* reported once, not 3^15 times */
  assert_int_equal(probs->dropped, 0);
  /* one level more: the merge depth limit */
  n = (size_t)sprintf(text, "templates:\n  a0: &a0 {step_s: 0.001}\n");
  for (int i = 1; i <= 17; ++i)
    n += (size_t)sprintf(text + n, "  a%d: &a%d\n    <<: [*a%d, *a%d, *a%d]\n", i, i, i - 1, i - 1,
                         i - 1);
  sprintf(text + n, "simulation:\n  <<: *a17\n");
  assert_int_equal(load_text("merge17.yaml", text, &err, probs), JAW_STATUS_ERR_INVALID);
  assert_non_null(strstr(err.message, "merge keys nested deeper"));
  /* 100,000 nested lists (200 KB) */
  n = (size_t)sprintf(text, "x: ");
  for (int i = 0; i < 100000; ++i)
    text[n++] = '[';
  for (int i = 0; i < 100000; ++i)
    text[n++] = ']';
  text[n++] = '\n';
  text[n] = 0;
  assert_int_equal(load_text("nest.yaml", text, &err, probs), JAW_STATUS_ERR_INVALID);
  assert_non_null(strstr(err.message, "nested deeper than 64 levels"));
  assert_int_equal(err.line, 1);
  assert_int_equal(err.column, 67);
  /* more aliases than a model needs */
  n = (size_t)sprintf(text, "templates:\n  a: &a 1\n  b: [");
  for (int i = 0; i <= JAW_Y_MAX_ALIASES; ++i)
    n += (size_t)sprintf(text + n, "*a, ");
  sprintf(text + n, "*a]\n");
  assert_int_equal(load_text("alias.yaml", text, &err, probs), JAW_STATUS_ERR_INVALID);
  assert_non_null(strstr(err.message, "aliases"));
  free(probs);
}

/* Readers refuse what they cannot read, at its line and column: a hexadecimal or overflowing
 * CSV field, a NUL inside a CSV line or a YAML string. */
static void test_silent_readings(void **state) {
  (void)state;
  jaw_error err;
  jaw_csv_table t;
  const char *hex = "time_s,m\n0,0x1\n1,1\n";
  write_bytes(at("hex.csv"), hex, strlen(hex));
  jaw_error_clear(&err);
  assert_int_equal(jaw_csv_read(at("hex.csv"), NULL, 0, &t, &err), JAW_STATUS_ERR_FORMAT);
  assert_int_equal(err.line, 2);
  assert_int_equal(err.column, 2);
  assert_non_null(strstr(err.message, "'0x1' is not a finite number"));
  const char *big = "time_s,m\n0,1\n1,1e999\n";
  write_bytes(at("big.csv"), big, strlen(big));
  jaw_error_clear(&err);
  assert_int_equal(jaw_csv_read(at("big.csv"), NULL, 0, &t, &err), JAW_STATUS_ERR_FORMAT);
  assert_int_equal(err.line, 3);
  const char nul[] = "time_s,m\n0,1\n1,0.5\0garbage\n2,1\n";
  write_bytes(at("nul.csv"), nul, sizeof(nul) - 1);
  jaw_error_clear(&err);
  assert_int_equal(jaw_csv_read(at("nul.csv"), NULL, 0, &t, &err), JAW_STATUS_ERR_FORMAT);
  assert_int_equal(err.line, 3);
  assert_non_null(strstr(err.message, "NUL"));
  jaw_warnings *probs = malloc(sizeof(*probs));
  assert_non_null(probs);
  assert_int_equal(load_text("nul.yaml", "name: \"ab\\0cd\"\n", &err, probs),
                   JAW_STATUS_ERR_INVALID);
  assert_non_null(strstr(err.message, "holds a NUL character"));
  assert_int_equal(err.line, 1);
  free(probs);
}

static int hidden_files(const char *sub) { return run_leftovers(g_dir, sub); }

/* g_dir/name: a model of two boxes (g_dir/jaw.obj dynamic, g_dir/skull.obj static; no
 * contact, no gravity) simulated for duration_s, which compiles in milliseconds: runs that
 * are about their files and signals, not the anatomy. */
static const char *box_model(const char *name, double duration_s) {
  assert_int_equal(write_box_obj(at("jaw.obj"), 0, 0, 0, 10), 0);
  assert_int_equal(write_box_obj(at("skull.obj"), 0, 0, 40, 10), 0);
  char text[600];
  snprintf(text, sizeof(text),
           "name: box\n"
           "simulation: {gravity_mm_s2: [0, 0, 0], step_s: 0.001, substeps: 2, duration_s: %g}\n"
           "bodies:\n"
           "  - {name: skull, type: static, meshes: [{name: s, file: skull.obj}]}\n"
           "  - {name: jaw, type: dynamic, meshes: [{name: j, file: jaw.obj}], mass: {mass_kg: "
           "0.1}}\n",
           duration_s);
  write_bytes(at(name), text, strlen(text));
  return at(name);
}

/* `jawsim run MODEL -o OUT` in a child process, its output discarded; returns its pid. */
static pid_t spawn_run(const char *model, const char *out) {
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl(JAW_CLI_PATH, JAW_CLI_PATH, "run", model, "-o", out, (char *)NULL);
    _exit(127);
  }
  return pid;
}

/* SIGINT and SIGTERM during `jawsim run` stop it cleanly: exit status 128 + the signal, no
 * temporary file left, the previous complete result untouched. The runs are of the box
 * model: a complete one of 0.1 s, then runs of 1000 s (seconds of wall time at least) that
 * are signalled as soon as they have opened their files. */
static void test_run_interrupted(void **state) {
  (void)state;
  char model[600], complete[600];
  snprintf(complete, sizeof(complete), "%s", box_model("box_short.yaml", 0.1));
  snprintf(model, sizeof(model), "%s", box_model("box_long.yaml", 1000.0));
  const char *out = at("out");
  /* the previous result */
  pid_t pid = spawn_run(complete, out);
  int status = 0;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  char trace[700];
  snprintf(trace, sizeof(trace), "%s/trace.csv", out);
  long n0 = 0;
  char *before = read_all(trace, &n0);
  assert_non_null(before);
  const int sigs[2] = {SIGINT, SIGTERM};
  for (int k = 0; k < 2; ++k) {
    pid = spawn_run(model, out);
    /* signal once the run has opened its temporary files (the model compiled) */
    const struct timespec tick = {0, 10000000}; /* 10 ms */
    for (int i = 0; i < 6000 && hidden_files("out") <= 0; ++i)
      nanosleep(&tick, NULL);
    assert_true(hidden_files("out") > 0);
    assert_int_equal(kill(pid, sigs[k]), 0);
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 128 + sigs[k]);
    assert_int_equal(hidden_files("out"), 0);
    long n1 = 0;
    char *after = read_all(trace, &n1);
    assert_non_null(after);
    assert_true(n1 == n0 && memcmp(before, after, (size_t)n0) == 0);
    free(after);
  }
  free(before);
}

/* The def's lower teeth moved up by dz_mm, written as g_dir/name and used instead. */
static void raise_lower_teeth(jaw_model_def *def, double dz_mm, const char *name) {
  jaw_mesh_ref_def *ref = NULL;
  for (int b = 0; b < def->num_bodies; ++b)
    for (int k = 0; k < def->bodies[b].num_meshes; ++k)
      if (strcmp(def->bodies[b].meshes[k].name, "lower_teeth") == 0)
        ref = &def->bodies[b].meshes[k];
  assert_non_null(ref);
  char src[1200];
  if (ref->path[0] == '/')
    snprintf(src, sizeof(src), "%s", ref->path);
  else
    snprintf(src, sizeof(src), "%s/%s", def->base_dir, ref->path);
  jaw_mesh *m = NULL;
  jaw_mesh_load_def ld = jaw_mesh_load_def_default();
  jaw_error err;
  jaw_error_clear(&err);
  if (jaw_mesh_load(src, &ld, &m, NULL, NULL, &err) != JAW_STATUS_OK)
    fail_msg("%s: %s", src, err.message);
  for (int v = 0; v < m->num_vertices; ++v)
    m->vertices[3 * v + 2] += dz_mm;
  assert_int_equal(jaw_mesh_write(m, at(name), &err), JAW_STATUS_OK);
  jaw_mesh_destroy(m);
  snprintf(ref->path, sizeof(ref->path), "%s", at(name));
}

/* A mandible placed 0.5 mm up into the maxilla: the overlap at t = 0 is measured, warned
 * about and counted as the run's deepest penetration; the model as shipped has none (the
 * sanitizer build measures the raised one alone, the same code; the Release build both). */
static void test_initial_overlap(void **state) {
  (void)state;
  jaw_error err;
  jaw_model_def *def = clench_def();
#ifdef JAW_TEST_SANITIZED
  const int first = 1;
#else
  const int first = 0;
#endif
  for (int up = first; up < 2; ++up) {
    if (up) raise_lower_teeth(def, 0.5, "lower_up.ply");
    jaw_model *mo = NULL;
    jaw_error_clear(&err);
    assert_int_equal(jaw_model_compile(def, &mo, &err), JAW_STATUS_OK);
    jaw_sim *sim = NULL;
    jaw_sim_def sd = jaw_sim_def_default();
    assert_int_equal(jaw_sim_create(mo, &sd, &sim, &err), JAW_STATUS_OK);
    int pair = -2;
    double pen = jaw_sim_get_initial_penetration(sim, &pair);
    jaw_warnings *w = malloc(sizeof(*w));
    assert_non_null(w);
    jaw_sim_get_warnings(sim, w);
    int warned = 0;
    for (int i = 0; i < w->count; ++i)
      warned += strstr(w->msg[i], "already overlap by") != NULL;
    printf("lower teeth %s: initial penetration %.3f mm (pair %d), warned %d\n",
           up ? "0.5 mm up" : "as shipped", pen, pair, warned);
    if (up) {
      assert_true(pen > 0.4 && pen < 0.6);
      assert_true(pair >= 0);
      assert_int_equal(warned, 1);
    } else {
      assert_true(pen < JAW_SIM_INITIAL_OVERLAP_WARN_MM);
      assert_int_equal(warned, 0);
    }
    free(w);
    jaw_sim_destroy(sim);
    jaw_model_destroy(mo);
  }
  jaw_model_def_destroy(def);
}

/* Temporary files a killed run left behind (SIGKILL cannot be caught) are removed by the
 * next run into the same directory, with a warning; a live process's and other files stay. */
static void test_stale_temporaries(void **state) {
  (void)state;
  const char *out = at("stale");
  assert_int_equal(mkdir(out, 0700), 0);
  pid_t dead = fork();
  assert_true(dead >= 0);
  if (dead == 0) _exit(0);
  int status;
  assert_int_equal(waitpid(dead, &status, 0), dead);
  pid_t live = fork();
  assert_true(live >= 0);
  if (live == 0) {
    pause();
    _exit(0);
  }
  char dead_tmp[700], live_tmp[700], other[700];
  snprintf(dead_tmp, sizeof(dead_tmp), "%s/.trace.csv.tmp.%ld", out, (long)dead);
  snprintf(live_tmp, sizeof(live_tmp), "%s/.muscles.csv.tmp.%ld", out, (long)live);
  snprintf(other, sizeof(other), "%s/.notes.tmp.txt", out);
  write_bytes(dead_tmp, "half", 4);
  write_bytes(live_tmp, "busy", 4);
  write_bytes(other, "mine", 4);
  jaw_error err;
  jaw_model *m = NULL;
  assert_int_equal(jaw_model_load(box_model("box_stale.yaml", 0.01), &m, &err), JAW_STATUS_OK);
  jaw_run_def rd = jaw_run_def_default();
  rd.out_dir = out;
  jaw_run_summary *sum = malloc(sizeof(*sum));
  assert_non_null(sum);
  assert_int_equal(jaw_run(m, &rd, sum, &err), JAW_STATUS_OK);
  struct stat st;
  assert_int_not_equal(stat(dead_tmp, &st), 0); /* removed */
  assert_int_equal(stat(live_tmp, &st), 0);     /* kept */
  assert_int_equal(stat(other, &st), 0);        /* not a temporary file of ours */
  int warned = 0;
  for (int i = 0; i < sum->warnings.count; ++i)
    warned += strstr(sum->warnings.msg[i], "removed 1 temporary file(s)") != NULL;
  assert_int_equal(warned, 1);
  kill(live, SIGKILL);
  waitpid(live, &status, 0);
  free(sum);
  jaw_model_destroy(m);
}

/* Every numeric field has a range the engine can represent: values beyond it stop at their
 * file, line and column with the key named, and coordinates beyond JAW_MAX_COORD_MM are
 * refused (points at 1e308 were "zero length" at -nan, a com_mm of 1e308 blamed a bolus
 * damping limit). */
static void test_range_checks(void **state) {
  (void)state;
  static const struct {
    const char *yaml, *key;
    int line;
  } cases[] = {
      {"contact: {sample_spacing_mm: 1e308}\n", "sample_spacing_mm", 2},
      {"contact: {grid_cell_mm: 1e308}\n", "grid_cell_mm", 2},
      {"contact: {max_penetration_mm: 3e8}\n", "max_penetration_mm", 2},
      {"contact: {solver_iterations: 2000000000}\n", "solver_iterations", 2},
      {"simulation: {substeps: 1000000000}\n", "substeps", 2},
      {"simulation: {duration_s: 1e300}\n", "duration_s", 2},
      {"strength: {closers: 1e6}\n", "closers", 2},
      {"landmarks:\n  far: {body: mandible, point_mm: [1e308, 0, 0]}\n", "point_mm", 3},
      {"bodies:\n  - {name: mandible, type: dynamic, mass: {mass_kg: 0.1, com_mm: [0, 1e308, 0],"
       " inertia_kg_mm2: [40, 40, 40]}}\n",
       "com_mm", 3},
      {"loads:\n  - {name: l, point_mm: [0, 0, 0], force_N: [0, 0, 1e300]}\n", "force_N", 3},
  };
  char model[600];
  snprintf(model, sizeof(model), "%s/examples/clench.yaml", JAW_SOURCE_DIR);
  jaw_warnings *probs = malloc(sizeof(*probs));
  assert_non_null(probs);
  for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); ++i) {
    char text[800];
    snprintf(text, sizeof(text), "include: %s\n%s", model, cases[i].yaml);
    jaw_error err;
    jaw_status st = load_text("range.yaml", text, &err, probs);
    printf("%s", cases[i].yaml);
    printf("  -> %s:%d:%d: %s\n", err.file, err.line, err.column, err.message);
    assert_int_not_equal(st, JAW_STATUS_OK);
    int found = 0;
    for (int k = 0; k < probs->count; ++k)
      found += strstr(probs->msg[k], cases[i].key) != NULL &&
               strstr(probs->msg[k], "range.yaml:") != NULL;
    if (!found) fail_msg("case %zu: no located problem naming '%s'", i, cases[i].key);
    int said = 0; /* the limit itself, not a lower bound or a syntax complaint */
    for (int k = 0; k < probs->count; ++k)
      said += strstr(probs->msg[k], "at most") != NULL || strstr(probs->msg[k], "beyond") != NULL;
    if (!said) fail_msg("case %zu: the limit is not named", i);
    assert_true(err.line == cases[i].line || probs->count > 1);
  }
  free(probs);
  /* a def built in code: the same coordinate limit at validation */
  jaw_error err;
  jaw_model_def *def = clench_def();
  def->muscles[0].origin.points_mm[0][1] = 1e308;
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_def_validate(def, &err), JAW_STATUS_ERR_INVALID);
  assert_non_null(strstr(err.message, "beyond"));
  assert_int_equal(err.index, 0);
  jaw_model_def_destroy(def);
  /* a mesh vertex 1e9 mm out (the distance grid's int cast once overflowed on it) */
  const char *far = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
                    "end_header\n0 0 0\n10 0 0\n0 10 0\n0 0 1e9\n3 0 2 1\n3 0 1 3\n3 0 3 2\n"
                    "3 1 2 3\n";
  write_bytes(at("far.ply"), far, strlen(far));
  jaw_mesh *m = NULL;
  jaw_mesh_load_def ld = jaw_mesh_load_def_default();
  jaw_error_clear(&err);
  assert_int_equal(jaw_mesh_load(at("far.ply"), &ld, &m, NULL, NULL, &err), JAW_STATUS_ERR_MESH);
  assert_int_equal(err.index, 3);
  assert_non_null(strstr(err.message, "beyond"));
}

/* Results no jaw produces come with a warning naming the cause: a sample spacing that
 * leaves a pair almost no points (contact effectively off), strength factors beyond
 * physiology and the occlusal force they give, a force balance that does not close at rest
 * (an unconverged contact solver). */
static void test_implausible_warnings(void **state) {
  (void)state;
  jaw_error err;
  jaw_model_def *def = clench_def();
  def->contact.sample_spacing_mm = 10.0;
  /* what is checked here does not depend on the distance grids: coarse ones (4 mm cells for
   * the compile's warnings, 1 mm for the run) compile at once */
  def->contact.grid_cell_mm = 4.0;
  def->sim.duration_s = 0.3;
  def->num_strength = 1;
  def->strength[0] = jaw_strength_def_default();
  snprintf(def->strength[0].target, sizeof(def->strength[0].target), "closers");
  def->strength[0].factor = 100.0;
  jaw_model *m = NULL;
  assert_int_equal(jaw_model_compile(def, &m, &err), JAW_STATUS_OK);
  int spacing = 0, strength = 0, occlusal = 0;
  for (int i = 0; i < m->warnings.count; ++i) {
    spacing += strstr(m->warnings.msg[i], "effectively switched off") != NULL;
    strength += strstr(m->warnings.msg[i], "factor 100 makes its muscles") != NULL;
  }
  assert_true(spacing >= 1);
  assert_int_equal(strength, 1);
  jaw_model_destroy(m);
  def->contact.sample_spacing_mm = 0.35;
  def->contact.grid_cell_mm = 1.0;
  assert_int_equal(jaw_model_compile(def, &m, &err), JAW_STATUS_OK);
  jaw_run_def rd = jaw_run_def_default();
  rd.write_files = 0;
  jaw_run_summary *sum = malloc(sizeof(*sum));
  assert_non_null(sum);
  assert_int_equal(jaw_run(m, &rd, sum, &err), JAW_STATUS_OK);
  for (int i = 0; i < sum->warnings.count; ++i)
    occlusal += strstr(sum->warnings.msg[i], "beyond human physiology") != NULL;
  printf("strength x100: peak occlusal force %.0f N, warned %d\n", sum->peak_occlusal_force_N,
         occlusal);
  assert_true(sum->peak_occlusal_force_N > JAW_RUN_PLAUSIBLE_OCCLUSAL_N);
  assert_int_equal(occlusal, 1);
  /* the force balance at rest: the end of a run whose reported forces leave 10 % over */
  jaw_sim *sim = NULL;
  assert_int_equal(jaw_sim_create(m, NULL, &sim, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_sim_step(sim, &err), JAW_STATUS_OK);
  jaw_run_sample smp;
  memset(&smp, 0, sizeof(smp));
  jaw_sim_get_state(sim, &smp.state);
  jaw_run_acc acc;
  jaw_run_acc_begin(&acc, m, &smp);
  for (int moving = 0; moving < 2; ++moving) {
    memset(smp.state.com_velocity_mm_s, 0, sizeof(smp.state.com_velocity_mm_s));
    memset(smp.state.angular_velocity_deg_s, 0, sizeof(smp.state.angular_velocity_deg_s));
    smp.state.com_velocity_mm_s[2] = moving ? 50.0 : 0.0; /* in motion: residual = m a */
    smp.state.largest_force_N = 500.0;
    smp.state.force_residual_N[0] = 50.0;
    smp.state.force_residual_N[1] = smp.state.force_residual_N[2] = 0.0;
    memset(&acc.sum.warnings, 0, sizeof(acc.sum.warnings));
    jaw_run_acc_end(&acc, m, sim, &smp, 1.0);
    int balance = 0;
    for (int i = 0; i < acc.sum.warnings.count; ++i)
      balance += strstr(acc.sum.warnings.msg[i], "has not converged") != NULL;
    assert_int_equal(balance, moving ? 0 : 1);
  }
  jaw_sim_destroy(sim);
  free(sum);
  jaw_model_destroy(m);
  jaw_model_def_destroy(def);
}

/* EMG and plot inputs too large to process stop at their line and column (an EMG column of
 * +-1e308 was "flat"; a plot of such a trace wrote -nan coordinates). */
static void test_overflowing_inputs(void **state) {
  (void)state;
  jaw_error err;
  jaw_model_def *def = clench_def();
  char emg[2000] = "time_s,masseters\n";
  for (int r = 0; r < 20; ++r)
    snprintf(emg + strlen(emg), sizeof(emg) - strlen(emg), "%.3f,%s\n", 0.001 * r,
             r == 7 ? "-1e308" : (r % 2 ? "1e308" : "0.5"));
  write_bytes(at("emg_big.csv"), emg, strlen(emg));
  def->num_channels = 1;
  def->channels[0] = jaw_channel_def_default();
  def->channels[0].kind = JAW_CHANNEL_KIND_EMG;
  snprintf(def->channels[0].file, sizeof(def->channels[0].file), "%s", at("emg_big.csv"));
  jaw_model *m = NULL;
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_compile(def, &m, &err), JAW_STATUS_ERR_INVALID);
  printf("EMG: %s:%d:%d: %s\n", err.file, err.line, err.column, err.message);
  assert_int_equal(err.line, 3); /* the first 1e308 */
  assert_int_equal(err.column, 2);
  assert_non_null(strstr(err.message, "beyond"));
  jaw_model_def_destroy(def);
  /* a results directory whose trace holds 1e308 */
  char dir[600];
  snprintf(dir, sizeof(dir), "%s", at("plot_big"));
  assert_int_equal(mkdir(dir, 0755), 0);
  char trace[700], contacts[700];
  snprintf(trace, sizeof(trace), "%s/trace.csv", dir);
  snprintf(contacts, sizeof(contacts), "%s/contacts.csv", dir);
  const char *cols = "time_s,incisal_x_mm,incisal_y_mm,incisal_z_mm,condyle_left_x_mm,"
                     "condyle_left_y_mm,condyle_left_z_mm,condyle_right_x_mm,condyle_right_y_mm,"
                     "condyle_right_z_mm\n";
  char text[2000];
  snprintf(text, sizeof(text), "%s0,0,0,0,0,0,0,0,0,0\n0.1,0,1e308,0,0,0,0,0,0,0\n", cols);
  write_bytes(trace, text, strlen(text));
  const char *ct = "time_s,tmj_left_fx_N,tmj_left_fy_N,tmj_left_fz_N,tmj_right_fx_N,"
                   "tmj_right_fy_N,tmj_right_fz_N,occlusal_fx_N,occlusal_fy_N,occlusal_fz_N\n"
                   "0,0,0,0,0,0,0,0,0,0\n0.1,0,0,0,0,0,0,0,0,0\n";
  write_bytes(contacts, ct, strlen(ct));
  jaw_error_clear(&err);
  jaw_status st = jaw_plot_results(dir, &err);
  printf("plot: %s:%d:%d: %s\n", err.file, err.line, err.column, err.message);
  assert_int_equal(st, JAW_STATUS_ERR_FORMAT);
  assert_int_equal(err.line, 3);
  assert_int_equal(err.column, 3);
  char svg[700];
  snprintf(svg, sizeof(svg), "%s/incisal_path.svg", dir);
  struct stat sb;
  assert_int_not_equal(stat(svg, &sb), 0); /* nothing written */
}

/* Bodies assimp reads wrongly, leaks on or crashes on are refused at their line by jawsim's
 * own checks: a PLY face index past the vertices, an ASCII STL vertex of two numbers, an OBJ
 * face before its vertices or with a material library that is a FIFO, an OFF face index out
 * of range; and each file limit can be raised or lowered for one mesh. */
static void test_mesh_bodies(void **state) {
  (void)state;
  const char *ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                    "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
  write_bytes(at("index.ply"), ply, strlen(ply));
  mesh_fails(at("index.ply"), JAW_STATUS_ERR_FORMAT, "line 13: face 0: vertex index 7");
  const char *stl = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n";
  write_bytes(at("two.stl"), stl, strlen(stl));
  mesh_fails(at("two.stl"), JAW_STATUS_ERR_FORMAT, "line 5: 'vertex' expected");
  const char *obj = "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n";
  write_bytes(at("early.obj"), obj, strlen(obj));
  mesh_fails(at("early.obj"), JAW_STATUS_ERR_FORMAT, "line 3: '3' is not a reference");
  assert_int_equal(mkfifo(at("pipe.mtl"), 0600), 0);
  const char *mtl = "mtllib pipe.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  write_bytes(at("mtl.obj"), mtl, strlen(mtl));
  mesh_fails(at("mtl.obj"), JAW_STATUS_ERR_FORMAT, "is not a regular file");
  const char *off = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n";
  write_bytes(at("index.off"), off, strlen(off));
  mesh_fails(at("index.off"), JAW_STATUS_ERR_FORMAT, "line 6: face 0: '3' is not a vertex index");
  /* the limits of one file */
  char fossa[600];
  snprintf(fossa, sizeof(fossa), "%s/meshes/fossa_left.ply", JAW_SOURCE_DIR);
  jaw_mesh_load_def d = jaw_mesh_load_def_default();
  jaw_mesh *m = NULL;
  jaw_error err;
  d.max_triangles = 1000;
  assert_int_equal(jaw_mesh_load(fossa, &d, &m, NULL, NULL, &err), JAW_STATUS_ERR_FORMAT);
  assert_non_null(strstr(err.message, "more than the limit of 1000"));
  d = jaw_mesh_load_def_default();
  d.max_file_mb = 0.01;
  assert_int_equal(jaw_mesh_load(fossa, &d, &m, NULL, NULL, &err), JAW_STATUS_ERR_IO);
  assert_non_null(strstr(err.message, "more than the limit of 10485 bytes"));
  d = jaw_mesh_load_def_default();
  d.max_triangles = 1e12; /* beyond what an int index array holds: refused, not defaulted */
  assert_int_equal(jaw_mesh_load(fossa, &d, &m, NULL, NULL, &err), JAW_STATUS_ERR_INVALID);
  assert_non_null(strstr(err.message, "max_triangles must be in"));
  d = jaw_mesh_load_def_default();
  assert_int_equal(jaw_mesh_load(fossa, &d, &m, NULL, NULL, &err), JAW_STATUS_OK);
  jaw_mesh_destroy(m);
  /* and in a model: a mesh entry's max_triangles, the contact grid's max_grid_nodes */
  jaw_model_def *def = clench_def();
  def->bodies[0].meshes[0].max_triangles = 100;
  jaw_model *mo = NULL;
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_compile(def, &mo, &err), JAW_STATUS_ERR_FORMAT);
  assert_non_null(strstr(err.message, "more than the limit of 100 "));
  def->bodies[0].meshes[0].max_triangles = 0;
  def->contact.max_grid_nodes = 1000;
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_compile(def, &mo, &err), JAW_STATUS_ERR_INVALID);
  assert_non_null(strstr(err.message, "contact.max_grid_nodes"));
  /* a millimetre mesh declared in metres: the grid error leads with the unit */
  def->contact.max_grid_nodes = JAW_SDF_DEFAULT_MAX_NODES;
  def->bodies[0].meshes[2].unit = JAW_LENGTH_UNIT_M; /* fossa_left, the first pair's */
  jaw_error_clear(&err);
  assert_int_equal(jaw_model_compile(def, &mo, &err), JAW_STATUS_ERR_INVALID);
  printf("unit: %s\n", err.message);
  assert_non_null(strstr(err.message, "check its unit"));
  jaw_model_def_destroy(def);
}

/* Meshes that overlap deeply at t = 0 blow the run up: the diagnosis names the overlap, not
 * only the runaway speed it causes. */
static void test_overlap_diagnosis(void **state) {
  (void)state;
  jaw_model_def *def = clench_def();
  raise_lower_teeth(def, 1.5, "lower_deep.ply"); /* 1.5 mm up into the upper teeth */
  jaw_error err;
  def->sim.duration_s = 0.2;
  jaw_model *mo = NULL;
  assert_int_equal(jaw_model_compile(def, &mo, &err), JAW_STATUS_OK);
  jaw_run_def rd = jaw_run_def_default();
  rd.write_files = 0;
  jaw_run_summary *sum = malloc(sizeof(*sum));
  assert_non_null(sum);
  jaw_error_clear(&err);
  jaw_status st = jaw_run(mo, &rd, sum, &err);
  printf("1.5 mm overlap: status %d: %s\n", (int)st, err.message);
  if (st == JAW_STATUS_OK) { /* pushed apart without a blow-up: warned and counted */
    int warned = 0;
    for (int i = 0; i < sum->warnings.count; ++i)
      warned += strstr(sum->warnings.msg[i], "already overlap by") != NULL;
    assert_int_equal(warned, 1);
    assert_true(sum->max_penetration_mm > 1.0);
  } else {
    assert_non_null(strstr(err.message, "overlap"));
  }
  free(sum);
  jaw_model_destroy(mo);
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
      cmocka_unit_test(test_yaml_budgets),
      cmocka_unit_test(test_silent_readings),
      cmocka_unit_test(test_run_interrupted),
      cmocka_unit_test(test_initial_overlap),
      cmocka_unit_test(test_stale_temporaries),
      cmocka_unit_test(test_range_checks),
      cmocka_unit_test(test_implausible_warnings),
      cmocka_unit_test(test_overflowing_inputs),
      cmocka_unit_test(test_mesh_bodies),
      cmocka_unit_test(test_overlap_diagnosis),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
