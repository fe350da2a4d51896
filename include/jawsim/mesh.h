/* jawsim: triangle meshes: loading (assimp), validation, repair, mass
 * properties, export, and the phantom anatomy generator (with glenoid
 * fossae that follow a condylar path).
 * All lengths are millimetres, masses kilograms, densities kg/mm^3. */
#ifndef JAWSIM_MESH_H
#define JAWSIM_MESH_H

#include "condylar_path.h"
#include "error.h"
#include "export.h"

/* Largest coordinate magnitude of a mesh vertex, model point or landmark, mm (10 km): far
 * outside any anatomy, and small enough that distances, grid sizes and forces stay
 * representable. Loading and model validation refuse what lies beyond. */
#define JAW_MAX_COORD_MM 1e7
/* Limits of a mesh file by default (jaw_mesh_load_def, a model's mesh entries). */
#define JAW_MESH_DEFAULT_MAX_TRIANGLES 50000000.0
#define JAW_MESH_DEFAULT_MAX_FILE_MB 2048.0
/* The most a limit may be raised to: 3 indices per triangle in an int array */
#define JAW_MESH_MAX_TRIANGLES_CAP 7e8

JAW_API_BEGIN
#ifdef __cplusplus
extern "C" {
#endif

/* Length unit of a mesh file; converted to millimetres on load. */
typedef enum jaw_length_unit {
  JAW_LENGTH_UNIT_MM = 0,
  JAW_LENGTH_UNIT_CM,
  JAW_LENGTH_UNIT_M,
  JAW_LENGTH_UNIT_COUNT
} jaw_length_unit;

/* Parse "mm", "cm" or "m"; JAW_STATUS_ERR_INVALID (and *out unchanged) otherwise. */
jaw_status jaw_length_unit_parse(const char *s, jaw_length_unit *out, jaw_error *err);
/* Millimetres per unit (1, 10, 1000). */
double jaw_length_unit_scale(jaw_length_unit u);

/* An indexed triangle mesh. Vertices in mm; triangles counter-clockwise seen
 * from outside (outward normals). `labels` is optional (NULL or one int per
 * triangle: connected-component or region label, e.g. tooth number). */
typedef struct jaw_mesh {
  int num_vertices;
  int num_triangles;
  double *vertices; /* 3 * num_vertices, mm */
  int *triangles;   /* 3 * num_triangles, vertex indices */
  int *labels;      /* num_triangles or NULL */
} jaw_mesh;

/* What validation found. */
typedef struct jaw_mesh_report {
  int input_vertices;       /* vertices before welding */
  int input_triangles;      /* triangles before clean-up */
  int welded_vertices;      /* duplicate vertices merged */
  int degenerate_removed;   /* zero-area or repeated-index triangles dropped */
  int boundary_edges;       /* edges used by one triangle (0 for a closed mesh) */
  int nonmanifold_edges;    /* edges used by more than two triangles */
  int inconsistent_edges;   /* edges whose two triangles disagree in orientation */
  int components;           /* connected components */
  int closed;               /* 1 if boundary_edges == 0 and nonmanifold_edges == 0 */
  int oriented;             /* 1 if orientation is consistent over every edge */
  int inverted;             /* 1 if closed, consistent, and the signed volume is negative */
  int flipped;              /* 1 if the loader reversed all triangles to fix inversion */
  double signed_volume_mm3; /* signed volume (meaningful only when closed) */
  double bbox_min[3];       /* mm */
  double bbox_max[3];       /* mm */
} jaw_mesh_report;

/* How to load a mesh. */
typedef struct jaw_mesh_load_def {
  jaw_length_unit unit;     /* unit of the file's coordinates (default mm) */
  double weld_tolerance_mm; /* vertices closer than this are merged (default 1e-6) */
  int repair;               /* 1 (default): weld, drop degenerates, fix inversion */
  const char *label;        /* name used in warnings (default: the file name) */
  double max_triangles;     /* most triangles the file may declare, in (0, 7e8] (default 5e7) */
  double max_file_mb;       /* largest file, MiB, in (0, 1e7] (default 2048) */
} jaw_mesh_load_def;

/* Unit mm, weld tolerance 1e-6 mm, repair on, label from the file name, at most 5e7
 * triangles and 2 GiB. */
jaw_mesh_load_def jaw_mesh_load_def_default(void);

/* Load any format assimp reads (STL, OBJ, PLY, OFF, glTF, ...); all meshes in
 * the file are merged into one. Fails with JAW_STATUS_ERR_IO (missing/unreadable),
 * JAW_STATUS_ERR_FORMAT (unsupported), JAW_STATUS_ERR_MESH (empty, NaN/Inf coordinate, with
 * the vertex index in err->index). Open, non-manifold or inconsistent meshes
 * load with warnings; a consistently inverted closed mesh is flipped with a
 * warning; a bounding box that suggests the wrong unit gives a warning.
 * `report` and `warnings` may be NULL. */
jaw_status jaw_mesh_load(const char *path, const jaw_mesh_load_def *def, jaw_mesh **out,
                         jaw_mesh_report *report, jaw_warnings *warnings, jaw_error *err);

/* Make a mesh from arrays (copied). Vertices in mm. Indices are checked. */
jaw_status jaw_mesh_create(int num_vertices, const double *vertices, int num_triangles,
                           const int *triangles, jaw_mesh **out, jaw_error *err);
/* A deep copy of `m` (labels included) into *out; JAW_STATUS_ERR_INVALID for NULL arguments,
 * JAW_STATUS_ERR_NOMEM. */
jaw_status jaw_mesh_clone(const jaw_mesh *m, jaw_mesh **out, jaw_error *err);
void jaw_mesh_destroy(jaw_mesh *m);

/* Validate topology and orientation without changing the mesh. JAW_STATUS_ERR_INVALID for a
 * NULL argument; JAW_STATUS_ERR_NOMEM leaves the topology counts of `report` at -1. */
jaw_status jaw_mesh_analyze(const jaw_mesh *m, jaw_mesh_report *report, jaw_error *err);
/* Weld (tolerance in mm), drop degenerate triangles and, if closed and
 * consistently inverted, reverse all triangles. Updates `report`. */
jaw_status jaw_mesh_repair(jaw_mesh *m, double weld_tolerance_mm, jaw_mesh_report *report,
                           jaw_error *err);

/* Mass properties of a solid bounded by a closed mesh. */
typedef struct jaw_mass_props {
  double volume_mm3;
  double mass_kg;
  double com_mm[3];            /* centre of mass, mesh frame, mm */
  double inertia_kg_mm2[3][3]; /* inertia tensor about the centre of mass, mesh axes, kg mm^2 */
} jaw_mass_props;

/* Computes from a uniform density (kg/mm^3). Refuses (JAW_STATUS_ERR_MESH) an open
 * or non-manifold mesh: give mass and inertia explicitly for those. */
jaw_status jaw_mesh_mass_properties(const jaw_mesh *m, double density_kg_mm3, jaw_mass_props *out,
                                    jaw_error *err);

/* Axis-aligned bounds, mm. */
void jaw_mesh_bounds(const jaw_mesh *m, double lo[3], double hi[3]);
/* Apply x' = R x + t (R row-major 3x3, t mm) to every vertex. */
void jaw_mesh_transform(jaw_mesh *m, const double R[9], const double t[3]);

/* Self-intersections: the pairs of triangles that share no vertex and cross (or touch).
 * *count gets how many there are; the first max_pairs (>= 0) go to pairs (2 triangle
 * indices each, the smaller first; may be NULL when max_pairs is 0). Deterministic.
 * JAW_STATUS_ERR_INVALID for bad arguments or a mesh whose few large triangles among many
 * small ones would need too many grid cells (err->index names one), JAW_STATUS_ERR_NOMEM. */
jaw_status jaw_mesh_self_intersections(const jaw_mesh *m, int max_pairs, int *pairs, long *count,
                                       jaw_error *err);

/* Keep only the triangles with a vertex within radius_mm of center_mm (mm) and the vertices
 * they use (labels follow their triangles); returns the number of triangles kept. */
int jaw_mesh_crop_sphere(jaw_mesh *m, const double center_mm[3], double radius_mm);

/* Write a mesh; format from the extension: .ply (binary big-endian),
 * .stl (binary), .obj. Written to a temporary name and renamed. */
jaw_status jaw_mesh_write(const jaw_mesh *m, const char *path, jaw_error *err);

/* How jaw_mesh_write_as writes. */
typedef struct jaw_mesh_write_def {
  /* 1: coordinates as doubles (PLY `property double`, OBJ 17 digits), so a mesh in metres
   * keeps sub-nanometre detail; 0 (default): floats (about 1e-7 relative). STL is always
   * float. */
  int double_precision;
} jaw_mesh_write_def;

/* Single precision. */
jaw_mesh_write_def jaw_mesh_write_def_default(void);
/* jaw_mesh_write with the precision of `def` (NULL: the default). */
jaw_status jaw_mesh_write_as(const jaw_mesh *m, const char *path, const jaw_mesh_write_def *def,
                             jaw_error *err);

/* ---- Phantom anatomy generator ---------------------------------------- */

/* Condylar slope group of Jehn 2021 (condylar_slopes.csv): rotatory, central, translatory. */
typedef enum jaw_slope_group {
  JAW_SLOPE_GROUP_RG = 0,
  JAW_SLOPE_GROUP_CG,
  JAW_SLOPE_GROUP_TG,
  JAW_SLOPE_GROUP_COUNT
} jaw_slope_group;
/* Parse "RG", "CG" or "TG"; JAW_STATUS_ERR_INVALID (and *out unchanged) otherwise. */
jaw_status jaw_slope_group_parse(const char *s, jaw_slope_group *out, jaw_error *err);

typedef struct jaw_phantom_def {
  int triangles;         /* approximate total triangle count of the set (default 40000) */
  jaw_slope_group slope; /* eminence profile (default CG) */
} jaw_phantom_def;

/* About 40000 triangles, slope group CG. */
jaw_phantom_def jaw_phantom_def_default(void);

/* The default anatomy in the model frame (origin at the midpoint of the
 * condylar axis in occlusion, x anterior, y left, z superior, mm). */
typedef struct jaw_phantom {
  jaw_mesh *mandible;    /* bone with condyles, rami, coronoid processes */
  jaw_mesh *lower_teeth; /* one closed crown per tooth; labels = tooth number (FDI) */
  jaw_mesh *maxilla;     /* maxillary bone */
  jaw_mesh *upper_teeth; /* one closed crown per tooth; labels = tooth number (FDI) */
  jaw_mesh *fossa_left;  /* glenoid fossa with articular eminence, left (y > 0) */
  jaw_mesh *fossa_right; /* right (y < 0) */
} jaw_phantom;

/* Number and file names of the phantom parts, in the order of jaw_phantom's fields. */
#define JAW_PHANTOM_PARTS 6
const char *jaw_phantom_part_name(int i); /* "mandible", "lower_teeth", ... */

/* Generate the default anatomy (`def` NULL: the defaults) into `out`; free it with
 * jaw_phantom_destroy. JAW_STATUS_ERR_INVALID (err->key names the field) for a bad def. */
jaw_status jaw_phantom_generate(const jaw_phantom_def *def, jaw_phantom *out, jaw_error *err);
/* Writes DIR/<part>.ply for every part (deterministic bytes). */
jaw_status jaw_phantom_write(const jaw_phantom *p, const char *dir, jaw_error *err);
/* Destroy the meshes of a generated phantom (the struct itself is the caller's); the fields
 * become NULL. */
void jaw_phantom_destroy(jaw_phantom *p);

/* A glenoid fossa solid (closed heightfield block, about `triangles`
 * triangles) whose cavity is the sweep of the phantom's condyle ellipsoid
 * (semi-axes 4.5, 9.5, 4.5 mm), inflated by 0.05 mm, along the path from
 * X = 0 to its length + 6 mm, for the condyle centre at rest `condyle_mm`
 * (model frame, mm; y > 0 left, y < 0 right: the exact mirror image of the
 * left fossa at -y). NULL: the phantom's left condyle (0, 45.425, 0). A
 * PHANTOM path with a group's parameters at (0, +-45.425, 0) gives the same
 * mesh as the phantom generator. */
jaw_status jaw_phantom_fossa_generate(const jaw_condylar_path_def *path, const double condyle_mm[3],
                                      int triangles, jaw_mesh **out, jaw_error *err);

#ifdef __cplusplus
}
#endif
JAW_API_END
#endif
