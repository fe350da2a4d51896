/* The jawsim command: run, validate, phantom. Uses only the public API. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "gltf_cmd.h"
#include "jawsim/jawsim.h"
#include "progress.h"
#include "sweep_mpi.h"
#include "view_cmd.h"

static void usage(FILE *f) {
  fprintf(
      f,
      "jawsim %s - simulation of the human jaw\n\n"
      "usage:\n"
      "  jawsim run MODEL.yaml -o DIR [--points] [--quiet]\n"
      "                                   run a model; writes DIR/trace.csv, muscles.csv,\n"
      "                                   contacts.csv, ligaments.csv, summary.json, model.yaml,\n"
      "                                   report.html and plots; --points: contact_points.csv of\n"
      "                                   every step (for jawsim view)\n"
      "  jawsim view DIR [--model MODEL.yaml] [-o FILE.html]\n"
      "                                   DIR/view.html: the run in 3D in any browser (one file)\n"
      "  jawsim gltf DIR [-o FILE.glb] [--maps T1,T2,...] [--fps F]\n"
      "                                   DIR/animation.glb: bodies, muscles and the motion as\n"
      "                                   glTF 2.0 (Blender, any glTF viewer), contact maps at\n"
      "                                   times T\n"
      "  jawsim validate MODEL.yaml       check a model file and its meshes; lists every problem\n"
      "  jawsim phantom -o DIR [--triangles N] [--slope RG|CG|TG] [--path SPEC]\n"
      "                                   write the default anatomy meshes (PLY); --path: fossae\n"
      "                                   following a condylar path: RG|CG|TG (Jehn 2021),\n"
      "                                   line:DEG, cubic:A,B,C,D, cubic:wen|artisynth,\n"
      "                                   piecewise:ALPHA,X_ATS,X_PP[,X_ATC], phantom:RG|CG|TG\n"
      "  jawsim patient --mandible MESH --skull MESH --landmarks FILE -o DIR [options]\n"
      "                                   a patient's meshes and landmarks to a model directory\n"
      "                                   (jawsim patient --help for the options)\n"
      "  jawsim check MODEL.yaml [--pose X,Y,Z,ALPHA,BETA,GAMMA] [--exact]\n"
      "                                   contact at one pose: per pair and tooth, gap and depth\n"
      "  jawsim articulate MODEL.yaml MOTION -o DIR [options]\n"
      "                                   the mandible along a motion or articulator program:\n"
      "                                   gaps per tooth, interferences, articulator values\n"
      "  jawsim envelope MODEL.yaml -o DIR [--no-teeth] [--step-deg D] [--step-mm M]\n"
      "                                   the Posselt envelope of border movements (SVG, CSV)\n"
      "  jawsim mesh-info FILE [--unit U] [--json]\n"
      "                                   what a mesh file holds: closed, orientation,\n"
      "                                   self-intersections, volume, size, a unit guess\n"
      "  jawsim sweep SWEEP.yaml -o DIR [-j N] [--quiet]\n"
      "                                   a sweep file's runs on N worker processes (or under\n"
      "                                   mpirun); DIR/results.csv, DIR/runs/<id>/ (resumable)\n"
      "  jawsim optimize OPT.yaml -o DIR [-j N] [--quiet]\n"
      "                                   fit parameters to target metrics or a trace (NLopt;\n"
      "                                   starts on N workers or under mpirun); DIR/best.yaml,\n"
      "                                   evaluations.csv, history.svg\n"
      "  jawsim sweep MODEL.yaml --strength TARGET=F1,F2,... -o DIR [--quiet]\n"
      "                                   one run per strength factor; sweep.csv, sweep.svg\n"
      "  jawsim plot DIR                  SVG plots and report.html of a run's results\n"
      "  jawsim plot --compare OUT.svg [--title TEXT] LABEL=DIR ...\n"
      "                                   sagittal incisal and condyle paths of up to 4 runs\n"
      "  jawsim --version | --help\n",
      JAWSIM_VERSION);
}

static void log_to_stderr(void *user, jaw_log_level level, const char *msg) {
  int *verbose = user;
  if (level >= JAW_LOG_LEVEL_WARN || (verbose && *verbose)) fprintf(stderr, "jawsim: %s\n", msg);
}

/* SIGINT or SIGTERM during run or sweep: the signal's number, which the library polls
 * (jaw_run_def.cancel) to stop after its current step and remove its temporary files; the
 * command then exits with 128 + the number, as the shell expects of a signalled process. */
