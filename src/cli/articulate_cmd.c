/* jawsim articulate: the mandible moved kinematically along a motion or an articulator
 * program; contact per pose and tooth, the interference report, articulator values. */
#define _XOPEN_SOURCE 700
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "progress.h"

static void usage(FILE *f) {
  fprintf(
      f, "usage: jawsim articulate MODEL.yaml MOTION -o DIR [options]\n"
         "  MOTION is a CSV file (jawsim/articulate.h, README \"Virtual articulator\"):\n"
         "           time_s,x_mm,y_mm,z_mm,qw,qx,qy,qz       6-DOF poses (quaternion)\n"
         "           time_s,x_mm,y_mm,z_mm,rz_deg,ry_deg,rx_deg  Euler angles, R = R1 R2 R3 in\n"
         "                                                   the columns' order\n"
         "           time_s,X_mm,..,gamma_deg                kinematic poses\n"
         "           a jawsim run's trace.csv                its mandible poses\n"
         "           time_s,incisal_x_mm,incisal_y_mm,incisal_z_mm\n"
         "                                                   an incisal path (inverse kinematics)\n"
         "  or an articulator movement: protrusion, laterotrusion_left, laterotrusion_right,\n"
         "           opening, retrusion, or 'program' (the five in turn)\n"
         "options:\n"
         "  -o DIR                    results: poses.csv, gaps.csv, interferences.csv,\n"
         "                            articulator.json, summary.json\n"
         "  --frame model|condylar|occlusal   the frame of a pose CSV (default model)\n"
         "  --contact MM              a tooth touches at this gap or less (default 0.1)\n"
         "  --band MM                 contact points are kept below this gap (default 0.2)\n"
         "  --exact                   each tooth's gap is FCL's exact distance, at any distance\n"
         "  --every N                 check every N-th pose (default 1)\n"
         "  --threads N               threads that check the poses (default 0: one per processor;\n"
         "                            the results are the same bits whatever N; 1 with --points)\n"
         "  --points                  also contact_points.csv: every contact point of every pose\n"
         "  --maps                    proximity maps of both dentitions (PLY, coloured): the\n"
         "                            minimum over the motion, proximity_{lower,upper}_min.ply\n"
         "  --map-band MM             the maps' band (default 1)\n"
         "  --map-every N             the minimum map takes every N-th checked pose (default 10)\n"
         "  --map-at T                also the maps at the pose at time T, s (repeatable, 8)\n"
         "articulator settings (movements):\n"
         "  --inclination DEG         sagittal condylar inclination (default 30)\n"
         "  --bennett DEG             Bennett angle (default 15)\n"
         "  --side-shift MM           immediate side shift (default 0.5)\n"
         "  --incisal-guidance DEG    incisal guidance, protrusive (default 55)\n"
         "  --lateral-guidance DEG    incisal guidance, lateral (default 43)\n"
         "  --distance MM             excursion (default 5; opening 20, retrusion 1)\n"
         "  --duration S              each movement out and back (default 1)\n"
         "  --rate HZ                 poses per second (default 1000)\n");
}

static void progress(void *user, double done, double total, jaw_progress_unit unit, double wall) {
  if (unit == JAW_PROGRESS_UNIT_POSES) jaw_cli_progress_show(user, done, total, wall);
}

static int number(const char *opt, const char *v, double *out) {
  char *end = NULL;
  double x = v ? strtod(v, &end) : NAN;
  if (!v || end == v || *end || !isfinite(x)) {
    fprintf(stderr, "jawsim articulate: %s wants a number, got '%s'\n", opt, v ? v : "");
    return -1;
  }
  *out = x;
  return 0;
}

