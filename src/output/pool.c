/* A pool of forked worker processes (pool.h). */
#define _GNU_SOURCE /* kill */
#include "output/pool.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/clock.h"

pid_t jaw_pool_fork(const jaw_pool_tasks *t, int id, const volatile sig_atomic_t *cancel) {
  fflush(NULL);
  pid_t pid = fork();
  if (pid != 0) return pid;
  jaw_error e;
  jaw_error_clear(&e);
  char *text = NULL;
  jaw_status st = t->run(t->ctx, id, cancel, &text, &e);
  if (st == JAW_STATUS_OK) st = t->record(t->ctx, id, text, &e);
  free(text);
  _exit(st == JAW_STATUS_OK ? 0 : st == JAW_STATUS_ERR_CANCELLED ? 2 : 1);
}

jaw_status jaw_pool_run(const jaw_pool_tasks *t, const int *ids, int n, int workers,
                        const volatile sig_atomic_t *cancel, jaw_progress_fn progress,
                        void *progress_user, int *done, int *cancelled, jaw_error *err) {
  *done = 0;
  *cancelled = 0;
  pid_t *pids = calloc((size_t)workers, sizeof(pid_t));
  int *slot = calloc((size_t)workers, sizeof(int));
  jaw_status st = JAW_STATUS_OK;
  if (!pids || !slot)
    st = jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "workers: out of memory");
  double wall0 = jaw_clock_s();
  int next = 0, running = 0;
  while (st == JAW_STATUS_OK && (next < n || running > 0)) {
    if (cancel && *cancel) *cancelled = 1;
    for (int w = 0; w < workers && next < n && !*cancelled; ++w) { /* fill the free slots */
      if (pids[w] > 0) continue;
      pid_t pid = jaw_pool_fork(t, ids[next], cancel);
      if (pid < 0) {
        st = jaw_error_set(err, JAW_STATUS_ERR_IO, NULL, -1, -1, NULL, -1,
                           "cannot start a worker process: %s", strerror(errno));
        break;
      }
      pids[w] = pid;
      slot[w] = ids[next++];
      ++running;
    }
    if (running == 0) break;
    int wst = 0;
    pid_t pid = waitpid(-1, &wst, 0);
    if (pid < 0) {
      if (errno == EINTR) {
        if (cancel && *cancel) {
          *cancelled = 1;
          for (int w = 0; w < workers; ++w) /* they stop after their current step */
            if (pids[w] > 0) kill(pids[w], SIGTERM);
        }
        continue;
      }
      st = jaw_error_set(err, JAW_STATUS_ERR_IO, NULL, -1, -1, NULL, -1,
                         "waiting for the worker processes: %s", strerror(errno));
      break;
    }
    int w = 0;
    while (w < workers && pids[w] != pid)
      ++w;
    if (w == workers) continue; /* not one of ours */
    pids[w] = 0;
    --running;
    int fin = 0;
    st = t->reap(t->ctx, slot[w], wst, cancel, &fin, err);
    if (!fin) {
      *cancelled = 1;
      continue;
    }
    ++*done;
    if (progress) progress(progress_user, *done, n, JAW_PROGRESS_UNIT_RUNS, jaw_clock_s() - wall0);
  }
  for (int w = 0; pids && w < workers; ++w) /* after an error: stop and reap the rest */
    if (pids[w] > 0) {
      kill(pids[w], SIGTERM);
      waitpid(pids[w], NULL, 0);
    }
  free(pids);
  free(slot);
  return st;
}
