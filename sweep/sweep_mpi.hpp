// The MPI transport of a sweep (sweep/sweep_transport.hpp). sweep/sweep_mpi.cpp is built twice
// when CMake finds MPI: with SNAKESIM_HAVE_MPI into the plugin snakesim_mpi.so (Open MPI's
// libraries), and with SNAKESIM_MPI_PLUGIN into snake_sweep_mpi, which the command line links:
// its calls go to the plugin, loaded only when start_mpi() is called (a sweep under a
// launcher, base/plugin.hpp). Built without MPI, start_mpi() says so. Waits poll with short
// sleeps: Open MPI's blocking calls spin, and on a small machine a spinning coordinator would
// take a core from the workers. Only the main thread of a rank calls it (MPI_THREAD_FUNNELED).
#pragma once

#include <memory>
#include <string>

#include "sweep/sweep_transport.hpp"

namespace snake::io::mpi {

/// Whether this binary was built with MPI.
bool built_with_mpi();
/// The number of processes a launcher (mpirun, srun) started, from the environment
/// (OMPI_COMM_WORLD_SIZE, PMI_SIZE, SLURM_STEP_NUM_TASKS under srun; 1 when only PMIX_RANK
/// says a PMIx launcher started it); 0 when not launched.
int launcher_size();
/// This process's rank according to the launcher's environment (0 when unknown).
int launcher_rank();

/// MPI_Init_thread (funneled) and the transport over MPI_COMM_WORLD; MPI_Finalize when it is
/// destroyed. Null with `error` when MPI is not built in or fails.
std::unique_ptr<SweepTransport> start_mpi(std::string& error);

}  // namespace snake::io::mpi
