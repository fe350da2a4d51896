/* jawsim sweep and jawsim optimize under mpirun: their tasks (a sweep's runs, an
 * optimisation's starts) spread over the ranks with dynamic load balancing. Rank 0 hands
 * out tasks one at a time, records every outcome (a run's result.json, a start's
 * evaluations) and merges; it also works on tasks itself, in a worker process it forks
 * (which calls no MPI), so that K ranks are K workers. Every other rank asks for a task, does
 * it (its files under DIR on its own file system) and sends the outcome back. The tasks are
 * jaw_study_plan's and jaw_optim_plan's, as on local workers, so the merged files have the
 * same bits whatever the ranks (wall times aside). Built only where MPI is found. */
#include <mpi.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "progress.h"
#include "sweep_mpi.h"

enum { TAG_ASK = 1, TAG_TASK = 2 };

/* What the scheduler needs of a kind of task. */
typedef struct tasks {
  void *ctx;
  /* do task k here; *text its outcome (free) */
  jaw_status (*run)(void *ctx, int k, const volatile sig_atomic_t *cancel, char **text,
                    jaw_error *err);
  /* write task k's outcome (from any rank) */
  jaw_status (*record)(void *ctx, int k, const char *text, jaw_error *err);
  /* task k in a forked worker process: its pid; then its wait status: finished (1), left
   * to be redone (0) */
  pid_t (*fork)(void *ctx, int k, const volatile sig_atomic_t *cancel);
  jaw_status (*reap)(void *ctx, int k, int wait_status, const volatile sig_atomic_t *cancel,
                     int *finished, jaw_error *err);
} tasks;

/* A worker rank: ask, do, send the outcome with the next ask, until told to stop (-1). The
 * message to rank 0 is the finished task (-1 for none yet) and its outcome's text. */