static volatile sig_atomic_t g_signal;

static void on_signal(int signo) { g_signal = signo; }

static void catch_signals(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof(sa));
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  /* past a file-size limit (ulimit -f) a write fails with EFBIG and the run stops with an
   * error, instead of the process being killed */
  sa.sa_handler = SIG_IGN;
  sigaction(SIGXFSZ, &sa, NULL);
}

void jaw_cli_print_error(const jaw_error *err) {
  char buf[2048];
  jaw_error_format(err, buf, sizeof(buf));
  fprintf(stderr, "jawsim: error: %s\n", buf);
}

static void print_error(const jaw_error *err) { jaw_cli_print_error(err); }

static void progress(void *user, double t, double duration, jaw_progress_unit unit, double wall) {
  if (unit == JAW_PROGRESS_UNIT_SECONDS) jaw_cli_progress_show(user, t, duration, wall);
}

static int cmd_run(int argc, char **argv) {
  const char *model_path = NULL, *out = NULL;
  int points = 0, quiet = 0;
  for (int i = 0; i < argc; ++i) {
    if ((!strcmp(argv[i], "-o") || !strcmp(argv[i], "--output")) && i + 1 < argc)
      out = argv[++i];
    else if (!strcmp(argv[i], "--points"))
      points = 1;
    else if (!strcmp(argv[i], "--quiet") || !strcmp(argv[i], "-q"))
      quiet = 1;
    else if (argv[i][0] == '-') {
      fprintf(stderr, "jawsim run: unknown option '%s'\n", argv[i]);
      return 2;
    } else if (!model_path)
      model_path = argv[i];
    else {
      fprintf(stderr, "jawsim run: unexpected argument '%s'\n", argv[i]);
      return 2;
    }
  }
  if (!model_path || !out) {
    fprintf(stderr, "usage: jawsim run MODEL.yaml -o DIR [--points] [--quiet]\n");
    return 2;
  }
  jaw_error err;
  jaw_error_clear(&err);
  jaw_model *model = NULL;
  if (!quiet) fprintf(stderr, "jawsim: loading %s\n", model_path);
  if (jaw_model_load(model_path, &model, &err) != JAW_STATUS_OK) {
    print_error(&err);
    return 1;
  }
  for (int i = 0; i < model->warnings.count; ++i)
    fprintf(stderr, "jawsim: warning: %s\n", model->warnings.msg[i]);
  jaw_cli_progress ps;
  jaw_cli_progress_init(&ps, "simulating", "s", quiet);
  jaw_run_def rd = jaw_run_def_default();
  rd.out_dir = out;
  rd.progress = progress;
  rd.progress_user = &ps;
  rd.cancel = &g_signal;
  rd.plots = 1;
  rd.points = points;
  rd.write_model = 1;
  jaw_run_summary s;
  catch_signals();
  jaw_status st = jaw_run(model, &rd, &s, &err);
  jaw_cli_progress_end(&ps);
  if (st != JAW_STATUS_OK) {
    print_error(&err);
    fprintf(stderr, "jawsim: no results were written\n");
    jaw_model_destroy(model);
    return st == JAW_STATUS_ERR_CANCELLED && g_signal ? 128 + (int)g_signal : 1;
  }
  if (quiet) {
    jaw_model_destroy(model);
    return 0;
  }
  printf("jawsim: %s: %.3f s simulated in %.2f s wall (%.2fx real time, %ld substeps)\n",
         model->def.name, s.sim_time_s, s.wall_time_s, s.real_time_factor, s.substeps);
  if (isfinite(s.max_opening_mm))
    printf("  max inter-incisal opening   %8.2f mm\n", s.max_opening_mm);
  else
    printf("  max inter-incisal opening        n/a (no upper_incisal_point landmark)\n");
  printf("  max incisal displacement    %8.2f mm\n", s.max_incisal_displacement_mm);
  printf("  max lateral excursion       %8.2f mm\n", s.max_lateral_mm);
  printf("  max condyle translation     %8.2f mm (forward %.2f mm)\n", s.max_condyle_translation_mm,
         s.max_condyle_forward_mm);
  printf("  peak TMJ force left/right   %8.2f / %.2f N\n", s.peak_tmj_force_left_N,
         s.peak_tmj_force_right_N);
  printf("  peak occlusal force         %8.2f N\n", s.peak_occlusal_force_N);
  printf("  max penetration             %8.3f mm\n", s.max_penetration_mm);
  for (int k = 0; k < s.num_boluses; ++k) /* food boluses */
    printf("  bolus %-21s %8.2f N peak, %.2f mm compression, %d hits, %d collapses\n",
           model->def.boluses[k].name, s.peak_bolus_force_N[k], s.max_bolus_compression_mm[k],
           s.bolus_hits[k], s.bolus_collapses[k]);
  printf("  warnings                    %8d\n", s.warnings.count);
  for (int i = 0; i < s.warnings.count; ++i)
    printf("    - %s\n", s.warnings.msg[i]);
  printf("results: %s/trace.csv, muscles.csv, contacts.csv, ligaments.csv, summary.json, "
         "model.yaml%s\n",
         out, points ? ", contact_points.csv" : "");
  printf("plots:   %s/report.html (summary, model, plots), incisal_path.svg, forces.svg\n", out);
  printf("3D view: jawsim view %s (writes %s/view.html)\n", out, out);
  jaw_model_destroy(model);
  return 0;
}

