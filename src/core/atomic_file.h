/* Atomic file writing: a file is written under a temporary name beside its
 * target and renamed onto the target only when it is complete, so a reader
 * (or a failed run) never leaves a half-written file under the real name.
 * The temporary name is "<dir>/.<name>.tmp.<pid>": hidden, and in the
 * target's directory so the rename stays on one file system. */
#ifndef JAW_CORE_ATOMIC_FILE_H
#define JAW_CORE_ATOMIC_FILE_H

#include <stdio.h>

#include "jawsim/error.h"

#define JAW_ATOMIC_PATH_LEN 1200

typedef struct jaw_atomic_file {
  FILE *f;                        /* the temporary file while open, else NULL */
  char path[JAW_ATOMIC_PATH_LEN]; /* target; "" when unused */
  char tmp[JAW_ATOMIC_PATH_LEN];  /* temporary name; "" once renamed or removed */
} jaw_atomic_file;

/* Open the temporary file of `path` for writing (binary). Errors name the
 * target: JAW_STATUS_ERR_INVALID (path too long), JAW_STATUS_ERR_IO (cannot create). */
jaw_status jaw_atomic_open(jaw_atomic_file *af, const char *path, jaw_error *err);

/* Flush and close the temporary file, keeping it under its temporary name
 * (for a set of files renamed together). A failed write, flush or close
 * removes it: JAW_STATUS_ERR_IO naming the target. No-op when already closed. */
jaw_status jaw_atomic_close(jaw_atomic_file *af, jaw_error *err);

/* Close (as jaw_atomic_close) and rename the temporary file onto the target.
 * On failure the temporary file is removed: JAW_STATUS_ERR_IO naming the target. */
jaw_status jaw_atomic_commit(jaw_atomic_file *af, jaw_error *err);

/* Close and remove the temporary file; the target is untouched. Safe on a
 * zeroed, committed or already aborted record. */
void jaw_atomic_abort(jaw_atomic_file *af);

/* Remove the temporary files ".<name>.tmp.<pid>" in `dir` whose process no longer exists
 * (a run killed by SIGKILL or a power cut leaves them behind); a live process's are kept.
 * Returns how many were removed, or -1 when the directory cannot be read. */
int jaw_atomic_remove_stale(const char *dir);

#endif
