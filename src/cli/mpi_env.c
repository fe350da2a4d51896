/* Whether jawsim was started by mpirun (sweep_mpi.h), in every build. */
#include <stdlib.h>

#include "sweep_mpi.h"

int jaw_cli_mpi_launched(void) {
  /* set by mpirun (Open MPI, MPICH / Hydra, Slurm's PMI) for every rank */
  static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"};
  for (size_t i = 0; i < sizeof(vars) / sizeof(vars[0]); ++i)
    if (getenv(vars[i])) return 1;
  return 0;
}
