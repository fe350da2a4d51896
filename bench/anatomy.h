/* Bench helper: the default phantom anatomy generated at a requested size
 * into a temporary directory, and model files pointed at it. */
#ifndef JAW_BENCH_ANATOMY_H
#define JAW_BENCH_ANATOMY_H

#include "jawsim/jawsim.h"

typedef struct bench_anatomy {
  char dir[64];                          /* temporary directory holding <part>.<ext> */
  char ext[8];                           /* file format: "ply" or "stl" */
  long triangles;                        /* total triangles of the generated set */
  int part_triangles[JAW_PHANTOM_PARTS]; /* per part, in jaw_phantom field order */
  double generate_s;                     /* wall seconds to generate and write it */
} bench_anatomy;

/* Generate the phantom with about `requested` triangles in total and write it
 * to a new directory under /tmp as "ply" (jaw_phantom_write) or "stl"
 * (binary STL: no tooth labels; assimp aborts the process on some of the
 * phantom's binary PLY files, e.g. maxilla.ply at 500k triangles). */
jaw_status bench_anatomy_make(int requested, const char *ext, bench_anatomy *out, jaw_error *err);
/* Remove the generated files and their directory. */
void bench_anatomy_remove(bench_anatomy *a);

/* Load a model file and point every mesh of it at the anatomy's file of the
 * same name (extension replaced by the anatomy's). Returns a heap def (free() it) or NULL with err
 * set. */
jaw_model_def *bench_anatomy_model_def(const char *model_path, const bench_anatomy *a,
                                       jaw_error *err);

#endif