static int cmd_validate(int argc, char **argv) {
  if (argc != 1) {
    fprintf(stderr, "usage: jawsim validate MODEL.yaml\n");
    return 2;
  }
  jaw_error err;
  jaw_error_clear(&err);
  jaw_model_def *def = NULL;
  jaw_model_def_create(&def, NULL);
  jaw_warnings *problems = calloc(1, sizeof(*problems));
  if (!def || !problems) {
    fprintf(stderr, "jawsim: out of memory\n");
    return 1;
  }
  int rc = 0;
  if (jaw_model_def_load(argv[0], def, problems, &err) != JAW_STATUS_OK) {
    for (int i = 0; i < problems->count; ++i)
      fprintf(stderr, "%s\n", problems->msg[i]);
    if (problems->count == 0) print_error(&err);
    if (problems->dropped) fprintf(stderr, "... and %d more problems\n", problems->dropped);
    fprintf(stderr, "jawsim: %s: %d problem(s)\n", argv[0], problems->count + problems->dropped);
    rc = 1;
  } else {
    jaw_model *model = NULL;
    if (jaw_model_compile(def, &model, &err) != JAW_STATUS_OK) {
      print_error(&err);
      rc = 1;
    } else {
      for (int i = 0; i < model->warnings.count; ++i)
        fprintf(stderr, "jawsim: warning: %s\n", model->warnings.msg[i]);
      printf("%s: ok (%d bodies, %d meshes, %d muscles, %d fibres, %d contact pairs, %d "
             "ligaments)\n",
             argv[0], model->num_bodies, model->num_meshes, model->def.num_muscles,
             model->num_fibres, model->def.num_contacts, model->def.num_ligaments);
      for (int i = 0; i < model->num_meshes; ++i)
        printf("  mesh %-12s %7d triangles %s\n", model->meshes[i].name,
               model->meshes[i].mesh->num_triangles,
               model->meshes[i].report.closed ? "closed" : "OPEN");
      /* what looks wrong in the anatomy (warnings: the model still runs) */
      jaw_warnings *look = calloc(1, sizeof(*look));
      int n = 0;
      if (look && jaw_patient_check(model, argv[0], look, &n, &err) != JAW_STATUS_OK)
        print_error(&err);
      if (look && n > 0) {
        printf("looks wrong (%d):\n", n);
        for (int i = 0; i < look->count; ++i)
          printf("  - %s\n", look->msg[i]);
        if (look->dropped) printf("  ... and %d more\n", look->dropped);
      } else if (look) {
        printf("anatomy: no muscle line through bone, every condyle under its fossa, no "
               "interpenetration at rest\n");
      }
      free(look);
      jaw_model_destroy(model);
    }
  }
  jaw_model_def_destroy(def);
  free(problems);
  return rc;
}

