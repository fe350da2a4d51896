/* jawsim view: the viewer page of the chew example, written by the command and checked in a
 * real headless Chromium: no console errors, every frame loaded, the mandible shown at the
 * trace's pose at two times, a drawn canvas, screenshots that change with time. Skipped
 * (with a message) where Chromium is absent or cannot start.
 *
 * Chromium (Debian's package, 156 here) renders the page's WebGL in software with:
 *   --headless=new                 the headless mode of current Chromium
 *   --no-sandbox                   needed as root (no user namespaces for the sandbox)
 *   --use-angle=swiftshader --enable-unsafe-swiftshader --disable-gpu-sandbox
 *                                  WebGL through ANGLE on SwiftShader (software Vulkan); the
 *                                  "unsafe" opt-in is what newer Chromium wants for it. (Without
 *                                  a GPU, Chromium 156 falls back to SwiftShader on its own;
 *                                  the flags make it so everywhere.)
 *   --user-data-dir=DIR            a fresh profile per run: no lock against another Chromium
 *   --virtual-time-budget=10000    let the page load and settle (10 s of virtual time; the
 *                                  page builds itself synchronously on load)
 *   --run-all-compositor-stages-before-draw --hide-scrollbars --window-size=1280,800
 *                                  screenshots of a composited frame of the page's layout
 * Set JAW_CHROMIUM to use another binary. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cjson/cJSON.h>
#include <cmocka.h>

#include "core/csv.h"
#include "jawsim/jawsim.h"
#include "jawsim/view.h"
#include "sim_util.h"

#define CHROMIUM_FLAGS                                                                             \
  "--headless=new --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader "               \
  "--disable-gpu-sandbox --no-first-run --no-default-browser-check --disable-extensions "          \
  "--mute-audio --hide-scrollbars --virtual-time-budget=10000 "                                    \
  "--run-all-compositor-stages-before-draw --window-size=1280,800"

/* Two moments of the chew run with different poses: opening (0.1 s) and near the peak
 * opening (0.295 s); screenshots at 0.1 s and at the peak occlusal force (1.945 s). */
static const double k_seek[2] = {0.1, 0.295};
static const double k_shot[2] = {0.1, 1.945};

static char g_dir[64];       /* temporary directory */
static char g_run[128];      /* the chew run */
static char g_page[160];     /* its view.html */
static char g_chromium[512]; /* the browser; "" when absent */
static char g_cli_out[4096]; /* what jawsim view printed */
static int g_cli_rc = -1;
static int g_started; /* 1: Chromium ran the page (test_browser) */

/* Run a shell command; its stdout (and stderr when `merge`) into a new buffer (*out, may
 * be NULL); the exit code, -1 when it did not exit. */
