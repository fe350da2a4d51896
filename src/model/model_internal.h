/* Private helpers of the model layer shared by the YAML loader and compile. */
#ifndef JAW_MODEL_INTERNAL_H
#define JAW_MODEL_INTERNAL_H

#include "jawsim/model.h"

/* Index lookups in a def by name; -1 if absent. */
int jaw_model_def_find_body(const jaw_model_def *def, const char *name);
int jaw_model_def_find_landmark(const jaw_model_def *def, const char *name);
int jaw_model_def_find_muscle(const jaw_model_def *def, const char *name);
int jaw_model_def_find_group(const jaw_model_def *def, const char *name);
/* Mesh by name over all bodies: returns the body index (and the mesh index
 * within it in *mesh), or -1. */
int jaw_model_def_find_mesh(const jaw_model_def *def, const char *name, int *mesh);

/* Outcome of resolving a group into muscles. */
typedef enum jaw_group_resolve {
  JAW_GROUP_OK = 0,
  JAW_GROUP_UNKNOWN_MEMBER, /* a member is neither a muscle nor a group */
  JAW_GROUP_CYCLE           /* a group contains itself, directly or not */
} jaw_group_resolve;

/* Resolve group `g` recursively: sets muscles[m] = 1 for every member muscle
 * (muscles has JAW_MAX_MUSCLES entries, cleared by the caller). On failure
 * *bad_group is the group and *bad_member the member index where it failed. */
jaw_group_resolve jaw_model_def_resolve_group(const jaw_model_def *def, int g,
                                              unsigned char *muscles, int *bad_group,
                                              int *bad_member);

/* Name check shared by loader and compile: non-empty, shorter than
 * JAW_NAME_LEN, letters, digits, '_', '-' and '.' only. 1 if valid. */
int jaw_model_name_valid(const char *name);

/* Every rule of a def that needs no meshes (counts, names, ranges); the
 * first violation goes to err with err->key and err->index. */
jaw_status jaw_model_def_validate(const jaw_model_def *def, jaw_error *err);

/* Set err (message "model: ...", file: the def's source file if any, key and
 * index as given); returns st. */
jaw_status jaw_model_def_fail(const jaw_model_def *def, jaw_error *err, jaw_status st,
                              const char *key, long index, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

/* Parts of a def jaw_model_def_write_parts writes. */
enum {
  JAW_WRITE_ANATOMY = 1u, /* attachments, bodies, landmarks, muscles, groups, ligaments, contact */
  JAW_WRITE_RUN = 2u      /* simulation, program, strength, boluses, loads */
};

/* jaw_model_def_write of the `parts` of a def, with `include: <include>` first when include
 * is not NULL, the files the def names made relative to `rel_dir` (NULL: the directory of
 * `path`; the directory the file will be read from when it is written elsewhere first). */
jaw_status jaw_model_def_write_parts(const jaw_model_def *def, const char *path,
                                     const char *rel_dir, const char *include, unsigned parts,
                                     jaw_error *err);

#endif