/* jawsim plot --compare OUT.svg [--title TEXT] LABEL=DIR ... */
static int cmd_plot_compare(int argc, char **argv) {
  const char *out = argv[0], *title = NULL, *dirs[JAW_PLOT_MAX_COMPARE];
  char labels[JAW_PLOT_MAX_COMPARE][64];
  const char *lab[JAW_PLOT_MAX_COMPARE];
  int n = 0;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--title") && i + 1 < argc) {
      title = argv[++i];
      continue;
    }
    const char *eq = strchr(argv[i], '=');
    if (n >= JAW_PLOT_MAX_COMPARE || !eq || eq == argv[i] || (size_t)(eq - argv[i]) >= 64) {
      fprintf(stderr, "jawsim plot --compare: want 1..%d LABEL=DIR arguments, got '%s'\n",
              JAW_PLOT_MAX_COMPARE, argv[i]);
      return 2;
    }
    snprintf(labels[n], sizeof(labels[n]), "%.*s", (int)(eq - argv[i]), argv[i]);
    lab[n] = labels[n];
    dirs[n++] = eq + 1;
  }
  jaw_error err;
  jaw_error_clear(&err);
  if (n == 0 || jaw_plot_compare(out, n, dirs, lab, title, &err) != JAW_STATUS_OK) {
    if (n == 0)
      fprintf(stderr, "usage: jawsim plot --compare OUT.svg [--title TEXT] LABEL=DIR ...\n");
    else
      print_error(&err);
    return n == 0 ? 2 : 1;
  }
  printf("plot: %s\n", out);
  return 0;
}

static int cmd_plot(int argc, char **argv) {
  if (argc >= 2 && !strcmp(argv[0], "--compare")) return cmd_plot_compare(argc - 1, argv + 1);
  if (argc != 1) {
    fprintf(stderr, "usage: jawsim plot DIR | jawsim plot --compare OUT.svg LABEL=DIR ...\n");
    return 2;
  }
  jaw_error err;
  jaw_error_clear(&err);
  if (jaw_plot_results(argv[0], &err) != JAW_STATUS_OK) {
    print_error(&err);
    return 1;
  }
  printf("plots: %s/incisal_path.svg, %s/forces.svg\n", argv[0], argv[0]);
  /* the report too, when the run recorded its model */
  char path[4096];
  snprintf(path, sizeof(path), "%s/model.yaml", argv[0]);
  if (access(path, R_OK) != 0) return 0;
  jaw_model *model = NULL;
  if (jaw_model_load(path, &model, &err) != JAW_STATUS_OK ||
      jaw_report_write(model, argv[0], &err) != JAW_STATUS_OK) {
    print_error(&err);
    jaw_model_destroy(model);
    return 1;
  }
  jaw_model_destroy(model);
  printf("report: %s/report.html\n", argv[0]);
  return 0;
}

static void sweep_progress(void *user, double k, double n, jaw_progress_unit unit, double wall) {
  if (unit == JAW_PROGRESS_UNIT_RUNS) jaw_cli_progress_show(user, k, n, wall);
}

#ifndef JAW_HAVE_MPI
/* Under mpirun without MPI built in: refuse, rather than run everything once per rank. */
static int refuse_mpi(const char *cmd) {
  fprintf(stderr,
          "jawsim %s: started by mpirun, but this jawsim was built without MPI (apt-get "
          "install libopenmpi-dev, then build again); run it without mpirun for local workers "
          "(-j N)\n",
          cmd);
  return 1;
}
#endif

