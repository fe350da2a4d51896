/* Runs a fuzz target's entry point (LLVMFuzzerTestOneInput) over every file of the
 * directories given, without libFuzzer: the seeds and the regression inputs of
 * tests/fuzz/ replayed in the ordinary (gcc, Release and ASan/UBSan) builds, so each input
 * that once crashed, hung or leaked stays a test there too. Exit status 1 when a directory
 * cannot be read; a crash ends the process (and the test) on its own. */
#include <dirent.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int cmp(const void *a, const void *b) {
  return strcmp(*(const char *const *)a, *(const char *const *)b);
}

int main(int argc, char **argv) {
  int total = 0;
  for (int i = 1; i < argc; ++i) {
    DIR *d = opendir(argv[i]);
    if (!d) {
      fprintf(stderr, "replay: cannot read '%s'\n", argv[i]);
      return 1;
    }
    char *names[4096];
    int n = 0;
    for (struct dirent *e; (e = readdir(d)) && n < 4096;)
      if (e->d_name[0] != '.') names[n++] = strdup(e->d_name);
    closedir(d);
    qsort(names, (size_t)n, sizeof(names[0]), cmp);
    for (int k = 0; k < n; ++k) {
      char path[4096];
      snprintf(path, sizeof(path), "%s/%s", argv[i], names[k]);
      struct stat st;
      FILE *f = stat(path, &st) == 0 && S_ISREG(st.st_mode) ? fopen(path, "rb") : NULL;
      if (f) {
        unsigned char *buf = malloc((size_t)st.st_size + 1);
        size_t got = buf ? fread(buf, 1, (size_t)st.st_size, f) : 0;
        fclose(f);
        if (buf) {
          printf("replay %s (%zu bytes)\n", path, got);
          fflush(stdout);
          LLVMFuzzerTestOneInput(buf, got);
          ++total;
        }
        free(buf);
      }
      free(names[k]);
    }
  }
  printf("replay: %d inputs, no crash\n", total);
  return 0;
}