static int run(const char *cmd, int merge, char **out) {
  char full[4096];
  snprintf(full, sizeof(full), "%s%s", cmd, merge ? " 2>&1" : "");
  FILE *p = popen(full, "r");
  if (!p) return -1;
  size_t cap = 1 << 16, n = 0;
  char *buf = malloc(cap);
  for (;;) {
    if (n + 4096 > cap) buf = realloc(buf, cap *= 2);
    size_t k = fread(buf + n, 1, cap - n - 1, p);
    if (k == 0) break;
    n += k;
  }
  buf[n] = 0;
  int st = pclose(p);
  if (out)
    *out = buf;
  else
    free(buf);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static long file_size(const char *path) {
  struct stat sb;
  return stat(path, &sb) == 0 ? (long)sb.st_size : -1;
}

static int group_setup(void **state) {
  (void)state;
  char model[600];
#ifdef JAW_TEST_SANITIZED
  /* the sanitizer build: the chew example's first 0.3 s (the Release build runs all of it
   * and takes it to the browser) */
  if (write_example_model(g_dir, model, "chew.yaml", "simulation:\n  duration_s: 0.3\n") != 0)
    return -1;
#else
  if (make_temp_dir(g_dir, "view") != 0) return -1;
  snprintf(model, sizeof(model), "%s/examples/chew.yaml", JAW_SOURCE_DIR);
#endif
  snprintf(g_run, sizeof(g_run), "%s/run", g_dir);
  snprintf(g_page, sizeof(g_page), "%s/view.html", g_run);
  char cmd[1024];
  snprintf(cmd, sizeof(cmd), "%s run %s -o %s --points", JAW_CLI_PATH, model, g_run);
  char *out = NULL;
  int rc = run(cmd, 1, &out);
  if (rc != 0) {
    fprintf(stderr, "%s\n%s\n", cmd, out);
    free(out);
    return -1;
  }
  free(out);
  /* the page, through the command */
  snprintf(cmd, sizeof(cmd), "%s view %s", JAW_CLI_PATH, g_run);
  g_cli_rc = run(cmd, 1, &out);
  snprintf(g_cli_out, sizeof(g_cli_out), "%s", out);
  free(out);
  /* the browser: in the Release build only. Its checks are of the page, the same bytes in
   * either build; the C code that writes the page runs under the sanitizers in the tests
   * above. */
#ifdef JAW_TEST_SANITIZED
  printf("chromium: the browser checks run in the Release build\n");
  g_chromium[0] = 0;
  return 0;
#endif
  const char *env = getenv("JAW_CHROMIUM");
  snprintf(g_chromium, sizeof(g_chromium), "%s", env && *env ? env : "/usr/bin/chromium");
  snprintf(cmd, sizeof(cmd), "timeout -k 5 60 '%s' --version", g_chromium);
  char *ver = NULL;
  if (run(cmd, 0, &ver) != 0) {
    printf("chromium: '%s --version' failed (%s): the browser checks are skipped\n", g_chromium,
           ver ? ver : "");
    g_chromium[0] = 0;
  } else {
    printf("browser: %s", ver);
  }
  free(ver);
  return 0;
}

static int group_teardown(void **state) {
  (void)state;
  if (g_dir[0]) rm_rf(g_dir);
  return 0;
}

/* The page's test report for #test=T1,T2, or NULL with *why set ("" and NULL: Chromium could
 * not start, so the test is skipped). */
static cJSON *browser_report(const char **why) {
  char cmd[2048];
  snprintf(cmd, sizeof(cmd),
           "timeout -k 5 90 '%s' " CHROMIUM_FLAGS " --user-data-dir=%s/profile-dom --dump-dom "
           "'file://%s#test=%.17g,%.17g' 2>%s/chromium-dom.log",
           g_chromium, g_dir, g_page, k_seek[0], k_seek[1], g_dir);
  char *dom = NULL;
  int rc = run(cmd, 0, &dom);
  *why = NULL;
  if (!strstr(dom, "<html")) {
    printf("chromium did not start or load the page (exit %d); see %s/chromium-dom.log\n", rc,
           g_dir);
    char log[600];
    snprintf(log, sizeof(log), "tail -5 %s/chromium-dom.log", g_dir);
    if (system(log) != 0) printf("(no log)\n");
    free(dom);
    *why = "";
    return NULL;
  }
  const char *p = strstr(dom, "id=\"jawsim-test-report\"");
  const char *s = p ? strchr(p, '>') : NULL;
  const char *e = s ? strstr(s, "</pre>") : NULL;
  if (!e || e == s + 1) {
    free(dom);
    *why = "the page wrote no test report (a script error before its end?)";
    return NULL;
  }
  /* the element's text, with HTML's escapes undone */
  size_t n = (size_t)(e - s - 1);
  char *json = malloc(n + 1);
  size_t k = 0;
  for (const char *q = s + 1; q < e;) {
    static const char *const ent[4][2] = {
        {"&amp;", "&"}, {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}};
    int hit = 0;
    for (int i = 0; i < 4 && !hit; ++i)
      if (!strncmp(q, ent[i][0], strlen(ent[i][0]))) {
        json[k++] = ent[i][1][0];
        q += strlen(ent[i][0]);
        hit = 1;
      }
    if (!hit) json[k++] = *q++;
  }
  json[k] = 0;
  free(dom);
  cJSON *r = cJSON_Parse(json);
  if (!r) printf("report: %s\n", json);
  free(json);
  if (!r) *why = "the test report is not JSON";
  return r;
}

/* The command wrote a page of a sensible size, every inlined script closed once. */
static void test_page_written(void **state) {
  (void)state;
  printf("%s", g_cli_out);
  assert_int_equal(g_cli_rc, 0);
  assert_non_null(strstr(g_cli_out, "view.html"));
  long size = file_size(g_page);
  printf("page: %s, %.2f MB\n", g_page, size / 1e6);
  assert_true(size > 1000000);   /* three.js alone is 0.85 MB */
  assert_true(size < 15000000L); /* aim: well under 15 MB */
  long len = 0;
  char *html = read_all(g_page, &len);
  assert_non_null(html);
  int open = 0, close = 0;
  for (const char *p = html; (p = strstr(p, "<script")); ++p)
    ++open;
  for (const char *p = html; (p = strstr(p, "</script")); ++p)
    ++close;
  assert_int_equal(open, 5); /* error collector, data, three.js, OrbitControls, viewer */
  assert_int_equal(close, 5);
  assert_null(strstr(html, "@@JAWSIM_")); /* every template marker replaced */
  free(html);
}

/* A failed write leaves the previous page and no temporary file; bad arguments are refused. */
static void test_failures(void **state) {
  (void)state;
  char bad[128], cmd[1024], path[256];
  snprintf(bad, sizeof(bad), "%s/bad", g_dir);
  assert_int_equal(mkdir(bad, 0755), 0);
  snprintf(cmd, sizeof(cmd), "ln -s %s/trace.csv %s/contacts.csv %s/", g_run, g_run, bad);
  assert_int_equal(system(cmd), 0);
  snprintf(path, sizeof(path), "%s/contact_points.csv", bad);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f, "time_s,pair,region,x_mm,y_mm,z_mm,nx,ny,nz,depth_mm,force_N\n"
             "0.1,occlusion,36,1,2,3,0,0,1,0.01,5\n"
             "0.1,occlusion,36,1,2,oops,0,0,1,0.01,5\n");
  fclose(f);
  snprintf(path, sizeof(path), "%s/view.html", bad);
  f = fopen(path, "w");
  assert_non_null(f);
  fputs("previous page", f);
  fclose(f);
  char *out = NULL;
  snprintf(cmd, sizeof(cmd), "%s view %s --model %s/model.yaml", JAW_CLI_PATH, bad, g_run);
  assert_int_equal(run(cmd, 1, &out), 1);
  printf("%s", out);
  assert_non_null(strstr(out, "contact_points.csv:3:6")); /* file:line:column */
  free(out);
  long len = 0;
  char *prev = read_all(path, &len);
  assert_string_equal(prev, "previous page");
  free(prev);
  snprintf(cmd, sizeof(cmd), "ls -A %s | grep -c tmp", bad);
  assert_int_equal(run(cmd, 1, &out), 1); /* grep found nothing */
  free(out);
  /* no model.yaml in the directory, an unwritable page, a wrong command line */
  snprintf(cmd, sizeof(cmd), "%s view %s", JAW_CLI_PATH, bad);
  assert_int_equal(run(cmd, 1, NULL), 1);
  snprintf(cmd, sizeof(cmd), "%s view %s -o %s/no/such/dir/v.html", JAW_CLI_PATH, g_run, g_dir);
  assert_int_equal(run(cmd, 1, NULL), 1);
  snprintf(cmd, sizeof(cmd), "%s view %s --max-triangles -3", JAW_CLI_PATH, g_run);
  assert_int_equal(run(cmd, 1, NULL), 2);
  snprintf(cmd, sizeof(cmd), "%s view", JAW_CLI_PATH);
  assert_int_equal(run(cmd, 1, NULL), 2);
  /* the library refuses a bad def and names its field */
  jaw_model *m = NULL;
  jaw_error err;
  snprintf(path, sizeof(path), "%s/model.yaml", g_run);
  assert_int_equal(jaw_model_load(path, &m, &err), JAW_STATUS_OK);
  jaw_view_def def = jaw_view_def_default();
  def.max_contact_points = 0;
  snprintf(path, sizeof(path), "%s/never.html", g_dir);
  assert_int_equal(jaw_view_write(m, g_run, path, &def, NULL, &err), JAW_STATUS_ERR_INVALID);
  assert_string_equal(err.key, "max_contact_points");
  assert_false(file_exists(path));
  /* a budget of a tenth of the run's contact points keeps every k-th output step */
  def = jaw_view_def_default();
  jaw_view_summary s;
  assert_int_equal(jaw_view_write(m, g_run, path, &def, &s, &err), JAW_STATUS_OK);
  long all = s.contact_points_read;
  assert_true(all >= 100);
  def.max_contact_points = all / 10;
  assert_int_equal(jaw_view_write(m, g_run, path, &def, &s, &err), JAW_STATUS_OK);
  printf("budget %ld: %ld of %ld points, stride %d, %.2f MB\n", def.max_contact_points,
         s.contact_points_kept, s.contact_points_read, s.contact_stride, s.file_bytes / 1e6);
  assert_true(s.contact_points_kept <= def.max_contact_points);
  assert_true(s.contact_points_kept > def.max_contact_points / 3);
  assert_true(s.contact_stride > 1);
  assert_int_equal(s.file_bytes, file_size(path));
  jaw_model_destroy(m);
}

