/* Private: a run's result set committed as a whole. The files of a run are written into a
 * staging directory, and only a complete set replaces the previous result in the output
 * directory, so that a reader, a failed run or an interrupted one finds either the previous
 * complete result or the new complete result, never a mix.
 *
 * The staging directory is a hidden sibling of the output directory D,
 * "<parent>/.<D's name>.stage.<pid>". At the commit the files of D that are not results
 * (a user's own files: every name but those jaw_result_name_is knows) are hard-linked into
 * it, and it is exchanged with D in one atomic rename (renameat2 RENAME_EXCHANGE; where the
 * file system lacks it, D is renamed aside and the staging directory renamed in its place,
 * with a moment in which D does not exist). The previous result is then removed.
 *
 * Where no sibling can be made (an unwritable parent, D "." or a mount point) or D holds a
 * directory or an entry that cannot be linked, the staging directory is D/.jawsim.stage.<pid>
 * and the commit moves D's previous result files into D/.jawsim.old.<pid> and then the new
 * ones in; a failed rename moves everything back. Only a process killed during these renames
 * can leave a partial state: the next run into D restores the previous result from the
 * .old directory first (jaw_result_dir_begin). Staging and .old directories of processes
 * that no longer exist are removed or restored by jaw_result_dir_begin. */
#ifndef JAW_OUTPUT_RESULT_DIR_H
#define JAW_OUTPUT_RESULT_DIR_H

#include "core/atomic_file.h"
#include "jawsim/error.h"

typedef struct jaw_result_dir {
  char target[JAW_ATOMIC_PATH_LEN]; /* the output directory D */
  char stage[JAW_ATOMIC_PATH_LEN];  /* where the result files are written; "" when closed */
  char aside[JAW_ATOMIC_PATH_LEN];  /* sibling mode: where D goes when it cannot be exchanged */
  int inner;                        /* 1: the staging directory is inside D */
  int restored; /* begin: previous results restored from an interrupted commit */
  int removed;  /* begin: leftovers of dead runs removed */
} jaw_result_dir;

/* Is `name` (a file name without directory) one of the files a run writes: trace.csv,
 * muscles.csv, contacts.csv, ligaments.csv, summary.json, contact_points.csv,
 * pressure_*.ply, incisal_path.svg, forces.svg, model.yaml, report.html? */
int jaw_result_name_is(const char *name);

/* Create D's parents, clean up after dead runs (see above), and make the staging
 * directory. JAW_STATUS_ERR_IO naming the directory; JAW_STATUS_ERR_INVALID for a path too
 * long. */
jaw_status jaw_result_dir_begin(jaw_result_dir *rd, const char *dir, jaw_error *err);

/* Replace D's previous result with the staged files (see above). On failure D holds its
 * previous content, the staging directory is removed and err names the failed operation. */
jaw_status jaw_result_dir_commit(jaw_result_dir *rd, jaw_error *err);

/* Remove the staging directory and everything in it; D is untouched. Safe after a commit,
 * a failed begin or a previous abort. */
void jaw_result_dir_abort(jaw_result_dir *rd);

/* Fault injection for tests: when set, called before every rename of a commit with its two
 * paths; a non-zero return is taken as that rename failing with that errno. */
extern int (*jaw_result_dir_rename_fault)(const char *from, const char *to);

#endif
