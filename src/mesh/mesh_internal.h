/* Private helpers of the mesh layer (validate.c, load.c, massprops.c). */
#ifndef JAW_MESH_INTERNAL_H
#define JAW_MESH_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "jawsim/mesh.h"

/* A sort record: 64-bit key and a 32-bit payload (e.g. a half-edge id). */
typedef struct jaw_key_rec {
  uint64_t key;
  uint32_t val;
} jaw_key_rec;

/* Stable LSD radix sort of `n` records by key; `tmp` holds n records.
 * Equal keys keep their input order, so the result is deterministic. */
void jaw_key_sort(jaw_key_rec *a, jaw_key_rec *tmp, size_t n);

/* Topology of a mesh: half-edges sorted by undirected edge, components. */
typedef struct jaw_mesh_topo {
  size_t
      num_half_edges; /* 3 * num_triangles; half-edge h = 3 t + k goes tri[h] -> tri[3t+(k+1)%3] */
  jaw_key_rec *edges; /* sorted by key = (min vertex << 32) | max vertex; val = half-edge id */
  int *component;     /* per triangle: component id 0..num_components-1, by first triangle */
  int num_components;
  int boundary_edges;
  int nonmanifold_edges;
  int inconsistent_edges;
} jaw_mesh_topo;

/* Build the topology (O(n) memory, O(n) radix sort). Returns 0, or -1 when out of memory. */
int jaw_mesh_topo_build(const jaw_mesh *m, jaw_mesh_topo *t);
void jaw_mesh_topo_free(jaw_mesh_topo *t);

/* Index of the first non-finite vertex coordinate, or -1 if all are finite. */
long jaw_mesh_find_nonfinite(const jaw_mesh *m);

/* Merge vertices closer than `tol_mm` (deterministic: each vertex maps to the
 * lowest-index earlier representative within tol), remap triangles. Does not
 * compact the vertex array. `map` receives num_vertices entries. 0 or -1 (nomem). */
int jaw_mesh_weld_map(const jaw_mesh *m, double tol_mm, int *map, int *welded);

/* Signed volume of triangles [all] relative to `origin` (divergence theorem). */
double jaw_mesh_signed_volume(const jaw_mesh *m, const double origin[3]);

/* What jaw_mesh_repair_ex did beyond the report fields (for the loader's warnings). */
typedef struct jaw_mesh_repair_info {
  int unreferenced_removed; /* vertices used by no triangle, dropped */
  int inconsistent_before;  /* inconsistent edges found before re-orienting */
  int reoriented_triangles; /* triangles reversed to agree with their neighbours */
  int reversed_components;  /* closed components reversed to fix their volume sign */
  int reversed_triangles;   /* triangles in those components */
} jaw_mesh_repair_info;

/* jaw_mesh_repair plus details; `info` may be NULL. */
jaw_status jaw_mesh_repair_ex(jaw_mesh *m, double weld_tolerance_mm, jaw_mesh_report *report,
                              jaw_mesh_repair_info *info, jaw_error *err);

#endif