/* The rotation and position of the trace's mandible at row r, as the page composes them. */
static void trace_pose(const jaw_csv_table *t, int r, double R[9], double p[3]) {
  double x = jaw_csv_at(t, r, 0), y = jaw_csv_at(t, r, 1), z = jaw_csv_at(t, r, 2);
  double w = jaw_csv_at(t, r, 3), a = jaw_csv_at(t, r, 4), b = jaw_csv_at(t, r, 5);
  double c = jaw_csv_at(t, r, 6);
  const double m[9] = {1 - 2 * (b * b + c * c), 2 * (a * b - w * c),     2 * (a * c + w * b),
                       2 * (a * b + w * c),     1 - 2 * (a * a + c * c), 2 * (b * c - w * a),
                       2 * (a * c - w * b),     2 * (b * c + w * a),     1 - 2 * (a * a + b * b)};
  memcpy(R, m, sizeof(m));
  p[0] = x;
  p[1] = y;
  p[2] = z;
}

/* In the browser: no errors, every frame, the mandible at the trace's poses, a drawn canvas. */
static void test_browser(void **state) {
  (void)state;
  if (!g_chromium[0]) {
    printf("skipped: no Chromium\n");
    skip();
  }
  assert_int_equal(g_cli_rc, 0);
  const char *why = NULL;
  cJSON *r = browser_report(&why);
  if (!r && why && !*why) {
    printf("skipped: Chromium cannot start here\n");
    skip();
  }
  g_started = 1;
  if (!r) fail_msg("%s", why);
  char *text = cJSON_PrintUnformatted(r);
  printf("report: %.1200s%s\n", text, strlen(text) > 1200 ? " ..." : "");
  free(text);
  /* (1) no console errors */
  cJSON *errors = cJSON_GetObjectItem(r, "errors");
  assert_true(cJSON_IsArray(errors));
  cJSON *e;
  cJSON_ArrayForEach(e, errors) printf("page error: %s\n", e->valuestring);
  assert_int_equal(cJSON_GetArraySize(errors), 0);
  assert_true(cJSON_IsTrue(cJSON_GetObjectItem(r, "ready")));
  if (!cJSON_IsTrue(cJSON_GetObjectItem(r, "webgl"))) {
    cJSON_Delete(r);
    printf("skipped: this Chromium offers no WebGL\n");
    skip();
  }
  /* (2) every row of trace.csv is a frame */
  static const char *const cols[8] = {"mandible_x_mm", "mandible_y_mm", "mandible_z_mm",
                                      "mandible_qw",   "mandible_qx",   "mandible_qy",
                                      "mandible_qz",   "time_s"};
  char path[256];
  snprintf(path, sizeof(path), "%s/trace.csv", g_run);
  jaw_csv_table t;
  jaw_error err;
  assert_int_equal(jaw_csv_read(path, cols, 8, &t, &err), JAW_STATUS_OK);
  assert_int_equal(cJSON_GetObjectItem(r, "frameCount")->valueint, t.num_rows);
  /* (3) at each time, the frame nearest to it, the mandible at its pose */
  cJSON *seeks = cJSON_GetObjectItem(r, "seeks");
  assert_int_equal(cJSON_GetArraySize(seeks), 2);
  double first[16] = {0};
  for (int k = 0; k < 2; ++k) {
    cJSON *s = cJSON_GetArrayItem(seeks, k);
    int fr = cJSON_GetObjectItem(s, "frame")->valueint;
    assert_true(fr >= 0 && fr < t.num_rows);
    double tf = jaw_csv_at(&t, fr, 7);
    assert_true(fabs(tf - k_seek[k]) < 1e-9); /* the chew trace has a row at each */
    assert_true(fabs(cJSON_GetObjectItem(s, "time_s")->valuedouble - tf) < 1e-12);
    cJSON *mx = cJSON_GetObjectItem(s, "matrix");
    assert_int_equal(cJSON_GetArraySize(mx), 16);
    double M[16], R[9], p[3];
    for (int i = 0; i < 16; ++i)
      M[i] = cJSON_GetArrayItem(mx, i)->valuedouble;
    trace_pose(&t, fr, R, p);
    /* three.js elements are column-major: element (row i, column j) at [4 j + i] */
    double dr = 0, dp = 0;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j)
        dr = fmax(dr, fabs(M[4 * j + i] - R[3 * i + j]));
      dp = fmax(dp, fabs(M[12 + i] - p[i]));
      assert_true(fabs(M[4 * i + 3]) == 0.0);
    }
    assert_true(M[15] == 1.0);
    printf("t = %g s: frame %d, rotation within %.3g, position within %.3g mm; "
           "%d non-background pixels (%.1f %%), checksum %s\n",
           k_seek[k], fr, dr, dp, cJSON_GetObjectItem(s, "nonBackground")->valueint,
           100 * cJSON_GetObjectItem(s, "fraction")->valuedouble,
           cJSON_GetObjectItem(s, "checksum")->valuestring);
    assert_true(dr <= 1e-9);
    assert_true(dp <= 1e-6);
    /* (5) the canvas is drawn: a fair part of it is not background */
    assert_true(cJSON_GetObjectItem(s, "fraction")->valuedouble > 0.05);
    if (k == 0)
      memcpy(first, M, sizeof(M));
    else {
      /* the two poses differ (the jaw opens by some 7 mm between them) */
      double d = 0;
      for (int i = 0; i < 16; ++i)
        d = fmax(d, fabs(M[i] - first[i]));
      assert_true(d > 0.01);
      assert_string_not_equal(
          cJSON_GetObjectItem(s, "checksum")->valuestring,
          cJSON_GetObjectItem(cJSON_GetArrayItem(seeks, 0), "checksum")->valuestring);
    }
  }
  jaw_csv_free(&t);
  cJSON_Delete(r);
}

