/* jawsim: proximity and contact maps of two posed meshes (e.g. the lower and the upper
 * dentition): for every vertex of each mesh, the distance to the other mesh's surface (its
 * antagonist) within a band, at one pose and as the running minimum over many poses (a
 * motion), written as a PLY with per-vertex colours and distances, and an SVG colour legend.
 * Lengths are millimetres, areas mm^2; poses are jaw_pose (collide.h): x_world = R x + t. */
#ifndef JAWSIM_PROXIMITY_H
#define JAWSIM_PROXIMITY_H

#include "collide.h"
#include "error.h"
#include "export.h"
#include "mesh.h"

JAW_API_BEGIN
#ifdef __cplusplus
extern "C" {
#endif

/* Largest band, mm (a band as wide as a skull makes every vertex an exact query). */
#define JAW_PROXIMITY_MAX_BAND_MM 1000.0

/* When a vertex's distance is signed (negative inside the antagonist). */
typedef enum jaw_proximity_sign {
  /* Signed when the antagonist is closed, manifold and consistently oriented (a solid: every
   * crown of the default anatomy); unsigned (>= 0) when it is open, non-manifold or
   * inconsistently oriented, since such a surface has no inside. */
  JAW_PROXIMITY_SIGN_AUTO = 0,
  /* Unsigned everywhere. */
  JAW_PROXIMITY_SIGN_NONE,
  /* Also on an open antagonist (e.g. an intraoral scan), within the band: negative behind the
   * nearest surface point, by the same pseudo-normal test; beyond the band such a surface has
   * no inside, so a vertex there is +INFINITY. On a closed antagonist the same as AUTO. */
  JAW_PROXIMITY_SIGN_SURFACE,
  JAW_PROXIMITY_SIGN_COUNT
} jaw_proximity_sign;

/* How the maps are computed and written. */
typedef struct jaw_proximity_def {
  /* Width of the band, mm, in (0, JAW_PROXIMITY_MAX_BAND_MM] (default 1): within it a vertex's
   * distance is exact; beyond it the vertex is +INFINITY (outside) or -INFINITY (inside the
   * antagonist, deeper than band_mm; signed distances only). */
  double band_mm;
  jaw_proximity_sign sign; /* default JAW_PROXIMITY_SIGN_AUTO */
  int ply_ascii;           /* 1: ASCII PLY; 0 (default): binary little-endian PLY */
  int ply_alpha;           /* 1: an alpha per vertex too (255, beyond the band 96); default 0 */
} jaw_proximity_def;

/* Band 1 mm, sign AUTO, binary PLY without alpha. */
jaw_proximity_def jaw_proximity_def_default(void);

/* The two meshes of a proximity map. */
typedef enum jaw_proximity_side {
  JAW_PROXIMITY_SIDE_A = 0, /* the vertices of mesh a, against the surface of mesh b */
  JAW_PROXIMITY_SIDE_B,     /* the vertices of mesh b, against the surface of mesh a */
  JAW_PROXIMITY_SIDE_COUNT
} jaw_proximity_side;

/* Which per-vertex value. */
typedef enum jaw_proximity_value {
  JAW_PROXIMITY_VALUE_CURRENT = 0, /* at the last jaw_proximity_pose */
  JAW_PROXIMITY_VALUE_MIN,         /* smallest over the poses since create or reset */
  JAW_PROXIMITY_VALUE_COUNT
} jaw_proximity_value;

/* Two meshes prepared for distance maps at any pair of poses: bounding-volume hierarchies of
 * both meshes' vertices and triangles (own copies), the pseudo-normals of the sign test, a
 * coarse grid per mesh (cell band / 2, at most 2 million cells) that settles vertices far from
 * the antagonist and their side, the current and minimum values and all scratch: about 250
 * bytes per triangle and 150 per vertex plus up to 10 MB per grid. jaw_proximity_pose writes
 * its scratch: one map serves one thread at a time. */
typedef struct jaw_proximity jaw_proximity;

/* Prepare meshes a and b (vertices in mm, each in its own frame; both may be destroyed
 * afterwards). `def` NULL: the defaults. Fails with JAW_STATUS_ERR_INVALID (NULL argument, a bad
 * def field named in err->key), JAW_STATUS_ERR_MESH (a mesh without triangles, a non-finite
 * vertex or an out-of-range index, with the element in err->index; err->key is "a" or "b") or
 * JAW_STATUS_ERR_NOMEM. Before the first pose every value is +INFINITY. */
jaw_status jaw_proximity_create(const jaw_mesh *a, const jaw_mesh *b, const jaw_proximity_def *def,
                                jaw_proximity **out, jaw_error *err);
/* Free; NULL is ignored. */
void jaw_proximity_destroy(jaw_proximity *p);

/* The maps at pose pa of mesh a and pb of mesh b (NULL: identity). Every vertex of a gets its
 * distance to the surface of b and every vertex of b its distance to the surface of a, mm:
 * within the band the exact point-to-triangle distance, negative inside the antagonist when
 * signed (sign of the nearest surface point's angle-weighted pseudo-normal, Baerentzen and
 * Aanaes 2005); beyond it +INFINITY, or -INFINITY for a vertex deeper inside than the band.
 * The running minimum of every vertex is updated. Allocates nothing; groups of vertices far
 * beyond the band are settled together, so the cost follows the vertices near the antagonist.
 * Deterministic: the same poses give the same bits. Fails with
 * JAW_STATUS_ERR_INVALID (NULL p, a pose that is not a rigid motion), values unchanged. */
jaw_status jaw_proximity_pose(jaw_proximity *p, const jaw_pose *pa, const jaw_pose *pb,
                              jaw_error *err);
/* Forget the running minimum (every vertex +INFINITY, pose count 0); NULL is ignored. */
void jaw_proximity_reset_min(jaw_proximity *p);

/* Number of vertices of a side (the vertex count of its mesh); 0 for NULL or a bad side. */
int jaw_proximity_get_vertex_count(const jaw_proximity *p, jaw_proximity_side side);
/* 1 if the side's distances are signed (def.sign and whether its antagonist is closed). */
int jaw_proximity_is_signed(const jaw_proximity *p, jaw_proximity_side side);
/* Poses taken into the running minimum since create or the last reset. */
long jaw_proximity_get_pose_count(const jaw_proximity *p);

/* The side's per-vertex values, mm, in the mesh's vertex order: the first min(cap, count)
 * go to out (may be NULL when cap is 0). Returns the vertex count (0 for bad arguments). */
int jaw_proximity_get_distances(const jaw_proximity *p, jaw_proximity_side side,
                                jaw_proximity_value value, double *out, int cap);

/* A side's map in numbers. Vertex areas are a third of the area of every triangle using the
 * vertex (they sum to the mesh's area). */
typedef struct jaw_proximity_summary {
  int vertices;   /* vertices of the side */
  int is_signed;  /* 1 if the values are signed (see jaw_proximity_is_signed) */
  long poses;     /* poses behind the values: 0 or 1 (current), since reset (min) */
  double band_mm; /* the band, mm */
  /* smallest value, mm: +INFINITY if none within the band, -INFINITY if a vertex lies deeper
   * inside the antagonist than the band */
  double min_distance_mm;
  int min_vertex;              /* the lowest-numbered vertex holding it, -1 when it is +INFINITY */
  int within_band;             /* vertices with value <= band_mm (penetrating ones included) */
  int penetrating;             /* vertices with value < 0 */
  double area_within_mm2;      /* area of the vertices within the band, mm^2 */
  double area_penetrating_mm2; /* area of the penetrating vertices, mm^2 */
} jaw_proximity_summary;

/* Summary of a side's current or minimum values. JAW_STATUS_ERR_INVALID for bad arguments. */
jaw_status jaw_proximity_get_summary(const jaw_proximity *p, jaw_proximity_side side,
                                     jaw_proximity_value value, jaw_proximity_summary *out,
                                     jaw_error *err);

/* The colour of a distance d (mm) on the map's scale over the band b = def->band_mm (def NULL:
 * the defaults), sRGB 0-255: d < 0 (penetrating) dark red (160, 0, 0); from d = 0 to d = b
 * linear between red (255, 0, 0) at 0, yellow (255, 255, 0) at b/4, green (0, 255, 0) at b/2,
 * cyan (0, 255, 255) at 3b/4 and blue (0, 0, 255) at b; beyond b (and NaN) light grey
 * (200, 200, 200). Channels are rounded to the nearest integer. */
void jaw_proximity_color(const jaw_proximity_def *def, double distance_mm, unsigned char rgb[3]);

/* Write a side's mesh as PLY (binary little-endian or ASCII, def.ply_ascii) at `pose` (NULL:
 * the mesh's own frame) with, per vertex: float x, y, z (mm, posed); uchar red, green, blue
 * (jaw_proximity_color of the value) and, with def.ply_alpha, uchar alpha; float distance_mm
 * (the value: exact within the band, +-inf beyond); float quality (the value clamped to
 * [-band, band], finite for MeshLab's quality tools); per face a uchar-int vertex_indices list
 * and, when the mesh has labels (e.g. FDI tooth numbers), int label. Written to a temporary
 * name and renamed (a failure leaves no file). Fails with JAW_STATUS_ERR_INVALID (bad
 * arguments, a pose that is not a rigid motion) or JAW_STATUS_ERR_IO naming the file. */
jaw_status jaw_proximity_write_ply(const jaw_proximity *p, jaw_proximity_side side,
                                   jaw_proximity_value value, const jaw_pose *pose,
                                   const char *path, jaw_error *err);

/* Write the colour scale of `def` (NULL: the defaults) as a small SVG: the bar from 0 to the
 * band with tick labels in mm, and swatches for penetrating and beyond the band. Atomic like
 * jaw_proximity_write_ply; JAW_STATUS_ERR_INVALID for a bad def or path, JAW_STATUS_ERR_IO. */
jaw_status jaw_proximity_write_legend_svg(const jaw_proximity_def *def, const char *path,
                                          jaw_error *err);

#ifdef __cplusplus
}
#endif
JAW_API_END
#endif
