/* The jawsim command's progress line (progress.h). */
#include "progress.h"

#include <math.h>
#include <stdio.h>
#include <unistd.h>

void jaw_cli_progress_init(jaw_cli_progress *p, const char *what, const char *unit, int quiet) {
  p->what = what;
  p->unit = unit;
  p->tty = isatty(fileno(stderr));
  p->quiet = quiet;
  p->quarter = 0;
  p->open = 0;
}

/* A duration as "12.3 s", "4 min 05 s" or "2 h 03 min". */
static void put_duration(double s) {
  if (!(s >= 0) || !isfinite(s)) {
    fputs("?", stderr);
  } else if (s < 60) {
    fprintf(stderr, "%.1f s", s);
  } else if (s < 3600) {
    long m = (long)(s / 60);
    fprintf(stderr, "%ld min %02ld s", m, (long)(s - 60.0 * (double)m));
  } else {
    long h = (long)(s / 3600);
    fprintf(stderr, "%ld h %02ld min", h, (long)((s - 3600.0 * (double)h) / 60));
  }
}

void jaw_cli_progress_show(jaw_cli_progress *p, double done, double total, double wall_s) {
  if (p->quiet || !(total > 0)) return;
  double frac = done >= total ? 1.0 : done / total;
  int finished = done >= total - 1e-9 * total;
  if (!p->tty) {
    int q = (int)floor(4 * frac + 1e-9);
    if (q <= p->quarter || wall_s < 2) return;
    p->quarter = q;
  }
  fprintf(stderr, "%s  %s %.4g / %.4g %s  %3.0f %%  elapsed ", p->tty ? "\r" : "", p->what, done,
          total, p->unit, 100 * frac);
  put_duration(wall_s);
  if (!finished && done > 0) {
    fputs(", about ", stderr);
    put_duration(wall_s * (total - done) / done);
    fputs(" left ", stderr);
  } else {
    fputs("            ", stderr);
  }
  if (!p->tty || finished) {
    fputc('\n', stderr);
    p->open = 0;
  } else {
    p->open = 1;
  }
  fflush(stderr);
}

void jaw_cli_progress_end(jaw_cli_progress *p) {
  if (p->open) fputc('\n', stderr);
  p->open = 0;
}
