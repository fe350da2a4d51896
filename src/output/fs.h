/* Small file-system helpers for the output layer. */
#ifndef JAW_OUTPUT_FS_H
#define JAW_OUTPUT_FS_H

/* Create a directory and its missing parents (mkdir -p); 0 on success,
 * -1 with errno set otherwise. */
int jaw_mkdir_p(const char *dir);

#endif
