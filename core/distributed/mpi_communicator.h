#pragma once
// MPI_COMM_WORLD behind the Communicator interface (library tof_mpi, built only when CMake's
// FindMPI finds MPI; TOF_HAVE_MPI is defined for what links it).
#include "core/distributed/communicator.h"

namespace tof::distributed {

/// Whether an MPI launcher (mpirun, mpiexec, srun) started this process: its environment names
/// a rank (OMPI_COMM_WORLD_RANK, PMIX_RANK or PMI_RANK).
bool launchedByMpi();

/// MPI_COMM_WORLD, initialised on the first call (MPI_Finalize runs at exit). Throws
/// InvalidArgumentError when no launcher started the process: `what` names the command for the
/// message ("tofcli train --mpi").
Communicator& mpiWorld(const std::string& what);

}  // namespace tof::distributed
