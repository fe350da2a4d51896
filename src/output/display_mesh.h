/* Private: a mesh made light enough to draw (glTF export, viewer): simplified with
 * meshoptimizer to a triangle budget, unused vertices dropped, single precision, with
 * area-weighted vertex normals. Contact always uses the full mesh; this is for display only. */
#ifndef JAW_OUTPUT_DISPLAY_MESH_H
#define JAW_OUTPUT_DISPLAY_MESH_H

#include "jawsim/mesh.h"
#include "jawsim/model.h"

typedef struct jaw_display_mesh {
  int num_vertices, num_triangles;
  float *positions;   /* 3 per vertex, mm, the source mesh's frame */
  float *normals;     /* 3 per vertex, unit length: the area-weighted mean of its triangles'
                       * (triangles of zero area are dropped) */
  unsigned *indices;  /* 3 per triangle, counter-clockwise seen from outside as the source */
  int *source_vertex; /* per vertex: its index in the source mesh (for per-vertex values) */
  float bbox_min[3], bbox_max[3]; /* of positions, mm */
  double error_mm; /* meshoptimizer's deviation from the source surface, mm (0: not simplified) */
} jaw_display_mesh;

/* What a model mesh is drawn as. */
typedef enum jaw_display_kind {
  JAW_DISPLAY_BONE = 0, /* everything not below */
  JAW_DISPLAY_TEETH,    /* a mesh of an occlusion pair, or named *teeth* / *tooth* */
  JAW_DISPLAY_FOSSA,    /* the fixed mesh of a TMJ pair, or named *fossa* */
  JAW_DISPLAY_KIND_COUNT
} jaw_display_kind;

/* The kind of model->meshes[i], and its name ("bone", "teeth", "fossa"). */
jaw_display_kind jaw_display_mesh_kind(const jaw_model *model, int i);
const char *jaw_display_kind_name(jaw_display_kind k);

/* `m` simplified to at most `max_triangles` triangles (<= 0: no limit; a mesh within the
 * budget is copied unchanged). meshopt_simplify keeps the topology (no holes are made), so
 * it may stop above the budget where more cannot be removed without tearing the surface.
 * JAW_STATUS_ERR_NOMEM, or JAW_STATUS_ERR_MESH for a mesh without triangles of non-zero area. */
jaw_status jaw_display_mesh_build(const jaw_mesh *m, int max_triangles, jaw_display_mesh *out,
                                  jaw_error *err);

/* Free; a zeroed mesh is fine. */
void jaw_display_mesh_free(jaw_display_mesh *d);

#endif
