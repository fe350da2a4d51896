/* Regular files only, opened without blocking (see file_open.h). */
#include "core/file_open.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* What a non-regular file is, for the message. */
static const char *kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO (named pipe)";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

/* Open read-only and non-blocking, then check with fstat: the file checked is the file
 * opened. Returns the descriptor or -1 with err set. */
static int open_checked(const char *path, const char *what, unsigned long long max_bytes,
                        unsigned long long *size_out, jaw_error *err) {
  if (!path || !*path) {
    jaw_error_set(err, JAW_STATUS_ERR_IO, NULL, -1, -1, NULL, -1, "no %s name given", what);
    return -1;
  }
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1, "cannot open %s '%s': %s", what,
                  path, strerror(errno));
    return -1;
  }
  struct stat st;
  if (fstat(fd, &st) != 0) {
    jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1, "cannot read %s '%s': %s", what,
                  path, strerror(errno));
    close(fd);
    return -1;
  }
  if (!S_ISREG(st.st_mode)) {
    jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1,
                  "cannot read %s '%s': it is %s, not a regular file", what, path,
                  kind_of(st.st_mode));
    close(fd);
    return -1;
  }
  unsigned long long size = (unsigned long long)st.st_size;
  if (max_bytes > 0 && size > max_bytes) {
    jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1,
                  "%s '%s' is %llu bytes, more than the limit of %llu bytes", what, path, size,
                  max_bytes);
    close(fd);
    return -1;
  }
  /* a regular file never blocks; reads are plain from here on */
  int fl = fcntl(fd, F_GETFL);
  if (fl >= 0) fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
  if (size_out) *size_out = size;
  return fd;
}

jaw_status jaw_file_open(const char *path, const char *what, unsigned long long max_bytes,
                         FILE **out, unsigned long long *size_out, jaw_error *err) {
  *out = NULL;
  int fd = open_checked(path, what, max_bytes, size_out, err);
  if (fd < 0) return JAW_STATUS_ERR_IO;
  FILE *f = fdopen(fd, "rb");
  if (!f) {
    close(fd);
    return jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1, "cannot open %s '%s': %s",
                         what, path, strerror(errno));
  }
  *out = f;
  return JAW_STATUS_OK;
}