static int worker(const tasks *t, const volatile sig_atomic_t *cancel) {
  int last = -1;
  char *text = NULL;
  for (;;) {
    int len = text ? (int)strlen(text) + 1 : 0;
    int head[2] = {last, len};
    MPI_Send(head, 2, MPI_INT, 0, TAG_ASK, MPI_COMM_WORLD);
    if (len > 0) MPI_Send(text, len, MPI_CHAR, 0, TAG_ASK, MPI_COMM_WORLD);
    free(text);
    text = NULL;
    int k = -1;
    MPI_Recv(&k, 1, MPI_INT, 0, TAG_TASK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (k < 0) return 0;
    jaw_error err;
    jaw_error_clear(&err);
    jaw_status st = t->run(t->ctx, k, cancel, &text, &err);
    if (st != JAW_STATUS_OK) { /* cancelled, or the task's files could not be written */
      if (st != JAW_STATUS_ERR_CANCELLED) jaw_cli_print_error(&err);
      free(text);
      text = NULL;
      last = -1;
      continue;
    }
    last = k;
  }
}

static double since(const struct timespec *t0) {
  struct timespec t1;
  clock_gettime(CLOCK_MONOTONIC, &t1);
  return (double)(t1.tv_sec - t0->tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0->tv_nsec);
}

/* Rank 0: hand out the n tasks todo[], record what comes back, do tasks in a forked local
 * worker. *done gets the tasks finished. */
static int master(const tasks *t, const int *todo, int n, int size,
                  const volatile sig_atomic_t *cancel, jaw_cli_progress *ps, int *done) {
  int next = 0, rc = 0, stopped = 0; /* stopped: worker ranks told to stop */
  pid_t local = 0;
  int local_k = -1;
  struct timespec t0;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  *done = 0;
  while (stopped < size - 1 || local > 0 || (next < n && !(cancel && *cancel))) {
    jaw_error err;
    jaw_error_clear(&err);
    /* the local worker: start one, or reap the one that finished */
    if (local == 0 && next < n && !(cancel && *cancel)) {
      local_k = todo[next++];
      local = t->fork(t->ctx, local_k, cancel);
      if (local < 0) {
        perror("jawsim: fork");
        local = 0;
        rc = 1;
        break;
      }
    }
    if (local > 0) {
      int wst = 0;
      if (waitpid(local, &wst, WNOHANG) == local) {
        int fin = 0;
        if (t->reap(t->ctx, local_k, wst, cancel, &fin, &err) != JAW_STATUS_OK) {
          jaw_cli_print_error(&err);
          rc = 1;
        }
        *done += fin;
        local = 0;
      }
    }
    /* a worker rank asking */
    int flag = 0;
    MPI_Status ms;
    MPI_Iprobe(MPI_ANY_SOURCE, TAG_ASK, MPI_COMM_WORLD, &flag, &ms);
    if (!flag) {
      struct timespec ts = {0, 1000000}; /* 1 ms */
      nanosleep(&ts, NULL);
    } else {
      int head[2];
      MPI_Recv(head, 2, MPI_INT, ms.MPI_SOURCE, TAG_ASK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (head[1] > 0) {
        char *text = malloc((size_t)head[1]);
        MPI_Recv(text, head[1], MPI_CHAR, ms.MPI_SOURCE, TAG_ASK, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        if (!text || t->record(t->ctx, head[0], text, &err) != JAW_STATUS_OK) {
          jaw_cli_print_error(&err);
          rc = 1;
        } else {
          ++*done;
        }
        free(text);
      }
      int k = next < n && !(cancel && *cancel) ? todo[next++] : -1;
      MPI_Send(&k, 1, MPI_INT, ms.MPI_SOURCE, TAG_TASK, MPI_COMM_WORLD);
      stopped += k < 0;
    }
    jaw_cli_progress_show(ps, *done, n, since(&t0));
  }
  return rc;
}

/* ---- a sweep's runs ---- */

static jaw_status sweep_run(void *ctx, int k, const volatile sig_atomic_t *cancel, char **text,
                            jaw_error *err) {
  return jaw_study_plan_run(ctx, k, cancel, text, err);
}
static jaw_status sweep_record(void *ctx, int k, const char *text, jaw_error *err) {
  return jaw_study_plan_record(ctx, k, text, err);
}
static pid_t sweep_fork(void *ctx, int k, const volatile sig_atomic_t *cancel) {
  return jaw_study_plan_fork(ctx, k, cancel);
}
static jaw_status sweep_reap(void *ctx, int k, int wst, const volatile sig_atomic_t *cancel,
                             int *fin, jaw_error *err) {
  return jaw_study_plan_reap(ctx, k, wst, cancel, fin, err);
}

/* ---- an optimisation's starts (1-based) ---- */

static jaw_status optim_run(void *ctx, int s, const volatile sig_atomic_t *cancel, char **text,
                            jaw_error *err) {
  return jaw_optim_plan_run(ctx, s, cancel, NULL, NULL, text, err);
}
static jaw_status optim_record(void *ctx, int s, const char *text, jaw_error *err) {
  return jaw_optim_plan_record(ctx, s, text, err);
}
static pid_t optim_fork(void *ctx, int s, const volatile sig_atomic_t *cancel) {
  return jaw_optim_plan_fork(ctx, s, cancel);
}
static jaw_status optim_reap(void *ctx, int s, int wst, const volatile sig_atomic_t *cancel,
                             int *fin, jaw_error *err) {
  return jaw_optim_plan_reap(ctx, s, wst, cancel, fin, err);
}

/* MPI up, or why not: rank and size. */
static void mpi_begin(int *rank, int *size) {
  /* the local worker is a forked process that calls no MPI: tell Open MPI it is meant */
  setenv("OMPI_MCA_mpi_warn_on_fork", "0", 0);
  int argc = 0;
  char **argv = NULL;
  MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
}

/* Every rank's ok, combined. */
static int all_ok(int ok) {
  int all = 0;
  MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
  return all;
}

int jaw_cli_sweep_mpi(const char *path, const char *out, int quiet,
                      const volatile sig_atomic_t *cancel) {
  int rank = 0, size = 1;
  mpi_begin(&rank, &size);
  double t0 = MPI_Wtime();
  jaw_error err;
  jaw_error_clear(&err);
  jaw_study_def *def = malloc(sizeof(*def));
  int ok = def && jaw_study_load(path, def, &err) == JAW_STATUS_OK;
  jaw_study_plan *plan = NULL;
  /* every rank compiles the base model at once; rank 0 also checks or writes sweep.json */
  if (ok) ok = jaw_study_plan_create(def, out, rank == 0, &plan, &err) == JAW_STATUS_OK;
  if (!ok && (rank == 0 || err.status != JAW_STATUS_OK)) jaw_cli_print_error(&err);
  int all = all_ok(ok), rc = all ? 0 : 1;
  tasks t = {plan, sweep_run, sweep_record, sweep_fork, sweep_reap};
  jaw_study_summary sum;
  memset(&sum, 0, sizeof(sum));
  if (all && rank == 0) {
    int n = jaw_study_plan_runs(plan);
    int *todo = malloc((size_t)n * sizeof(int));
    int ntodo = todo ? jaw_study_plan_todo(plan, todo) : 0;
    sum.runs = n;
    sum.skipped = n - ntodo;
    if (!quiet)
      fprintf(stderr, "jawsim sweep: %s: %d runs of %s on %d MPI ranks\n", path, n, def->model,
              size);
    jaw_cli_progress ps;
    jaw_cli_progress_init(&ps, "sweep:", "runs", quiet);
    rc = todo ? master(&t, todo, ntodo, size, cancel, &ps, &sum.done) : 1;
    jaw_cli_progress_end(&ps);
    free(todo);
    if (jaw_study_plan_merge(plan, &sum.failed, &err) != JAW_STATUS_OK) {
      jaw_cli_print_error(&err);
      rc = 1;
    }
  } else if (all) {
    rc = worker(&t, cancel);
  }
  if (all && rank == 0 && rc == 0 && cancel && *cancel) {
    fprintf(stderr, "jawsim sweep: stopped on request; run it again into %s to finish it\n", out);
    rc = 128 + (int)*cancel;
  }
  if (all && rank == 0 && rc == 0 && !quiet) {
    sum.wall_s = MPI_Wtime() - t0;
    sum.runs_per_minute = sum.wall_s > 0 ? 60.0 * sum.done / sum.wall_s : 0;
    printf("jawsim sweep: %d runs: %d run now, %d found finished, %d failed; %.1f s wall, %.1f "
           "runs per minute (MPI, %d ranks)\n",
           sum.runs, sum.done, sum.skipped, sum.failed, sum.wall_s, sum.runs_per_minute, size);
    printf("results: %s/results.csv, %s/runs/<id>/\n", out, out);
  }
  jaw_study_plan_destroy(plan);
  free(def);
  MPI_Finalize();
  return rc;
}

int jaw_cli_optimize_mpi(const char *path, const char *out, int quiet,
                         const volatile sig_atomic_t *cancel) {
  int rank = 0, size = 1;
  mpi_begin(&rank, &size);
  double t0 = MPI_Wtime();
  jaw_error err;
  jaw_error_clear(&err);
  jaw_optim_def *def = malloc(sizeof(*def));
  int ok = def && jaw_optim_load(path, def, &err) == JAW_STATUS_OK;
  jaw_optim_plan *plan = NULL;
  if (ok) ok = jaw_optim_plan_create(def, out, &plan, &err) == JAW_STATUS_OK;
  if (!ok && (rank == 0 || err.status != JAW_STATUS_OK)) jaw_cli_print_error(&err);
  int all = all_ok(ok), rc = all ? 0 : 1;
  tasks t = {plan, optim_run, optim_record, optim_fork, optim_reap};
  if (all && rank == 0) {
    int ns = jaw_optim_plan_starts(plan), done = 0;
    int *todo = malloc((size_t)ns * sizeof(int));
    for (int s = 0; todo && s < ns; ++s)
      todo[s] = s + 1;
    if (!quiet)
      fprintf(stderr, "jawsim optimize: %s: %d starts of at most %d evaluations on %d MPI ranks\n",
              path, ns, def->max_evaluations, size);
    jaw_cli_progress ps;
    jaw_cli_progress_init(&ps, "optimize:", "starts", quiet);
    rc = todo ? master(&t, todo, ns, size, cancel, &ps, &done) : 1;
    jaw_cli_progress_end(&ps);
    free(todo);
    jaw_optim_summary s;
    if (rc == 0 && cancel && *cancel) {
      fprintf(stderr, "jawsim optimize: stopped on request\n");
      rc = 128 + (int)*cancel;
    } else if (rc == 0 && jaw_optim_plan_merge(plan, &s, &err) != JAW_STATUS_OK) {
      jaw_cli_print_error(&err);
      rc = 1;
    } else if (rc == 0 && !quiet) {
      printf("jawsim optimize: best objective %.6g (from %.6g at the start) after %d evaluations "
             "(%d failed), %.1f s wall (MPI, %d ranks)\n",
             s.best_f, s.start_f, s.evaluations, s.failed, MPI_Wtime() - t0, size);
      for (int i = 0; i < def->num_params; ++i)
        printf("  %-40s %.9g\n", def->paths[i], s.best[i]);
      printf("results: %s/best.yaml, optimize.json, evaluations.csv, history.svg\n", out);
    }
  } else if (all) {
    rc = worker(&t, cancel);
  }
  jaw_optim_plan_destroy(plan);
  free(def);
  MPI_Finalize();
  return rc;
}
