/* Private: the jawsim command's progress line for long work (a run, a sweep, an articulation
 * or an envelope): done of total, percent, elapsed wall time and the estimated time remaining
 * (elapsed x (total - done) / done), rewritten in place on a terminal. Off the terminal (a log
 * file, CI) a line at every quarter, and only for work that has taken more than 2 s by then;
 * nothing at all with --quiet. */
#ifndef JAW_CLI_PROGRESS_H
#define JAW_CLI_PROGRESS_H

typedef struct jaw_cli_progress {
  const char *what; /* e.g. "simulating" */
  const char *unit; /* e.g. "s", "runs", "poses" */
  int tty;          /* stderr is a terminal */
  int quiet;        /* --quiet: nothing */
  int quarter;      /* off the terminal: the last quarter reported (0..4) */
  int open;         /* a terminal line is being rewritten */
} jaw_cli_progress;

/* Ready for `what` counted in `unit` (both static strings). */
void jaw_cli_progress_init(jaw_cli_progress *p, const char *what, const char *unit, int quiet);

/* `done` of `total` (in the unit) after `wall_s` seconds of wall time. */
void jaw_cli_progress_show(jaw_cli_progress *p, double done, double total, double wall_s);

/* End the terminal line, if one is open (before other output, or on an error). */
void jaw_cli_progress_end(jaw_cli_progress *p);

#endif