/* jawsim sweep SWEEP.yaml -o DIR [-j N]: a sweep file on N worker processes. */
static int cmd_study(const char *path, const char *out, int workers, int quiet) {
  if (jaw_cli_mpi_launched()) {
#ifdef JAW_HAVE_MPI
    catch_signals();
    return jaw_cli_sweep_mpi(path, out, quiet, &g_signal);
#else
    return refuse_mpi("sweep");
#endif
  }
  jaw_error err;
  jaw_error_clear(&err);
  jaw_study_def *def = malloc(sizeof(*def));
  if (!def) {
    fprintf(stderr, "jawsim: out of memory\n");
    return 1;
  }
  if (jaw_study_load(path, def, &err) != JAW_STATUS_OK) {
    print_error(&err);
    free(def);
    return 1;
  }
  int n = jaw_study_count(def);
  if (!quiet)
    fprintf(stderr, "jawsim sweep: %s: %d runs of %s on %d worker%s\n", path, n, def->model,
            workers, workers == 1 ? "" : "s");
  jaw_cli_progress ps;
  jaw_cli_progress_init(&ps, "sweep:", "runs", quiet);
  jaw_study_run_def rd = jaw_study_run_def_default();
  rd.out_dir = out;
  rd.workers = workers;
  rd.progress = sweep_progress;
  rd.progress_user = &ps;
  rd.cancel = &g_signal;
  catch_signals();
  jaw_study_summary sum;
  jaw_status st = jaw_study_run(def, &rd, &sum, &err);
  jaw_cli_progress_end(&ps);
  free(def);
  if (st != JAW_STATUS_OK) {
    print_error(&err);
    return st == JAW_STATUS_ERR_CANCELLED && g_signal ? 128 + (int)g_signal : 1;
  }
  if (!quiet) {
    printf("jawsim sweep: %d runs: %d run now, %d found finished, %d failed; %.1f s wall, %.1f "
           "runs per minute (local, %d worker%s)\n",
           sum.runs, sum.done, sum.skipped, sum.failed, sum.wall_s, sum.runs_per_minute, workers,
           workers == 1 ? "" : "s");
    printf("results: %s/results.csv, %s/runs/<id>/\n", out, out);
  }
  return 0;
}

/* The options of sweep and optimize: FILE -o DIR [-j N] [--quiet], and with strength not
 * NULL --strength SPEC. 0, or the exit status of a wrong command line (2, said on stderr). */
static int study_args(const char *cmd, int argc, char **argv, const char **file, const char **out,
                      int *workers, int *quiet, const char **strength) {
  for (int i = 0; i < argc; ++i) {
    if ((!strcmp(argv[i], "-o") || !strcmp(argv[i], "--output")) && i + 1 < argc)
      *out = argv[++i];
    else if (!strcmp(argv[i], "--quiet") || !strcmp(argv[i], "-q"))
      *quiet = 1;
    else if (!strcmp(argv[i], "-j") && i + 1 < argc) {
      char *end = NULL;
      long j = strtol(argv[++i], &end, 10);
      if (!end || *end || j < 1 || j > 256) {
        fprintf(stderr, "jawsim %s: -j wants a number of workers 1..256, got '%s'\n", cmd, argv[i]);
        return 2;
      }
      *workers = (int)j;
    } else if (strength && !strcmp(argv[i], "--strength") && i + 1 < argc)
      *strength = argv[++i];
    else if (argv[i][0] == '-') {
      fprintf(stderr, "jawsim %s: unknown option '%s'\n", cmd, argv[i]);
      return 2;
    } else if (!*file)
      *file = argv[i];
    else {
      fprintf(stderr, "jawsim %s: unexpected argument '%s'\n", cmd, argv[i]);
      return 2;
    }
  }
  return 0;
}

