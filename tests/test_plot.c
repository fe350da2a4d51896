/* jaw_plot_results: SVG plots from synthetic trace.csv / contacts.csv files. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "jawsim/output.h"
#include "sim_util.h"

/* Headers exactly as run.c write_headers() writes them. */
static const char *k_trace_header = "time_s,incisal_x_mm,incisal_y_mm,incisal_z_mm,"
                                    "condyle_left_x_mm,condyle_left_y_mm,condyle_left_z_mm,"
                                    "condyle_right_x_mm,condyle_right_y_mm,condyle_right_z_mm,"
                                    "mandible_x_mm,mandible_y_mm,mandible_z_mm,"
                                    "mandible_qw,mandible_qx,mandible_qy,mandible_qz";
static const char *k_contacts_header =
    "time_s,tmj_left_fx_N,tmj_left_fy_N,tmj_left_fz_N,tmj_left_count,"
    "tmj_right_fx_N,tmj_right_fy_N,tmj_right_fz_N,tmj_right_count,"
    "occlusal_fx_N,occlusal_fy_N,occlusal_fz_N,occlusal_count,"
    "other_fx_N,other_fy_N,other_fz_N,other_count,max_penetration_mm";

static char *make_dir(void) {
  static char dirs[8][64];
  static int n = 0;
  char *d = dirs[n++ % 8];
  snprintf(d, 64, "/tmp/jawsim-plot-XXXXXX");
  assert_non_null(mkdtemp(d));
  return d;
}

