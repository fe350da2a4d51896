/* The Posselt envelope: the corners of Jehn 2021 Fig. 5.2 from the kinematic model alone
 * (positions from the sagittal kinematics worked out here, X and beta directly, the 44 mm of
 * maximal opening the thesis reports), the tooth-contact upper border on the default anatomy
 * (no penetration at the border, contact just above it, never above the kinematic border),
 * and `jawsim envelope`: its files, and no output directory after bad input. */
#define _XOPEN_SOURCE 700
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include <cmocka.h>

#include "jawsim/jawsim.h"
#include "model_util.h"

/* The incisal point of a sagittal pose (Y = gamma = 0: alpha = 0, both condyles at the
 * path height Z(X)): (X, Z(X)) plus the rest incisal point rotated by beta about y. */
static void sagittal_ip(const jaw_kin_def *k, double X, double beta_deg, double ip[3]) {
  double b = beta_deg * M_PI / 180, Z = jaw_condylar_path_z(&k->path[0], X, NULL, NULL);
  double x0 = k->incisal_mm[0], z0 = k->incisal_mm[2];
  ip[0] = X + cos(b) * x0 + sin(b) * z0;
  ip[1] = 0;
  ip[2] = Z - sin(b) * x0 + cos(b) * z0;
}

static double dist3(const double a[3], const double b[3]) {
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
              (a[2] - b[2]) * (a[2] - b[2]));
}

/* Trace; fails the test with the error's message. */
static jaw_envelope *trace(const jaw_model *m, const jaw_kin_def *k, const jaw_envelope_def *d) {
  jaw_envelope *e = NULL;
  jaw_error err;
  jaw_error_clear(&err);
  jaw_status st = jaw_envelope_create(m, k, d, &e, &err);
  if (st == JAW_STATUS_OK) st = jaw_envelope_trace(e, &err);
  if (st != JAW_STATUS_OK) print_error("%s\n", err.message);
  assert_int_equal(st, JAW_STATUS_OK);
  return e;
}

/* Fig. 5.2: A (0, 0 deg), B (0, 16 deg), C (15 mm, 34 deg), D (15 mm, -4 deg), with the
 * default kinematics (the ArtiSynth incisal point, slope group CG: the 44 mm of opening). */
