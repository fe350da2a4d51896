/* jawsim: model description (what is simulated). A jaw_model_def is plain
 * data (filled by the YAML loader or by code); jaw_model_compile() loads
 * meshes, computes mass properties and fibres, validates, and returns an
 * immutable jaw_model that any number of simulations can share.
 *
 * Units: lengths mm, masses kg, forces N, times s, angles degrees.
 *
 * Contents: limits; bodies and meshes; landmarks; muscles (curves, via points, groups);
 * ligaments; contact (pairs, probes, regions, solver settings); the activation program and
 * strength; food boluses; external loads; simulation settings; the whole def and its
 * loader; the compiled model. Every element def has a jaw_X_def_default() beside it. */
#ifndef JAWSIM_MODEL_H
#define JAWSIM_MODEL_H

#include "bolus.h"
#include "curve.h"
#include "error.h"
#include "export.h"
#include "mesh.h"
#include "muscle.h"
#include "tmj.h"

JAW_API_BEGIN
#ifdef __cplusplus
extern "C" {
#endif

/* ---- limits ---- */

#define JAW_NAME_LEN 48
#define JAW_PATH_LEN 512
#define JAW_MAX_BODIES 8
#define JAW_MAX_BODY_MESHES 8
#define JAW_MAX_LANDMARKS 48
#define JAW_MAX_MUSCLES 64
#define JAW_MAX_GROUPS 24
#define JAW_MAX_GROUP_MEMBERS 64
#define JAW_MAX_CURVE_POINTS 32
#define JAW_MAX_VIA 8 /* via points of one muscle or ligament */
#define JAW_MAX_LIGAMENTS 32
#define JAW_MAX_CONTACTS 16
#define JAW_MAX_PROBES 16
#define JAW_MAX_REGIONS 32
#define JAW_MAX_PRESSURE_TIMES 16
#define JAW_MAX_CHANNELS 64
#define JAW_MAX_CHANNEL_POINTS 256
#define JAW_MAX_CHANNEL_SEGMENTS 16 /* B-spline segments of one channel */
#define JAW_MAX_CHANNEL_COLUMNS 64  /* data columns of one CSV or EMG file (time excluded) */
#define JAW_MAX_STRENGTH 64         /* strength entries of a model */
#define JAW_MAX_BOLUSES 4
#define JAW_MAX_LOADS 16
#define JAW_MAX_FIBRES_PER_MUSCLE 10000       /* fibres of one muscle (muscles.fibres) */
#define JAW_MAX_STRENGTH_FACTOR 1000.0        /* largest strength factor accepted */
#define JAW_PLAUSIBLE_STRENGTH_FACTOR 5.0     /* strength factors above it are warned about */
#define JAW_DEFAULT_MAX_SUBSTEPS 100000000    /* jaw_sim_settings.max_substeps by default */
#define JAW_SDF_DEFAULT_MAX_NODES 600000000.0 /* jaw_contact_settings.max_grid_nodes by default */
#define JAW_MAX_LOAD_KEYS 32

/* ---- bodies and meshes ---- */

/* One mesh of a body. */
typedef struct jaw_mesh_ref_def {
  char name[JAW_NAME_LEN]; /* unique within the model, e.g. "fossa_left" */
  char path[JAW_PATH_LEN]; /* file path; relative paths are relative to the model file */
  jaw_length_unit unit;    /* unit of the file (default mm) */
  double max_triangles;    /* most triangles the file may declare (0: 5e7) */
  double max_file_mb;      /* largest file, MiB (0: 2048) */
  /* Placement into the model frame (YAML `transform`), applied after the unit conversion:
   * x' = scale * rotation x + translation_mm. Ignored unless has_transform is 1. */
  int has_transform;
  double rotation[9];       /* row-major, orthonormal with determinant +1 */
  double translation_mm[3]; /* mm */
  double scale;             /* uniform, > 0 (1: none) */
  /* The part of the mesh near a point (YAML `crop`): after the placement, only the triangles
   * with a vertex within crop_radius_mm of crop_center_mm (model frame, mm) are kept, e.g. the
   * glenoid fossa of a whole skull mesh. Ignored unless has_crop is 1. */
  int has_crop;
  double crop_center_mm[3]; /* mm */
  double crop_radius_mm;    /* mm, > 0 */
} jaw_mesh_ref_def;

/* Empty name and path, unit mm, the default file limits, no transform (identity). */
jaw_mesh_ref_def jaw_mesh_ref_def_default(void);

typedef enum jaw_body_type {
  JAW_BODY_TYPE_STATIC = 0,
  JAW_BODY_TYPE_DYNAMIC,
  JAW_BODY_TYPE_COUNT
} jaw_body_type;

/* A rigid body. Static bodies are fixed to the world (skull, hyoid anchor). */
typedef struct jaw_body_def {
  char name[JAW_NAME_LEN];
  jaw_body_type type;
  int num_meshes;
  jaw_mesh_ref_def meshes[JAW_MAX_BODY_MESHES];
  /* Mass properties of a dynamic body: either from `mass_mesh` (name of one
   * of its meshes, closed) and `density_kg_mm3`, or given explicitly. */
  char mass_mesh[JAW_NAME_LEN];
  double density_kg_mm3;    /* default 1.1e-6 kg/mm^3 (see README) */
  double mass_kg;           /* > 0: overrides the mesh mass (inertia scaled to match) */
  int has_inertia;          /* 1: use com_mm and inertia_kg_mm2 as given */
  double com_mm[3];         /* centre of mass, model frame, mm */
  double inertia_kg_mm2[3]; /* principal moments about com along model axes, kg mm^2 */
  double linear_damping;    /* Bullet linear damping, 1/s fraction (default 0) */
  double angular_damping;   /* Bullet angular damping (default 0) */
  /* Viscous damping of a dynamic body against the world (the skull takes the reaction): a
   * force -c v at the centre of mass, N s/mm (v in mm/s; 0.02 N s/mm = 20 kg/s), and a torque
   * -c_r w, N mm s/rad (w in rad/s); default 0. On the mandible they are applied with the other
   * forces (so they count in its force balance) and sim create refuses values its substep
   * cannot integrate stably; on the other dynamic bodies they are taken implicitly. */
  double damping_N_s_mm;
  double angular_damping_N_mm_s_rad;
} jaw_body_def;

/* A static body with no meshes; density 1.1e-6 kg/mm^3, mass from the meshes, no damping. */
jaw_body_def jaw_body_def_default(void);

/* ---- landmarks ---- */

/* A named point fixed in a body, model frame at rest, mm. */
typedef struct jaw_landmark_def {
  char name[JAW_NAME_LEN];
  char body[JAW_NAME_LEN];
  double point_mm[3];
} jaw_landmark_def;

/* Empty name and body, point (0, 0, 0). */
jaw_landmark_def jaw_landmark_def_default(void);

/* ---- muscles: curves, via points, groups ---- */

/* A curve of points in a body (given in the model frame at rest, mm). */
typedef struct jaw_curve_def {
  char body[JAW_NAME_LEN];
  jaw_curve_kind kind;
  int num_points; /* >= 1 (one point: every fibre ends there) */
  double points_mm[JAW_MAX_CURVE_POINTS][3];
} jaw_curve_def;

/* A polyline on no body with no points (jaw_model_compile wants at least one). */
jaw_curve_def jaw_curve_def_default(void);

/* A point a muscle's or ligament's path passes through, fixed in a body (model frame at rest,
 * mm). */
typedef struct jaw_via_point_def {
  char body[JAW_NAME_LEN];
  double point_mm[3]; /* model frame at rest, mm */
} jaw_via_point_def;

/* Empty body, point (0, 0, 0). */
jaw_via_point_def jaw_via_point_def_default(void);

/* A muscle: Hill parameters plus origin and insertion curves. */
typedef struct jaw_muscle_def {
  char name[JAW_NAME_LEN];  /* e.g. "left_superficial_masseter" */
  char side[8];             /* "left", "right" or "midline" */
  char group[JAW_NAME_LEN]; /* anatomical group tag, e.g. "masseter" (informative) */
  jaw_hill_params hill;     /* model and parameters (muscle.h) */
  jaw_curve_def origin;     /* usually on the skull */
  jaw_curve_def insertion;  /* usually on the mandible */
  int num_fibres;           /* >= 1 */
  /* Via points, in order from origin to insertion: every fibre runs origin -> via[0] -> ...
   * -> insertion (fibre length = sum of its segments; the tension acts at every point) */
  int num_via; /* 0..JAW_MAX_VIA */
  jaw_via_point_def via[JAW_MAX_VIA];
} jaw_muscle_def;

/* One fibre, PECK Hill defaults (jaw_hill_params_default), polyline curves, side midline.
 * hill.max_force_N is NAN (unset), which jaw_model_compile refuses: a muscle built in code
 * must be given its force, and 0 (paralysed) only on purpose. */
jaw_muscle_def jaw_muscle_def_default(void);

/* A named group of muscles (openers, closers, ...), for activation programs. */
typedef struct jaw_group_def {
  char name[JAW_NAME_LEN];
  int num_members;
  char members[JAW_MAX_GROUP_MEMBERS][JAW_NAME_LEN]; /* muscle or group names */
} jaw_group_def;

/* Empty name, no members. */
jaw_group_def jaw_group_def_default(void);

/* ---- ligaments ----
 * A passive, tension-only spring between a point on one body (usually the
 * skull) and a point on the other (the mandible), straight or through via
 * points fixed in either body. Path length L (mm) is the sum of its
 * segments; with slack length L0 (mm) and stretch e = L - L0:
 *   e <= 0:            tension 0 (slack; no damping either)
 *   0 < e < toe_mm:    elastic k e^2 / (2 toe_mm)  (quadratic toe region)
 *   e >= toe_mm:       elastic k (e - toe_mm / 2)  (linear, slope k)
 * plus damping c dL/dt while taut; the total is clamped at >= 0 (it never
 * pushes). toe_mm = 0 gives a plain linear spring k e. See README. */

/* Anatomical kind (informative; all kinds use the same force law). */
typedef enum jaw_ligament_kind {
  JAW_LIGAMENT_KIND_OTHER = 0,
  JAW_LIGAMENT_KIND_CAPSULAR,
  JAW_LIGAMENT_KIND_TEMPOROMANDIBULAR,
  JAW_LIGAMENT_KIND_STYLOMANDIBULAR,
  JAW_LIGAMENT_KIND_SPHENOMANDIBULAR,
  JAW_LIGAMENT_KIND_POSTERIOR_ATTACHMENT,
  JAW_LIGAMENT_KIND_COUNT
} jaw_ligament_kind;

/* How the slack length is given. */
typedef enum jaw_ligament_slack {
  JAW_LIGAMENT_SLACK_REST_PLUS_MM =
      0,                          /* slack = rest-pose path length + slack_value (mm, may be < 0) */
  JAW_LIGAMENT_SLACK_ABSOLUTE_MM, /* slack = slack_value (mm, > 0) */
  JAW_LIGAMENT_SLACK_REST_STRAIN, /* slack = rest length x (1 + slack_value) (dimensionless, > -1)
                                   */
  JAW_LIGAMENT_SLACK_COUNT
} jaw_ligament_slack;

typedef struct jaw_ligament_def {
  char name[JAW_NAME_LEN]; /* e.g. "left_stylomandibular" */
  char side[8];            /* "left", "right" or "midline" */
  jaw_ligament_kind kind;
  jaw_via_point_def origin;    /* body + point, model frame at rest, mm (usually on the skull) */
  jaw_via_point_def insertion; /* body + point, model frame at rest, mm (usually the mandible) */
  int num_via;                 /* 0..JAW_MAX_VIA path points between origin and insertion */
  jaw_via_point_def via[JAW_MAX_VIA];
  jaw_ligament_slack slack_kind; /* default JAW_LIGAMENT_SLACK_REST_PLUS_MM */
  double slack_value;            /* mm or strain, see slack_kind (default 0: taut from rest on) */
  double stiffness_N_mm;         /* k: slope of the linear region, N/mm (>= 0; default 50) */
  double toe_mm;                 /* stretch where the toe region ends, mm (>= 0; default 0) */
  double damping_N_s_mm;         /* c: while taut, N s/mm (>= 0; default 0.05) */
} jaw_ligament_def;

/* Kind other, slack = rest length, 50 N/mm, no toe, 0.05 N s/mm. */
jaw_ligament_def jaw_ligament_def_default(void);

/* ---- contact ---- */

/* What a contact pair is, for reporting. */
typedef enum jaw_contact_kind {
  JAW_CONTACT_KIND_TMJ_LEFT = 0,
  JAW_CONTACT_KIND_TMJ_RIGHT,
  JAW_CONTACT_KIND_OCCLUSION,
  JAW_CONTACT_KIND_OTHER,
  JAW_CONTACT_KIND_COUNT
} jaw_contact_kind;

/* Contact law of a pair (YAML `law:`). */
typedef enum jaw_contact_law {
  JAW_CONTACT_LAW_RIGID = 0,
  JAW_CONTACT_LAW_FOUNDATION = 1,
  JAW_CONTACT_LAW_EXPONENTIAL = 2,
  JAW_CONTACT_LAW_COUNT
} jaw_contact_law;

/* Mesh-mesh contact between a mesh of the dynamic body and a mesh of a static body. */
typedef struct jaw_contact_def {
  char name[JAW_NAME_LEN];
  jaw_contact_kind kind;
  char moving_mesh[JAW_NAME_LEN]; /* mesh on the dynamic body */
  char fixed_mesh[JAW_NAME_LEN];  /* mesh on a static body */
  /* Optional region of the moving mesh that can touch: within region_radius_mm
   * of landmark `region_landmark` (empty/0: the whole mesh). */
  char region_landmark[JAW_NAME_LEN];
  double region_radius_mm;
  double friction;  /* Coulomb coefficient (default 0: cartilage and enamel are slippery) */
  double margin_mm; /* contacts are created below this gap (default 0.5) */
  /* Contact law under the implicit solver. RIGID: a foundation of contact.rigid_stiffness_N_mm3
   * (stiff enough to act rigid); FOUNDATION: elastic foundation (cartilage-like layer): each patch
   * pushes with stiffness_N_mm3 x its area x its penetration, plus damping_s x that stiffness x the
   * approach speed while in contact. */
  jaw_contact_law law;
  double stiffness_N_mm3; /* FOUNDATION: pressure per penetration, N/mm^2 per mm (> 0) */
  double damping_s;       /* damping / stiffness, s (default 0) */
  /* EXPONENTIAL (the laws of the pig mastication model: condyle 1000 N at 0.25 mm, teeth
   * 2000 N at 0.25 mm):
   * pressure p(d) = exp_force_N / exp_area_mm2 x (e^(s d / D) - 1) / (e^s - 1) with
   * D = exp_depth_mm and s = exp_shape, so a contact of exp_area_mm2 compressed by D
   * carries exp_force_N. damping_s x the pressure slope at D / s gives the damping. */
  double exp_force_N;  /* > 0 */
  double exp_depth_mm; /* > 0 */
  double exp_area_mm2; /* > 0: the contact area the law stands for */
  double exp_shape;    /* > 0 (default 3: the force rises 20-fold over the last 1/3 of D) */
} jaw_contact_def;

/* Kind other, whole moving mesh, frictionless, margin 0.5 mm, law RIGID (exponential shape
 * 3). */
jaw_contact_def jaw_contact_def_default(void);

/* A force probe: the contact force of one pair's patches within radius_mm of
 * a landmark (e.g. the bite force on the first molar), reported separately
 * (the pair's total still includes it). */
typedef struct jaw_force_probe_def {
  char name[JAW_NAME_LEN];
  char pair[JAW_NAME_LEN];     /* contact pair name */
  char landmark[JAW_NAME_LEN]; /* a landmark of the dynamic body */
  double radius_mm;            /* patches whose centre is within this distance, mm */
} jaw_force_probe_def;

/* Empty names; radius_mm 0, which jaw_model_compile refuses: a probe needs a radius (> 0). */
jaw_force_probe_def jaw_force_probe_def_default(void);

/* A contact region: the patches of pair `pair` nearest to landmark `landmark` (contact.regions). */
typedef struct jaw_region_def {
  char name[JAW_NAME_LEN];     /* e.g. an FDI tooth number "36" */
  char pair[JAW_NAME_LEN];     /* contact pair name */
  char landmark[JAW_NAME_LEN]; /* a landmark of the dynamic body: the region's seed */
} jaw_region_def;

/* Empty name, pair and landmark. */
jaw_region_def jaw_region_def_default(void);

/* Contact solver (YAML contact.solver): IMPLICIT, every pair an elastic foundation solved by
 * backward Euler with the body (exact, any stiffness); BULLET, Bullet's sequential-impulse
 * solver with speculative rigid contacts (the law of each pair is ignored). */
typedef enum jaw_contact_solver {
  JAW_CONTACT_SOLVER_IMPLICIT = 0,
  JAW_CONTACT_SOLVER_BULLET = 1,
  JAW_CONTACT_SOLVER_COUNT
} jaw_contact_solver;

/* Global contact solver settings. */
typedef struct jaw_contact_settings {
  double grid_cell_mm;          /* signed-distance grid cell of the fixed meshes (default 0.25) */
  double max_penetration_mm;    /* deeper penetration stops the run (default 2.0) */
  int solver_iterations;        /* Bullet solver iterations (default 50) */
  double erp;                   /* error reduction parameter (default 0.2) */
  jaw_contact_solver solver;    /* IMPLICIT (default) or BULLET (rigid, sequential impulses) */
  double rigid_stiffness_N_mm3; /* foundation stiffness of RIGID pairs, N/mm^3 (default 2000) */
  /* Contact sample points of the moving meshes are thinned to one per cube of this edge, mm
   * (the vertex nearest its centre, carrying its cube's area; default 0.35; 0 = every
   * vertex), so detection cost stops growing with mesh resolution beyond it. */
  double sample_spacing_mm;
  /* Most nodes of one fixed mesh's distance grid (default JAW_SDF_DEFAULT_MAX_NODES, 6e8: some
   * 8 GB while it builds); a finer grid is refused at compile, naming the keys to change */
  double max_grid_nodes;
  /* jaw_run writes a pressure map of every pair (PLY) and the loaded contact points
   * (contact_points.csv) at the first output step at or after each of these times, s */
  int num_pressure_times;
  double pressure_times_s[JAW_MAX_PRESSURE_TIMES];
} jaw_contact_settings;

/* 0.25 mm grid, 2 mm penetration stop, 50 Bullet iterations, ERP 0.2, the implicit solver,
 * rigid stiffness 2000 N/mm^3, sample spacing 0.35 mm, no pressure maps. */
jaw_contact_settings jaw_contact_settings_default(void);

/* ---- the activation program and strength ---- */

/* An activation channel: a time function that adds excitation to its target. */
typedef enum jaw_channel_kind {
  JAW_CHANNEL_KIND_KEYFRAMES = 0,
  JAW_CHANNEL_KIND_BSPLINE,
  JAW_CHANNEL_KIND_CATMULL_ROM, /* (time s, excitation) points, interpolated through them */
  JAW_CHANNEL_KIND_CSV,         /* excitation time series from a CSV file, one column per target */
  JAW_CHANNEL_KIND_EMG,         /* raw EMG from a CSV file -> envelope -> excitation */
  JAW_CHANNEL_KIND_COUNT
} jaw_channel_kind;

/* One segment of a joined B-spline channel: a clamped uniform B-spline of
 * control values points[first_point .. first_point + num_points)[1] over
 * [start_s, end_s]. */
typedef struct jaw_bspline_segment_def {
  int degree;      /* >= 1 */
  double start_s;  /* s, >= the previous segment's end_s */
  double end_s;    /* s, > start_s */
  int first_point; /* index into the channel's points[] */
  int num_points;  /* control values, > degree */
} jaw_bspline_segment_def;

/* Degree 3, no window, no points. */
jaw_bspline_segment_def jaw_bspline_segment_def_default(void);

/* Reference of excitation 1 for EMG channels. */
typedef enum jaw_emg_normalise {
  JAW_EMG_NORMALISE_COLUMN_MAX = 0, /* the maximum of each column's filtered envelope */
  JAW_EMG_NORMALISE_MVC, /* the envelope value at maximal voluntary contraction, per column */
  JAW_EMG_NORMALISE_COUNT
} jaw_emg_normalise;

/* MVC envelope value of one EMG column (same units as the raw EMG). */
typedef struct jaw_emg_mvc_def {
  char target[JAW_NAME_LEN]; /* column name: a muscle or group */
  double value;              /* > 0 */
} jaw_emg_mvc_def;

/* Empty target; value 0, which jaw_model_compile refuses: an MVC value must be given (> 0). */
jaw_emg_mvc_def jaw_emg_mvc_def_default(void);

/* One channel of the activation program (YAML `program:` entry). */
typedef struct jaw_channel_def {
  char target[JAW_NAME_LEN]; /* muscle or group name */
  jaw_channel_kind kind;
  int num_points;
  /* KEYFRAMES: (time s, excitation 0..1) pairs, strictly increasing times,
   * piecewise-linear, held constant outside. BSPLINE: control values in
   * points[i][1] (points[i][0] unused), uniform clamped knots over
   * [start_s, end_s], value 0 outside. */
  double points[JAW_MAX_CHANNEL_POINTS][2];
  int degree;      /* B-spline degree (default 3) */
  double start_s;  /* B-spline start time */
  double end_s;    /* B-spline end time */
  int repeat;      /* number of repetitions (default 1) */
  double period_s; /* repetition period (default: end_s - start_s or last key time) */
  /* CATMULL_ROM: (time s, excitation) in points[] like KEYFRAMES, strictly
   * increasing times, interpolated through the points (C1), held outside.
   * CSV / EMG: `target` is unused; the file's columns name the targets (muscles
   * or groups); the series is read at compile time and linearly interpolated
   * at each substep, held at its first/last sample outside its time range. */
  int num_segments; /* BSPLINE: 0 = one segment (degree, start_s, end_s, points
                       above); >= 1: segments[] evaluated back to back, each
                       segment's values in points[], start_s/end_s the whole span */
  jaw_bspline_segment_def segments[JAW_MAX_CHANNEL_SEGMENTS];
  char file[JAW_PATH_LEN];        /* CSV, EMG: data file; relative: to the def's base_dir */
  char time_column[JAW_NAME_LEN]; /* CSV, EMG: header of the time column, s ("" = "time_s") */
  double cutoff_hz;               /* EMG: envelope low-pass cutoff, Hz (0 = 6 Hz) */
  jaw_emg_normalise normalise;    /* EMG: reference of excitation 1 (default column max) */
  int num_mvc;                    /* EMG with JAW_EMG_NORMALISE_MVC: one entry per data column */
  jaw_emg_mvc_def mvc[JAW_MAX_CHANNEL_COLUMNS];
} jaw_channel_def;

/* An empty keyframe channel (no target, no points), B-spline degree 3, one repetition. */
jaw_channel_def jaw_channel_def_default(void);

/* A strength factor of a muscle or group (personalisation). */
typedef struct jaw_strength_def {
  char target[JAW_NAME_LEN]; /* muscle or group name */
  double factor;             /* multiplies max_force_N; >= 0 (0 = paralysed) */
} jaw_strength_def;

/* Empty target, factor 1 (strength unchanged; 0 would paralyse the target). */
jaw_strength_def jaw_strength_def_default(void);

/* ---- food boluses ----
 * A food bolus between the teeth at a bite point (a landmark of the dynamic
 * body, e.g. first_molar_right). Its force acts on the mandible at the bite
 * point along `direction` (opposing closing), with the equal and opposite
 * reaction on the skull. The gap of a bolus is the bite point's distance
 * from its rest (intercuspal) position measured against the direction at
 * rest (it points the way the jaw opens): gap_mm = direction . (p - p_rest),
 * > 0 when the jaw is open.
 * Three models (README "Food bolus" gives the laws):
 *   CONSTANT (UBC jaw thesis): force_N (75 N) while on. Armed once the bite
 *     point is further than onset_mm (3 mm, Euclidean distance from its
 *     rest position); on when it comes back within onset_mm (closing);
 *     off when it is pushed back out beyond onset_mm + release_mm (still
 *     armed), or when opening starts after the teeth came through the bolus
 *     (closest approach within release_mm of the rest position, then
 *     release_mm of opening), then disarmed until the bite point is again
 *     beyond onset_mm.
 *   SOFT_EDGE (pig mastication model): thickness_mm (3 mm) thick; compression c =
 *     thickness_mm - gap_mm; force rises as the ADAMS STEP cubic from 0 at
 *     c = 0 to max_force_N (60 N) at c = edge_mm (1.5 mm) and stays there.
 *     Switching as CONSTANT on the gap with zone thickness_mm (off as soon
 *     as the gap reaches thickness_mm): a fresh bolus once the gap opened
 *     beyond thickness_mm, spent (no rebound) when opening starts after
 *     full compression.
 *   COLLAPSING (Jehn 2021, ArtiSynth FoodBolus): diameter_mm, resistance_N;
 *     linear spring stiffness_N_mm (0: resistance_N / diameter_mm, as in
 *     ArtiSynth) on c = diameter_mm - gap_mm, plus damping_N_s_mm times the
 *     closing speed while closing. It collapses when the spring force reaches
 *     resistance_N (then only a residual_mm layer resists) and a fresh bolus
 *     is placed when the gap opens beyond diameter_mm. */

/* Which body carries the force direction. */
typedef enum jaw_bolus_frame {
  JAW_BOLUS_FRAME_AUTO = 0, /* CONSTANT: mandible (as the UBC jaw thesis); others: skull */
  JAW_BOLUS_FRAME_MANDIBLE, /* direction turns with the mandible */
  JAW_BOLUS_FRAME_SKULL,    /* direction fixed in the world */
  JAW_BOLUS_FRAME_COUNT
} jaw_bolus_frame;

typedef struct jaw_bolus_def {
  char name[JAW_NAME_LEN];
  jaw_bolus_kind kind;
  char bite_point[JAW_NAME_LEN]; /* landmark of the dynamic body */
  /* Direction of the force on the mandible (model frame at rest, unit after
   * normalising): `direction` when has_direction; else perpendicular to the
   * molar line bite_point -> molar_line (a landmark of the dynamic body), in
   * the plane of that line and the model z axis, pointing to -z; else -z. */
  char molar_line[JAW_NAME_LEN];
  int has_direction;
  double direction[3];
  jaw_bolus_frame frame;
  /* CONSTANT */
  double force_N;    /* N, >= 0 (default 75, UBC jaw thesis) */
  double onset_mm;   /* mm, > 0 (default 3, UBC jaw thesis) */
  double release_mm; /* mm, > 0 (default 0.5; also SOFT_EDGE) */
  /* SOFT_EDGE */
  double thickness_mm; /* mm, > 0 (default 3, pig mastication model) */
  double edge_mm;      /* mm, > 0 and <= thickness_mm (default 1.5, pig mastication model) */
  double max_force_N;  /* N, >= 0 (default 60, pig mastication model) */
  /* COLLAPSING */
  double diameter_mm;    /* mm, > 0 (default 10, ArtiSynth JawDemo) */
  double resistance_N;   /* N, > 0 (default 35, ArtiSynth JawDemo) */
  double stiffness_N_mm; /* N/mm, >= 0 (default 0: resistance_N / diameter_mm) */
  double damping_N_s_mm; /* N s/mm, >= 0 (default 0.01, ArtiSynth JawDemo) */
  double residual_mm;    /* mm, in [0, diameter_mm) (default 0: nothing left) */
} jaw_bolus_def;

/* A constant bolus of the UBC jaw thesis (75 N, onset 3 mm, release 0.5 mm) with every other
 * model's parameters at their defaults; set name, bite_point and kind. */
jaw_bolus_def jaw_bolus_def_default(void);

/* ---- external loads ----
 * A force on the mandible (the dynamic body) from outside the model's muscles:
 * a bite-force device, a clamp, a test load. It acts at `point_mm`, a point
 * fixed in the mandible (model frame at rest, mm; it moves with the body),
 * with the world-frame vector force_N (N; its direction does not turn with
 * the body) times a scale over time; the equal and opposite force goes to the
 * skull and is recorded in jaw_sim_state.skull_reaction_N, as for muscles. */
typedef struct jaw_load_def {
  char name[JAW_NAME_LEN];
  double point_mm[3]; /* application point on the mandible, model frame at rest, mm */
  double force_N[3];  /* force on the mandible at scale 1, world frame, N */
  /* Scale of force_N over time: (time s, scale) keyframes, times >= 0 and
   * strictly increasing, any finite scale; piecewise linear, held at the
   * first/last scale outside. num_keys = 0: constant scale 1. */
  int num_keys;
  double keys[JAW_MAX_LOAD_KEYS][2];
} jaw_load_def;

/* Empty name, force (0, 0, 0) at (0, 0, 0), constant scale 1. */
jaw_load_def jaw_load_def_default(void);

/* ---- simulation settings ---- */

/* Simulation settings. */
typedef struct jaw_sim_settings {
  double step_s;           /* output sample interval (default 0.001) */
  int substeps;            /* physics substeps per step (default 2) */
  double duration_s;       /* simulated time (default 1) */
  double gravity_mm_s2[3]; /* default (0, 0, -9810) */
  double max_speed_mm_s;   /* runaway guard: faster stops the run (default 5000) */
  /* most substeps a run may take (duration_s / step_s x substeps; default 100,000,000): a
   * larger run is refused at validation, naming the keys */
  int max_substeps;
} jaw_sim_settings;

/* 1 ms output steps, 2 substeps, 1 s, gravity (0, 0, -9810) mm/s^2, runaway guard 5000 mm/s,
 * at most 100,000,000 substeps. */
jaw_sim_settings jaw_sim_settings_default(void);

/* ---- the whole description ---- */

/* The whole description (several hundred kilobytes). It has no jaw_model_def_default(), which
 * would return it by value on the stack: fill one in place with jaw_model_def_init(), or get a
 * filled one on the heap from jaw_model_def_create(), then set fields. */
typedef struct jaw_model_def {
  char name[JAW_NAME_LEN];
  char source_file[JAW_PATH_LEN]; /* model file this came from ("" if built in code) */
  char base_dir[JAW_PATH_LEN];    /* relative mesh paths resolve against this ("" = cwd) */
  int num_bodies;
  jaw_body_def bodies[JAW_MAX_BODIES];
  int num_landmarks;
  jaw_landmark_def landmarks[JAW_MAX_LANDMARKS];
  int num_muscles;
  jaw_muscle_def muscles[JAW_MAX_MUSCLES];
  int num_groups;
  jaw_group_def groups[JAW_MAX_GROUPS];
  int num_contacts;
  jaw_contact_def contacts[JAW_MAX_CONTACTS];
  jaw_contact_settings contact;
  int num_probes;
  jaw_force_probe_def probes[JAW_MAX_PROBES];
  /* Muscle attachment points further than attachment_tolerance_mm (mm; 0 =
   * 2 mm) from their body's surface are warned about; with snap_attachments
   * = 1 they are first projected onto the nearest surface point. Points
   * outside every mesh box of their body (anatomy not modelled there) are
   * left alone. */
  int snap_attachments;
  double attachment_tolerance_mm;
  /* Longest snap, mm (0 = 5 mm): a point further from its body's surface, or nearer the
   * surface of another body than its own, is not moved, with a warning naming the muscle
   * (a point copied from another anatomy may lie by the wrong bone). */
  double attachment_max_snap_mm;
  int num_channels;
  jaw_channel_def channels[JAW_MAX_CHANNELS];
  jaw_sim_settings sim;
  /* Personalised strength: each entry multiplies max_force_N of its target (a muscle, or every
   * member of a group) by factor (>= 0; 0 = paralysed); a muscle named by
   * several entries gets the product. Applied by jaw_model_compile, which
   * sets strength_applied in the compiled model's def (its max_force_N
   * already include the factors, so compiling that def again does not
   * apply them twice). */
  int num_strength;
  jaw_strength_def strength[JAW_MAX_STRENGTH];
  int strength_applied; /* 0 in a def to be compiled */
  /* Contact regions (per-tooth forces): each patch of a region's contact pair belongs to the region
   * whose seed landmark is nearest its centre (at rest), if that is within region_max_distance_mm;
   * the force of a region is the sum over its patches (e.g. one region per tooth of the lower
   * arch). */
  int num_regions;
  jaw_region_def regions[JAW_MAX_REGIONS];
  double region_max_distance_mm; /* mm (default 12) */
  /* Ligaments (see jaw_ligament_def). */
  int num_ligaments;
  jaw_ligament_def ligaments[JAW_MAX_LIGAMENTS];
  /* Food boluses (see jaw_bolus_def). */
  int num_boluses; /* 0..JAW_MAX_BOLUSES */
  jaw_bolus_def boluses[JAW_MAX_BOLUSES];
  /* Condylar guidance: how each temporomandibular joint is modelled (jawsim/tmj.h): tmj[0] the
   * left joint, tmj[1] the right. Default: mesh contact with the fossa
   * meshes as loaded (jaw_tmj_def_default). */
  jaw_tmj_def tmj[2];
  /* External loads on the mandible (see jaw_load_def). */
  int num_loads; /* 0..JAW_MAX_LOADS */
  jaw_load_def loads[JAW_MAX_LOADS];
} jaw_model_def;

/* ---- landmark files ----
 * Named points digitised on a patient's meshes, read from a 3D Slicer markups file
 * (`.mrk.json`, or the older `.fcsv`) or a plain CSV (`.csv`: a header naming `name`, `x`,
 * `y` and `z`, one point per row). Slicer writes its points in LPS (its default since 4.11)
 * or RAS, the file says which; the points come back in the frame asked for (the frame of
 * the meshes they were digitised on), mm. Labels must be jawsim names (letters, digits, _ -
 * .), unique in the file. */

/* Anatomical frames of scanner coordinates: LPS (x to the patient's left, y posterior, z
 * superior: DICOM, Slicer's files) or RAS (x right, y anterior, z superior). */
typedef enum jaw_point_frame {
  JAW_POINT_FRAME_LPS = 0,
  JAW_POINT_FRAME_RAS,
  JAW_POINT_FRAME_COUNT
} jaw_point_frame;

typedef struct jaw_landmark_point {
  char name[JAW_NAME_LEN];
  double point_mm[3]; /* in the frame asked for, mm */
  int line;           /* 1-based line of the point in its file (JSON: of its label) */
} jaw_landmark_point;

typedef struct jaw_landmark_set {
  int count; /* 0..JAW_MAX_LANDMARKS */
  jaw_landmark_point points[JAW_MAX_LANDMARKS];
} jaw_landmark_set;

/* How to read a landmark file. */
typedef struct jaw_landmark_read_def {
  jaw_length_unit unit;  /* plain CSV only: the unit of its numbers (default mm) */
  jaw_point_frame frame; /* the frame the points are returned in (default LPS) */
} jaw_landmark_read_def;

/* Unit mm, frame LPS. */
jaw_landmark_read_def jaw_landmark_read_def_default(void);

/* Read the landmark file `path` (format from its extension) into *out. Points Slicer marks
 * as not placed (positionStatus "undefined" or "missing") are left out with a warning.
 * Errors name the file and the line and column (JSON syntax, a bad number, a short row) or
 * the key (markups[m].controlPoints[p].position): JAW_STATUS_ERR_IO (not a regular file,
 * unreadable, larger than 16 MiB), JAW_STATUS_ERR_FORMAT (syntax, unknown coordinate system
 * or unit, more than JAW_MAX_LANDMARKS points), JAW_STATUS_ERR_INVALID (a label that is no
 * name, or repeated). */
jaw_status jaw_landmark_file_read(const char *path, const jaw_landmark_read_def *def,
                                  jaw_landmark_set *out, jaw_warnings *warnings, jaw_error *err);

/* The anatomical landmarks jawsim knows by name: their body in a jaw model and what point
 * they are. A model's `landmark_files` give each point of this set its body without being
 * told; `required` marks the points that fix the model frame of a patient's anatomy (the
 * condylar midpoint, the direction to the lower incisal point, the occlusal plane through
 * the first molars). */
typedef struct jaw_anatomical_landmark {
  const char *name;    /* e.g. "condyle_left" */
  const char *body;    /* "mandible", "skull" or "hyoid" */
  int required;        /* 1: needed to place a patient's anatomy in the model frame */
  const char *meaning; /* which point, in words */
} jaw_anatomical_landmark;

/* The whole set (*count entries, in a fixed order). */
const jaw_anatomical_landmark *jaw_anatomical_landmarks(int *count);
/* The entry named `name`, or NULL. */
const jaw_anatomical_landmark *jaw_anatomical_landmark_find(const char *name);

/* Fill a def with the defaults of an empty model (no elements, default settings). */
void jaw_model_def_init(jaw_model_def *def);
/* A heap-allocated def filled as jaw_model_def_init does (the struct is large: keep it off the
 * stack); free it with jaw_model_def_destroy. JAW_STATUS_ERR_NOMEM. */
jaw_status jaw_model_def_create(jaw_model_def **out, jaw_error *err);
/* Free a def of jaw_model_def_create; NULL is ignored. */
void jaw_model_def_destroy(jaw_model_def *def);

/* Parse a YAML model file into a def. Every problem found is reported: the
 * first in `err` (file, line, column, key), all of them in `problems` (may be
 * NULL) as "file:line:col: message". Unknown keys are errors that list the
 * keys allowed there. */
jaw_status jaw_model_def_load(const char *path, jaw_model_def *def, jaw_warnings *problems,
                              jaw_error *err);

/* Write `def` as a model file at `path` (atomically: the file appears whole or not at all)
 * that jaw_model_def_load reads back into the same def: every number with the fewest
 * digits that read back to the same double (lengths mm, as in the def), every file the def
 * names (meshes, CSV and EMG inputs) relative to the written file's directory when it
 * exists, else absolute. A compiled model's def (strength already applied) is written
 * without its `strength`. JAW_STATUS_ERR_INVALID for NULL arguments, JAW_STATUS_ERR_IO
 * naming the file when it cannot be written. */
jaw_status jaw_model_def_write(const jaw_model_def *def, const char *path, jaw_error *err);

/* ---- the compiled model ---- */

/* A fibre of a muscle: its end points in their bodies' rest frames. */
typedef struct jaw_fibre {
  int origin_body, insertion_body; /* body indices */
  double origin_mm[3];             /* model frame at rest */
  double insertion_mm[3];          /* model frame at rest */
  double rest_length_mm;           /* length in the rest pose */
  double force_share;              /* fraction of the muscle's force (sums to 1) */
} jaw_fibre;

/* A body as compiled. */
typedef struct jaw_model_body {
  jaw_body_def def;
  int mesh_index[JAW_MAX_BODY_MESHES]; /* into jaw_model.meshes */
  jaw_mass_props mass;                 /* dynamic bodies: used mass properties */
} jaw_model_body;

/* A mesh as loaded, in the model frame at rest. */
typedef struct jaw_model_mesh {
  char name[JAW_NAME_LEN];
  int body;       /* owning body index */
  jaw_mesh *mesh; /* model frame at rest, mm */
  jaw_mesh_report report;
} jaw_model_mesh;

/* A ligament as compiled (its points stay in its def). */
typedef struct jaw_ligament {
  int origin_body, insertion_body; /* body indices */
  int via_body[JAW_MAX_VIA];       /* body index of each via point */
  double rest_length_mm;           /* path length in the rest pose (model frame), mm */
  double slack_length_mm;          /* resolved slack length L0, mm (> 0) */
} jaw_ligament;

/* Principal frame of the dynamic body, the frame the engine integrates: a point x of the
 * model frame at rest has body coordinates R^T (x - com_mm). */
typedef struct jaw_body_frame {
  double R[9];              /* principal axes as columns, row-major, dimensionless */
  double com_mm[3];         /* centre of mass, model frame at rest, mm */
  double moments_kg_mm2[3]; /* principal moments of inertia, ascending, kg mm^2 (> 0) */
  double mass_kg;           /* mass, kg (> 0) */
} jaw_body_frame;

/* The immutable compiled model. Read its fields; do not modify them. */
typedef struct jaw_model {
  jaw_model_def def; /* the description it was compiled from */
  int num_bodies;
  jaw_model_body bodies[JAW_MAX_BODIES];
  /* The dynamic bodies. The first is the mandible: the body of the landmark incisal_point,
   * or without one the first dynamic body; contact pairs, loads, boluses and the incisal and
   * condyle landmarks move with it. The others (e.g. a hyoid) follow in file order, moved by
   * muscles and ligaments only. */
  int dynamic_body;                      /* body index of the mandible */
  jaw_body_frame frame;                  /* principal frame of the mandible (frames[0]) */
  int num_dynamic;                       /* dynamic bodies, >= 1 */
  int dynamic[JAW_MAX_BODIES];           /* their body indices; dynamic[0] = dynamic_body */
  jaw_body_frame frames[JAW_MAX_BODIES]; /* the principal frame of each */
  int dynamic_slot[JAW_MAX_BODIES];      /* per body: its place in `dynamic`, or -1: static */
  int num_meshes;
  jaw_model_mesh meshes[JAW_MAX_BODIES * JAW_MAX_BODY_MESHES];
  int num_fibres;
  jaw_fibre *fibres;                    /* all fibres, muscle by muscle */
  int fibre_start[JAW_MAX_MUSCLES + 1]; /* fibres of muscle m: [fibre_start[m], fibre_start[m+1]) */
  int landmark_incisal, landmark_condyle_left, landmark_condyle_right; /* indices or -1 */
  /* index of `upper_incisal_point` when it is on a static body (the fixed end of the
   * inter-incisal opening), else -1 */
  int landmark_upper_incisal;
  /* Group membership resolved to muscles: group_muscles[g][m] = 1 if member. */
  unsigned char group_muscles[JAW_MAX_GROUPS][JAW_MAX_MUSCLES];
  jaw_warnings warnings; /* from loading and compiling */
  /* Contact geometry (distance grids of fixed meshes, sample patches of
   * moving meshes), built once at compile time and shared by simulations. */
  const struct jaw_contact_data *contact_data;
  /* Muscle, ligament and load geometry in the bodies' frames, scaled fibre parameters and
   * the compiled activation program, derived once for every simulation (private). */
  const struct jaw_model_dynamics *dynamics;
  /* CSV / EMG input series of the program, read and processed at compile time (private;
   * NULL when there are none). */
  struct jaw_inputs *inputs;
  /* Ligaments resolved at compile time, one per def ligament. */
  jaw_ligament ligaments[JAW_MAX_LIGAMENTS];
  /* jaw_model_compile_shared: the model whose meshes (shares_meshes) and contact data
   * (shares_contact) this one borrows instead of owning copies; NULL otherwise */
  const struct jaw_model *shared_from;
  int shares_meshes, shares_contact;
  /* What loading the meshes and building the contact data warned (also in `warnings`), kept
   * for the models that borrow them (private). */
  struct jaw_model_geometry *geometry;
} jaw_model;

/* Compile a def: load meshes, compute mass properties, fibres, groups; check
 * every reference. */
jaw_status jaw_model_compile(const jaw_model_def *def, jaw_model **out, jaw_error *err);
/* jaw_model_compile, borrowing from `base` what would come out the same: its meshes when
 * `def`'s bodies have base's names and mesh references (mass and damping may differ) and its
 * base directory, and its contact data (distance grids, sample
 * patches, regions) when, besides, the contact pairs and settings, probes, regions, landmarks,
 * TMJ models and the dynamic bodies' principal frames are base's. So many models that differ
 * from one in their muscles, ligaments, program, strength, boluses, loads or simulation
 * settings (a sweep, an optimisation) compile in a fraction of the time and share the memory
 * of the geometry; anything else is loaded and built as by jaw_model_compile, and the model
 * is the same either way (its simulations give the same bits). `base` NULL: jaw_model_compile.
 * `base` must outlive the model; both stay read-only, so one base serves many threads. */
jaw_status jaw_model_compile_shared(const jaw_model_def *def, const jaw_model *base,
                                    jaw_model **out, jaw_error *err);
/* Load + compile a YAML model file. */
jaw_status jaw_model_load(const char *path, jaw_model **out, jaw_error *err);
/* Free a compiled model and its meshes; NULL is ignored. */
void jaw_model_destroy(jaw_model *m);

/* Lookups by name: the index in the compiled model (jaw_model_find_mesh: into
 * jaw_model.meshes; the others: into the def's arrays), or -1 when there is none. */
int jaw_model_find_body(const jaw_model *m, const char *name);
int jaw_model_find_mesh(const jaw_model *m, const char *name);
int jaw_model_find_muscle(const jaw_model *m, const char *name);
int jaw_model_find_landmark(const jaw_model *m, const char *name);
int jaw_model_find_group(const jaw_model *m, const char *name);
int jaw_model_find_ligament(const jaw_model *m, const char *name);

#ifdef __cplusplus
}
#endif
JAW_API_END
#endif
