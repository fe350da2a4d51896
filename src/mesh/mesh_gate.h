/* Private: what a mesh file must pass before assimp reads it. A regular file (no FIFO,
 * device or directory) of at most max_bytes; a PLY file's header complete (its
 * `end_header` within the first 64 KiB), with known formats, elements and property types,
 * and counts the file's size can hold; a binary STL file as long as its triangle count
 * says; an OFF file's counts within its size; at most max_triangles faces (0: no limit).
 * Other formats pass to assimp as they are. Errors name the file and, in a PLY header, the
 * line: JAW_STATUS_ERR_IO (file), JAW_STATUS_ERR_MESH (empty), JAW_STATUS_ERR_FORMAT. */
#ifndef JAW_MESH_MESH_GATE_H
#define JAW_MESH_MESH_GATE_H

#include "jawsim/error.h"

jaw_status jaw_mesh_gate(const char *path, unsigned long long max_bytes,
                         unsigned long long max_triangles, jaw_error *err);

#endif
