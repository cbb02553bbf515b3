#pragma once
/// `mpirun -np N vssga sweep ...`: the sweep distributed over MPI ranks. Compiled only when
/// CMake found MPI (VSSGA_MPI, which defines VSSGA_HAVE_MPI).
///
/// Rank 0 reads the sweep file, opens (and locks) the sweep directory, broadcasts the file to
/// the other ranks and hands out the unfinished runs of its shard one at a time, to whichever
/// worker asks first; it runs none itself. Each worker (ranks 1..N-1) expands the same plan,
/// runs the run it was given into DIR/runs/<id>/ with its own evaluator threads (resuming
/// from the run's checkpoint), and sends back the run's results row, which rank 0 records
/// (results.csv rewritten atomically after each). So results, checkpoints and resume are the
/// serial sweep's, and results_deterministic.csv is identical to a serial sweep's. The run
/// directories must be on a file system every rank sees (the same path), as on a cluster's
/// shared home or scratch.

#include <filesystem>
#include <string>

#include "vssga/app/sweep/sweep_runner.hpp"

namespace vssga::app {

/// Runs the sweep under MPI (MPI_Init to MPI_Finalize inside). On rank 0 returns the
/// sweep's status like run_sweep (0, or 130 when stopped) and throws its errors; other ranks
/// return their own status quietly (2 when rank 0 refused the input). With one rank, runs
/// the serial sweep. `options.jobs` must be 0 or 1 (one run per worker at a time).
int run_sweep_mpi(const std::string& sweep_path, const std::filesystem::path& dir,
                  const SweepOptions& options);

}  // namespace vssga::app
