/* jawsim gltf: a run's or a motion's result directory as one glTF 2.0 binary file. */
#include "gltf_cmd.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "jawsim/gltf.h"

#define GLTF_USAGE                                                                                 \
  "usage: jawsim gltf DIR [-o FILE.glb] [--model MODEL.yaml] [--max-triangles N]\n"                \
  "                   [--maps T1,T2,...|none] [--fps F] [--band MM] [--no-paths]\n"                \
  "  DIR              a result directory of jawsim run (trace.csv) or jawsim articulate\n"         \
  "                   (poses.csv)\n"                                                               \
  "  -o FILE.glb      the file to write (default DIR/animation.glb)\n"                             \
  "  --model FILE     the model the directory was made with (default DIR/model.yaml)\n"            \
  "  --max-triangles  most triangles of one mesh; larger ones are simplified for display\n"        \
  "                   (default 60000; 0: no limit)\n"                                              \
  "  --maps           times (s) of per-vertex contact maps of the dentition, one scene each\n"     \
  "                   (default: the time of the peak occlusal force in contacts.csv)\n"            \
  "  --fps F          keyframes per second (default: every frame of the trace)\n"                  \
  "  --band MM        the contact maps' colour band, mm (default 1)\n"                             \
  "  --no-paths       no muscle and ligament lines\n"

static int usage_error(const char *fmt, const char *arg) {
  if (fmt) {
    fprintf(stderr, "jawsim gltf: ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\n");
  }
  fputs(GLTF_USAGE, stderr);
  return 2;
}

/* A finite number filling the whole of s. */
static int parse_number(const char *s, double *out) {
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (end == s || *end || errno || !isfinite(v)) return 0;
  *out = v;
  return 1;
}

/* "T1,T2,..." or "none" into def->map_times_s. */
static int parse_maps(const char *s, jaw_gltf_def *def) {
  if (!strcmp(s, "none")) {
    def->num_maps = 0;
    return 1;
  }
  def->num_maps = 0;
  char buf[1024];
  if (strlen(s) >= sizeof(buf)) return 0;
  strcpy(buf, s);
  for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
    double t;
    if (def->num_maps >= JAW_GLTF_MAX_MAPS || !parse_number(tok, &t) || t < 0) return 0;
    def->map_times_s[def->num_maps++] = t;
  }
  return def->num_maps > 0;
}

int jaw_cli_gltf(int argc, char **argv) {
  const char *dir = NULL, *out = NULL, *model_path = NULL;
  jaw_gltf_def def = jaw_gltf_def_default();
  for (int i = 0; i < argc; ++i) {
    const char *a = argv[i];
    int has = i + 1 < argc;
    double v;
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      fputs(GLTF_USAGE, stdout);
      return 0;
    } else if ((!strcmp(a, "-o") || !strcmp(a, "--output")) && has) {
      out = argv[++i];
    } else if (!strcmp(a, "--model") && has) {
      model_path = argv[++i];
    } else if (!strcmp(a, "--max-triangles") && has) {
      if (!parse_number(argv[++i], &v) || v < 0 || v > 2e9 || v != floor(v))
        return usage_error("--max-triangles wants a whole number >= 0, got '%s'", argv[i]);
      def.max_triangles = (int)v;
    } else if (!strcmp(a, "--maps") && has) {
      if (!parse_maps(argv[++i], &def))
        return usage_error("--maps wants times in s separated by commas (at most 16), or "
                           "none, got '%s'",
                           argv[i]);
    } else if (!strcmp(a, "--fps") && has) {
      if (!parse_number(argv[++i], &v) || v <= 0 || v > 100000)
        return usage_error("--fps wants a rate in (0, 100000] Hz, got '%s'", argv[i]);
      def.fps = v;
    } else if (!strcmp(a, "--band") && has) {
      if (!parse_number(argv[++i], &v) || v <= 0 || v > 1000)
        return usage_error("--band wants a width in (0, 1000] mm, got '%s'", argv[i]);
      def.band_mm = v;
    } else if (!strcmp(a, "--no-paths")) {
      def.paths = 0;
    } else if (a[0] == '-' || dir) {
      return usage_error("unexpected argument '%s'", a);
    } else {
      dir = a;
    }
  }
  if (!dir) return usage_error(NULL, NULL);
  size_t n = strlen(dir);
  while (n > 1 && dir[n - 1] == '/')
    --n;
  char model_buf[1200], out_buf[1200];
  if (!model_path) {
    snprintf(model_buf, sizeof(model_buf), "%.*s/model.yaml", (int)n, dir);
    model_path = model_buf;
  }
  if (!out) {
    snprintf(out_buf, sizeof(out_buf), "%.*s/animation.glb", (int)n, dir);
    out = out_buf;
  }
  jaw_error err;
  jaw_error_clear(&err);
  jaw_model *model = NULL;
  if (jaw_model_load(model_path, &model, &err) != JAW_STATUS_OK) {
    jaw_cli_print_error(&err);
    fprintf(stderr,
            "jawsim gltf: no model to draw: give the one %s was made with (--model "
            "MODEL.yaml; jawsim run writes it as DIR/model.yaml)\n",
            dir);
    return 1;
  }
  jaw_gltf_summary s;
  jaw_status st = jaw_gltf_write(model, dir, out, &def, &s, &err);
  jaw_model_destroy(model);
  if (st != JAW_STATUS_OK) {
    jaw_cli_print_error(&err);
    fprintf(stderr, "jawsim gltf: nothing was written\n");
    return 1;
  }
  printf("jawsim: %s: %.2f MB, %d keyframes over %.3f s from %s\n", out, (double)s.file_bytes / 1e6,
         s.num_keyframes, s.duration_s, s.trace_path);
  printf("  meshes     %d (%ld triangles", s.num_body_meshes, s.num_triangles);
  if (s.num_simplified) printf(", %d simplified to %d each", s.num_simplified, def.max_triangles);
  printf(")\n");
  if (def.paths)
    printf("  lines      %d muscle fibres, %d ligaments\n", s.num_muscle_lines,
           s.num_ligament_lines);
  for (int k = 0; k < s.num_maps; ++k) {
    printf("  scene %-4d contact map at %.3f s", k + 1, s.map_times_s[k]);
    if (isfinite(s.map_min_distance_mm[k]))
      printf(" (closest %.3f mm)", s.map_min_distance_mm[k]);
    else
      printf(" (nothing within %g mm)", def.band_mm);
    if (def.num_maps < 0) printf(", the peak occlusal force %.2f N", s.peak_occlusal_force_N);
    printf("\n");
  }
  if (s.num_maps == 0 && def.num_maps != 0)
    printf("  no contact map (%s)\n", isnan(s.peak_occlusal_force_N)
                                          ? "no contacts.csv or no occlusion pair"
                                          : "no frame at the peak occlusal force");
  return 0;
}
