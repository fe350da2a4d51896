/* Ligaments of the default anatomy (examples/jaw_default.yaml) in the real
 * Bullet simulation: slack in the rest pose; protrusion by both lateral
 * pterygoids and the wide opening of examples/opening.yaml travel less with
 * them than with the ligaments removed, and they carry tension there. Two models are
 * compiled once for the file: examples/opening.yaml (the default anatomy with its
 * ligaments) and the same with the ligaments removed; the rest and protrusion runs drive
 * their muscles by excitation overrides instead of the opening program. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "jawsim/jawsim.h"
#include "model_util.h"

/* Outcomes of one run. */
typedef struct outcome {
  double condyle_fwd_mm; /* largest forward (x) travel of either condyle */
  double incisal_fwd_mm; /* largest forward (x) travel of the incisal point */
  double opening_mm;     /* largest incisal displacement */
  double max_tension_N;  /* largest tension of any ligament at any step */
  char max_name[JAW_NAME_LEN];
} outcome;

/* The models of the file, compiled on first use: [0] examples/opening.yaml, [1] the same
 * without ligaments; def: its def. */
static struct {
  jaw_model_def *def;
  jaw_model *m[2];
} g;

static jaw_model_def *opening_def(void) {
  if (!g.def) {
    char path[1024];
    snprintf(path, sizeof(path), "%s/examples/opening.yaml", JAW_SOURCE_DIR);
    g.def = test_load_def(path);
  }
  return g.def;
}

/* The opening model with its ligaments (with = 1) or without them (0). */
static const jaw_model *model(int with) {
  jaw_model **m = &g.m[with ? 0 : 1];
  if (!*m) {
    jaw_model_def *def = opening_def();
    int n = def->num_ligaments;
    if (!with) def->num_ligaments = 0;
    jaw_error err;
    jaw_status st = jaw_model_compile(def, m, &err);
    def->num_ligaments = n;
    if (st != JAW_STATUS_OK) print_error("%s\n", err.message);
    assert_int_equal(st, JAW_STATUS_OK);
    assert_int_equal((*m)->warnings.count, 0);
  }
  return *m;
}

static int teardown(void **state) {
  (void)state;
  jaw_model_destroy(g.m[0]);
  jaw_model_destroy(g.m[1]);
  jaw_model_def_destroy(g.def);
  return 0;
}

/* How a run drives the muscles: the model's activation program, nothing, or both lateral
 * pterygoids fully excited (ramped from 0 at 0.1 s to 1 at 0.3 s, then held). */
typedef enum drive { DRIVE_PROGRAM, DRIVE_NONE, DRIVE_PROTRUSION } drive;

/* Run m for duration_s, driven by `how`. */
static outcome run(const jaw_model *m, double duration_s, drive how) {
  jaw_error err;
  jaw_sim_def sd = jaw_sim_def_default();
  sd.use_program = how == DRIVE_PROGRAM;
  jaw_sim *s = NULL;
  assert_int_equal(jaw_sim_create(m, &sd, &s, &err), JAW_STATUS_OK);
  int lp_group = jaw_model_find_group(m, "lateral_pterygoids");
  assert_true(lp_group >= 0);
  outcome o;
  memset(&o, 0, sizeof(o));
  jaw_sim_state s0, st1;
  jaw_sim_get_state(s, &s0);
  jaw_ligament_probe lp[JAW_MAX_LIGAMENTS];
  double h = m->def.sim.step_s;
  long steps = (long)floor(duration_s / h + 0.5);
  for (long i = 0; i < steps; ++i) {
    if (how == DRIVE_PROTRUSION) { /* the ramp at the middle of the coming step */
      double t = (i + 0.5) * h, e = t <= 0.1 ? 0 : (t >= 0.3 ? 1 : (t - 0.1) / 0.2);
      for (int k = 0; k < m->def.num_muscles; ++k)
        if (m->group_muscles[lp_group][k])
          assert_int_equal(jaw_sim_set_excitation(s, k, JAW_EXCITATION_MODE_REPLACE, e, &err),
                           JAW_STATUS_OK);
    }
    jaw_status st = jaw_sim_step(s, &err);
    if (st != JAW_STATUS_OK) print_error("%s\n", err.message);
    assert_int_equal(st, JAW_STATUS_OK);
    jaw_sim_get_state(s, &st1);
    jaw_sim_get_ligaments(s, lp, JAW_MAX_LIGAMENTS);
    double fl = st1.condyle_left_mm[0] - s0.condyle_left_mm[0];
    double fr = st1.condyle_right_mm[0] - s0.condyle_right_mm[0];
    o.condyle_fwd_mm = fmax(o.condyle_fwd_mm, fmax(fl, fr));
    o.incisal_fwd_mm = fmax(o.incisal_fwd_mm, st1.incisal_mm[0] - s0.incisal_mm[0]);
    double d2 = 0;
    for (int k = 0; k < 3; ++k)
      d2 += pow(st1.incisal_mm[k] - s0.incisal_mm[k], 2);
    o.opening_mm = fmax(o.opening_mm, sqrt(d2));
    for (int k = 0; k < m->def.num_ligaments; ++k) {
      assert_true(lp[k].tension_N >= 0.0);
      if (lp[k].tension_N > o.max_tension_N) {
        o.max_tension_N = lp[k].tension_N;
        snprintf(o.max_name, sizeof(o.max_name), "%s", m->def.ligaments[k].name);
      }
    }
  }
  jaw_sim_destroy(s);
  return o;
}

