/* Private: jawsim sweep's and jawsim optimize's MPI mode (sweep_mpi.c, built where MPI is
 * found: JAW_HAVE_MPI). */
#ifndef JAW_CLI_SWEEP_MPI_H
#define JAW_CLI_SWEEP_MPI_H

#include <signal.h>

/* Was this process started by mpirun (Open MPI, MPICH, Slurm set their variables)? Known
 * without MPI, so that a build without it can refuse instead of running the whole sweep once
 * per rank. */
int jaw_cli_mpi_launched(void);

/* The sweep file `path` into `out` over the MPI ranks; the exit status. */
int jaw_cli_sweep_mpi(const char *path, const char *out, int quiet,
                      const volatile sig_atomic_t *cancel);

/* The optimisation file `path` into `out`, its starts over the MPI ranks; the exit status. */
int jaw_cli_optimize_mpi(const char *path, const char *out, int quiet,
                         const volatile sig_atomic_t *cancel);

#endif