/* (4) Screenshots at two times differ. */
static void test_screenshots(void **state) {
  (void)state;
  if (!g_chromium[0]) {
    printf("skipped: no Chromium\n");
    skip();
  }
  assert_int_equal(g_cli_rc, 0);
  char *png[2];
  long len[2];
  for (int k = 0; k < 2; ++k) {
    char shot[256], cmd[2048];
    snprintf(shot, sizeof(shot), "%s/shot%d.png", g_dir, k);
    snprintf(cmd, sizeof(cmd),
             "timeout -k 5 90 '%s' " CHROMIUM_FLAGS " --user-data-dir=%s/profile-%d "
             "--screenshot=%s 'file://%s#seek=%.17g' >%s/chromium-shot%d.log 2>&1",
             g_chromium, g_dir, k, shot, g_page, k_shot[k], g_dir, k);
    int rc = run(cmd, 0, NULL);
    png[k] = read_all(shot, &len[k]);
    if (!png[k]) {
      printf("no screenshot (chromium exit %d, log %s/chromium-shot%d.log)\n", rc, g_dir, k);
      if (k) free(png[0]);
      if (g_started) fail_msg("Chromium ran the page but took no screenshot");
      printf("skipped: Chromium cannot start here\n");
      skip();
    }
    printf("screenshot at %g s: %ld bytes\n", k_shot[k], len[k]);
    assert_true(len[k] > 20000); /* a drawn page, not an empty one */
    assert_memory_equal(png[k], "\x89PNG\r\n\x1a\n", 8);
  }
  assert_true(len[0] != len[1] || memcmp(png[0], png[1], (size_t)len[0]) != 0);
  free(png[0]);
  free(png[1]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_page_written),
      cmocka_unit_test(test_failures),
      cmocka_unit_test(test_browser),
      cmocka_unit_test(test_screenshots),
  };
  return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
