/* jawsim view DIR [--model MODEL.yaml] [-o FILE.html] [--max-triangles N] [--max-points N]:
 * one self-contained HTML page that plays the run in 3D (jawsim/view.h). */
#include "view_cmd.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "jawsim/view.h"

static void usage(FILE *f) {
  fprintf(f, "usage: jawsim view DIR [--model MODEL.yaml] [-o FILE.html] [--max-triangles N]\n"
             "                  [--max-points N] [--title TEXT]\n"
             "  writes DIR/view.html (or FILE.html): the run in 3D with its plots, one file that\n"
             "  any web browser opens without a server. The model is DIR/model.yaml (written by\n"
             "  jawsim run) unless --model names one; contact points need jawsim run --points.\n"
             "  --max-triangles N  most triangles of one mesh on the page (default 20000;\n"
             "                     0: every triangle)\n"
             "  --max-points N     most contact points on the page (default 250000); beyond,\n"
             "                     every k-th output step's points are kept\n");
}

/* A whole decimal integer in [lo, hi]. */
static int parse_long(const char *s, long lo, long hi, long *out) {
  char *end;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (errno || end == s || *end || v < lo || v > hi) return 0;
  *out = v;
  return 1;
}

int jaw_cli_view(int argc, char **argv) {
  const char *dir = NULL, *model_path = NULL, *out = NULL, *title = NULL;
  jaw_view_def def = jaw_view_def_default();
  for (int i = 0; i < argc; ++i) {
    const char *a = argv[i];
    long v;
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      usage(stdout);
      return 0;
    } else if (!strcmp(a, "--model") && i + 1 < argc) {
      model_path = argv[++i];
    } else if ((!strcmp(a, "-o") || !strcmp(a, "--output")) && i + 1 < argc) {
      out = argv[++i];
    } else if (!strcmp(a, "--title") && i + 1 < argc) {
      title = argv[++i];
    } else if (!strcmp(a, "--max-triangles") && i + 1 < argc) {
      if (!parse_long(argv[++i], 0, INT_MAX, &v)) {
        fprintf(stderr, "jawsim view: --max-triangles wants a whole number >= 0, got '%s'\n",
                argv[i]);
        return 2;
      }
      def.max_triangles = (int)v;
    } else if (!strcmp(a, "--max-points") && i + 1 < argc) {
      if (!parse_long(argv[++i], 1, LONG_MAX, &v)) {
        fprintf(stderr, "jawsim view: --max-points wants a whole number >= 1, got '%s'\n", argv[i]);
        return 2;
      }
      def.max_contact_points = v;
    } else if (a[0] == '-') {
      fprintf(stderr, "jawsim view: unknown option '%s'\n", a);
      usage(stderr);
      return 2;
    } else if (!dir) {
      dir = a;
    } else {
      fprintf(stderr, "jawsim view: one result directory, got '%s' and '%s'\n", dir, a);
      return 2;
    }
  }
  if (!dir) {
    usage(stderr);
    return 2;
  }
  def.title = title;
  char model_buf[4096];
  if (!model_path) {
    if ((size_t)snprintf(model_buf, sizeof(model_buf), "%s/model.yaml", dir) >= sizeof(model_buf)) {
      fprintf(stderr, "jawsim view: result directory path too long\n");
      return 2;
    }
    model_path = model_buf;
  }
  jaw_error err;
  jaw_error_clear(&err);
  jaw_model *model = NULL;
  if (jaw_model_load(model_path, &model, &err) != JAW_STATUS_OK) {
    jaw_cli_print_error(&err);
    if (model_path == model_buf)
      fprintf(stderr, "jawsim view: DIR/model.yaml is written by jawsim run; for another "
                      "directory name the model with --model MODEL.yaml\n");
    return 1;
  }
  jaw_view_summary s;
  jaw_status st = jaw_view_write(model, dir, out, &def, &s, &err);
  jaw_model_destroy(model);
  if (st != JAW_STATUS_OK) {
    jaw_cli_print_error(&err);
    return 1;
  }
  printf("view: %s (%.1f MB)\n", s.path, (double)s.file_bytes / 1e6);
  printf("  %d frames over %.3f s from %s\n", s.num_frames, s.duration_s, s.trace_path);
  printf("  %d meshes, %ld triangles", s.num_meshes, s.num_triangles);
  if (s.num_simplified) printf(" (%d simplified for display)", s.num_simplified);
  printf(", %d muscle fibres%s\n", s.num_fibres, s.has_muscles ? "" : " (no muscles.csv)");
  if (s.contact_points_read == 0)
    printf("  no contact points (jawsim run --points writes them)\n");
  else if (s.contact_stride > 1 || s.contact_points_kept < s.contact_points_read)
    printf("  %ld of %ld contact points (the points of 1 output step in %d, at most %d a "
           "step)\n",
           s.contact_points_kept, s.contact_points_read, s.contact_stride,
           def.max_points_per_frame);
  else
    printf("  %ld contact points\n", s.contact_points_kept);
  if (!s.has_contacts) printf("  no contacts.csv: no force plots\n");
  return 0;
}
