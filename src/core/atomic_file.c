/* Atomic file writing (see atomic_file.h). */
#include "core/atomic_file.h"

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* errno, or EIO when a failing call left it 0. */
static int io_errno(void) { return errno ? errno : EIO; }

static jaw_status fail(jaw_atomic_file *af, int e, jaw_error *err) {
  jaw_atomic_abort(af);
  return jaw_error_set(err, JAW_STATUS_ERR_IO, af->path, -1, -1, NULL, -1, "cannot write '%s': %s",
                       af->path, strerror(e));
}

jaw_status jaw_atomic_open(jaw_atomic_file *af, const char *path, jaw_error *err) {
  memset(af, 0, sizeof(*af));
  if (!path || !path[0])
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "cannot write: no file name");
  const char *slash = strrchr(path, '/');
  int dir_len = slash ? (int)(slash - path) + 1 : 0;
  int n = snprintf(af->tmp, sizeof(af->tmp), "%.*s.%s.tmp.%ld", dir_len, path,
                   slash ? slash + 1 : path, (long)getpid());
  if ((size_t)snprintf(af->path, sizeof(af->path), "%s", path) >= sizeof(af->path) || n < 0 ||
      n >= (int)sizeof(af->tmp)) {
    af->tmp[0] = 0;
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, path, -1, -1, NULL, -1,
                         "cannot write '%s': path too long (limit %d characters)", path,
                         JAW_ATOMIC_PATH_LEN - 32);
  }
  errno = 0;
  af->f = fopen(af->tmp, "wb");
  if (!af->f) {
    int e = io_errno();
    af->tmp[0] = 0;
    return jaw_error_set(err, JAW_STATUS_ERR_IO, path, -1, -1, NULL, -1, "cannot write '%s': %s",
                         path, strerror(e));
  }
  return JAW_STATUS_OK;
}

jaw_status jaw_atomic_close(jaw_atomic_file *af, jaw_error *err) {
  if (!af->f) return af->tmp[0] ? JAW_STATUS_OK : fail(af, EBADF, err);
  int e = ferror(af->f) ? io_errno() : 0; /* an earlier write failed: its errno, if kept */
  errno = 0;
  if (!e && fflush(af->f) != 0) e = io_errno();
  if (fclose(af->f) != 0 && !e) e = io_errno();
  af->f = NULL;
  return e ? fail(af, e, err) : JAW_STATUS_OK;
}

jaw_status jaw_atomic_commit(jaw_atomic_file *af, jaw_error *err) {
  jaw_status st = jaw_atomic_close(af, err);
  if (st != JAW_STATUS_OK) return st;
  errno = 0;
  if (rename(af->tmp, af->path) != 0) {
    int e = io_errno();
    jaw_atomic_abort(af);
    return jaw_error_set(err, JAW_STATUS_ERR_IO, af->path, -1, -1, NULL, -1,
                         "cannot rename the temporary file to '%s': %s", af->path, strerror(e));
  }
  af->tmp[0] = 0;
  return JAW_STATUS_OK;
}

int jaw_atomic_remove_stale(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return -1;
  int removed = 0;
  for (struct dirent *e; (e = readdir(d));) {
    const char *name = e->d_name, *tag = strstr(name, ".tmp.");
    if (name[0] != '.' || !tag) continue;
    const char *digits = tag + 5, *p = digits;
    while (*p >= '0' && *p <= '9')
      ++p;
    if (p == digits || *p || p - digits > 9) continue; /* not ".tmp.<pid>" */
    long pid = strtol(digits, NULL, 10);
    if (pid <= 0 || pid == (long)getpid()) continue;
    errno = 0;
    if (kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue; /* alive, or not ours to ask */
    char path[JAW_ATOMIC_PATH_LEN];
    if ((size_t)snprintf(path, sizeof(path), "%s/%s", dir, name) >= sizeof(path)) continue;
    if (unlink(path) == 0) ++removed;
  }
  closedir(d);
  return removed;
}

void jaw_atomic_abort(jaw_atomic_file *af) {
  if (af->f) fclose(af->f);
  af->f = NULL;
  if (af->tmp[0]) unlink(af->tmp);
  af->tmp[0] = 0;
}