int jaw_cli_articulate(int argc, char **argv) {
  const char *model_path = NULL, *motion_arg = NULL, *out = NULL, *frame = "model";
  jaw_articulate_run_def rd = jaw_articulate_run_def_default();
  jaw_articulator_program prog = jaw_articulator_program_default();
  double distance = NAN, duration = 1, every = 1, map_every = 10, threads = 0;
  for (int i = 0; i < argc; ++i) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    double *target = NULL;
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      usage(stdout);
      return 0;
    } else if (!strcmp(a, "-o") && v)
      out = v, ++i;
    else if (!strcmp(a, "--frame") && v)
      frame = v, ++i;
    else if (!strcmp(a, "--exact"))
      rd.articulate.exact_regions = 1;
    else if (!strcmp(a, "--points"))
      rd.points = 1;
    else if (!strcmp(a, "--maps"))
      rd.maps = 1;
    else if (!strcmp(a, "--map-band"))
      target = &rd.map_band_mm, rd.maps = 1;
    else if (!strcmp(a, "--map-every"))
      target = &map_every, rd.maps = 1;
    else if (!strcmp(a, "--map-at")) {
      if (rd.num_map_times >= JAW_ARTIC_MAX_MAP_TIMES) {
        fprintf(stderr, "jawsim articulate: at most %d --map-at times\n", JAW_ARTIC_MAX_MAP_TIMES);
        return 2;
      }
      target = &rd.map_times_s[rd.num_map_times++];
      rd.maps = 1;
    } else if (!strcmp(a, "--contact"))
      target = &rd.articulate.contact_mm;
    else if (!strcmp(a, "--band"))
      target = &rd.articulate.band_mm;
    else if (!strcmp(a, "--every"))
      target = &every;
    else if (!strcmp(a, "--threads"))
      target = &threads;
    else if (!strcmp(a, "--inclination"))
      target = &prog.articulator.condylar_inclination_deg;
    else if (!strcmp(a, "--bennett"))
      target = &prog.articulator.bennett_deg;
    else if (!strcmp(a, "--side-shift"))
      target = &prog.articulator.side_shift_mm;
    else if (!strcmp(a, "--incisal-guidance"))
      target = &prog.articulator.incisal_guidance_deg;
    else if (!strcmp(a, "--lateral-guidance"))
      target = &prog.articulator.lateral_guidance_deg;
    else if (!strcmp(a, "--distance"))
      target = &distance;
    else if (!strcmp(a, "--duration"))
      target = &duration;
    else if (!strcmp(a, "--rate"))
      target = &prog.rate_hz;
    else if (a[0] == '-') {
      fprintf(stderr, "jawsim articulate: unknown option '%s'\n", a);
      usage(stderr);
      return 2;
    } else if (!model_path)
      model_path = a;
    else if (!motion_arg)
      motion_arg = a;
    else {
      fprintf(stderr, "jawsim articulate: unexpected argument '%s'\n", a);
      return 2;
    }
    if (target) {
      if (number(a, v, target)) return 2;
      ++i;
    }
  }
  if (!model_path || !motion_arg || !out) {
    usage(stderr);
    return 2;
  }
  if (!(every >= 1 && every <= 1e6 && every == floor(every))) {
    fprintf(stderr, "jawsim articulate: --every wants a whole number >= 1\n");
    return 2;
  }
  rd.every = (int)every;
  if (!(map_every >= 1 && map_every <= 1e6 && map_every == floor(map_every))) {
    fprintf(stderr, "jawsim articulate: --map-every wants a whole number >= 1\n");
    return 2;
  }
  rd.map_every = (int)map_every;
  if (!(threads >= 0 && threads <= JAW_ARTIC_MAX_THREADS && threads == floor(threads))) {
    fprintf(stderr, "jawsim articulate: --threads wants a whole number 0..%d\n",
            JAW_ARTIC_MAX_THREADS);
    return 2;
  }
  rd.articulate.threads = (int)threads;
  int fr = jaw_motion_frame_from_name(frame);
  if (fr < 0) {
    fprintf(stderr, "jawsim articulate: --frame '%s': model, condylar or occlusal\n", frame);
    return 2;
  }
  /* an articulator movement or program, or a file */
  int mv = jaw_articulator_movement_from_name(motion_arg);
  int is_program = mv >= 0 || !strcmp(motion_arg, "program");
  if (is_program) {
    static const double dflt[JAW_ARTIC_MOVEMENT_COUNT] = {5, 5, 5, 20, 1};
    prog.num_moves = 0;
    for (int k = 0; k < JAW_ARTIC_MOVEMENT_COUNT; ++k) {
      if (mv >= 0 && k != mv) continue;
      jaw_articulator_move *m = &prog.moves[prog.num_moves++];
      m->kind = (jaw_articulator_movement)k;
      m->distance_mm = isnan(distance) ? dflt[k] : distance;
      m->duration_s = duration;
      m->returns = 1;
    }
    rd.program = &prog;
  } else if (access(motion_arg, R_OK) != 0) {
    fprintf(stderr,
            "jawsim articulate: '%s' is neither a readable motion file nor a movement "
            "(protrusion, laterotrusion_left, laterotrusion_right, opening, retrusion, "
            "program)\n",
            motion_arg);
    return 2;
  }
  jaw_error err;
  jaw_error_clear(&err);
  jaw_model *model = NULL;
  if (jaw_model_load(model_path, &model, &err) != JAW_STATUS_OK) {
    jaw_cli_print_error(&err);
    return 1;
  }
  jaw_motion *motion = NULL;
  jaw_status st;
  if (is_program) {
    jaw_kin_def k;
    st = jaw_kin_def_from_model(model, &k, &err);
    if (st == JAW_STATUS_OK) st = jaw_articulator_motion(&prog, &k, &motion, &err);
  } else
    st = jaw_motion_read_csv(motion_arg, model, (jaw_motion_frame)fr, &motion, &err);
  if (st != JAW_STATUS_OK) {
    jaw_cli_print_error(&err);
    jaw_model_destroy(model);
    return 1;
  }
  jaw_cli_progress ps;
  jaw_cli_progress_init(&ps, "checking poses", "poses", 0);
  rd.out_dir = out;
  rd.progress = progress;
  rd.progress_user = &ps;
  jaw_articulate_summary s;
  st = jaw_articulate_run(model, motion, &rd, &s, &err);
  jaw_cli_progress_end(&ps);
  if (st != JAW_STATUS_OK) {
    jaw_cli_print_error(&err);
    fprintf(stderr, "jawsim: no results were written\n");
    jaw_motion_destroy(motion);
    jaw_model_destroy(model);
    return 1;
  }
  printf("%s: %d poses (%s) over %.3f s checked in %.3f s (%.0fx real time)\n", model_path,
         motion->count, motion->source, s.duration_s, s.wall_s, s.realtime_factor);
  for (int p = 0; p < model->def.num_contacts && p < JAW_MAX_CONTACTS; ++p) {
    printf("  pair %-12s min gap ", model->def.contacts[p].name);
    if (isinf(s.min_gap_mm[p]))
      printf("beyond reach\n");
    else
      printf("%.3f mm at %.3f s\n", s.min_gap_mm[p], s.min_gap_time_s[p]);
  }
  printf("  contact events %d: %d guiding, %d interfering, %d intercuspal, %d other\n", s.events,
         s.events_by_role[JAW_ARTIC_ROLE_GUIDING], s.events_by_role[JAW_ARTIC_ROLE_INTERFERING],
         s.events_by_role[JAW_ARTIC_ROLE_INTERCUSPAL], s.events_by_role[JAW_ARTIC_ROLE_CONTACT]);
  if (!isnan(s.first_contact_s))
    printf("  first contact at %.3f s, tooth %s\n", s.first_contact_s,
           s.first_contact_region >= 0 ? model->def.regions[s.first_contact_region].name : "?");
  printf("  %d excursions measured: %s/articulator.json; interferences: %s/interferences.csv\n",
         s.excursions, out, out);
  if (rd.maps)
    printf(
        "  proximity maps: lower teeth within %g mm of the upper: %d vertices (closest %.3f mm); "
        "%s/proximity_lower_min.ply\n",
        rd.map_band_mm, s.map[0].within_band, s.map[0].min_distance_mm, out);
  jaw_motion_destroy(motion);
  jaw_model_destroy(model);
  return 0;
}