/* jawsim optimize OPT.yaml -o DIR [-j N] [--quiet] */
static int cmd_optimize(int argc, char **argv) {
  const char *path = NULL, *out = NULL;
  int quiet = 0, workers = 1;
  int bad = study_args("optimize", argc, argv, &path, &out, &workers, &quiet, NULL);
  if (bad) return bad;
  if (!path || !out) {
    fprintf(stderr, "usage: jawsim optimize OPT.yaml -o DIR [-j N] [--quiet]\n");
    return 2;
  }
  if (jaw_cli_mpi_launched()) {
#ifdef JAW_HAVE_MPI
    catch_signals();
    return jaw_cli_optimize_mpi(path, out, quiet, &g_signal);
#else
    return refuse_mpi("optimize");
#endif
  }
  jaw_error err;
  jaw_error_clear(&err);
  jaw_optim_def *def = malloc(sizeof(*def));
  if (!def) {
    fprintf(stderr, "jawsim: out of memory\n");
    return 1;
  }
  if (jaw_optim_load(path, def, &err) != JAW_STATUS_OK) {
    print_error(&err);
    free(def);
    return 1;
  }
  if (!quiet)
    fprintf(stderr,
            "jawsim optimize: %s: %d parameter%s, %d start%s of at most %d evaluations, "
            "on %d worker%s\n",
            path, def->num_params, def->num_params == 1 ? "" : "s", def->starts,
            def->starts == 1 ? "" : "s", def->max_evaluations, workers, workers == 1 ? "" : "s");
  jaw_cli_progress ps;
  jaw_cli_progress_init(&ps, "optimize:", def->starts == 1 ? "evaluations (at most)" : "starts",
                        quiet);
  jaw_optim_run_def rd = jaw_optim_run_def_default();
  rd.out_dir = out;
  rd.workers = workers;
  rd.progress = sweep_progress;
  rd.progress_user = &ps;
  rd.cancel = &g_signal;
  catch_signals();
  jaw_optim_summary s;
  jaw_status st = jaw_optim_run(def, &rd, &s, &err);
  jaw_cli_progress_end(&ps);
  if (st != JAW_STATUS_OK) {
    print_error(&err);
    free(def);
    return st == JAW_STATUS_ERR_CANCELLED && g_signal ? 128 + (int)g_signal : 1;
  }
  if (!quiet) {
    printf("jawsim optimize: best objective %.6g (from %.6g at the start) after %d evaluations "
           "(%d failed), %.1f s wall\n",
           s.best_f, s.start_f, s.evaluations, s.failed, s.wall_s);
    for (int i = 0; i < def->num_params; ++i)
      printf("  %-40s %.9g\n", def->paths[i], s.best[i]);
    printf("results: %s/best.yaml, optimize.json, evaluations.csv, history.svg\n", out);
  }
  free(def);
  return 0;
}

