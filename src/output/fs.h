/* Small file-system helpers for the output layer. */
#ifndef JAW_OUTPUT_FS_H
#define JAW_OUTPUT_FS_H

/* Create a directory and its missing parents (mkdir -p); 0 on success,
 * -1 with errno set otherwise. */
int jaw_mkdir_p(const char *dir);

/* The whole of a file as a NUL-terminated string (free it), or NULL when it cannot be read
 * or there is no memory. */
char *jaw_read_text(const char *path);

#endif
