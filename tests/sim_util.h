/* Helpers shared by the simulation tests (temporary directories, files). */
#ifndef JAW_TESTS_SIM_UTIL_H
#define JAW_TESTS_SIM_UTIL_H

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

static inline void rm_rf(const char *dir) {
  char cmd[1200];
  snprintf(cmd, sizeof(cmd), "rm -rf '%s'", dir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
}

#endif