/* jawsim sweep MODEL.yaml --strength TARGET=f1,f2,... -o DIR, or a sweep file. */
static int cmd_sweep(int argc, char **argv) {
  const char *model_path = NULL, *out = NULL, *spec = NULL;
  int quiet = 0, workers = 1;
  int bad = study_args("sweep", argc, argv, &model_path, &out, &workers, &quiet, &spec);
  if (bad) return bad;
  if (model_path && out && !spec) return cmd_study(model_path, out, workers, quiet);
  if (!model_path || !out || !spec) {
    fprintf(stderr,
            "usage: jawsim sweep SWEEP.yaml -o DIR [-j N] [--quiet]\n"
            "       jawsim sweep MODEL.yaml --strength TARGET=F1,F2,... -o DIR [--quiet]\n");
    return 2;
  }
  jaw_sweep_def sw = jaw_sweep_def_default();
  char target[JAW_NAME_LEN];
  const char *eq = strchr(spec, '=');
  if (!eq || eq == spec || (size_t)(eq - spec) >= sizeof(target)) {
    fprintf(stderr, "jawsim sweep: --strength wants TARGET=F1,F2,..., got '%s'\n", spec);
    return 2;
  }
  memcpy(target, spec, (size_t)(eq - spec));
  target[eq - spec] = 0;
  sw.target = target;
  for (const char *p = eq + 1; *p;) {
    char *end;
    double v = strtod(p, &end);
    if (end == p || (*end && *end != ',') || sw.num_factors >= JAW_SWEEP_MAX_VALUES || v < 0) {
      fprintf(stderr,
              "jawsim sweep: bad strength factor list '%s' (numbers >= 0, commas, at most %d)\n",
              eq + 1, JAW_SWEEP_MAX_VALUES);
      return 2;
    }
    sw.factors[sw.num_factors++] = v;
    p = *end ? end + 1 : end;
  }
  sw.out_dir = out;
  jaw_cli_progress ps;
  jaw_cli_progress_init(&ps, "sweep:", "runs", quiet);
  sw.progress = sweep_progress;
  sw.progress_user = &ps;
  sw.cancel = &g_signal;
  catch_signals();
  jaw_error err;
  jaw_error_clear(&err);
  jaw_model_def *def = NULL;
  jaw_model_def_create(&def, NULL);
  jaw_warnings *problems = calloc(1, sizeof(*problems));
  jaw_run_summary *sum = calloc(JAW_SWEEP_MAX_VALUES, sizeof(*sum));
  if (!def || !problems || !sum) {
    fprintf(stderr, "jawsim: out of memory\n");
    return 1;
  }
  int rc = 0;
  if (jaw_model_def_load(model_path, def, problems, &err) != JAW_STATUS_OK) {
    for (int i = 0; i < problems->count; ++i)
      fprintf(stderr, "%s\n", problems->msg[i]);
    if (problems->count == 0) print_error(&err);
    rc = 1;
  } else if (jaw_sweep_strength(def, &sw, sum, &err) != JAW_STATUS_OK) {
    print_error(&err);
    rc = err.status == JAW_STATUS_ERR_CANCELLED && g_signal ? 128 + (int)g_signal : 1;
  } else if (!quiet) {
    printf("jawsim sweep: %s strength of '%s'\n", def->name, target);
    printf("  %8s %12s %14s %14s %12s\n", "factor", "opening_mm", "condyle_fw_mm", "occlusal_N",
           "probe_N");
    for (int k = 0; k < sw.num_factors; ++k)
      printf("  %8.3g %12.2f %14.2f %14.1f %12.1f\n", sw.factors[k], sum[k].max_opening_mm,
             sum[k].max_condyle_forward_mm, sum[k].peak_occlusal_force_N,
             sum[k].peak_other_force_N);
    printf("results: %s/sweep.csv, %s/sweep.svg and %s/run_*/\n", out, out, out);
  }
  jaw_model_def_destroy(def);
  free(problems);
  free(sum);
  return rc;
}

/* Replace both fossae of a phantom by fossae following `path` (10 % of the budget each). */
static jaw_status phantom_path_fossae(jaw_phantom *p, const jaw_condylar_path_def *path,
                                      int triangles, jaw_error *err) {
  const double left[3] = {0, 45.425, 0}, right[3] = {0, -45.425, 0};
  jaw_mesh *l = NULL, *r = NULL;
  int budget = (int)((long long)triangles * 10 / 100);
  jaw_status st = jaw_phantom_fossa_generate(path, left, budget, &l, err);
  if (st == JAW_STATUS_OK) st = jaw_phantom_fossa_generate(path, right, budget, &r, err);
  if (st != JAW_STATUS_OK) {
    jaw_mesh_destroy(l);
    return st;
  }
  jaw_mesh_destroy(p->fossa_left);
  jaw_mesh_destroy(p->fossa_right);
  p->fossa_left = l;
  p->fossa_right = r;
  return JAW_STATUS_OK;
}