static void test_fig52_corners(void **state) {
  (void)state;
  static const double fig[4][2] = {{0, 0}, {0, 16}, {15, 34}, {15, -4}};
  jaw_kin_def k = jaw_kin_def_default();
  assert_string_equal(k.path[0].name, "CG");
  jaw_envelope_def d = jaw_envelope_def_default();
  d.teeth = 0;
  jaw_envelope *e = trace(NULL, &k, &d);
  jaw_envelope_summary s;
  jaw_envelope_get_summary(e, &s);
  for (int c = 0; c < JAW_ENVELOPE_CORNER_COUNT; ++c) {
    const jaw_envelope_point *p = &s.corner[c];
    double ref[3];
    sagittal_ip(&k, fig[c][0], fig[c][1], ref);
    print_message("corner %c: X %.3f mm beta %.3f deg, incisal (%.3f, %.3f) mm, Fig. 5.2 "
                  "(%.3f, %.3f) mm: %.2g mm apart\n",
                  'A' + c, p->q.X, p->q.beta, p->ip_mm[0], p->ip_mm[2], ref[0], ref[2],
                  dist3(p->ip_mm, ref));
    assert_true(dist3(p->ip_mm, ref) < 1.0);
    assert_true(fabs(p->q.X - fig[c][0]) < 0.1 && fabs(p->q.beta - fig[c][1]) < 0.5);
    assert_true(fabs(p->q.Y) < 1e-12 && fabs(p->q.gamma) < 1e-12 && fabs(p->q.alpha) < 1e-9);
    assert_true(isnan(p->gap_mm));
  }
  /* "The resulting maximum opening distance is 44 mm" (Sec. 5.1.2) */
  print_message("max opening %.2f mm, protrusion %.2f mm, laterotrusion %.2f / %.2f mm\n",
                s.max_opening_mm, s.max_protrusion_mm, s.laterotrusion_left_mm,
                s.laterotrusion_right_mm);
  assert_true(fabs(s.max_opening_mm - 44) < 1.0);
  assert_true(s.max_protrusion_mm > 15 && s.laterotrusion_left_mm > 10);
  assert_true(fabs(s.laterotrusion_left_mm - s.laterotrusion_right_mm) < 1e-9);
  /* a closed sagittal path through the corners in order, every point on the model's paths */
  int n = jaw_envelope_get_sagittal(e, NULL, 0);
  assert_int_equal(n, s.num_sagittal);
  jaw_envelope_point *pts = malloc(sizeof(*pts) * (size_t)n);
  assert_int_equal(jaw_envelope_get_sagittal(e, pts, n), n);
  assert_true(dist3(pts[0].ip_mm, pts[n - 1].ip_mm) < 1e-12);
  int seg = 0;
  for (int i = 0; i < n; ++i) {
    assert_true((int)pts[i].segment >= seg && pts[i].segment <= JAW_ENVELOPE_SEGMENT_UPPER);
    seg = pts[i].segment;
    double ref[3];
    sagittal_ip(&k, pts[i].q.X, pts[i].q.beta, ref);
    assert_true(dist3(pts[i].ip_mm, ref) < 1e-6);
    if (pts[i].segment == JAW_ENVELOPE_SEGMENT_OPENING && pts[i].q.X > 0) /* 1.2 deg per mm */
      assert_true(fabs((pts[i].q.beta - 16) / pts[i].q.X - 1.2) < 1e-9);
  }
  /* the same trace again: the same bits */
  jaw_envelope *e2 = trace(NULL, &k, &d);
  jaw_envelope_point *pts2 = malloc(sizeof(*pts2) * (size_t)n);
  assert_int_equal(jaw_envelope_get_sagittal(e2, pts2, n), n);
  assert_memory_equal(pts, pts2, sizeof(*pts) * (size_t)n);
  free(pts);
  free(pts2);
  jaw_envelope_destroy(e2);
  jaw_envelope_destroy(e);
  /* a def out of range names its field */
  jaw_envelope *bad = NULL;
  jaw_error err;
  d.step_deg = 0;
  assert_int_equal(jaw_envelope_create(NULL, &k, &d, &bad, &err), JAW_STATUS_ERR_INVALID);
  assert_string_equal(err.key, "step_deg");
  d = jaw_envelope_def_default(); /* teeth without a model */
  assert_int_equal(jaw_envelope_create(NULL, &k, &d, &bad, &err), JAW_STATUS_ERR_INVALID);
  assert_null(bad);
}

/* The mandible at kinematic pose q as the pose query wants it (about the condylar midpoint). */
static jaw_pose query_pose(const jaw_kin_def *k, const jaw_kin_pose *q) {
  double R[9], t[3], o[3];
  jaw_kin_transform(q, R, t);
  jaw_pose p;
  memcpy(p.R, R, sizeof(R));
  for (int i = 0; i < 3; ++i)
    o[i] = 0.5 * (k->condyle_left_mm[i] + k->condyle_right_mm[i]);
  for (int i = 0; i < 3; ++i)
    p.t_mm[i] = o[i] + t[i] - (R[3 * i] * o[0] + R[3 * i + 1] * o[1] + R[3 * i + 2] * o[2]);
  return p;
}

/* The occlusion pair at pose q, asked of a query of our own. */
static jaw_query_pair occlusion_at(jaw_query *qu, const jaw_model *m, const jaw_kin_def *k,
                                   jaw_kin_pose q) {
  jaw_error err;
  q.alpha = q.Z = 0;
  assert_int_equal(jaw_kin_forward(k, &q, NULL, &err), JAW_STATUS_OK);
  jaw_pose p = query_pose(k, &q);
  assert_int_equal(jaw_query_pose(qu, &p, &err), JAW_STATUS_OK);
  jaw_query_pair pairs[JAW_MAX_CONTACTS];
  jaw_query_get_pairs(qu, pairs, JAW_MAX_CONTACTS);
  for (int i = 0; i < m->def.num_contacts; ++i)
    if (m->def.contacts[i].kind == JAW_CONTACT_KIND_OCCLUSION) return pairs[i];
  fail_msg("no occlusion pair");
  return pairs[0];
}

/* On the default anatomy: every upper-border point (sagittal D-A, frontal laterotrusion)
 * clear of the teeth, the teeth touching just above where they hold the border, and the
 * border never above the kinematic one; without teeth the same anatomy penetrates. */
