/* Contact on the real CT meshes of ../shared/real/artisynth-dynjaw (optional
 * development data, referenced in place and never copied into the project):
 * (a) loading and the distance-grid sign of the open maxilla, (b) the lower
 * dentition pressed into the upper one by a 500 N load and by closer-like
 * loads of full closer strength, each under the implicit contact solver
 * (default) and under Bullet's, (c) the TMJ. Model files (and the condylar
 * stops of case b) are written at run time into a temporary directory. Every
 * case skips, with a printed line, when the meshes are absent;
 * JAW_REAL_MESH_DIR overrides where they are looked for.
 *
 * What the meshes hold (measured here, printed by cases a and c): jaw.obj is
 * a mandible with its lower dentition whose rami are cut flat at z = 50-52 mm
 * (no condyles, no coronoid processes); cranium.obj is a coarse calvarium
 * whose open base lies about 40 mm above the cut; maxilla.obj is open (the
 * bone sheets) while its 16 crowns are closed and outward. With no condyle
 * and no glenoid fossa, case (c) skips with those numbers, and the full clench
 * of case (b) bears the ramus ends on flat condylar stops. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <time.h>

#include <cmocka.h>

#include "collide_util.h"
#include "jawsim/jawsim.h"
#include "mesh/sdf.h"
#include "model/contact_data.h"
#include "sim_util.h"

/* The mandible's mass properties: 0.15 kg (the brief: 0.1-0.2 kg) with the
 * centre and principal moments of jaw.obj by the divergence theorem (volume
 * 50,023 mm^3; the mesh is almost closed, so the loader refuses it as a mass
 * mesh); the small y-z product of inertia (-17 kg mm^2) is dropped. */
#define MANDIBLE_MASS "{mass_kg: 0.15, com_mm: [0, -9.9, 26.3], inertia_kg_mm2: [74, 141, 179]}"
#define MANDIBLE_KG 0.15

/* Both contact solvers; the sanitizer build runs the default (implicit) one only: Bullet's
 * runs on these meshes take most of the time there, and the Release build checks them. The
 * sanitizer build leaves the full clench to the Release build too: its model's compile (the
 * maxilla's distance grid again) is most of the file's time there, and the 500 N case runs
 * the same code on the same meshes. */
#ifdef JAW_TEST_SANITIZED
#define LAST_SOLVER JAW_CONTACT_SOLVER_IMPLICIT
#else
#define LAST_SOLVER JAW_CONTACT_SOLVER_BULLET
#endif

static struct {
  int have;                  /* the meshes are there */
  char dir[600];             /* where they are */
  char tmp[64];              /* temporary directory of this run */
  jaw_model *teeth;          /* maxilla + jaw + the 500 N press (cases a, b) */
  int have_pose;             /* pose below is set (case b, 500 N) */
  double R[9], t[3];         /* rest pose of the mandible under the 500 N press: x' = R x + t */
  jaw_collide_mesh *cj, *cm; /* FCL hierarchies of jaw.obj and maxilla.obj (built once) */
} g;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double norm3(const double *v) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* Skip (with a printed reason) when the meshes are absent. */
#define REQUIRE_MESHES()                                                                           \
  do {                                                                                             \
    if (!g.have) {                                                                                 \
      print_message("SKIPPED: real CT meshes not found in %s (optional development data; "         \
                    "JAW_REAL_MESH_DIR overrides the place)\n",                                    \
                    g.dir);                                                                        \
      skip();                                                                                      \
    }                                                                                              \
  } while (0)

/* Write `text` to tmp/name. */
static void write_text(const char *name, const char *text) {
  char p[700];
  snprintf(p, sizeof(p), "%s/%s", g.tmp, name);
  FILE *f = fopen(p, "w");
  assert_non_null(f);
  fputs(text, f);
  assert_int_equal(fclose(f), 0);
}

/* Load and compile tmp/name. */
static jaw_model *compile(const char *name) {
  char p[700];
  snprintf(p, sizeof(p), "%s/%s", g.tmp, name);
  jaw_model *m = NULL;
  jaw_error err;
  jaw_error_clear(&err);
  double t0 = now_s();
  jaw_status st = jaw_model_load(p, &m, &err);
  if (st != JAW_STATUS_OK)
    print_error("%s:%d:%d: %s (key %s)\n", err.file, err.line, err.column, err.message, err.key);
  assert_int_equal(st, JAW_STATUS_OK);
  print_message("%s: compiled in %.1f s, %d warnings\n", name, now_s() - t0, m->warnings.count);
  return m;
}

