/* Private: the result files of a run. trace.csv, muscles.csv, contacts.csv and
 * ligaments.csv get a row per output step, the pressure maps and
 * contact_points.csv are written at the model's contact.pressure_maps_s
 * times, summary.json at the end (and the plots, when asked for); all into a
 * staging directory that jaw_run_files_commit puts in place of the previous
 * result as a whole (result_dir.h) and jaw_run_files_abort removes. */
#ifndef JAW_OUTPUT_RUN_FILES_H
#define JAW_OUTPUT_RUN_FILES_H

#include <stdio.h>

#include "core/atomic_file.h"
#include "output/result_dir.h"
#include "output/run_sample.h"

/* The CSV files (JAW_RUN_NCSV of them) come first, summary.json last. */
enum { JAW_RUN_NCSV = 4, JAW_RUN_SUMMARY = 4, JAW_RUN_NFILES = 5 };

typedef struct jaw_run_files {
  const jaw_model *model;
  jaw_result_dir rd; /* the output directory and the staging directory written into */
  const char *dir;   /* the staging directory (rd.stage) */
  jaw_atomic_file af[JAW_RUN_NFILES];
  /* pressure maps and contact points */
  int num_maps, cap_maps;
  jaw_atomic_file *maps;  /* cap_maps PLY files, num_maps written */
  jaw_atomic_file points; /* contact_points.csv, opened at the first map time */
  int all_points;         /* 1: contact_points.csv gets every output step, not the map times */
  int next_map_time;      /* index of the next contact.pressure_maps_s time */
  jaw_contact_point *cp;  /* contact point readout, cp_cap */
  int cp_cap;
  int stale_removed; /* leftovers of dead runs removed from (or restored into) D at open */
} jaw_run_files;

/* Begin the result of `dir` (jaw_result_dir_begin: parents created, leftovers of dead runs
 * cleaned up), open the CSV files in the staging directory and write their headers. With
 * `all_points` contact_points.csv gets every output step (jaw_run_files_points); with
 * `write_model` model.yaml is written, the model as run, its file paths relative to `dir`.
 * On failure nothing is left behind. */
jaw_status jaw_run_files_open(jaw_run_files *rf, const jaw_model *model, const char *dir,
                              int all_points, int write_model, jaw_error *err);

/* The contact points of the current output step (t, s) into contact_points.csv (opened and
 * headed at its first call). */
jaw_status jaw_run_files_points(jaw_run_files *rf, const jaw_sim *sim, double t, jaw_error *err);

/* One row of every CSV file. */
void jaw_run_files_rows(jaw_run_files *rf, const jaw_run_sample *s);

/* JAW_STATUS_ERR_IO naming the file and the system's reason (e.g. "No space left on
 * device") once a write to one of the CSV files has failed; JAW_STATUS_OK otherwise. */
jaw_status jaw_run_files_check(jaw_run_files *rf, jaw_error *err);

/* At the first output step at or after the next pressure-map time (t, s): a
 * pressure map per contact pair and the loaded contact points. */
jaw_status jaw_run_files_maps(jaw_run_files *rf, const jaw_sim *sim, double t, jaw_error *err);

/* Open summary.json: its stream, or NULL with err set. */
FILE *jaw_run_files_summary(jaw_run_files *rf, jaw_error *err);

/* Close every file, write the plots (jaw_plot_results) when `plots` is 1, and commit the
 * whole set in place of the previous result; on failure, as abort (the previous result
 * stays). Frees rf. */
jaw_status jaw_run_files_commit(jaw_run_files *rf, int plots, jaw_error *err);

/* Remove every temporary file and free rf (safe after commit or a failed open). */
void jaw_run_files_abort(jaw_run_files *rf);

#endif