static void test_teeth_upper_border(void **state) {
  (void)state;
  jaw_model *m = test_load_model(JAW_SOURCE_DIR "/examples/jaw_default.yaml");
  jaw_kin_def k;
  jaw_error err;
  assert_int_equal(jaw_kin_def_from_model(m, &k, &err), JAW_STATUS_OK);
  jaw_envelope_def d = jaw_envelope_def_default();
  d.step_deg = 2;
  d.step_mm = 1;
  jaw_envelope *e = trace(m, NULL, &d);
  jaw_envelope_summary s;
  jaw_envelope_get_summary(e, &s);
  jaw_query *qu = NULL;
  jaw_query_def qd = jaw_query_def_default();
  assert_int_equal(jaw_query_create(m, &qd, &qu, &err), JAW_STATUS_OK);
  int checked = 0, limited = 0;
  double worst_gap = INFINITY, worst_above = -INFINITY;
  for (int v = 0; v < 2; ++v) {
    int n = v ? jaw_envelope_get_frontal(e, NULL, 0) : jaw_envelope_get_sagittal(e, NULL, 0);
    jaw_envelope_point *pts = malloc(sizeof(*pts) * (size_t)n);
    if (v)
      jaw_envelope_get_frontal(e, pts, n);
    else
      jaw_envelope_get_sagittal(e, pts, n);
    for (int i = 0; i < n; ++i) {
      const jaw_envelope_point *p = &pts[i];
      if (p->segment != JAW_ENVELOPE_SEGMENT_UPPER && p->segment != JAW_ENVELOPE_SEGMENT_LATERAL)
        continue;
      ++checked;
      /* no penetration at the border, by the envelope's query and by ours */
      jaw_query_pair at = occlusion_at(qu, m, &k, p->q);
      assert_false(p->penetrating);
      assert_false(at.penetrating);
      assert_true(at.min_gap_mm >= -1e-6 && p->gap_mm > 0);
      worst_gap = fmin(worst_gap, at.min_gap_mm);
      /* at or below the kinematic border at the same X, Y and gamma */
      jaw_kin_pose kq = p->q;
      kq.beta = d.lo.beta * kq.X / d.hi.X;
      kq.alpha = kq.Z = 0;
      double kip[3];
      assert_int_equal(jaw_kin_forward(&k, &kq, kip, &err), JAW_STATUS_OK);
      assert_true(p->q.beta >= kq.beta - 1e-12);
      worst_above = fmax(worst_above, p->ip_mm[2] - kip[2]);
      assert_true(p->ip_mm[2] <= kip[2] + 1e-9);
      if (p->tooth_limited) {
        /* contact: within the band of the teeth, which penetrate a little higher */
        ++limited;
        assert_true(p->gap_mm <= d.band_mm + 1e-9);
        jaw_kin_pose up = p->q;
        up.beta -= 0.2;
        assert_true(occlusion_at(qu, m, &k, up).penetrating);
      } else {
        assert_true(fabs(p->q.beta - kq.beta) < 1e-12);
      }
    }
    free(pts);
  }
  print_message("teeth: %d upper-border points, %d held by contact, smallest gap %.4f mm, "
                "highest above the kinematic border %.3g mm; %ld queries\n",
                checked, limited, worst_gap, worst_above, s.queries);
  assert_true(checked > 25 && limited > 0 && limited == s.tooth_limited);
  assert_int_equal(s.penetrating, 0);
  /* the kinematic border alone runs into these teeth */
  d.teeth = 0;
  jaw_envelope *k_only = trace(m, NULL, &d);
  jaw_envelope_summary ks;
  jaw_envelope_get_summary(k_only, &ks);
  print_message("kinematic border: %d penetrating points, smallest gap %.3f mm\n", ks.penetrating,
                ks.min_gap_mm);
  assert_true(ks.penetrating > 0 && ks.min_gap_mm < 0 && ks.tooth_limited == 0);
  jaw_envelope_destroy(k_only);
  jaw_query_destroy(qu);
  jaw_envelope_destroy(e);
  jaw_model_destroy(m);
}

