/* Small file-system helpers for the output layer. */
#ifndef JAW_OUTPUT_FS_H
#define JAW_OUTPUT_FS_H

#include "jawsim/error.h"

/* Create a directory and its missing parents (mkdir -p); 0 on success,
 * -1 with errno set otherwise. */
int jaw_mkdir_p(const char *dir);

/* The whole of a file as a NUL-terminated string (free it), or NULL when it cannot be read
 * or there is no memory. */
char *jaw_read_text(const char *path);

/* Is `path` a regular file? */
int jaw_is_file(const char *path);

/* `text` as the whole of file `path`, written atomically (core/atomic_file.h: the file
 * appears whole or not at all). */
jaw_status jaw_write_text(const char *path, const char *text, jaw_error *err);

#endif