static void write_file(const char *dir, const char *name, const char *text) {
  char path[512];
  snprintf(path, sizeof(path), "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  assert_int_equal(fclose(f), 0);
}

static char *read_in(const char *dir, const char *name) {
  char path[512];
  snprintf(path, sizeof(path), "%s/%s", dir, name);
  return read_all(path, NULL);
}

static int exists_in(const char *dir, const char *name) {
  char path[512];
  snprintf(path, sizeof(path), "%s/%s", dir, name);
  return file_exists(path);
}

/* Number of directory entries (besides . and ..), to catch stray temp files. */
static int count_entries(const char *dir) {
  char cmd[600];
  snprintf(cmd, sizeof(cmd), "ls -A '%s' | wc -l", dir);
  FILE *p = popen(cmd, "r");
  assert_non_null(p);
  int n = -1;
  assert_int_equal(fscanf(p, "%d", &n), 1);
  pclose(p);
  return n;
}

/* Synthetic 5-row open/close trace (text in *buf, caller frees). */
static char *small_trace(void) {
  char *b = malloc(8192);
  int k = sprintf(b, "%s\n", k_trace_header);
  for (int i = 0; i < 5; ++i) {
    double t = 0.1 * i, o = 10.0 * (i < 3 ? i : 4 - i);
    k += sprintf(b + k,
                 "%.6f,%.17g,%.17g,%.17g,%.17g,45.425,%.17g,%.17g,-45.425,%.17g,0,0,0,1,0,0,0\n", t,
                 84.0 - 0.2 * o, 0.05 * i, -42.0 - o, 0.4 * o, -0.15 * o, 0.4 * o, -0.15 * o);
  }
  return b;
}

/* Synthetic 5-row contacts; occlusal force peaks at |(3,4,0)| = 5 N. */
static char *small_contacts(void) {
  char *b = malloc(8192);
  int k = sprintf(b, "%s\n", k_contacts_header);
  for (int i = 0; i < 5; ++i) {
    double t = 0.1 * i;
    double occl = i == 4 ? 1.0 : 0.0;
    k += sprintf(b + k, "%.6f,0,0,%.17g,2,0,0,%.17g,2,%.17g,%.17g,0,%d,0,0,0,0,0.001\n", t,
                 10.0 + i, 9.0 + i, 3.0 * occl, 4.0 * occl, i == 4 ? 3 : 0);
  }
  return b;
}

/* Point counts of every <polyline> of an SVG (returns how many polylines). */
static int polyline_points(const char *svg, long *counts, int max) {
  int n = 0;
  for (const char *p = strstr(svg, "<polyline"); p && n < max; p = strstr(p + 1, "<polyline")) {
    const char *q = strstr(p, " points=\"");
    assert_non_null(q);
    q += 9;
    const char *e = strchr(q, '"');
    assert_non_null(e);
    long c = 0;
    for (const char *s = q; s < e; ++s)
      if (*s == ',') ++c;
    counts[n++] = c;
  }
  return n;
}

/* Smallest pixel y among the points of polyline number idx. */
static double polyline_min_y(const char *svg, int idx) {
  const char *p = strstr(svg, "<polyline");
  for (int i = 0; i < idx && p; ++i)
    p = strstr(p + 1, "<polyline");
  assert_non_null(p);
  const char *q = strstr(p, " points=\"") + 9;
  const char *e = strchr(q, '"');
  double best = INFINITY;
  while (q < e) {
    char *end;
    strtod(q, &end);
    assert_true(*end == ',');
    double y = strtod(end + 1, &end);
    if (y < best) best = y;
    q = end;
    while (q < e && (*q == ' ' || *q == '\n'))
      ++q;
  }
  return best;
}

static void check_svg_shape(const char *svg) {
  assert_non_null(svg);
  assert_memory_equal(svg, "<svg", 4);
  assert_non_null(strstr(svg, "</svg>"));
}

static void test_plot_small(void **state) {
  (void)state;
  char *dir = make_dir();
  char *tr = small_trace(), *ct = small_contacts();
  write_file(dir, "trace.csv", tr);
  write_file(dir, "contacts.csv", ct);
  jaw_error err;
  jaw_error_clear(&err);
  assert_int_equal(jaw_plot_results(dir, &err), JAW_STATUS_OK);
  assert_int_equal(count_entries(dir), 4); /* no temp files left */

  char *path = read_in(dir, "incisal_path.svg");
  check_svg_shape(path);
  assert_non_null(strstr(path, "x, anterior (mm)"));
  assert_non_null(strstr(path, "z, superior (mm)"));
  assert_non_null(strstr(path, "y, subject\xe2\x80\x99s left (mm)"));
  assert_non_null(strstr(path, "Incisal point, sagittal"));
  assert_non_null(strstr(path, "Incisal point, frontal"));
  assert_non_null(strstr(path, "Incisal point, horizontal"));
  assert_non_null(strstr(path, "Condyles, sagittal"));
  assert_non_null(strstr(path, ">left condyle<"));
  assert_non_null(strstr(path, ">start<"));
  long cnt[16];
  /* 3 views of the incisal point (1 series) and of the condyles (2 series) */
  assert_int_equal(polyline_points(path, cnt, 16), 9);
  for (int i = 0; i < 9; ++i)
    assert_int_equal(cnt[i], 5);

  char *forces = read_in(dir, "forces.svg");
  check_svg_shape(forces);
  assert_non_null(strstr(forces, "time (s)"));
  assert_non_null(strstr(forces, "force (N)"));
  /* no opening column (no upper incisal point): the displacement, said so */
  assert_non_null(strstr(forces, "displacement (mm)"));
  assert_null(strstr(forces, "inter-incisal"));
  assert_non_null(strstr(forces, "TMJ left (peak 14.0 N)"));
  assert_non_null(strstr(forces, "TMJ right (peak 13.0 N)"));
  assert_non_null(strstr(forces, "occlusal (peak 5.0 N)"));
  /* opening max at row 2: |(-4, 0.1, -20)| = 20.40 mm */
  assert_non_null(strstr(forces, "incisal displacement (max 20.4 mm)"));
  assert_int_equal(polyline_points(forces, cnt, 16), 4);
  for (int i = 0; i < 4; ++i)
    assert_int_equal(cnt[i], 5);
  /* no locale or sign artefacts in numbers */
  assert_null(strstr(forces, "-0.00"));
  assert_null(strstr(path, "nan"));

  /* same input bytes -> same output bytes */
  assert_int_equal(jaw_plot_results(dir, &err), JAW_STATUS_OK);
  char *path2 = read_in(dir, "incisal_path.svg"), *forces2 = read_in(dir, "forces.svg");
  assert_string_equal(path, path2);
  assert_string_equal(forces, forces2);
  free(path);
  free(forces);
  free(path2);
  free(forces2);
  free(tr);
  free(ct);
  rm_rf(dir);
}

/* A trace with the inter-incisal opening column: that is what the opening panel draws. */
static void test_plot_opening_column(void **state) {
  (void)state;
  char *dir = make_dir();
  char *tr = small_trace(), *ct = small_contacts();
  /* the same rows with opening_mm = 0.3 + 1.5 x row number appended */
  char *b = malloc(16384);
  int k = 0, row = -1;
  for (const char *q = tr; *q; ++q) {
    if (*q == '\n') {
      k += row < 0 ? sprintf(b + k, ",opening_mm") : sprintf(b + k, ",%.17g", 0.3 + 1.5 * row);
      ++row;
    }
    b[k++] = *q;
  }
  b[k] = 0;
  write_file(dir, "trace.csv", b);
  write_file(dir, "contacts.csv", ct);
  jaw_error err;
  jaw_error_clear(&err);
  assert_int_equal(jaw_plot_results(dir, &err), JAW_STATUS_OK);
  char *forces = read_in(dir, "forces.svg");
  check_svg_shape(forces);
  assert_non_null(strstr(forces, "Inter-incisal opening (sagittal)"));
  assert_non_null(strstr(forces, "opening (mm)"));
  assert_non_null(strstr(forces, "inter-incisal opening (max 6.3 mm)"));
  assert_null(strstr(forces, "displacement"));
  free(forces);
  free(b);
  free(tr);
  free(ct);
  rm_rf(dir);
}

/* Columns are found by header name: reordered columns plus an unknown
 * extra column give byte-identical plots. */
static void test_plot_by_header_name(void **state) {
  (void)state;
  char *a = make_dir(), *b = make_dir();
  char *tr = small_trace(), *ct = small_contacts();
  write_file(a, "trace.csv", tr);
  write_file(a, "contacts.csv", ct);
  /* b: reverse the field order of every trace line and append a column */
  char *rev = malloc(16384);
  size_t k = 0;
  for (char *line = strtok(tr, "\n"); line; line = strtok(NULL, "\n")) {
    char *fld[32];
    int nf = 0;
    for (char *s = line;; ++s) {
      fld[nf++] = s;
      s = strchr(s, ',');
      if (!s) break;
      *s = 0;
    }
    for (int i = nf - 1; i >= 0; --i)
      k += (size_t)sprintf(rev + k, "%s%s", fld[i], i ? "," : "");
    k += (size_t)sprintf(rev + k, ",%s\r\n", nf && strcmp(fld[0], "time_s") == 0 ? "note" : "7");
  }
  write_file(b, "trace.csv", rev);
  write_file(b, "contacts.csv", ct);
  jaw_error err;
  assert_int_equal(jaw_plot_results(a, &err), JAW_STATUS_OK);
  assert_int_equal(jaw_plot_results(b, &err), JAW_STATUS_OK);
  const char *names[2] = {"incisal_path.svg", "forces.svg"};
  for (int i = 0; i < 2; ++i) {
    char *x = read_in(a, names[i]), *y = read_in(b, names[i]);
    assert_non_null(x);
    assert_non_null(y);
    assert_string_equal(x, y);
    free(x);
    free(y);
  }
  free(rev);
  free(tr);
  free(ct);
  rm_rf(a);
  rm_rf(b);
}

/* Many rows: polylines are decimated to at most 2000 points, and a
 * one-sample force spike survives the decimation. */
static void test_plot_large(void **state) {
  (void)state;
  char *dir = make_dir();
  const int n = 30000;
  char path[512];
  snprintf(path, sizeof(path), "%s/trace.csv", dir);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f, "%s\n", k_trace_header);
  unsigned s = 12345;
  for (int i = 0; i < n; ++i) {
    double t = 0.0001 * i, o = 20 * (1 - cos(2 * 3.14159265358979 * t / 3.0));
    s = s * 1103515245u + 12345u;
    double noise = 0.05 * ((double)(s >> 16 & 0x7fff) / 32767.0 - 0.5);
    fprintf(f, "%.6f,%.17g,%.17g,%.17g,%.17g,45,%.17g,%.17g,-45,%.17g,0,0,0,1,0,0,0\n", t,
            84 - 0.2 * o + noise, noise, -42 - o, 0.4 * o, -0.15 * o + noise, 0.4 * o, -0.15 * o);
  }
  assert_int_equal(fclose(f), 0);
  snprintf(path, sizeof(path), "%s/contacts.csv", dir);
  f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f, "%s\n", k_contacts_header);
  for (int i = 0; i < n; ++i) {
    double t = 0.0001 * i;
    double occl = i == 17777 ? 500.0 : 20 + 10 * sin(40 * t);
    fprintf(f, "%.6f,0,0,%.17g,1,0,0,%.17g,1,0,0,%.17g,3,0,0,0,0,0\n", t, 30 + sin(7 * t),
            30 + cos(7 * t), occl);
  }
  assert_int_equal(fclose(f), 0);
  jaw_error err;
  assert_int_equal(jaw_plot_results(dir, &err), JAW_STATUS_OK);
  char *svg = read_in(dir, "incisal_path.svg");
  check_svg_shape(svg);
  long cnt[16];
  assert_int_equal(polyline_points(svg, cnt, 16), 9);
  for (int i = 0; i < 9; ++i) {
    assert_true(cnt[i] <= 2000);
    assert_true(cnt[i] >= 50);
  }
  free(svg);
  svg = read_in(dir, "forces.svg");
  check_svg_shape(svg);
  assert_int_equal(polyline_points(svg, cnt, 16), 4);
  for (int i = 0; i < 4; ++i) {
    assert_true(cnt[i] <= 2000);
    assert_true(cnt[i] >= 50);
  }
  assert_non_null(strstr(svg, "occlusal (peak 500.0 N)"));
  /* the occlusal polyline (third) reaches the 500 N spike (y = 136 px with the
   * axis at 0..600 N over 76..436 px); all other samples are below 30 N (y > 400 px) */
  double ymin = polyline_min_y(svg, 2);
  assert_true(ymin < 140);
  free(svg);
  rm_rf(dir);
}

