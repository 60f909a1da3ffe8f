// snakesim sweep SWEEP.json --out DIR [-j N]: the command's arguments, its messages and exit
// codes. The sweep itself: sweep/sweep_scheduler.hpp (threads, or MPI ranks under mpirun / srun
// through sweep/sweep_mpi.hpp), each job run by sim/sweep_case.hpp.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include "apps/app_common.hpp"
#include "apps/commands.hpp"
#include "apps/sweep_progress.hpp"
#include "scene/scene_override.hpp"
#include "sim/sweep_case.hpp"
#include "sweep/sweep_mpi.hpp"
#include "sweep/sweep_scheduler.hpp"
#include "sweep/sweep_spec.hpp"

namespace snake::app {

namespace {

struct SweepArgs {
  std::string sweep, out;
  int jobs = 0;
  std::vector<std::string> sets;
  bool keep_runs = false, quiet = false;
  std::string detector = "auto";
};

// Rank 0's messages and exit code for how the sweep ended.
int report_end(const io::SweepPlan& plan, const SweepArgs& a, const io::SweepEnd& end) {
  if (end.write_failed) {
    std::cerr << "snakesim sweep: " << end.write_error << " (stop_reason write_failed)\n";
    return 3;
  }
  if (!a.quiet)
    std::printf(
        "sweep: %ld of %ld runs in %s (%ld failed or invalid), %.3f s; %s/results.csv, "
        "summary.csv\n",
        end.complete, plan.jobs(), a.out.c_str(), end.failed, end.seconds, a.out.c_str());
  if (end.interrupted) {
    std::cerr << "snakesim sweep: interrupted; " << end.complete << " of " << plan.jobs()
              << " runs are complete in " << a.out << "/results.csv (run the same command again to "
              << "run the rest)\n";
    return interrupted_exit_code();
  }
  if (end.failed > 0) {
    // Every row is written; a sweep some of whose runs did not complete says so (issue 25).
    std::cerr << "snakesim sweep: " << end.failed << " of " << plan.jobs()
              << " runs failed or were invalid (their rows in " << a.out
              << "/results.csv say why; summary.csv counts them as missing)\n";
    return 3;
  }
  return 0;
}

int sweep_command(const SweepArgs& a) {
  std::atomic<bool>& interrupt = install_stop_signals();
  std::vector<io::SceneOverride> sets;
  for (const std::string& s : a.sets) {
    io::SceneOverride o;
    std::string e;
    if (!io::parse_override(s, o, e)) {
      std::cerr << "snakesim sweep: " << e << "\n";
      return 2;
    }
    sets.push_back(o);
  }
  const int launched = io::mpi::launcher_size();
  if (launched > 1 && !io::mpi::built_with_mpi()) {
    if (io::mpi::launcher_rank() == 0)
      std::cerr << "snakesim sweep: started by mpirun/srun as " << launched
                << " processes, but this "
                << "snakesim was built without MPI (CMake found no MPI when it was built), so "
                << "each process would run the whole sweep. Install libopenmpi-dev and rebuild, or "
                << "run it without mpirun (-j N runs N threads).\n";
    return 2;
  }
  std::unique_ptr<io::SweepTransport> transport;
  if (launched > 0 && io::mpi::built_with_mpi()) {
    std::string e;
    transport = io::mpi::start_mpi(e);
    if (!transport) {
      std::cerr << "snakesim sweep: " << e << "\n";
      return 2;
    }
  } else {
    transport = std::make_unique<io::LocalTransport>();
  }
  const int rank = transport->rank(), size = transport->size();
  const int threads = a.jobs > 0 ? a.jobs
                      : size > 1
                          ? 1
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  io::SweepPlan plan;
  std::vector<std::string> errors;
  if (!io::load_sweep(a.sweep, sets, plan, errors) || !io::check_sweep_axes(plan, errors)) {
    if (rank == 0)
      for (const std::string& e : errors) std::cerr << e << "\n";
    return 2;
  }
  SweepCaseSettings settings{a.out, a.keep_runs, a.detector, command_line()};
  io::SweepWork work;
  work.out = a.out;
  work.threads = threads;
  work.run_job = [&](long job, int job_rank) {
    return run_sweep_case(plan, settings, job, job_rank, interrupt);
  };
  if (rank != 0) {
    io::serve_sweep(work, *transport, interrupt);
    return 0;
  }

  // Rank 0: the output folder, an earlier run of the same sweep, the plan of work.
  io::SweepFolder folder;
  std::string err;
  const bool setup_ok = io::open_sweep_folder(plan, a.out, folder, err);
  if (!setup_ok) std::cerr << "snakesim sweep: " << err << "\n";
  if (setup_ok && !a.quiet) {
    std::printf("sweep: %zu cases x %d repeats = %ld runs on %d worker%s (%d rank%s x %d thread%s)",
                plan.cases.size(), plan.repeats, plan.jobs(), size * threads,
                size * threads > 1 ? "s" : "", size, size > 1 ? "s" : "", threads,
                threads > 1 ? "s" : "");
    if (!folder.records.empty())
      std::printf("; %zu complete from an earlier run", folder.records.size());
    std::printf("\n");
    std::fflush(stdout);
  }
  SweepProgress progress(plan.jobs(), static_cast<long>(folder.records.size()),
                         !a.quiet && setup_ok);
  work.progress = [&](long done, long failed, double wall, bool final) {
    progress.update(done, failed, wall, final);
    if (final) progress.finish();
  };
  const io::SweepEnd end =
      io::coordinate_sweep(plan, work, *transport, folder, interrupt, !setup_ok);
  if (end.threads_started < threads)
    std::cerr << "snakesim sweep: -j " << threads << ": the system started only "
              << end.threads_started << " threads (an address-space or thread limit); "
              << (end.threads_started > 0 ? "running on those" : "cannot run") << "\n";
  if (!setup_ok) return 2;
  if (end.threads_started == 0 && size == 1) return 2;
  const int code = report_end(plan, a, end);
  if (size > 1 && code >= 128) transport->abort(code);  // ranks may be gone: do not wait
  return code;
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand("sweep", "Run a parameter sweep (threads, or MPI under mpirun)");
  cmd->add_option("sweep", a->sweep, "Sweep file (JSON)")->required();
  cmd->add_option("--out", a->out, "Output folder")->required();
  cmd->add_option("-j,--jobs", a->jobs,
                  "Threads per process (default: every core; 1 per rank under mpirun)")
      ->check(CLI::Range(1, 4096));
  add_set_option(cmd, a->sets);
  cmd->add_flag("--keep-runs", a->keep_runs, "Also keep each run's folder in DIR/runs/");
  cmd->add_flag("--quiet", a->quiet, "No progress bar and no summary");
  add_detector_option(cmd, a->detector);
  cmd->callback([a] { set_exit_code(sweep_command(*a)); });
}

}  // namespace snake::app
