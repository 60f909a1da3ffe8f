// The sweep's scheduler (README.md, "Sweeps"): the sweep folder (an earlier run of the same
// sweep resumed: its complete rows are kept, only the rest run), the distribution of the jobs
// (a case's repeat each) over this process's threads and the other ranks of a transport
// (sweep/sweep_transport.hpp: threads only, or MPI), and the gathering of their outputs into
// results.csv, timing.csv and summary.csv (sweep/sweep_results.hpp), rewritten under temporary
// names as rows complete, so an interrupted sweep leaves complete rows and a rerun runs only
// the rest. Rank 0 hands out jobs from one counter (dynamic scheduling), writes the files and
// runs jobs on its own threads while it waits. What a job does is the caller's (run_job).
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "output/output_file.hpp"
#include "sweep/sweep_results.hpp"
#include "sweep/sweep_spec.hpp"
#include "sweep/sweep_transport.hpp"

namespace snake::io {

/// What the ranks of a sweep share.
struct SweepWork {
  std::string out;  // the sweep folder
  int threads = 1;  // threads of this process
  /// Runs one job in this process (from any of its threads): `rank` is this process's.
  std::function<JobOutput(long job, int rank)> run_job;
  /// Rank 0's progress: runs done (earlier ones included), of them failed or invalid, wall
  /// time of this session [s]; `final` for the last call. May be empty.
  std::function<void(long done, long failed, double wall, bool final)> progress;
};

/// Rank 0's sweep folder: locked for the sweep (a second sweep or run into it is refused), the
/// complete rows of an earlier run of the same sweep, the jobs still to run.
struct SweepFolder {
  FolderLock lock;
  std::map<long, JobRecord> records;
  std::vector<long> todo;
};
/// Opens `out` for `plan`: locks it, reads an earlier run's sweep.json, results.csv and
/// timing.csv (regular files of at most 1 GB; a folder of another sweep is refused) and writes
/// sweep.json. False with `error` (bad input: exit 2).
bool open_sweep_folder(const SweepPlan& plan, const std::string& out, SweepFolder& folder,
                       std::string& error);

/// How rank 0's sweep ended.
struct SweepEnd {
  long complete = 0;  // rows in results.csv
  long failed = 0;    // of them, runs that failed or were invalid
  double seconds = 0.0;
  int threads_started = 0;    // of SweepWork::threads (the system may refuse some)
  bool interrupted = false;   // jobs were interrupted (by `stop`), or some did not run
  bool write_failed = false;  // a file of the folder could not be written (write_error)
  std::string write_error;
};
/// Rank 0 (or the only process): runs folder.todo over the threads and the transport's other
/// ranks until done or `stop` (a signal; also raised by a failed write), then writes the files.
/// With `setup_failed` (rank 0 could not open its folder) it hands out nothing, tells the other
/// ranks to stop and writes nothing.
SweepEnd coordinate_sweep(const SweepPlan& plan, const SweepWork& work, SweepTransport& transport,
                          SweepFolder& folder, std::atomic<bool>& stop, bool setup_failed = false);
/// Ranks > 0: asks rank 0 for jobs, one request per idle thread, sends back what they produced,
/// until rank 0 has no more or `stop`.
void serve_sweep(const SweepWork& work, SweepTransport& transport, const std::atomic<bool>& stop);

}  // namespace snake::io
