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

/* Names in g_dir/sub starting with '.' (temporary files), or -1 if it cannot be read. */
static int hidden_files(const char *sub) {
  DIR *d = opendir(at(sub));
  if (!d) return -1;
  int n = 0;
  for (struct dirent *e; (e = readdir(d));)
    n += e->d_name[0] == '.' && strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
  closedir(d);
  return n;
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
 * temporary file left, the previous complete result untouched. */
static void test_run_interrupted(void **state) {
  (void)state;
  char model[600];
  snprintf(model, sizeof(model), "%s/examples/chew.yaml", JAW_SOURCE_DIR);
  const char *out = at("out");
  /* the previous result */
  pid_t pid = spawn_run(model, out);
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

/* A mandible placed 0.5 mm up into the maxilla: the overlap at t = 0 is measured, warned
 * about and counted as the run's deepest penetration; the model as shipped has none. */
static void test_initial_overlap(void **state) {
  (void)state;
  char model[600];
  snprintf(model, sizeof(model), "%s/examples/clench.yaml", JAW_SOURCE_DIR);
  jaw_error err;
  jaw_model_def *def = NULL;
  assert_int_equal(jaw_model_def_create(&def, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_model_def_load(model, def, NULL, &err), JAW_STATUS_OK);
  for (int up = 0; up < 2; ++up) {
    if (up) { /* the lower teeth 0.5 mm higher, written as a mesh of their own */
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
      jaw_error_clear(&err);
      if (jaw_mesh_load(src, &ld, &m, NULL, NULL, &err) != JAW_STATUS_OK)
        fail_msg("%s: %s", src, err.message);
      for (int v = 0; v < m->num_vertices; ++v)
        m->vertices[3 * v + 2] += 0.5;
      assert_int_equal(jaw_mesh_write(m, at("lower_up.ply"), &err), JAW_STATUS_OK);
      jaw_mesh_destroy(m);
      snprintf(ref->path, sizeof(ref->path), "%s", at("lower_up.ply"));
    }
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
  char model_path[600];
  snprintf(model_path, sizeof(model_path), "%s/examples/clench.yaml", JAW_SOURCE_DIR);
  jaw_error err;
  jaw_model_def *def = NULL;
  assert_int_equal(jaw_model_def_create(&def, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_model_def_load(model_path, def, NULL, &err), JAW_STATUS_OK);
  def->sim.duration_s = 0.01;
  jaw_model *m = NULL;
  assert_int_equal(jaw_model_compile(def, &m, &err), JAW_STATUS_OK);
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
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
