/* Shared by the libFuzzer targets: each input is written to a file in a
 * private temporary directory, because jawsim's loaders read files (with
 * their size and type checks) and never memory. */
#ifndef JAW_FUZZ_UTIL_H
#define JAW_FUZZ_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The target's temporary directory, made once per process; removed by the
 * atexit hook with the files the target wrote into it. */
static char jaw_fuzz_dir[256];
static char jaw_fuzz_files[8][320];
static int jaw_fuzz_num_files;

static void jaw_fuzz_cleanup(void) {
  for (int i = 0; i < jaw_fuzz_num_files; i++)
    unlink(jaw_fuzz_files[i]);
  if (jaw_fuzz_dir[0]) rmdir(jaw_fuzz_dir);
}

static const char *jaw_fuzz_tmpdir(void) {
  if (!jaw_fuzz_dir[0]) {
    const char *base = getenv("TMPDIR");
    snprintf(jaw_fuzz_dir, sizeof jaw_fuzz_dir, "%s/jawfuzz.XXXXXX",
             base && base[0] ? base : "/tmp");
    if (!mkdtemp(jaw_fuzz_dir)) abort();
    atexit(jaw_fuzz_cleanup);
  }
  return jaw_fuzz_dir;
}

/* Path of the file `name` in the temporary directory (registered for removal). */
static const char *jaw_fuzz_path(const char *name) {
  const char *dir = jaw_fuzz_tmpdir();
  for (int i = 0; i < jaw_fuzz_num_files; i++) {
    const char *slash = strrchr(jaw_fuzz_files[i], '/');
    if (slash && strcmp(slash + 1, name) == 0) return jaw_fuzz_files[i];
  }
  if (jaw_fuzz_num_files == 8) abort();
  char *p = jaw_fuzz_files[jaw_fuzz_num_files++];
  snprintf(p, sizeof jaw_fuzz_files[0], "%s/%s", dir, name);
  return p;
}

/* Write `size` bytes to the file `name` of the temporary directory; its path. */
static const char *jaw_fuzz_write(const char *name, const unsigned char *data, size_t size) {
  const char *path = jaw_fuzz_path(name);
  FILE *f = fopen(path, "wb");
  if (!f) abort();
  if (size && fwrite(data, 1, size, f) != size) abort();
  if (fclose(f) != 0) abort();
  return path;
}

#endif