/* Load one mesh of the corpus through assimp. */
static jaw_mesh *load_mesh(const char *file, jaw_mesh_report *r, jaw_warnings *w) {
  char p[700];
  snprintf(p, sizeof(p), "%s/%s", g.dir, file);
  return test_load_mesh(p, r, w);
}

/* FCL hierarchy of one mesh of the corpus. */
static jaw_collide_mesh *collide_mesh(const char *file) {
  char p[700];
  snprintf(p, sizeof(p), "%s/%s", g.dir, file);
  return test_collide_mesh(p);
}

/* Does any warning contain `what`? */
static int warned(const jaw_warnings *w, const char *what) {
  for (int i = 0; i < w->count; ++i)
    if (strstr(w->msg[i], what)) return 1;
  return 0;
}

/* The teeth model: maxilla (static) and jaw (dynamic), occlusion restricted to
 * the dentition, and a 500 N load pressing the mandible up at the centre of
 * the dental arch, ramped from 5 N at t = 0 to 500 N at 0.3 s. */
static const char *teeth_model =
    "name: real_teeth\n"
    "bodies:\n"
    "  - {name: skull, type: static, meshes: [{name: maxilla, file: %s/maxilla.obj}]}\n"
    "  - {name: mandible, type: dynamic, meshes: [{name: jaw, file: %s/jaw.obj}],\n"
    "     mass: " MANDIBLE_MASS "}\n"
    "landmarks:\n"
    "  dentition: {body: mandible, point_mm: [0, -12, 40]}\n"
    "contact:\n"
    "  pairs:\n"
    "    - {name: occlusion, kind: occlusion, moving: jaw, fixed: maxilla,\n"
    "       region: {landmark: dentition, radius_mm: 40}, margin_mm: 0.25}\n"
    "loads:\n"
    "  - {name: press, point_mm: [0, -9.9, 40], force_N: [0, 0, 500],\n"
    "     keyframes: [[0, 0.0032], [0.15, 0.0032], [0.45, 1]]}\n"
    "simulation: {step_s: 0.001, substeps: 2, duration_s: 0.75}\n";

static int setup(void **state) {
  (void)state;
  const char *env = getenv("JAW_REAL_MESH_DIR");
  if (env && *env)
    snprintf(g.dir, sizeof(g.dir), "%s", env);
  else
    snprintf(g.dir, sizeof(g.dir), "%s/real/artisynth-dynjaw", JAW_SHARED_DIR);
  const char *files[] = {"jaw.obj", "maxilla.obj", "cranium.obj"};
  g.have = 1;
  for (int i = 0; i < 3; ++i) {
    char p[700];
    snprintf(p, sizeof(p), "%s/%s", g.dir, files[i]);
    if (!file_exists(p)) g.have = 0;
  }
  if (!g.have) {
    printf("test_sim_real: real CT meshes not found in %s: every case is skipped\n", g.dir);
    return 0;
  }
  snprintf(g.tmp, sizeof(g.tmp), "/tmp/jawsim-real-XXXXXX");
  if (!mkdtemp(g.tmp)) return -1;
  char text[4096];
  snprintf(text, sizeof(text), teeth_model, g.dir, g.dir);
  write_text("teeth.yaml", text);
  return 0;
}

static int teardown(void **state) {
  (void)state;
  jaw_model_destroy(g.teeth);
  jaw_collide_mesh_destroy(g.cj);
  jaw_collide_mesh_destroy(g.cm);
  if (g.tmp[0]) rm_rf(g.tmp);
  return 0;
}

/* The teeth model, compiled once for cases (a) and (b). */
static jaw_model *teeth(void) {
  if (!g.teeth) g.teeth = compile("teeth.yaml");
  return g.teeth;
}

/* ---- (a) loading and the grid sign ------------------------------------ */

/* The three meshes load through assimp with warnings that say what is wrong;
 * the occlusion grid of the open maxilla has the right sign on both sides of
 * the tooth surfaces: positive at every jaw vertex (the jaw is apart, FCL
 * distance > 2 mm), positive just below each upper cusp tip and negative just
 * above it (inside the crown). */