static int cmd_phantom(int argc, char **argv) {
  jaw_phantom_def pd = jaw_phantom_def_default();
  const char *out = NULL;
  jaw_condylar_path_def path;
  int has_path = 0;
  for (int i = 0; i < argc; ++i) {
    if ((!strcmp(argv[i], "-o") || !strcmp(argv[i], "--output")) && i + 1 < argc)
      out = argv[++i];
    else if (!strcmp(argv[i], "--triangles") && i + 1 < argc) {
      char *end;
      long n = strtol(argv[++i], &end, 10);
      if (*end || n < 1000 || n > 20000000) {
        fprintf(stderr,
                "jawsim phantom: --triangles wants an integer in 1000..20000000, got '%s'\n",
                argv[i]);
        return 2;
      }
      pd.triangles = (int)n;
    } else if (!strcmp(argv[i], "--slope") && i + 1 < argc) {
      if (jaw_slope_group_parse(argv[++i], &pd.slope, NULL) != JAW_STATUS_OK) {
        fprintf(stderr, "jawsim phantom: --slope wants RG, CG or TG, got '%s'\n", argv[i]);
        return 2;
      }
    } else if (!strcmp(argv[i], "--path") && i + 1 < argc) {
      jaw_error perr;
      jaw_error_clear(&perr);
      if (jaw_condylar_path_parse(argv[++i], &path, &perr) != JAW_STATUS_OK) {
        fprintf(stderr, "jawsim phantom: --path: %s\n", perr.message);
        return 2;
      }
      has_path = 1;
    } else {
      fprintf(stderr, "jawsim phantom: unknown argument '%s'\n", argv[i]);
      return 2;
    }
  }
  if (!out) {
    fprintf(stderr,
            "usage: jawsim phantom -o DIR [--triangles N] [--slope RG|CG|TG] [--path SPEC]\n");
    return 2;
  }
  jaw_error err;
  jaw_error_clear(&err);
  jaw_phantom p;
  memset(&p, 0, sizeof(p));
  if (jaw_phantom_generate(&pd, &p, &err) != JAW_STATUS_OK ||
      (has_path && phantom_path_fossae(&p, &path, pd.triangles, &err) != JAW_STATUS_OK) ||
      jaw_phantom_write(&p, out, &err) != JAW_STATUS_OK) {
    print_error(&err);
    jaw_phantom_destroy(&p);
    return 1;
  }
  jaw_mesh *parts[JAW_PHANTOM_PARTS] = {p.mandible,    p.lower_teeth, p.maxilla,
                                        p.upper_teeth, p.fossa_left,  p.fossa_right};
  long total = 0;
  for (int i = 0; i < JAW_PHANTOM_PARTS; ++i) {
    printf("  %s/%s.ply  %8d triangles\n", out, jaw_phantom_part_name(i), parts[i]->num_triangles);
    total += parts[i]->num_triangles;
  }
  printf("phantom: %ld triangles in total\n", total);
  jaw_phantom_destroy(&p);
  return 0;
}

int main(int argc, char **argv) {
  int verbose = 0;
  jaw_log_set_callback(log_to_stderr, &verbose);
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const char *cmd = argv[1];
  if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
    usage(stdout);
    return 0;
  }
  if (!strcmp(cmd, "--version")) {
    printf("jawsim %s\n", JAWSIM_VERSION);
    return 0;
  }
  if (!strcmp(cmd, "run")) return cmd_run(argc - 2, argv + 2);
  if (!strcmp(cmd, "gltf")) return jaw_cli_gltf(argc - 2, argv + 2);
  if (!strcmp(cmd, "optimize")) return cmd_optimize(argc - 2, argv + 2);
  if (!strcmp(cmd, "view")) return jaw_cli_view(argc - 2, argv + 2);
  if (!strcmp(cmd, "validate")) return cmd_validate(argc - 2, argv + 2);
  if (!strcmp(cmd, "phantom")) return cmd_phantom(argc - 2, argv + 2);
  if (!strcmp(cmd, "plot")) return cmd_plot(argc - 2, argv + 2);
  if (!strcmp(cmd, "sweep")) return cmd_sweep(argc - 2, argv + 2);
  if (!strcmp(cmd, "patient")) return jaw_cli_patient(argc - 2, argv + 2);
  if (!strcmp(cmd, "mesh-info")) return jaw_cli_mesh_info(argc - 2, argv + 2);
  if (!strcmp(cmd, "check")) return jaw_cli_check(argc - 2, argv + 2);
  if (!strcmp(cmd, "envelope")) return jaw_cli_envelope(argc - 2, argv + 2);
  if (!strcmp(cmd, "articulate")) return jaw_cli_articulate(argc - 2, argv + 2);
  fprintf(stderr, "jawsim: unknown command '%s'\n\n", cmd);
  usage(stderr);
  return 2;
}
