/* jawsim mesh-info: what a mesh file holds, and what is wrong with it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char *unit_name(jaw_length_unit u) {
  return u == JAW_LENGTH_UNIT_M ? "m" : u == JAW_LENGTH_UNIT_CM ? "cm" : "mm";
}

/* The unit a file's size suggests for jaw anatomy (5-200 mm across): the largest edge of its
 * box in file units. */
static const char *unit_guess(double extent, const char **hint) {
  *hint = "";
  if (extent >= 20 && extent <= 400) return "mm";
  if (extent >= 2 && extent < 20) {
    *hint = " (--unit cm)";
    return "cm";
  }
  if (extent >= 0.02 && extent <= 0.4) {
    *hint = " (--unit m)";
    return "m";
  }
  return "unknown (no unit gives a jaw of 20-400 mm)";
}

/* A JSON string's text (quotes and backslashes escaped, control characters dropped). */
static void json_text(const char *s) {
  for (; *s; ++s) {
    if (*s == '"' || *s == '\\')
      printf("\\%c", *s);
    else if ((unsigned char)*s >= 0x20)
      putchar(*s);
  }
}

int jaw_cli_mesh_info(int argc, char **argv) {
  const char *file = NULL;
  int json = 0;
  jaw_length_unit unit = JAW_LENGTH_UNIT_MM;
  for (int i = 0; i < argc; ++i) {
    if (!strcmp(argv[i], "--json"))
      json = 1;
    else if (!strcmp(argv[i], "--unit") && i + 1 < argc) {
      if (jaw_length_unit_parse(argv[++i], &unit, NULL) != JAW_STATUS_OK) {
        fprintf(stderr, "jawsim mesh-info: --unit wants mm, cm or m, got '%s'\n", argv[i]);
        return 2;
      }
    } else if (!file && argv[i][0] != '-')
      file = argv[i];
    else {
      fprintf(stderr, "usage: jawsim mesh-info FILE [--unit mm|cm|m] [--json]\n");
      return 2;
    }
  }
  if (!file) {
    fprintf(stderr, "usage: jawsim mesh-info FILE [--unit mm|cm|m] [--json]\n");
    return 2;
  }
  jaw_mesh_load_def ld = jaw_mesh_load_def_default();
  ld.unit = unit;
  jaw_mesh *m = NULL;
  jaw_mesh_report r;
  jaw_warnings w;
  memset(&w, 0, sizeof(w));
  jaw_error err;
  jaw_error_clear(&err);
  if (jaw_mesh_load(file, &ld, &m, &r, &w, &err) != JAW_STATUS_OK) {
    jaw_cli_print_error(&err);
    return 1;
  }
  enum { SHOW = 5 };
  int pairs[2 * SHOW];
  long nself = 0;
  if (jaw_mesh_self_intersections(m, SHOW, pairs, &nself, &err) != JAW_STATUS_OK) {
    jaw_cli_print_error(&err);
    jaw_mesh_destroy(m);
    return 1;
  }
  double size[3], extent = 0, diag = 0, scale = jaw_length_unit_scale(unit);
  for (int k = 0; k < 3; ++k) {
    size[k] = r.bbox_max[k] - r.bbox_min[k];
    extent = fmax(extent, size[k] / scale);
    diag += size[k] * size[k];
  }
  diag = sqrt(diag);
  const char *hint, *guess = unit_guess(extent, &hint);
  const char *orient = !r.oriented ? "inconsistent"
                       : !r.closed ? "consistent (open: no inside)"
                       : r.flipped ? "inside out in the file (reversed at load)"
                                   : "consistent, outward";
  if (json) {
    printf("{\n  \"file\": \"");
    json_text(file);
    printf("\",\n  \"unit\": \"%s\",\n", unit_name(unit));
    printf("  \"input_vertices\": %d,\n  \"input_triangles\": %d,\n  \"vertices\": %d,\n"
           "  \"triangles\": %d,\n  \"welded_vertices\": %d,\n  \"degenerate_removed\": %d,\n",
           r.input_vertices, r.input_triangles, m->num_vertices, m->num_triangles,
           r.welded_vertices, r.degenerate_removed);
    printf("  \"boundary_edges\": %d,\n  \"nonmanifold_edges\": %d,\n  \"inconsistent_edges\": "
           "%d,\n  \"components\": %d,\n  \"closed\": %s,\n  \"oriented\": %s,\n  \"flipped\": "
           "%s,\n",
           r.boundary_edges, r.nonmanifold_edges, r.inconsistent_edges, r.components,
           r.closed ? "true" : "false", r.oriented ? "true" : "false",
           r.flipped ? "true" : "false");
    printf("  \"volume_mm3\": %s%.6g,\n  \"self_intersecting_pairs\": %ld,\n",
           r.closed ? "" : "null, \"volume_if_closed_mm3\": ", r.signed_volume_mm3, nself);
    printf("  \"bbox_min_mm\": [%.6g, %.6g, %.6g],\n  \"bbox_max_mm\": [%.6g, %.6g, %.6g],\n",
           r.bbox_min[0], r.bbox_min[1], r.bbox_min[2], r.bbox_max[0], r.bbox_max[1],
           r.bbox_max[2]);
    printf("  \"unit_guess\": \"%s\",\n  \"warnings\": [", guess);
    for (int i = 0; i < w.count; ++i) {
      printf("%s\n    \"", i ? "," : "");
      json_text(w.msg[i]);
      printf("\"");
    }
    printf("%s]\n}\n", w.count ? "\n  " : "");
  } else {
    printf("%s: %d triangles, %d vertices", file, m->num_triangles, m->num_vertices);
    if (r.welded_vertices || r.degenerate_removed)
      printf(" (the file: %d vertices, %d triangles; %d vertices welded, %d degenerate "
             "triangles dropped)",
             r.input_vertices, r.input_triangles, r.welded_vertices, r.degenerate_removed);
    printf("\n  closed              %s (%d boundary edges, %d non-manifold edges)\n",
           r.closed ? "yes" : "NO", r.boundary_edges, r.nonmanifold_edges);
    printf("  orientation         %s", orient);
    if (r.inconsistent_edges) printf(" (%d edges disagree)", r.inconsistent_edges);
    printf("\n  components          %d\n", r.components);
    if (r.closed) printf("  volume              %.6g mm^3\n", r.signed_volume_mm3);
    printf("  self-intersections  %ld triangle pairs", nself);
    for (long i = 0; i < nself && i < SHOW; ++i)
      printf("%s%d/%d", i ? ", " : " (", pairs[2 * i], pairs[2 * i + 1]);
    printf("%s\n", nself > SHOW ? ", ...)" : nself ? ")" : "");
    printf("  bounding box        [%.4g, %.4g, %.4g] .. [%.4g, %.4g, %.4g] mm (%.4g x %.4g x %.4g, "
           "diagonal %.4g)\n",
           r.bbox_min[0], r.bbox_min[1], r.bbox_min[2], r.bbox_max[0], r.bbox_max[1], r.bbox_max[2],
           size[0], size[1], size[2], diag);
    printf("  unit                read as %s; its size suggests %s%s\n", unit_name(unit), guess,
           strcmp(guess, unit_name(unit)) ? hint : "");
    for (int i = 0; i < w.count; ++i)
      printf("  warning: %s\n", w.msg[i]);
  }
  jaw_mesh_destroy(m);
  return 0;
}