static void test_load(void **state) {
  (void)state;
  REQUIRE_MESHES();
  const char *files[] = {"jaw.obj", "maxilla.obj", "cranium.obj"};
  jaw_mesh *mesh[3];
  jaw_mesh_report rep[3];
  for (int i = 0; i < 3; ++i) {
    jaw_warnings w;
    memset(&w, 0, sizeof(w));
    mesh[i] = load_mesh(files[i], &rep[i], &w);
    print_message("%s: %d vertices, %d triangles, %d boundary and %d non-manifold edges, %d "
                  "components, closed %d, signed volume about the box centre %.0f mm^3\n",
                  files[i], mesh[i]->num_vertices, mesh[i]->num_triangles, rep[i].boundary_edges,
                  rep[i].nonmanifold_edges, rep[i].components, rep[i].closed,
                  rep[i].signed_volume_mm3);
    for (int k = 0; k < w.count; ++k)
      print_message("  warning: %s\n", w.msg[k]);
    assert_true(mesh[i]->num_triangles > 900);
    assert_false(rep[i].closed);
    assert_true(warned(&w, "mesh is open"));
  }
  assert_true(rep[1].boundary_edges > 1000); /* the maxilla: open bone sheets */

  /* where the brief looked for condyles and fossae */
  double jlo[3], jhi[3], clo[3], chi[3];
  jaw_mesh_bounds(mesh[0], jlo, jhi);
  jaw_mesh_bounds(mesh[2], clo, chi);
  print_message("jaw.obj top z = %.1f mm (rami cut flat, no condyles); cranium.obj lowest z = "
                "%.1f mm (open base, no fossa)\n",
                jhi[2], clo[2]);

  /* the compiled teeth model reports the open maxilla */
  jaw_model *m = teeth();
  for (int k = 0; k < m->warnings.count; ++k)
    print_message("  model warning: %s\n", m->warnings.msg[k]);
  assert_true(warned(&m->warnings, "maxilla: mesh is open"));
  const jaw_sdf *sdf = m->contact_data->pairs[0].sdf;

  /* every jaw vertex inside the grid reads outside, and the nearest agrees with FCL */
  jaw_collide_mesh *cj = NULL, *cm = NULL;
  jaw_error err;
  assert_int_equal(jaw_collide_mesh_create(mesh[0], &cj, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_collide_mesh_create(mesh[1], &cm, &err), JAW_STATUS_OK);
  jaw_pose id = jaw_pose_identity();
  jaw_collide_distance_result dr;
  assert_int_equal(jaw_collide_distance(cj, &id, cm, &id, &dr, &err), JAW_STATUS_OK);
  int inside = 0, negative = 0;
  double dmin = INFINITY;
  for (int v = 0; v < mesh[0]->num_vertices; ++v) {
    double d;
    if (!jaw_sdf_sample(sdf, &mesh[0]->vertices[3 * v], &d, NULL)) continue;
    inside++;
    if (d < 0) negative++;
    if (d < dmin) dmin = d;
  }
  print_message("grid at %d jaw vertices: %d negative, nearest %.3f mm; FCL distance %.3f mm\n",
                inside, negative, dmin, dr.distance_mm);
  assert_false(dr.intersecting);
  assert_true(dr.distance_mm > 2.0);
  assert_int_equal(negative, 0);
  assert_true(fabs(dmin - dr.distance_mm) < 0.1);

  /* upper cusp tips: the lowest maxilla vertex (z < 50) in each 4 mm bin of x */
  int tips = 0, right = 0;
  for (double x0 = -32; x0 < 32; x0 += 4) {
    int best = -1;
    for (int v = 0; v < mesh[1]->num_vertices; ++v) {
      const double *p = &mesh[1]->vertices[3 * v];
      if (p[0] >= x0 && p[0] < x0 + 4 && p[2] < 50 &&
          (best < 0 || p[2] < mesh[1]->vertices[3 * best + 2]))
        best = v;
    }
    if (best < 0) continue;
    const double *p = &mesh[1]->vertices[3 * best];
    double below[3] = {p[0], p[1], p[2] - 0.3}, above[3] = {p[0], p[1], p[2] + 0.3}, db = 0, da = 0;
    assert_true(jaw_sdf_sample(sdf, below, &db, NULL) && jaw_sdf_sample(sdf, above, &da, NULL));
    tips++;
    right += db > 0 && da < 0;
    if (!(db > 0 && da < 0))
      print_message("  wrong sign at tip (%.2f, %.2f, %.2f): below %.3f above %.3f\n", p[0], p[1],
                    p[2], db, da);
  }
  print_message("upper cusp tips: %d of %d with + below and - above\n", right, tips);
  assert_true(tips >= 12);
  assert_int_equal(right, tips);
  jaw_collide_mesh_destroy(cj);
  jaw_collide_mesh_destroy(cm);
  for (int i = 0; i < 3; ++i)
    jaw_mesh_destroy(mesh[i]);
}

/* ---- running to rest --------------------------------------------------- */

/* Outcome of a run: the last state, the deepest penetration per contact kind,
 * how far the incisal point moved over the last 0.1 s, and the worst
 * force-balance residual over the last 0.05 s relative to `ref_N`. */
typedef struct run_result {
  const char *solver; /* "implicit" or "bullet" */
  double friction;    /* of the condylar stops */
  jaw_sim_state last;
  double pen[4];   /* deepest penetration per contact kind over the run, mm */
  double pen_t;    /* when the deepest of them happened, s */
  double drift_mm; /* incisal point travel over the last 0.1 s, mm */
  double residual; /* max |sum of forces| / ref over the last 0.05 s */
  double balance;  /* max |force_residual_N| / largest_force_N over the last 0.05 s */
  double ext_N[3]; /* external force at the end, N */
  double wall_s;   /* wall time of the run, s */
} run_result;

/* Run m under `solver` (a simulation option; the model's friction of the condylar stops
 * applies under Bullet's solver). */
static void run_to_rest(const jaw_model *m, jaw_contact_solver solver, double ref_N,
                        run_result *r) {
  memset(r, 0, sizeof(*r));
  r->solver = solver == JAW_CONTACT_SOLVER_BULLET ? "bullet" : "implicit";
  for (int k = 0; k < m->def.num_contacts; ++k)
    if (m->def.contacts[k].kind != JAW_CONTACT_KIND_OCCLUSION)
      r->friction = m->def.contacts[k].friction;
  jaw_sim_def sd = jaw_sim_def_default();
  sd.use_program = 0;
  sd.use_model_solver = 0;
  sd.solver = solver;
  jaw_sim *s = NULL;
  jaw_error err;
  assert_int_equal(jaw_sim_create(m, &sd, &s, &err), JAW_STATUS_OK);
  int steps = (int)lround(m->def.sim.duration_s / m->def.sim.step_s);
  int w100 = (int)lround(0.1 / m->def.sim.step_s), w50 = w100 / 2;
  double ref_pt[3] = {0, 0, 0};
  double t0 = now_s();
  for (int i = 0; i < steps; ++i) {
    jaw_status st = jaw_sim_step(s, &err);
    if (st != JAW_STATUS_OK) print_error("%s\n", err.message);
    assert_int_equal(st, JAW_STATUS_OK);
    jaw_sim_state *x = &r->last;
    jaw_sim_get_state(s, x);
    for (int k = 0; k < 4; ++k)
      if (x->contact[k].max_penetration_mm > r->pen[k]) {
        r->pen[k] = x->contact[k].max_penetration_mm;
        r->pen_t = x->time_s;
      }
    /* a point at the incisors, moved with the body */
    double R[9], p[3], q[3] = {0, -45, 38};
    test_quat_to_R(x->orientation, R);
    for (int a = 0; a < 3; ++a)
      p[a] = R[3 * a] * q[0] + R[3 * a + 1] * q[1] + R[3 * a + 2] * q[2] + x->position_mm[a];
    if (i == steps - w100) memcpy(ref_pt, p, sizeof(p));
    if (i >= steps - w100) {
      double d[3] = {p[0] - ref_pt[0], p[1] - ref_pt[1], p[2] - ref_pt[2]};
      if (norm3(d) > r->drift_mm) r->drift_mm = norm3(d);
    }
    if (i >= steps - w50) {
      double ext[3], sum[3];
      jaw_sim_get_external_force(s, ext);
      for (int a = 0; a < 3; ++a) {
        sum[a] = ext[a] + MANDIBLE_KG * m->def.sim.gravity_mm_s2[a] * 1e-3;
        for (int k = 0; k < 4; ++k)
          sum[a] += x->contact[k].force_N[a];
      }
      if (norm3(sum) / ref_N > r->residual) r->residual = norm3(sum) / ref_N;
      memcpy(r->ext_N, ext, sizeof(ext));
      /* the simulation's own balance counts the loads as applied forces */
      double diff[3];
      for (int a = 0; a < 3; ++a)
        diff[a] = x->force_residual_N[a] - sum[a];
      assert_true(norm3(diff) < 1e-6 * ref_N);
      jaw_load_probe lf[JAW_MAX_LOADS];
      int nl = jaw_sim_get_loads(s, lf, JAW_MAX_LOADS);
      for (int k = 0; k < nl; ++k) /* and each load's magnitude in its scale */
        assert_true(x->largest_force_N >= norm3(lf[k].force_N));
      double bal = norm3(x->force_residual_N) / x->largest_force_N;
      if (bal > r->balance) r->balance = bal;
    }
  }
  r->wall_s = now_s() - t0;
  jaw_sim_destroy(s);
}

static void print_run(const char *what, const run_result *r) {
  const jaw_sim_state *x = &r->last;
  print_message(
      "%s (%s, stop friction %.1f): %.2f s wall for %.2f s; occlusion %.1f N (%d points), TMJ left "
      "%.1f N (%d), "
      "right %.1f N (%d), load %.1f N; max penetration occlusion %.4f mm, TMJ %.4f / "
      "%.4f mm (deepest at t = %.4f s; at the end %.4f mm); incisal drift over the last 0.1 s %.5f "
      "mm, speed %.3f mm/s; balance "
      "residual %.3f %% (simulation's own: %.3f %% of the largest force)\n",
      what, r->solver, r->friction, r->wall_s, x->time_s,
      norm3(x->contact[JAW_CONTACT_KIND_OCCLUSION].force_N),
      x->contact[JAW_CONTACT_KIND_OCCLUSION].count,
      norm3(x->contact[JAW_CONTACT_KIND_TMJ_LEFT].force_N),
      x->contact[JAW_CONTACT_KIND_TMJ_LEFT].count,
      norm3(x->contact[JAW_CONTACT_KIND_TMJ_RIGHT].force_N),
      x->contact[JAW_CONTACT_KIND_TMJ_RIGHT].count, norm3(r->ext_N),
      r->pen[JAW_CONTACT_KIND_OCCLUSION], r->pen[JAW_CONTACT_KIND_TMJ_LEFT],
      r->pen[JAW_CONTACT_KIND_TMJ_RIGHT], r->pen_t, x->max_penetration_mm, r->drift_mm,
      norm3(x->velocity_mm_s), 100 * r->residual, 100 * r->balance);
}

/* Independent bound on the penetration at the rest pose, by FCL on the
 * meshes themselves: the smallest downward shift of the jaw that separates it
 * from the maxilla (bisection to 0.001 mm; 0 if already apart). A vertex
 * sampled grid cannot see a cusp tip between the jaw's vertices; this can. */
static double vertical_overlap(const jaw_sim_state *x) {
  if (!g.cj) g.cj = collide_mesh("jaw.obj");
  if (!g.cm) g.cm = collide_mesh("maxilla.obj");
  jaw_pose pj = test_state_pose(x), id = jaw_pose_identity();
  const double down[3] = {0, 0, -1};
  jaw_collide_distance_result d;
  double shift = test_separation_shift(g.cj, &pj, g.cm, &id, down, 1.0, &d);
  print_message("FCL at rest: %s at (%.2f, %.2f, %.2f) mm\n", d.intersecting ? "crossing" : "apart",
                d.point_a_mm[0], d.point_a_mm[1], d.point_a_mm[2]);
  assert_true(isfinite(shift)); /* 1 mm lower is apart */
  return shift;
}

/* ---- (b) teeth --------------------------------------------------------- */

/* 500 N upward on the vertical through the centre of mass (no torque in
 * flight), held at 1.6 N (just above the weight) for 0.15 s so the dentition
 * closes its 2.75 mm gap at about 70 mm/s, then ramped to 500 N by 0.45 s:
 * the dentition seats, rests, penetrates at most 0.3 mm and the occlusal
 * force balances the load (and gravity) within 2 %, under the implicit
 * solver (default) and under Bullet's. Measured: implicit 0.063 mm (FCL
 * 0.170 mm), a residual of 1.45 %: the frictionless cusps keep a limit cycle
 * of a few micrometres (the contact normals are taken at the start of each
 * substep); Bullet 0.010 mm (FCL 0.121 mm), 0.19 %. */
static void test_teeth_500(void **state) {
  (void)state;
  REQUIRE_MESHES();
  for (int solver = JAW_CONTACT_SOLVER_IMPLICIT; solver <= LAST_SOLVER; ++solver) {
    run_result r;
    run_to_rest(teeth(), (jaw_contact_solver)solver, 500.0, &r);
    print_run("teeth, 500 N press", &r);
    double overlap = vertical_overlap(&r.last);
    print_message("FCL at rest: jaw and maxilla separate after a %.3f mm downward shift\n",
                  overlap);
    assert_true(r.pen[JAW_CONTACT_KIND_OCCLUSION] <= 0.3);
    assert_true(overlap <= 0.3);
    assert_true(r.last.contact[JAW_CONTACT_KIND_OCCLUSION].count >= 3);
    assert_true(r.drift_mm < 0.01);
    assert_true(fabs(r.ext_N[2] - 500.0) < 1e-9);
    assert_true(r.residual < 0.02);
    if (solver == JAW_CONTACT_SOLVER_IMPLICIT) { /* the default solver's pose places the stops */
      test_quat_to_R(r.last.orientation, g.R);
      memcpy(g.t, r.last.position_mm, sizeof(g.t));
      g.have_pose = 1;
    }
  }
}

/* The top-posterior end of one ramus of jaw.obj (side +1: x > 0, the
 * subject's left in this frame; -1: right): the vertex with the largest y + z
 * among those more than 25 mm from the midline, model frame. */
static void ramus_end(const jaw_mesh *jm, int side, double end[3]) {
  int best = -1;
  const double *V = jm->vertices;
  for (int v = 0; v < jm->num_vertices; ++v)
    if (V[3 * v] * side > 25 &&
        (best < 0 || V[3 * v + 1] + V[3 * v + 2] > V[3 * best + 1] + V[3 * best + 2]))
      best = v;
  assert_true(best >= 0);
  memcpy(end, &V[3 * best], sizeof(double) * 3);
}

/* A condylar stop over one ramus end, as in an articulator's condylar housing:
 * a closed 16 mm cube (tmp/name) whose flat underside lies STOP_GAP_MM above
 * the highest jaw vertex within 8 mm (horizontally) of the end at pose (R, t).
 * The ramus end is the cut top of the ramus, so the stop stands where the
 * condylar neck would be. Returns the end (model frame) in end[3]. */
#define STOP_GAP_MM 0.2
#define STOP_HALF_MM 8.0
static void make_stop(const char *name, int side, const double R[9], const double t[3],
                      double end[3]) {
  jaw_mesh_report rep;
  jaw_mesh *jm = load_mesh("jaw.obj", &rep, NULL);
  ramus_end(jm, side, end);
  double we[3], top = -INFINITY;
  for (int a = 0; a < 3; ++a)
    we[a] = R[3 * a] * end[0] + R[3 * a + 1] * end[1] + R[3 * a + 2] * end[2] + t[a];
  for (int v = 0; v < jm->num_vertices; ++v) {
    const double *q = &jm->vertices[3 * v];
    double p[3];
    for (int a = 0; a < 3; ++a)
      p[a] = R[3 * a] * q[0] + R[3 * a + 1] * q[1] + R[3 * a + 2] * q[2] + t[a];
    if (fabs(p[0] - we[0]) < STOP_HALF_MM && fabs(p[1] - we[1]) < STOP_HALF_MM && p[2] > top)
      top = p[2];
  }
  char path[700];
  snprintf(path, sizeof(path), "%s/%s", g.tmp, name);
  assert_int_equal(
      write_box_obj(path, we[0], we[1], top + STOP_GAP_MM + STOP_HALF_MM, STOP_HALF_MM), 0);
  print_message("%s: underside z = %.2f mm over the ramus end (%.1f, %.1f, %.1f) mm\n", name,
                top + STOP_GAP_MM, we[0], we[1], we[2]);
  jaw_mesh_destroy(jm);
}

/* Closer-like loads: the six closers of each side (superficial and deep
 * masseter, medial pterygoid, anterior, middle and posterior temporalis) at
 * their insertion points, pulling toward their origins, with the default
 * model's maximum forces (examples/jaw_default.yaml, 1552 N in all). Points
 * (mm, this frame, left side; the right side mirrors x) after the landmark
 * files of the ArtiSynth dynjaw model these meshes come from; the temporalis
 * and deep masseter insert on the part of the ramus that jaw.obj lacks. */
static const struct {
  const char *name;
  double insertion[3], origin[3], force_N;
} closers[] = {
    {"superficial_masseter", {47.1, 18.2, 31.1}, {57.2, -4.1, 73.8}, 190.4},
    {"deep_masseter", {46.9, 17.1, 55.4}, {62.2, 10.3, 81.5}, 81.6},
    {"medial_pterygoid", {43.2, 21.8, 31.3}, {21.9, 10.9, 76.0}, 174.8},
    {"anterior_temporalis", {37.6, 7.9, 57.7}, {58.3, -8.8, 144.0}, 158.0},
    {"middle_temporalis", {47.0, -0.2, 79.9}, {74.1, 33.3, 149.1}, 95.6},
    {"posterior_temporalis", {46.7, -0.3, 80.0}, {72.8, 50.4, 108.6}, 75.6},
};

/* Full clench: the closer-like loads, ramped to full force from 0.1 to 0.5 s.
 * They pull up and forward and their resultant crosses the occlusal plane
 * behind the last molars, so the dentition alone cannot hold them (a real jaw
 * needs its TMJs, which these meshes lack): the ramus ends bear on condylar
 * stops set 0.2 mm above them at the rest pose of the 500 N case. Penetration
 * at most 0.3 mm everywhere, at rest, and occlusion + stops + loads + gravity
 * balance within 2 % of the resultant load, under both solvers. The implicit
 * solver (default) holds the jaw on frictionless stops exactly (measured:
 * residual 0.000 %, no drift; occlusion 0.127 mm deep, FCL 0.266 mm). Bullet's
 * sequential impulses chatter on frictionless stops (drift 0.16 mm over the
 * last 0.1 s, 37 mm/s), so its run gives the stops friction 0.3 (then 0.001
 * mm, FCL 0.154 mm, residual 0.15 %). */
static void test_teeth_clench(void **state) {
  (void)state;
#ifdef JAW_TEST_SANITIZED
  print_message("skipped under the sanitizers (the Release build runs it)\n");
  return;
#endif
  REQUIRE_MESHES();
  if (!g.have_pose) { /* run on its own: find the seated pose first */
    run_result r0;
    run_to_rest(teeth(), JAW_CONTACT_SOLVER_IMPLICIT, 500.0, &r0);
    test_quat_to_R(r0.last.orientation, g.R);
    memcpy(g.t, r0.last.position_mm, sizeof(g.t));
    g.have_pose = 1;
  }
  double endl[3], endr[3];
  make_stop("stop_left.obj", 1, g.R, g.t, endl);
  make_stop("stop_right.obj", -1, g.R, g.t, endr);
  static char text[16384], loads[6144];
  loads[0] = 0;
  double total[3] = {0, 0, 0}, sum_max = 0;
  for (int side = 1; side >= -1; side -= 2)
    for (size_t i = 0; i < sizeof(closers) / sizeof(closers[0]); ++i) {
      double d[3], f[3];
      for (int a = 0; a < 3; ++a)
        d[a] = (closers[i].origin[a] - closers[i].insertion[a]) * (a == 0 ? side : 1);
      double l = norm3(d);
      for (int a = 0; a < 3; ++a) {
        f[a] = closers[i].force_N * d[a] / l;
        total[a] += f[a];
      }
      sum_max += closers[i].force_N;
      snprintf(loads + strlen(loads), sizeof(loads) - strlen(loads),
               "  - {name: %s_%s, point_mm: [%g, %g, %g], force_N: [%.6f, %.6f, %.6f], "
               "keyframes: [[0.15, 0], [0.55, 1]]}\n",
               side > 0 ? "left" : "right", closers[i].name, side * closers[i].insertion[0],
               closers[i].insertion[1], closers[i].insertion[2], f[0], f[1], f[2]);
    }
  /* frictionless stops for the implicit solver; friction 0.3 on them for Bullet's */
  jaw_model *models[2] = {NULL, NULL};
  for (int solver = JAW_CONTACT_SOLVER_IMPLICIT; solver <= LAST_SOLVER; ++solver) {
    const char *fr = solver == JAW_CONTACT_SOLVER_BULLET ? ", friction: 0.3" : "";
    snprintf(
        text, sizeof(text),
        "name: real_clench\n"
        "bodies:\n"
        "  - {name: skull, type: static, meshes: [{name: maxilla, file: %s/maxilla.obj},\n"
        "     {name: stop_left, file: stop_left.obj}, {name: stop_right, file: stop_right.obj}]}\n"
        "  - {name: mandible, type: dynamic, meshes: [{name: jaw, file: %s/jaw.obj}],\n"
        "     mass: " MANDIBLE_MASS "}\n"
        "landmarks:\n"
        "  dentition: {body: mandible, point_mm: [0, -12, 40]}\n"
        "  end_left: {body: mandible, point_mm: [%.6f, %.6f, %.6f]}\n"
        "  end_right: {body: mandible, point_mm: [%.6f, %.6f, %.6f]}\n"
        "contact:\n"
        "  solver: %s\n"
        "  pairs:\n"
        "    - {name: occlusion, kind: occlusion, moving: jaw, fixed: maxilla,\n"
        "       region: {landmark: dentition, radius_mm: 40}, margin_mm: 0.25}\n"
        "    - {name: stop_left, kind: tmj_left, moving: jaw, fixed: stop_left,\n"
        "       region: {landmark: end_left, radius_mm: 10}, margin_mm: 0.25%s}\n"
        "    - {name: stop_right, kind: tmj_right, moving: jaw, fixed: stop_right,\n"
        "       region: {landmark: end_right, radius_mm: 10}, margin_mm: 0.25%s}\n"
        "loads:\n%s"
        "  - {name: seat, point_mm: [0, -9.9, 40], force_N: [0, 0, 1.6],\n"
        "     keyframes: [[0.15, 1], [0.25, 0]]}\n"
        "simulation: {step_s: 0.001, substeps: 2, duration_s: 1.0}\n",
        g.dir, g.dir, endl[0], endl[1], endl[2], endr[0], endr[1], endr[2],
        solver == JAW_CONTACT_SOLVER_BULLET ? "bullet" : "implicit", fr, fr, loads);
    const char *name = solver == JAW_CONTACT_SOLVER_BULLET ? "clench_bullet.yaml" : "clench.yaml";
    write_text(name, text);
    models[solver] = compile(name);
  }
  print_message("closer-like loads: %.1f N of maximum force, resultant (%.1f, %.1f, %.1f) N\n",
                sum_max, total[0], total[1], total[2]);
  for (int solver = JAW_CONTACT_SOLVER_IMPLICIT; solver <= LAST_SOLVER; ++solver) {
    run_result r;
    run_to_rest(models[solver], (jaw_contact_solver)solver, norm3(total), &r);
    print_run("teeth, full clench", &r);
    double overlap = vertical_overlap(&r.last);
    print_message("FCL at rest: jaw and maxilla separate after a %.3f mm downward shift\n",
                  overlap);
    for (int k = 0; k < 3; ++k)
      assert_true(r.pen[k] <= 0.3);
    assert_true(overlap <= 0.3);
    assert_true(r.last.contact[JAW_CONTACT_KIND_OCCLUSION].count >= 3);
    assert_true(norm3(r.last.contact[JAW_CONTACT_KIND_OCCLUSION].force_N) > 0.3 * norm3(total));
    assert_true(r.drift_mm < 0.01);
    assert_true(r.residual < 0.02);
  }
  jaw_model_destroy(models[0]);
  jaw_model_destroy(models[1]);
}

/* ---- (c) TMJ ------------------------------------------------------------ */

/* The brief: press a condyle (the top-posterior end of jaw.obj) into its
 * fossa of cranium.obj with up to 500 N. Measured first: how far cranium.obj
 * lies from the ramus ends (FCL distance jaw-cranium at the identity pose)
 * and whether the ends are condylar heads at all (the vertices within 5 mm
 * below the top of each end). With the artisynth-dynjaw meshes the cranium is
 * ~38 mm away with an open base, and the rami are cut flat: no joint can be
 * formed, so the case is skipped with those numbers. */
static void test_tmj(void **state) {
  (void)state;
  REQUIRE_MESHES();
  jaw_mesh_report rep;
  jaw_mesh *jm = load_mesh("jaw.obj", &rep, NULL);
  jaw_collide_mesh *a = collide_mesh("jaw.obj"), *b = collide_mesh("cranium.obj");
  jaw_error err;
  jaw_pose id = jaw_pose_identity();
  jaw_collide_distance_result d;
  assert_int_equal(jaw_collide_distance(a, &id, b, &id, &d, &err), JAW_STATUS_OK);
  double endl[3], endr[3];
  ramus_end(jm, 1, endl);
  ramus_end(jm, -1, endr);
  print_message("ramus ends (%.1f, %.1f, %.1f) and (%.1f, %.1f, %.1f) mm; jaw to cranium %.1f mm "
                "(nearest cranium point (%.1f, %.1f, %.1f) mm)\n",
                endl[0], endl[1], endl[2], endr[0], endr[1], endr[2], d.distance_mm,
                d.point_b_mm[0], d.point_b_mm[1], d.point_b_mm[2]);
  jaw_collide_mesh_destroy(a);
  jaw_collide_mesh_destroy(b);
  jaw_mesh_destroy(jm);
  if (d.distance_mm > 5.0) {
    print_message("SKIPPED: no TMJ in these meshes: cranium.obj is %.1f mm from jaw.obj (no "
                  "glenoid fossa; its base is open) and jaw.obj's rami end in flat cuts (no "
                  "condyles); the clench case bears the ramus ends on condylar stops instead\n",
                  d.distance_mm);
    skip();
  }
  fail_msg("cranium.obj within 5 mm of jaw.obj: a fossa may exist; write the TMJ press case");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_load),
      cmocka_unit_test(test_teeth_500),
      cmocka_unit_test(test_teeth_clench),
      cmocka_unit_test(test_tmj),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
