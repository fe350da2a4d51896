/* jawsim: a run or a motion as one glTF 2.0 binary file (.glb) that any 3D viewer plays
 * (Blender, three.js, Khronos' sample viewer, assimp): the model's meshes on their bodies,
 * the recorded motion of every dynamic body as an animation, the muscle fibres and ligaments
 * as lines that follow it, and per-vertex proximity colours of the dentition at chosen times.
 *
 * What the file holds (glTF is metres and y up; the model is millimetres and z up):
 * - scene 0 (the default), "run": a root node "jawsim" with scale 0.001 and the rotation
 *   (x, y, z, w) = (-sqrt(1/2), 0, 0, sqrt(1/2)) that takes the model frame (x anterior,
 *   y left, z up) to glTF's y up; everything else is below it, in model millimetres:
 *   - one node per body, named as the body: static bodies at rest (no transform), dynamic
 *     ones animated; under each, one node per mesh of the body, named as the mesh, holding
 *     a glTF mesh of the same name: POSITION (float32, mm, model frame at rest, with
 *     min/max), NORMAL, uint32 indices, one material per kind (bone "bone", teeth "teeth":
 *     the meshes of an occlusion pair or named *teeth* / *tooth*, fossae "fossa": the fixed
 *     meshes of TMJ pairs or named *fossa*, translucent). A mesh above max_triangles is
 *     simplified for display (meshoptimizer, topology kept; contact used the full mesh);
 *   - one node per muscle fibre "muscle:<muscle>:<fibre>" (fibre 0-based within its
 *     muscle), or, for a muscle with more than max_fibre_lines fibres, one for the mean of
 *     its fibres "muscle:<muscle>:mean", and one per ligament "ligament:<ligament>": a
 *     shared unit line (mode LINES from (0, 0, 0) to (1, 0, 0), material "muscle" red or
 *     "ligament" yellow) whose translation, rotation and scale (length, 1, 1) are animated
 *     so that it runs from the origin to the insertion at every keyframe (each end moved
 *     with its body). A path with via points is a node of that name without a mesh and one
 *     child line per segment, "<name>:<segment>" (0-based, from the origin);
 * - one animation "run": per dynamic body node a translation and a rotation channel, per
 *   line node translation, rotation and scale, all LINEAR and sharing one input: the
 *   trace's time_s (float32 s), every frame by default, or resampled at `fps`. The body
 *   keyframes are the trace's positions (mm) and quaternions (in glTF's order x, y, z, w;
 *   the file's sign) to float32 precision;
 * - per contact map k (1-based), scene k "contact map at <t> s": a root node of that name
 *   (the same scale and rotation) with the two meshes of the model's occlusion pair posed
 *   at the trace frame of time t, their vertices coloured (COLOR_0, float, linear) by the
 *   distance to the antagonist's surface on the scale of the project's proximity maps
 *   (jaw_proximity_color over band_mm, converted from sRGB to glTF's linear colours).
 *
 * Times are seconds, lengths millimetres. */
#ifndef JAWSIM_GLTF_H
#define JAWSIM_GLTF_H

#include "error.h"
#include "export.h"
#include "model.h"

