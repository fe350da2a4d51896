/* jawsim envelope: the Posselt envelope of border movements of a model's incisal point
 * (jawsim/envelope.h). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "progress.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: jawsim envelope MODEL.yaml -o DIR [--no-teeth] [--step-deg D] [--step-mm M]\n"
          "                       [--x-max MM] [--hinge-deg D] [--path SPEC]\n"
          "       jawsim envelope --jehn -o DIR [options]\n"
          "  the border movements of the incisal point with the 4-DOF kinematic model (Jehn\n"
          "  2021 Fig. 5.2): DIR/sagittal.csv, frontal.csv, envelope.svg, envelope.json\n"
          "  -o DIR        output directory (replaced as a whole, or left as it was on an error)\n"
          "  --no-teeth    the kinematic bounds alone bound the upper border (Fig. 5.2; the\n"
          "                teeth are still checked); by default tooth contact (the occlusion\n"
          "                pair) does\n"
          "  --step-deg D  resolution of the rotations, degrees (0.01..10; default 0.5)\n"
          "  --step-mm M   resolution of the condylar translation, mm (0.01..10; default 0.25)\n"
          "  --x-max MM    largest forward translation X, mm (default 15, Table 5.1)\n"
          "  --hinge-deg D end of the hinge opening B, degrees (default 16)\n"
          "  --path SPEC   both condylar paths instead of the model's: RG|CG|TG, line:DEG,\n"
          "                cubic:A,B,C,D, cubic:wen|artisynth, piecewise:ALPHA,X_ATS,X_PP[,X_ATC]\n"
          "  --jehn        no model: the kinematic model of Jehn 2021 (ArtiSynth incisal point,\n"
          "                slope group CG) with the kinematic bounds alone, as Fig. 5.2\n");
}

/* A whole-string number into *v; 0 when `s` is not one. */
static int parse_number(const char *s, double *v) {
  char *end;
  double x = strtod(s, &end);
  if (end == s || *end || !isfinite(x)) return 0;
  *v = x;
  return 1;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct progress_state {
  jaw_cli_progress line;
  double t0; /* s, monotonic */
} progress_state;

static void progress(void *user, int done, int total) {
  progress_state *ps = user;
  jaw_cli_progress_show(&ps->line, done, total, now_s() - ps->t0);
}

int jaw_cli_envelope(int argc, char **argv) {
  const char *path = NULL, *out = NULL;
  jaw_envelope_def def = jaw_envelope_def_default();
  jaw_condylar_path_def cpath;
  int has_path = 0, jehn = 0;
  for (int i = 0; i < argc; ++i) {
    const char *a = argv[i];
    double *num = NULL;
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      usage(stdout);
      return 0;
    } else if ((!strcmp(a, "-o") || !strcmp(a, "--output")) && i + 1 < argc)
      out = argv[++i];
    else if (!strcmp(a, "--no-teeth"))
      def.teeth = 0;
    else if (!strcmp(a, "--jehn"))
      jehn = 1;
    else if (!strcmp(a, "--path") && i + 1 < argc) {
      jaw_error perr;
      jaw_error_clear(&perr);
      if (jaw_condylar_path_parse(argv[++i], &cpath, &perr) != JAW_STATUS_OK) {
        fprintf(stderr, "jawsim envelope: --path: %s\n", perr.message);
        return 2;
      }
      has_path = 1;
    } else if (!strcmp(a, "--step-deg"))
      num = &def.step_deg;
    else if (!strcmp(a, "--step-mm"))
      num = &def.step_mm;
    else if (!strcmp(a, "--x-max"))
      num = &def.hi.X;
    else if (!strcmp(a, "--hinge-deg"))
      num = &def.hinge_deg;
    else if (!path && a[0] != '-')
      path = a;
    else {
      fprintf(stderr, "jawsim envelope: %s '%s'\n",
              a[0] == '-' ? "unknown option" : "unexpected argument", a);
      usage(stderr);
      return 2;
    }
    if (num && (i + 1 >= argc || !parse_number(argv[i + 1], num))) {
      fprintf(stderr, "jawsim envelope: %s wants a number, got '%s'\n", a,
              i + 1 < argc ? argv[i + 1] : "nothing");
      return 2;
    }
    if (num) ++i;
  }
  if (!out || (!path) == !jehn) {
    if (path && jehn) fprintf(stderr, "jawsim envelope: --jehn takes no model file\n");
    usage(stderr);
    return 2;
  }
  if (jehn) def.teeth = 0;
  double t0 = now_s();
  jaw_error err;
  jaw_error_clear(&err);
  if (jaw_envelope_def_check(&def, &err) != JAW_STATUS_OK) {
    jaw_cli_print_error(&err);
    return 2;
  }
  jaw_model *m = NULL;
  jaw_envelope *e = NULL;
  jaw_kin_def kin = jaw_kin_def_default();
  jaw_status st = JAW_STATUS_OK;
  if (!jehn) {
    st = jaw_model_load(path, &m, &err);
    if (st == JAW_STATUS_OK) st = jaw_kin_def_from_model(m, &kin, &err);
  }
  if (has_path) kin.path[0] = kin.path[1] = cpath;
  double t_load = now_s() - t0;
  progress_state ps;
  jaw_cli_progress_init(&ps.line, "tracing the envelope", "steps", 0);
  ps.t0 = now_s();
  def.progress = progress;
  def.progress_user = &ps;
  if (st == JAW_STATUS_OK) st = jaw_envelope_create(m, &kin, &def, &e, &err);
  if (st == JAW_STATUS_OK) st = jaw_envelope_trace(e, &err);
  if (st == JAW_STATUS_OK) st = jaw_envelope_write(e, out, path, &err);
  jaw_cli_progress_end(&ps.line);
  if (st != JAW_STATUS_OK) {
    jaw_cli_print_error(&err);
    fprintf(stderr, "jawsim envelope: no results were written\n");
    jaw_envelope_destroy(e);
    jaw_model_destroy(m);
    return 1;
  }
  jaw_envelope_summary s;
  jaw_envelope_get_summary(e, &s);
  printf("jawsim envelope: %s, upper border by %s (%d + %d points, %ld pose queries; load "
         "%.2f s, trace and write %.2f s)\n",
         jehn ? "the kinematic model of Jehn 2021" : path,
         def.teeth ? "tooth contact" : "the kinematic bounds", s.num_sagittal, s.num_frontal,
         s.queries, t_load, now_s() - ps.t0);
  printf("  corner      X mm   beta deg   incisal x, y, z mm          gap mm\n");
  static const char *const names[JAW_ENVELOPE_CORNER_COUNT] = {"A", "B", "C", "D"};
  for (int c = 0; c < JAW_ENVELOPE_CORNER_COUNT; ++c) {
    const jaw_envelope_point *p = &s.corner[c];
    printf("  %-6s %9.3f %10.3f   %8.3f %8.3f %8.3f", names[c], p->q.X, p->q.beta, p->ip_mm[0],
           p->ip_mm[1], p->ip_mm[2]);
    if (isnan(p->gap_mm))
      printf("          -\n");
    else if (isinf(p->gap_mm))
      printf("   beyond reach\n");
    else
      printf("   %8.3f%s\n", p->gap_mm, p->tooth_limited ? " (teeth)" : "");
  }
  printf("  max opening %.2f mm (distance %.2f mm), protrusion %.2f mm, laterotrusion left %.2f "
         "mm, right %.2f mm\n",
         s.max_opening_mm, s.max_opening_distance_mm, s.max_protrusion_mm, s.laterotrusion_left_mm,
         s.laterotrusion_right_mm);
  if (!isnan(s.min_gap_mm))
    printf("  teeth: %d points held by contact, %d penetrating, smallest gap %.3f mm\n",
           s.tooth_limited, s.penetrating, s.min_gap_mm);
  if (s.out_of_bounds)
    printf("  %d border poses leave the alpha or Z bounds (largest |alpha| %.2f deg)\n",
           s.out_of_bounds, s.max_abs_alpha_deg);
  printf("results: %s/sagittal.csv, frontal.csv, envelope.svg, envelope.json\n", out);
  jaw_envelope_destroy(e);
  jaw_model_destroy(m);
  return 0;
}
