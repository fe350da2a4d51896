/* Small file-system helpers for the output layer. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

#include "output/fs.h"

#include "core/atomic_file.h"

int jaw_mkdir_p(const char *dir) {
  char buf[1024];
  snprintf(buf, sizeof(buf), "%s", dir);
  for (char *p = buf + 1; *p; ++p)
    if (*p == '/') {
      *p = 0;
      if (mkdir(buf, 0755) != 0 && errno != EEXIST) return -1;
      *p = '/';
    }
  if (mkdir(buf, 0755) != 0 && errno != EEXIST) return -1;
  return 0;
}

char *jaw_read_text(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 1 << 16, n = 0, k;
  char *s = malloc(cap);
  while (s && (k = fread(s + n, 1, cap - n - 1, f)) > 0) {
    n += k;
    if (cap - n < 2) {
      char *t = realloc(s, cap *= 2);
      if (!t) free(s);
      s = t;
    }
  }
  if (s && ferror(f)) {
    free(s);
    s = NULL;
  }
  fclose(f);
  if (s) s[n] = '\0';
  return s;
}

int jaw_is_file(const char *path) {
  struct stat sb;
  return stat(path, &sb) == 0 && S_ISREG(sb.st_mode);
}

jaw_status jaw_write_text(const char *path, const char *text, jaw_error *err) {
  jaw_atomic_file af;
  jaw_status st = jaw_atomic_open(&af, path, err);
  if (st != JAW_STATUS_OK) return st;
  fputs(text, af.f);
  st = jaw_atomic_close(&af, err);
  if (st == JAW_STATUS_OK) st = jaw_atomic_commit(&af, err);
  if (st != JAW_STATUS_OK) jaw_atomic_abort(&af);
  return st;
}
