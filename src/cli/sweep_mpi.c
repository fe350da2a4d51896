/* jawsim sweep SWEEP.yaml -o DIR under mpirun: the runs spread over the ranks with dynamic
 * load balancing. Rank 0 hands out runs one at a time, records every result (result.json in
 * DIR/runs/<id>/) and merges results.csv; it also runs runs itself, in a worker process it
 * forks (which calls no MPI), so that K ranks are K workers. Every other rank asks for a run,
 * runs it (its result files under DIR/runs/<id>/ on its own file system) and sends the
 * result back. The per-run work is jaw_study_plan's, as in a local sweep, so results.csv has
 * the same bits whatever the ranks (wall_s aside). Built only where MPI is found. */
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

enum { TAG_ASK = 1, TAG_RUN = 2 };

/* A worker rank: ask, run, send the result with the next ask, until told to stop (-1). The
 * message to rank 0 is the finished run's index (-1 for none yet) and its result.json text. */
static int worker(const jaw_study_plan *plan, const volatile sig_atomic_t *cancel) {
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
    MPI_Recv(&k, 1, MPI_INT, 0, TAG_RUN, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (k < 0) return 0;
    jaw_error err;
    jaw_error_clear(&err);
    jaw_status st = jaw_study_plan_run(plan, k, cancel, &text, &err);
    if (st != JAW_STATUS_OK) { /* cancelled, or the run's files could not be written */
      if (st != JAW_STATUS_ERR_CANCELLED) jaw_cli_print_error(&err);
      text = NULL;
      last = -1;
      continue;
    }
    last = k;
  }
}

/* Rank 0: hand out the runs, record what comes back, run runs in a forked local worker. */
static int master(const jaw_study_plan *plan, int size, const volatile sig_atomic_t *cancel,
                  jaw_cli_progress *ps, jaw_study_summary *sum) {
  int n = jaw_study_plan_runs(plan);
  int *todo = malloc((size_t)n * sizeof(int));
  if (!todo) return 1;
  int ntodo = jaw_study_plan_todo(plan, todo), next = 0, rc = 0;
  sum->runs = n;
  sum->skipped = n - ntodo;
  int stopped = 0; /* worker ranks told to stop */
  pid_t local = 0;
  int local_k = -1;
  struct timespec t0;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  while (stopped < size - 1 || local > 0 || (next < ntodo && !(cancel && *cancel))) {
    jaw_error err;
    jaw_error_clear(&err);
    /* the local worker: start one, or reap the one that finished */
    if (local == 0 && next < ntodo && !(cancel && *cancel)) {
      local_k = todo[next++];
      local = jaw_study_plan_fork(plan, local_k, cancel);
      if (local < 0) {
        perror("jawsim sweep: fork");
        local = 0;
        rc = 1;
        break;
      }
    }
    if (local > 0) {
      int wst = 0;
      if (waitpid(local, &wst, WNOHANG) == local) {
        int fin = 0;
        if (jaw_study_plan_reap(plan, local_k, wst, cancel, &fin, &err) != JAW_STATUS_OK) {
          jaw_cli_print_error(&err);
          rc = 1;
        }
        sum->done += fin;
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
        if (!text || jaw_study_plan_record(plan, head[0], text, &err) != JAW_STATUS_OK) {
          jaw_cli_print_error(&err);
          rc = 1;
        } else {
          sum->done++;
        }
        free(text);
      }
      int k = next < ntodo && !(cancel && *cancel) ? todo[next++] : -1;
      MPI_Send(&k, 1, MPI_INT, ms.MPI_SOURCE, TAG_RUN, MPI_COMM_WORLD);
      stopped += k < 0;
    }
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    jaw_cli_progress_show(ps, sum->done, ntodo,
                          (double)(t1.tv_sec - t0.tv_sec) +
                              1e-9 * (double)(t1.tv_nsec - t0.tv_nsec));
  }
  free(todo);
  return rc;
}

int jaw_cli_sweep_mpi(const char *path, const char *out, int quiet,
                      const volatile sig_atomic_t *cancel) {
  /* the local worker is a forked process that calls no MPI: tell Open MPI it is meant */
  setenv("OMPI_MCA_mpi_warn_on_fork", "0", 0);
  int argc = 0;
  char **argv = NULL;
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  double t0 = MPI_Wtime();
  jaw_error err;
  jaw_error_clear(&err);
  jaw_study_def *def = malloc(sizeof(*def));
  int ok = def && jaw_study_load(path, def, &err) == JAW_STATUS_OK;
  jaw_study_plan *plan = NULL;
  /* every rank compiles the base model at once; rank 0 also checks or writes sweep.json */
  if (ok) ok = jaw_study_plan_create(def, out, rank == 0, &plan, &err) == JAW_STATUS_OK;
  if (!ok && (rank == 0 || err.status != JAW_STATUS_OK)) jaw_cli_print_error(&err);
  int all = 0;
  MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
  int rc = all ? 0 : 1;
  jaw_study_summary sum;
  memset(&sum, 0, sizeof(sum));
  if (all) {
    if (rank == 0) {
      if (!quiet)
        fprintf(stderr, "jawsim sweep: %s: %d runs of %s on %d MPI ranks\n", path,
                jaw_study_plan_runs(plan), def->model, size);
      jaw_cli_progress ps;
      jaw_cli_progress_init(&ps, "sweep:", "runs", quiet);
      rc = master(plan, size, cancel, &ps, &sum);
      jaw_cli_progress_end(&ps);
      if (jaw_study_plan_merge(plan, &sum.failed, &err) != JAW_STATUS_OK) {
        jaw_cli_print_error(&err);
        rc = 1;
      }
    } else {
      rc = worker(plan, cancel);
    }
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
