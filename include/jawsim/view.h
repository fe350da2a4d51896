/* jawsim: a run as one self-contained HTML page that plays it in 3D in any web browser
 * (jawsim view): no server and no network, the page opens from file:// and holds
 * everything it needs (three.js r111 and its OrbitControls, the viewer's script and style,
 * the run's data).
 *
 * What the page shows:
 * - the model's meshes on their bodies, the dynamic ones (the mandible) moving as recorded
 *   in trace.csv (jawsim run) or poses.csv (jawsim articulate); static bodies (skull,
 *   maxilla, upper teeth, fossae) translucent. Kinds as in jawsim/gltf.h: teeth (the meshes
 *   of an occlusion pair, or named *teeth* / *tooth*), fossae (the fixed meshes of TMJ pairs,
 *   or named *fossa*), bone (the rest). A mesh above max_triangles is simplified for display
 *   (meshoptimizer, topology kept; contact used the full mesh);
 * - every muscle fibre as a thin rod from origin through its via points to insertion, each
 *   end moved with its body, coloured by the muscle's activation (muscles.csv: 0 grey-blue,
 *   1 red);
 * - the contact points of contact_points.csv (jawsim run --points) as small spheres whose
 *   radius and colour grow with their force (N), drawn over the bones;
 * - the paths of the incisal point and of both condyle points (trace.csv), the part up to
 *   the shown time bright;
 * - a time slider with play/pause and speeds 0.1x to 2x, an orbit camera with sagittal,
 *   frontal and occlusal presets, a switch per mesh and per layer;
 * - linked plots with a cursor at the shown time (a click seeks): opening (inter-incisal,
 *   or the incisal point's displacement when the trace has no opening_mm) and condyle
 *   displacements, mm; TMJ left/right and occlusal force magnitudes, N (contacts.csv); the
 *   force of every contact region (tooth) over time, N, as a heat map; every muscle's
 *   activation over time as a heat map.
 * Files a result directory lacks (muscles.csv, contacts.csv, contact_points.csv) leave
 * their layers and plots empty.
 *
 * The page's script offers window.jawsimView (ready, frameCount, seek(t_s), time_s, frame,
 * mandibleMatrix(): the mandible's 4x4 matrix in the model frame, column-major, composed
 * from the trace's pose in doubles; errors: console errors and uncaught exceptions) and
 * reads its URL's hash: #seek=T shows time T s, #view=sagittal|frontal|occlusal a camera
 * preset, #test=T1,T2,... renders each time and writes a JSON report (frame, matrix,
 * non-background pixels, canvas checksum, errors) into <pre id="jawsim-test-report">.
 *
 * Times are seconds, lengths millimetres, forces newtons. */
#ifndef JAWSIM_VIEW_H
#define JAWSIM_VIEW_H

#include "error.h"
#include "export.h"
#include "model.h"

JAW_API_BEGIN
#ifdef __cplusplus
extern "C" {
#endif

/* What to put in the page. */
typedef struct jaw_view_def {
  /* Most triangles of one mesh on the page (default 20000); a larger mesh is simplified for
   * display. <= 0: every mesh as loaded. */
  int max_triangles;
  /* Most contact points on the page over the whole run (default 250000, some 5 MB of the
   * page; >= 1). Beyond it, the points of every k-th output step only are kept (k the
   * smallest stride that fits) and the page shows, at each frame, those of the last kept
   * step at or before it. */
  long max_contact_points;
  /* Most contact points of one output step (default 1000; >= 1): the strongest are kept. */
  int max_points_per_frame;
  /* Page title; NULL (default): the model's name. */
  const char *title;
} jaw_view_def;

/* Meshes up to 20000 triangles, at most 250000 contact points in all and 1000 per output
 * step, the model's name as title. */
jaw_view_def jaw_view_def_default(void);

/* What was written. */
typedef struct jaw_view_summary {
  char path[JAW_PATH_LEN + 64];       /* the page written */
  char trace_path[JAW_PATH_LEN + 64]; /* the file the motion came from */
  int num_frames;                     /* frames of the trace (the page's frameCount) */
  double duration_s;                  /* last frame time - first, s */
  int num_meshes;                     /* meshes on the page */
  int num_simplified;                 /* of them, simplified to max_triangles */
  long num_triangles;                 /* triangles of the meshes as written */
  int num_fibres;                     /* muscle fibres drawn */
  int has_muscles;                    /* 1: muscles.csv was read (activations) */
  int has_contacts;                   /* 1: contacts.csv was read (force plots) */
  /* contact_points.csv: points in the file (0: no file or no force_N column), on the page,
   * and the stride k of the output steps kept (1: every step) */
  long contact_points_read, contact_points_kept;
  int contact_stride;
  long data_bytes; /* the run's data on the page, bytes */
  long file_bytes; /* the page, bytes */
} jaw_view_summary;

/* Write the viewer page of the result directory `run_dir` (trace.csv of jawsim run or
 * poses.csv of jawsim articulate, read as jaw_run_track; muscles.csv, contacts.csv and
 * contact_points.csv when there) of `model` (the model the directory was made with, e.g.
 * jaw_model_load of its model.yaml) to `path` (NULL: run_dir/view.html), atomically: the
 * file appears whole or not at all (a failure leaves any previous file). `def` NULL: the
 * defaults; `summary` may be NULL. Nothing is printed.
 * Errors name the file and the line, the def field (err->key) or the element (err->index):
 * JAW_STATUS_ERR_INVALID (a NULL argument, a bad def field), JAW_STATUS_ERR_IO (no
 * trace.csv or poses.csv in run_dir, `path` not writable), JAW_STATUS_ERR_FORMAT (a column
 * missing or not a number, times that do not increase, a CSV whose rows do not match the
 * trace's frames), JAW_STATUS_ERR_MESH, JAW_STATUS_ERR_NOMEM. */
jaw_status jaw_view_write(const jaw_model *model, const char *run_dir, const char *path,
                          const jaw_view_def *def, jaw_view_summary *summary, jaw_error *err);

#ifdef __cplusplus
}
#endif
JAW_API_END
#endif
