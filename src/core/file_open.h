/* Opening a file jawsim reads (model, include, mesh, CSV, trace): regular files only, of a
 * bounded size. A FIFO, device, socket or directory is refused at once with a message saying
 * which it is; opening never blocks (a FIFO with no writer would otherwise wait forever). */
#ifndef JAW_CORE_FILE_OPEN_H
#define JAW_CORE_FILE_OPEN_H

#include <stdio.h>

#include "jawsim/error.h"

/* Largest file of each kind jawsim reads, bytes (a mesh's: jaw_mesh_load_def.max_file_mb). */
#define JAW_FILE_MAX_YAML_BYTES (16ull << 20) /* a model file or an include */
#define JAW_FILE_MAX_CSV_BYTES (1ull << 30)   /* a program, EMG or trace CSV */

/* Open `path` for reading in binary mode if it names a regular file of at most max_bytes (0:
 * any size); `what` names the file in messages ("mesh file", "included file", ...). *out is
 * the stream (close with fclose); *size_out (may be NULL) gets its size in bytes. Errors:
 * JAW_STATUS_ERR_IO (missing, unreadable, not a regular file, too large), with the path as
 * the error's file. */
jaw_status jaw_file_open(const char *path, const char *what, unsigned long long max_bytes,
                         FILE **out, unsigned long long *size_out, jaw_error *err);

#endif