/* A missing file is JAW_STATUS_ERR_IO naming that file; nothing is written. */
static void test_plot_missing_file(void **state) {
  (void)state;
  char *dir = make_dir();
  jaw_error err;
  jaw_error_clear(&err);
  assert_int_equal(jaw_plot_results(dir, &err), JAW_STATUS_ERR_IO);
  assert_non_null(strstr(err.file, "trace.csv"));
  char *tr = small_trace();
  write_file(dir, "trace.csv", tr);
  jaw_error_clear(&err);
  assert_int_equal(jaw_plot_results(dir, &err), JAW_STATUS_ERR_IO);
  assert_non_null(strstr(err.file, "contacts.csv"));
  assert_false(exists_in(dir, "incisal_path.svg"));
  assert_false(exists_in(dir, "forces.svg"));
  assert_int_equal(count_entries(dir), 1);
  assert_int_equal(jaw_plot_results(NULL, &err), JAW_STATUS_ERR_INVALID);
  free(tr);
  rm_rf(dir);
}

/* Malformed content: JAW_STATUS_ERR_FORMAT naming file, line and column; nothing written. */
static void test_plot_malformed(void **state) {
  (void)state;
  char *dir = make_dir();
  char *tr = small_trace(), *ct = small_contacts();
  write_file(dir, "contacts.csv", ct);
  jaw_error err;
  char buf[4096];

  /* a non-number in a used column on line 4 */
  char *bad = strdup(tr);
  char *l4 = bad;
  for (int i = 0; i < 3; ++i)
    l4 = strchr(l4, '\n') + 1;
  char *c3 = l4;
  for (int i = 0; i < 3; ++i)
    c3 = strchr(c3, ',') + 1; /* start of incisal_z_mm */
  memcpy(c3, "abc", 3);
  write_file(dir, "trace.csv", bad);
  jaw_error_clear(&err);
  assert_int_equal(jaw_plot_results(dir, &err), JAW_STATUS_ERR_FORMAT);
  assert_non_null(strstr(err.file, "trace.csv"));
  assert_int_equal(err.line, 4);
  assert_int_equal(err.column, 4); /* the CSV column number of incisal_z_mm */
  assert_string_equal(err.key, "incisal_z_mm");
  jaw_error_format(&err, buf, sizeof(buf));
  print_message("%s\n", buf);
  free(bad);

  /* a short line (field count differs from the header) on line 3 of contacts */
  write_file(dir, "trace.csv", tr);
  bad = strdup(ct);
  char *l3 = strchr(strchr(bad, '\n') + 1, '\n') + 1;
  char *eol = strchr(l3, '\n');
  char *lastc = eol;
  while (*lastc != ',')
    --lastc;
  memmove(lastc, eol, strlen(eol) + 1); /* drop the last field */
  write_file(dir, "contacts.csv", bad);
  jaw_error_clear(&err);
  assert_int_equal(jaw_plot_results(dir, &err), JAW_STATUS_ERR_FORMAT);
  assert_non_null(strstr(err.file, "contacts.csv"));
  assert_int_equal(err.line, 3);
  jaw_error_format(&err, buf, sizeof(buf));
  print_message("%s\n", buf);
  free(bad);

  /* a header without a needed column */
  write_file(dir, "contacts.csv", "time_s,tmj_left_fx_N\n0,1\n");
  jaw_error_clear(&err);
  assert_int_equal(jaw_plot_results(dir, &err), JAW_STATUS_ERR_FORMAT);
  assert_non_null(strstr(err.file, "contacts.csv"));
  assert_int_equal(err.line, 1);
  assert_string_equal(err.key, "tmj_left_fy_N");

  /* empty file, and header without rows */
  write_file(dir, "contacts.csv", "");
  assert_int_equal(jaw_plot_results(dir, &err), JAW_STATUS_ERR_FORMAT);
  assert_non_null(strstr(err.file, "contacts.csv"));
  snprintf(buf, sizeof(buf), "%s\n", k_contacts_header);
  write_file(dir, "contacts.csv", buf);
  assert_int_equal(jaw_plot_results(dir, &err), JAW_STATUS_ERR_FORMAT);
  assert_non_null(strstr(err.message, "no data rows"));

  /* a non-finite value */
  bad = strdup(tr);
  char *v = strstr(bad, "\n0.100000,") + 10;
  memcpy(v, "inf", 3);
  while (v[3] != ',') /* make "inf" the whole field */
    memmove(v + 3, v + 4, strlen(v + 4) + 1);
  write_file(dir, "contacts.csv", ct);
  write_file(dir, "trace.csv", bad);
  jaw_error_clear(&err);
  assert_int_equal(jaw_plot_results(dir, &err), JAW_STATUS_ERR_FORMAT);
  assert_int_equal(err.line, 3);
  assert_string_equal(err.key, "incisal_x_mm");
  free(bad);

  assert_false(exists_in(dir, "incisal_path.svg"));
  assert_false(exists_in(dir, "forces.svg"));
  assert_int_equal(count_entries(dir), 2);
  free(tr);
  free(ct);
  rm_rf(dir);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_plot_small),          cmocka_unit_test(test_plot_opening_column),
      cmocka_unit_test(test_plot_by_header_name), cmocka_unit_test(test_plot_large),
      cmocka_unit_test(test_plot_missing_file),   cmocka_unit_test(test_plot_malformed),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
