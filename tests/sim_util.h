/* Helpers shared by the simulation tests (temporary directories, files). */
#ifndef JAW_TESTS_SIM_UTIL_H
#define JAW_TESTS_SIM_UTIL_H

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Read a whole file; NULL if missing. *len gets its size. */
static inline char *read_all(const char *path, long *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  if (fread(b, 1, (size_t)n, f) != (size_t)n) n = 0;
  b[n] = 0;
  fclose(f);
  if (len) *len = n;
  return b;
}

static inline int file_exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* Number value of "key" in a flat JSON object (summary.json); NAN if absent. */
static inline double json_number(const char *json, const char *key) {
  char pat[256];
  snprintf(pat, sizeof(pat), "\"%s\": ", key);
  const char *p = strstr(json, pat);
  if (!p) return 0.0 / 0.0;
  return strtod(p + strlen(pat), NULL);
}

/* A new temporary directory "/tmp/jawsim-<what>-XXXXXX" into dir (remove it with rm_rf); 0 on
 * success. */
static inline int make_temp_dir(char dir[64], const char *what) {
  snprintf(dir, 64, "/tmp/jawsim-%s-XXXXXX", what);
  return mkdtemp(dir) ? 0 : -1;
}

/* `text` as the whole of file `path`; 0 on success. */
static inline int write_text_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  int bad = fputs(text, f) < 0;
  return fclose(f) == 0 && !bad ? 0 : -1;
}

/* A model file that includes examples/<example> and adds `extra`, in a new temporary
 * directory: dir gets the directory (remove it with rm_rf), path the file. 0 on success. */
static inline int write_example_model(char dir[64], char path[600], const char *example,
                                      const char *extra) {
  if (make_temp_dir(dir, "test") != 0) return -1;
  snprintf(path, 600, "%s/m.yaml", dir);
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  fprintf(f, "include: %s/examples/%s\n%s", JAW_SOURCE_DIR, example, extra);
  return fclose(f) == 0 ? 0 : -1;
}

static inline void rm_rf(const char *dir) {
  char cmd[1200];
  snprintf(cmd, sizeof(cmd), "rm -rf '%s'", dir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
}

/* Write the closed axis-aligned box [lo, hi] (mm) as an OBJ with outward faces; 0 on
 * success. */
static inline int write_aabb_obj(const char *path, const double lo[3], const double hi[3]) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  for (int i = 0; i < 8; ++i)
    fprintf(f, "v %g %g %g\n", i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]);
  static const int q[6][4] = {{1, 3, 4, 2}, {5, 6, 8, 7}, {1, 2, 6, 5},
                              {3, 7, 8, 4}, {1, 5, 7, 3}, {2, 4, 8, 6}};
  for (int k = 0; k < 6; ++k) {
    fprintf(f, "f %d %d %d\n", q[k][0], q[k][1], q[k][2]);
    fprintf(f, "f %d %d %d\n", q[k][0], q[k][2], q[k][3]);
  }
  return fclose(f) == 0 ? 0 : -1;
}

/* The cube of half edge h about centre c (mm), as write_aabb_obj. */
static inline int write_box_obj(const char *path, double cx, double cy, double cz, double h) {
  const double lo[3] = {cx - h, cy - h, cz - h}, hi[3] = {cx + h, cy + h, cz + h};
  return write_aabb_obj(path, lo, hi);
}

/* What a run into dir/sub leaves while it runs or after it died: hidden entries in dir/sub
 * (temporary files) and ".sub.*" entries beside it (its staging directory); -1 when dir
 * cannot be read. */
static inline int run_leftovers(const char *dir, const char *sub) {
  char path[1024], prefix[300];
  snprintf(path, sizeof(path), "%s/%s", dir, sub);
  snprintf(prefix, sizeof(prefix), ".%s.", sub);
  int n = 0;
  DIR *d = opendir(path);
  for (struct dirent *e; d && (e = readdir(d));)
    n += e->d_name[0] == '.' && strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
  if (d) closedir(d);
  if (!(d = opendir(dir))) return -1;
  for (struct dirent *e; (e = readdir(d));)
    n += strncmp(e->d_name, prefix, strlen(prefix)) == 0;
  closedir(d);
  return n;
}

/* The text of a CSV file without each line's last field (e.g. a wall time that differs from
 * run to run), for comparing two results files; NULL when it cannot be read. Free it. */
static inline char *read_csv_without_last_column(const char *path) {
  long size = 0;
  char *s = read_all(path, &size), *out = s ? calloc(1, (size_t)size + 2) : NULL, *o = out;
  if (!out) {
    free(s);
    return NULL;
  }
  for (char *line = s; *line;) {
    char *nl = strchr(line, '\n');
    size_t len = nl ? (size_t)(nl - line) : strlen(line);
    char *comma = NULL;
    for (char *p = line; p < line + len; ++p)
      if (*p == ',') comma = p;
    size_t keep = comma ? (size_t)(comma - line) : len;
    memcpy(o, line, keep);
    o += keep;
    *o++ = '\n';
    line += len + (nl ? 1 : 0);
  }
  free(s);
  return out;
}

/* In a cmocka test: skip it, saying why, where jawsim was built without MPI, mpirun is
 * missing, or in the sanitizer build (Open MPI's own allocations at exit would read as
 * leaks; the Release build runs it). */
#ifdef JAW_TEST_SANITIZED
#define JAW_SKIP_WITHOUT_MPI()                                                                     \
  do {                                                                                             \
    printf("mpi: skipped in the sanitizer build (the Release build runs it)\n");                   \
    skip();                                                                                        \
  } while (0)
#else
#define JAW_SKIP_WITHOUT_MPI()                                                                     \
  do {                                                                                             \
    if (!JAW_CLI_HAS_MPI) {                                                                        \
      printf("mpi: skipped: jawsim was built without MPI (apt-get install libopenmpi-dev)\n");     \
      skip();                                                                                      \
    }                                                                                              \
    if (system("command -v mpirun >/dev/null 2>&1") != 0) {                                        \
      printf("mpi: skipped: no mpirun on this machine (apt-get install openmpi-bin)\n");           \
      skip();                                                                                      \
    }                                                                                              \
  } while (0)
#endif

#endif
