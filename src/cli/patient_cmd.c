/* jawsim patient: a patient's meshes and landmarks to a model directory. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

static void patient_usage(FILE *f) {
  fprintf(f,
          "usage: jawsim patient --mandible MESH --skull MESH --landmarks FILE -o DIR [options]\n"
          "  --mandible MESH        the mandible (with its teeth unless --lower-teeth)\n"
          "  --skull MESH           the maxilla or the skull (with the upper teeth unless\n"
          "                         --upper-teeth)\n"
          "  --landmarks FILE       3D Slicer markups (.mrk.json, .fcsv) or CSV name,x,y,z,\n"
          "                         digitised on the meshes (README, \"Landmark files\")\n"
          "  -o DIR                 the model directory: model.yaml, registration.json, ...\n"
          "options:\n"
          "  --lower-teeth MESH     separate lower teeth\n"
          "  --upper-teeth MESH     separate upper teeth\n"
          "  --fossae LEFT,RIGHT    glenoid fossa meshes (default: generated, each condyle\n"
          "                         swept along its condylar path)\n"
          "  --fossae-from-skull    the fossae are the skull mesh around each condyle\n"
          "  --unit mm|cm|m         unit of the mesh files (default mm)\n"
          "  --frame lps|ras        anatomical frame of the mesh files (default lps)\n"
          "  --landmark-unit U      unit of a CSV landmark file (default mm)\n"
          "  --template MODEL.yaml  the model mapped onto the patient (default: the default\n"
          "                         anatomy, %s/jaw_default.yaml)\n"
          "  --program FILE         a model file whose program is carried over (repeatable;\n"
          "                         default with the default template: open_close, chew and\n"
          "                         clench)\n"
          "  --no-programs          carry no program over\n"
          "  --name NAME            model name (default patient)\n"
          "  --max-move MM          longest projection of a point onto bone (default 5)\n"
          "  --scale-forces         scale maximum muscle forces by the size ratio squared\n"
          "  --keep-overlap         report an interpenetration of the rest pose, do not\n"
          "                         resolve it (default: the mandible is moved down, a\n"
          "                         generated fossa raised, until clear)\n",
          JAW_TEMPLATE_DIR);
}

static int copy_arg(char *dst, size_t n, const char *src, const char *opt) {
  if (strlen(src) >= n) {
    fprintf(stderr, "jawsim patient: %s: path too long\n", opt);
    return -1;
  }
  snprintf(dst, n, "%s", src);
  return 0;
}

int jaw_cli_patient(int argc, char **argv) {
  jaw_patient_def d = jaw_patient_def_default();
  const char *out = NULL;
  int no_programs = 0;
  char tmpl[JAW_PATH_LEN];
  snprintf(tmpl, sizeof(tmpl), "%s/jaw_default.yaml", JAW_TEMPLATE_DIR);
  int own_template = 0;
  for (int i = 0; i < argc; ++i) {
    const char *a = argv[i];
    const char *v = i + 1 < argc ? argv[i + 1] : NULL;
    int rc = 0;
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      patient_usage(stdout);
      return 0;
    } else if (!strcmp(a, "--no-programs")) {
      no_programs = 1;
      continue;
    } else if (!strcmp(a, "--scale-forces")) {
      d.scale_forces = 1;
      continue;
    } else if (!strcmp(a, "--fossae-from-skull")) {
      d.fossae_from_skull = 1;
      continue;
    } else if (!strcmp(a, "--keep-overlap")) {
      d.keep_overlap = 1;
      continue;
    }
    if (!v) {
      fprintf(stderr, "jawsim patient: unknown argument or missing value: '%s'\n", a);
      patient_usage(stderr);
      return 2;
    }
    ++i;
    if (!strcmp(a, "-o") || !strcmp(a, "--output"))
      out = v;
    else if (!strcmp(a, "--mandible"))
      rc = copy_arg(d.mandible, sizeof(d.mandible), v, a);
    else if (!strcmp(a, "--skull"))
      rc = copy_arg(d.skull, sizeof(d.skull), v, a);
    else if (!strcmp(a, "--lower-teeth"))
      rc = copy_arg(d.lower_teeth, sizeof(d.lower_teeth), v, a);
    else if (!strcmp(a, "--upper-teeth"))
      rc = copy_arg(d.upper_teeth, sizeof(d.upper_teeth), v, a);
    else if (!strcmp(a, "--landmarks"))
      rc = copy_arg(d.landmarks, sizeof(d.landmarks), v, a);
    else if (!strcmp(a, "--template")) {
      rc = copy_arg(tmpl, sizeof(tmpl), v, a);
      own_template = 1;
    } else if (!strcmp(a, "--name"))
      rc = copy_arg(d.name, sizeof(d.name), v, a);
    else if (!strcmp(a, "--fossae")) {
      const char *comma = strchr(v, ',');
      if (!comma || comma == v || !comma[1]) {
        fprintf(stderr, "jawsim patient: --fossae wants LEFT,RIGHT, got '%s'\n", v);
        return 2;
      }
      if ((size_t)(comma - v) >= sizeof(d.fossa_left)) rc = -1;
      if (rc == 0) {
        memcpy(d.fossa_left, v, (size_t)(comma - v));
        d.fossa_left[comma - v] = 0;
        rc = copy_arg(d.fossa_right, sizeof(d.fossa_right), comma + 1, a);
      }
    } else if (!strcmp(a, "--unit") || !strcmp(a, "--landmark-unit")) {
      jaw_length_unit u;
      if (jaw_length_unit_parse(v, &u, NULL) != JAW_STATUS_OK) {
        fprintf(stderr, "jawsim patient: %s wants mm, cm or m, got '%s'\n", a, v);
        return 2;
      }
      if (!strcmp(a, "--unit"))
        d.unit = u;
      else
        d.landmark_unit = u;
    } else if (!strcmp(a, "--frame")) {
      if (!strcmp(v, "lps") || !strcmp(v, "LPS"))
        d.mesh_frame = JAW_POINT_FRAME_LPS;
      else if (!strcmp(v, "ras") || !strcmp(v, "RAS"))
        d.mesh_frame = JAW_POINT_FRAME_RAS;
      else {
        fprintf(stderr, "jawsim patient: --frame wants lps or ras, got '%s'\n", v);
        return 2;
      }
    } else if (!strcmp(a, "--max-move")) {
      char *end;
      d.max_move_mm = strtod(v, &end);
      if (*end || !(d.max_move_mm > 0)) {
        fprintf(stderr, "jawsim patient: --max-move wants a length > 0 in mm, got '%s'\n", v);
        return 2;
      }
    } else if (!strcmp(a, "--program")) {
      if (d.num_programs >= JAW_PATIENT_MAX_PROGRAMS) {
        fprintf(stderr, "jawsim patient: at most %d --program files\n", JAW_PATIENT_MAX_PROGRAMS);
        return 2;
      }
      rc = copy_arg(d.programs[d.num_programs++], JAW_PATH_LEN, v, a);
    } else {
      fprintf(stderr, "jawsim patient: unknown argument '%s'\n", a);
      patient_usage(stderr);
      return 2;
    }
    if (rc) return 2;
  }
  if (!out || !d.mandible[0] || !d.skull[0] || !d.landmarks[0]) {
    fprintf(stderr, "jawsim patient: --mandible, --skull, --landmarks and -o are required\n");
    patient_usage(stderr);
    return 2;
  }
  snprintf(d.template_model, sizeof(d.template_model), "%s", tmpl);
  if (!own_template && d.num_programs == 0 && !no_programs) {
    static const char *const progs[] = {"open_close", "chew", "clench"};
    for (int k = 0; k < 3; ++k)
      snprintf(d.programs[d.num_programs++], JAW_PATH_LEN, "%s/%s.yaml", JAW_TEMPLATE_DIR,
               progs[k]);
  }
  if (no_programs) d.num_programs = 0;
  jaw_patient_summary s;
  jaw_warnings w;
  memset(&w, 0, sizeof(w));
  jaw_error err;
  jaw_error_clear(&err);
  if (jaw_patient_build(&d, out, &s, &w, &err) != JAW_STATUS_OK) {
    jaw_cli_print_error(&err);
    for (int k = 0; k < w.count; ++k)
      fprintf(stderr, "  warning: %s\n", w.msg[k]);
    return 1;
  }
  printf("jawsim patient: %s/model.yaml (report %s/registration.json)\n", out, out);
  printf("  landmarks used / estimated     %d / %d\n", s.landmarks_used, s.landmarks_estimated);
  printf("  similarity scale                %.4f (rotation %.2f deg after the frame)\n", s.scale,
         s.rotation_deg);
  int named = s.residual_max_landmark[0] && s.residual_max_mm >= 0.0005;
  printf("  landmark residual rms / max     %.3f / %.3f mm%s%s%s\n", s.residual_rms_mm,
         s.residual_max_mm, named ? " (" : "", named ? s.residual_max_landmark : "",
         named ? ")" : "");
  printf("  points placed on bone           %d", s.points_projected);
  if (s.projection_max_what[0])
    printf(" (longest %.2f mm: %s)", s.projection_max_mm, s.projection_max_what);
  printf(", refused %d\n", s.points_refused);
  printf("  muscle rest length ratio        %.4f (%s) .. %.4f (%s)\n", s.length_ratio_min,
         s.length_ratio_min_muscle, s.length_ratio_max, s.length_ratio_max_muscle);
  printf("  mandible mass                   %.4f kg (%s)\n", s.mass_kg,
         s.mass_from_volume ? "from its volume" : "estimated from its size");
  if (s.tmj_analytic[0] || s.tmj_analytic[1])
    printf("  joints                          %s: the analytic path constraint (%.1f / %.1f deg, "
           "%s)\n",
           s.tmj_analytic[0] && s.tmj_analytic[1] ? "both"
           : s.tmj_analytic[0]                    ? "left"
                                                  : "right",
           s.fossa_slope_deg[0], s.fossa_slope_deg[1],
           s.fossa_from_landmarks[0] ? "through the eminence landmarks" : "slope group CG");
  if (s.fossa_generated[0])
    printf("  fossae                          generated: each condyle swept along a %.1f / "
           "%.1f deg path (%s)\n",
           s.fossa_slope_deg[0], s.fossa_slope_deg[1],
           s.fossa_from_landmarks[0] ? "through the eminence landmarks" : "slope group CG");
  else if (s.fossae_from_skull)
    printf("  fossae                          the skull's underside around each condyle, made "
           "solids\n");
  else if (!s.tmj_analytic[0] || !s.tmj_analytic[1])
    printf("  fossae                          given\n");
  if (s.max_penetration_mm > 0)
    printf("  rest pose interpenetration      %.3f mm (%s): %s\n", s.max_penetration_mm,
           s.max_penetration_pair, d.keep_overlap ? "kept (--keep-overlap)" : "resolved");
  else
    printf("  rest pose interpenetration      none\n");
  if (s.mandible_moved_mm > 0 || s.fossa_raised_mm[0] > 0 || s.fossa_raised_mm[1] > 0)
    printf("  resolved by                     mandible %.3f mm down, fossae raised %.3f / %.3f "
           "mm\n",
           s.mandible_moved_mm, s.fossa_raised_mm[0], s.fossa_raised_mm[1]);
  if (s.teeth_found)
    printf("  lower teeth                     %d found in the teeth mesh (regions and bite "
           "points from them)\n",
           s.teeth_found);
  printf("  programs                        %d\n", s.num_programs_written);
  printf("  warnings                        %d\n", w.count + w.dropped);
  for (int k = 0; k < w.count; ++k)
    printf("    %s\n", w.msg[k]);
  return 0;
}