static void report(const char *what, const outcome *o) {
  print_message("%s: condyle forward %.2f mm, incisal forward %.2f mm, opening %.2f mm, max "
                "ligament tension %.2f N (%s)\n",
                what, o->condyle_fwd_mm, o->incisal_fwd_mm, o->opening_mm, o->max_tension_N,
                o->max_name[0] ? o->max_name : "-");
}

/* No activation for 1 s: the jaw settles in the rest pose and every
 * ligament stays slack (tension exactly 0 at every step). */
static void test_rest_slack(void **state) {
  (void)state;
  const jaw_model_def *def = opening_def();
  assert_int_equal(def->num_ligaments, 10);
  int kinds[6] = {0};
  for (int k = 0; k < def->num_ligaments; ++k)
    kinds[def->ligaments[k].kind]++;
  assert_int_equal(kinds[JAW_LIGAMENT_KIND_CAPSULAR], 4);
  assert_int_equal(kinds[JAW_LIGAMENT_KIND_TEMPOROMANDIBULAR], 2);
  assert_int_equal(kinds[JAW_LIGAMENT_KIND_STYLOMANDIBULAR], 2);
  assert_int_equal(kinds[JAW_LIGAMENT_KIND_POSTERIOR_ATTACHMENT], 2);
  outcome o = run(model(1), 1.0, DRIVE_NONE);
  report("rest", &o);
  assert_true(o.max_tension_N == 0.0);
  assert_true(o.opening_mm < 8.0);
}

/* Protrusion (both lateral pterygoids, 0.6 s): less condylar and incisal travel with the
 * ligaments, which are then under tension. */
static void test_protrusion_limited(void **state) {
  (void)state;
  outcome with = run(model(1), 0.6, DRIVE_PROTRUSION);
  report("protrusion with ligaments", &with);
  outcome without = run(model(0), 0.6, DRIVE_PROTRUSION);
  report("protrusion without ligaments", &without);
  assert_true(with.max_tension_N > 1.0);
  assert_true(without.max_tension_N == 0.0);
  assert_true(with.condyle_fwd_mm < without.condyle_fwd_mm - 3.0);
  assert_true(with.incisal_fwd_mm < without.incisal_fwd_mm - 3.0);
}

/* Wide opening (examples/opening.yaml): without ligaments the condyles run
 * past 18 mm; with them they stop near the 15-16 mm of people, and the
 * opening stays in the healthy 35-55 mm band. */
static void test_opening_travel(void **state) {
  (void)state;
  double duration = opening_def()->sim.duration_s;
  outcome with = run(model(1), duration, DRIVE_PROGRAM);
  report("opening with ligaments", &with);
  outcome without = run(model(0), duration, DRIVE_PROGRAM);
  report("opening without ligaments", &without);
  assert_true(without.condyle_fwd_mm > 18.0);
  assert_true(with.condyle_fwd_mm >= 14.0 && with.condyle_fwd_mm <= 17.0);
  assert_true(with.opening_mm >= 35.0 && with.opening_mm <= 55.0);
  assert_true(with.max_tension_N > 1.0);
}

/* jaw_run of the opening (0.8 s) writes ligaments.csv (length, strain, tension per
 * ligament, a row per output step) and the peak tension of each ligament in summary.json. */
static void test_run_outputs(void **state) {
  (void)state;
  const jaw_model *m = model(1);
  assert_true(m->def.sim.duration_s == 0.8 && m->def.sim.step_s == 0.001);
  jaw_error err;
  char dir[] = "/tmp/jawsim-ligrun-XXXXXX";
  assert_non_null(mkdtemp(dir));
  jaw_run_def rd = jaw_run_def_default();
  rd.out_dir = dir;
  jaw_run_summary sum;
  assert_int_equal(jaw_run(m, &rd, &sum, &err), JAW_STATUS_OK);
  char p[1200];
  snprintf(p, sizeof(p), "%s/ligaments.csv", dir);
  char *csv = read_all(p, NULL);
  assert_non_null(csv);
  const char *head = "time_s,right_capsular_lateral_length_mm,right_capsular_lateral_strain,"
                     "right_capsular_lateral_tension_N,";
  assert_true(strncmp(csv, head, strlen(head)) == 0);
  /* the largest tension of left_posterior_attachment (column 3 x 9 + 3) over the rows */
  int col = 3 * 9 + 3, rows = 0;
  double peak = 0;
  for (char *line = strchr(csv, '\n'); line && line[1]; line = strchr(line + 1, '\n')) {
    char *c = line + 1;
    for (int k = 0; k < col && c; ++k)
      c = strchr(c, ',') ? strchr(c, ',') + 1 : NULL;
    assert_non_null(c);
    peak = fmax(peak, strtod(c, NULL));
    ++rows;
  }
  free(csv);
  snprintf(p, sizeof(p), "%s/summary.json", dir);
  char *json = read_all(p, NULL);
  assert_non_null(json);
  assert_non_null(strstr(json, "\"peak_ligament_tension_N\": {"));
  double js = json_number(json, "left_posterior_attachment");
  print_message("%d rows; left_posterior_attachment peak %.4f N (csv), %.4f N (summary)\n", rows,
                peak, js);
  assert_int_equal(rows, 801);
  assert_true(peak > 1.0);
  assert_float_equal(js, peak, 1e-6 * peak);
  free(json);
  rm_rf(dir);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rest_slack),
      cmocka_unit_test(test_protrusion_limited),
      cmocka_unit_test(test_opening_travel),
      cmocka_unit_test(test_run_outputs),
  };
  return cmocka_run_group_tests(tests, NULL, teardown);
}