JAW_API_BEGIN
#ifdef __cplusplus
extern "C" {
#endif

/* Most contact maps (extra scenes) of one file. */
#define JAW_GLTF_MAX_MAPS 16
/* Longest path kept in a summary, with its NUL. */
#define JAW_GLTF_PATH_LEN 1200

/* What to write. */
typedef struct jaw_gltf_def {
  /* Most triangles of one mesh in the file (default 60000); a larger mesh is simplified for
   * display. <= 0: every mesh as loaded. */
  int max_triangles;
  /* Keyframe rate, Hz: 0 (default) every frame of the trace; > 0 (at most 100000) keyframes
   * every 1/fps s from the first frame's time, and the last frame's time, poses interpolated
   * (positions linearly, orientations by slerp) */
  double fps;
  /* Contact maps: -1 (default) one at the frame of the largest occlusal force (the magnitude
   * of contacts.csv's occlusal_fx_N, occlusal_fy_N, occlusal_fz_N; none when the directory
   * has no contacts.csv, e.g. a motion of jawsim articulate, or the model no occlusion
   * pair; the first frame when the force is 0 throughout); 0 none; 1..JAW_GLTF_MAX_MAPS the
   * times map_times_s */
  int num_maps;
  /* s: each map is at the first frame at or after its time (after the last frame: an
   * error) */
  double map_times_s[JAW_GLTF_MAX_MAPS];
  /* Width of the maps' colour band, mm, in (0, JAW_PROXIMITY_MAX_BAND_MM] (default 1: red at
   * contact, blue at 1 mm, grey beyond; see jaw_proximity_color) */
  double band_mm;
  /* Muscles with more fibres than this are drawn as the mean line of their fibres (default
   * 32; every muscle of the default model has at most 4). >= 1. */
  int max_fibre_lines;
  /* 1 (default): the muscle and ligament lines; 0: bodies and maps only */
  int paths;
} jaw_gltf_def;

/* Meshes up to 60000 triangles, every frame, one map at the peak occlusal force, band 1 mm,
 * fibre lines up to 32 per muscle, paths on. */
jaw_gltf_def jaw_gltf_def_default(void);

/* What was written. */
typedef struct jaw_gltf_summary {
  char trace_path[JAW_GLTF_PATH_LEN]; /* the file the motion came from (trace.csv or poses.csv) */
  int num_frames;                     /* frames of the trace */
  int num_keyframes;                  /* keyframes of every channel (num_frames unless fps) */
  double duration_s;                  /* last keyframe time - first, s */
  int num_nodes, num_meshes, num_accessors; /* of the glTF file */
  int num_body_meshes;                      /* model meshes in scene 0 (one glTF mesh each) */
  int num_simplified;                       /* of them, simplified to max_triangles */
  long num_triangles;                       /* triangles of the body meshes as written */
  int num_muscle_lines;                     /* fibre or mean-line nodes ("muscle:...") */
  int num_ligament_lines;                   /* ligament nodes ("ligament:...") */
  int num_segments; /* line nodes with a mesh (one per segment: more than the lines when
                       paths have via points) */
  int num_channels; /* animation channels */
  /* the occlusal force's peak in contacts.csv, N, and its time, s (NAN when not read) */
  double peak_occlusal_force_N, peak_occlusal_time_s;
  int num_maps;                          /* extra scenes */
  double map_times_s[JAW_GLTF_MAX_MAPS]; /* each map's frame time, s */
  /* the smallest distance there of the moving mesh's vertices (lower dentition) to the fixed
   * mesh's surface, mm: negative where they penetrate, +INFINITY: none within the band */
  double map_min_distance_mm[JAW_GLTF_MAX_MAPS];
  long json_bytes, bin_bytes; /* the two chunks, bytes (padded) */
  long file_bytes;            /* the .glb, bytes */
} jaw_gltf_summary;

/* Write the .glb of the result directory `run_dir` (trace.csv of jawsim run or poses.csv of
 * jawsim articulate, the mandible alone; contacts.csv for the default map) of `model`
 * (the model the directory was made with, e.g. jaw_model_load of its model.yaml) to `path`,
 * atomically: the file appears whole or not at all (a failure leaves any previous file).
 * `def` NULL: the defaults; `summary` may be NULL. Nothing is printed.
 * Errors name the file and the line, the def field (err->key) or the element (err->index):
 * JAW_STATUS_ERR_INVALID (a NULL argument, a bad def field, a map time after the last frame,
 * maps without an occlusion pair), JAW_STATUS_ERR_IO (no trace.csv or poses.csv in
 * run_dir, `path` not writable), JAW_STATUS_ERR_FORMAT (a trace or contacts.csv column
 * missing or not a number, times that do not increase), JAW_STATUS_ERR_MESH,
 * JAW_STATUS_ERR_NOMEM. */
jaw_status jaw_gltf_write(const jaw_model *model, const char *run_dir, const char *path,
                          const jaw_gltf_def *def, jaw_gltf_summary *summary, jaw_error *err);

#ifdef __cplusplus
}
#endif
JAW_API_END
#endif
