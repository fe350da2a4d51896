/* Small file-system helpers for the output layer. */
#include <errno.h>
#include <stdio.h>
#include <sys/stat.h>

#include "output/fs.h"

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
