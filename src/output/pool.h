/* Private: a pool of forked worker processes for the tasks of a sweep or an optimisation:
 * up to `workers` at a time, each task in its own process (a crash takes only its task), the
 * parent reaping them and handing out the next. */
#ifndef JAW_OUTPUT_POOL_H
#define JAW_OUTPUT_POOL_H

#include <signal.h>
#include <sys/types.h>

#include "jawsim/output.h"

typedef struct jaw_pool_tasks {
  void *ctx;
  /* do task id here; *text its outcome (free it) */
  jaw_status (*run)(void *ctx, int id, const volatile sig_atomic_t *cancel, char **text,
                    jaw_error *err);
  /* write task id's outcome */
  jaw_status (*record)(void *ctx, int id, const char *text, jaw_error *err);
  /* the wait status of task id's worker: *finished 1 when it is done (recorded), 0 when it
   * was cancelled and is left to be redone; not OK stops the pool */
  jaw_status (*reap)(void *ctx, int id, int wait_status, const volatile sig_atomic_t *cancel,
                     int *finished, jaw_error *err);
} jaw_pool_tasks;

/* Task id in a worker process forked from this one: it runs and records the task and exits
 * (0 recorded, 2 cancelled, 1 its outcome could not be written); the pid, or -1 with errno. */
pid_t jaw_pool_fork(const jaw_pool_tasks *t, int id, const volatile sig_atomic_t *cancel);

/* The n tasks ids[] on `workers` processes. *done gets the tasks finished, *cancelled 1 when
 * *cancel stopped the pool (the workers are told with SIGTERM and reaped). `progress` (may
 * be NULL) gets the finished tasks of n after each (unit `unit`). */
jaw_status jaw_pool_run(const jaw_pool_tasks *t, const int *ids, int n, int workers,
                        const volatile sig_atomic_t *cancel, jaw_progress_fn progress,
                        void *progress_user, int *done, int *cancelled, jaw_error *err);

#endif