/* `jawsim envelope ARGS` in `dir`; its exit status. */
static int run_cli(const char *dir, const char *args) {
  char cmd[1600];
  snprintf(cmd, sizeof(cmd), "cd '%s' && '%s' envelope %s > cli.log 2>&1", dir, JAW_CLI_PATH, args);
  int rc = system(cmd);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static void test_cli(void **state) {
  (void)state;
  char dir[64] = "/tmp/jawsim-envelope-XXXXXX", p[700], args[800];
  assert_non_null(mkdtemp(dir));
  static const char *const files[4] = {"sagittal.csv", "frontal.csv", "envelope.svg",
                                       "envelope.json"};
  /* the default anatomy's envelope (the sanitizer build leaves this to the Release build: the
   * model load is most of the time) */
#ifndef JAW_TEST_SANITIZED
  snprintf(args, sizeof(args), "'%s/examples/jaw_default.yaml' -o out --step-deg 2 --step-mm 1",
           JAW_SOURCE_DIR);
  assert_int_equal(run_cli(dir, args), 0);
  for (int i = 0; i < 4; ++i) {
    snprintf(p, sizeof(p), "%s/out/%s", dir, files[i]);
    char *text = read_all(p, NULL);
    assert_non_null(text);
    if (i < 2) {
      assert_true(strncmp(text, "segment,side,X_mm,Y_mm,Z_mm,alpha_deg,beta_deg,", 47) == 0);
      assert_non_null(strstr(text, i ? "\nlateral,1," : "\nupper,0,"));
    }
    if (i == 2) {
      assert_non_null(strstr(text, "<svg"));
      assert_non_null(strstr(text, "x, anterior (mm)"));
      assert_non_null(strstr(text, "</svg>"));
    }
    if (i == 3) {
      assert_non_null(strstr(text, "\"corners\""));
      assert_non_null(strstr(text, "\"max_opening_mm\""));
      assert_non_null(strstr(text, "jaw_default.yaml"));
    }
    free(text);
  }
  assert_int_equal(run_leftovers(dir, "out"), 0);
#endif
  /* the kinematic model of Fig. 5.2 alone: corner C at X 15 mm, beta 34 degrees */
  assert_int_equal(run_cli(dir, "--jehn -o jehn"), 0);
  snprintf(p, sizeof(p), "%s/jehn/envelope.json", dir);
  char *json = read_all(p, NULL);
  assert_non_null(json);
  const char *c = strstr(json, "\"C\": {");
  assert_non_null(c);
  assert_true(fabs(json_number(c, "X_mm") - 15) < 1e-9 &&
              fabs(json_number(c, "beta_deg") - 34) < 1e-9);
  assert_non_null(strstr(json, "\"model\": null"));
  free(json);
  for (int i = 0; i < 4; ++i) {
    snprintf(p, sizeof(p), "%s/jehn/%s", dir, files[i]);
    assert_true(file_exists(p));
  }
  /* bad input: a usage error or a failed load, and no output directory */
  static const char *const bad[][2] = {
      {"missing.yaml -o bad", "1"},
      {"%s/examples/jaw_default.yaml -o bad --bogus", "2"},
      {"%s/examples/jaw_default.yaml -o bad --step-deg abc", "2"},
      {"%s/examples/jaw_default.yaml -o bad --step-deg 0", "2"},
      {"%s/examples/jaw_default.yaml", "2"},
      {"%s/examples/jaw_default.yaml --jehn -o bad", "2"},
      {"--jehn -o bad --path nosuch", "2"},
      {"--jehn -o cli.log/bad", "1"}, /* a file where the directory's parent would be */
  };
  for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); ++i) {
    snprintf(args, sizeof(args), bad[i][0], JAW_SOURCE_DIR);
    int rc = run_cli(dir, args);
    snprintf(p, sizeof(p), "%s/cli.log", dir);
    char *log = read_all(p, NULL);
    print_message("jawsim envelope %s: exit %d: %s", args, rc, log ? log : "");
    free(log);
    assert_int_equal(rc, atoi(bad[i][1]));
    snprintf(p, sizeof(p), "%s/bad", dir);
    assert_false(file_exists(p));
    assert_int_equal(run_leftovers(dir, "bad"), 0);
  }
  rm_rf(dir);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fig52_corners),
      cmocka_unit_test(test_teeth_upper_border),
      cmocka_unit_test(test_cli),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
