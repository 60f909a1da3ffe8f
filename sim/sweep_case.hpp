// One job of a sweep (a case's repeat, sweep/sweep_spec.hpp) run in this process: its scene,
// a Simulation (sim/simulation.hpp) to the scene's end, and its outcome cells for results.csv;
// with keep_runs also its run folder (run_to_dir). The sweep's scheduler
// (sweep/sweep_scheduler.hpp) calls it from its threads.
#pragma once

#include <atomic>
#include <string>

#include "sweep/sweep_spec.hpp"
#include "sweep/sweep_transport.hpp"

namespace snake {

struct SweepCaseSettings {
  std::string out;  // the sweep folder (keep_runs: its runs/ get the run folders)
  bool keep_runs = false;
  std::string detector = "auto";
  std::string command_line;  // the run folders' summary.json command_line
};

/// Runs job (case * repeats + repeat) of `plan`: nothing shared with other threads but the plan
/// (read only) and `interrupt` (SIGINT / SIGTERM: the job's run stops, and says so).
io::JobOutput run_sweep_case(const io::SweepPlan& plan, const SweepCaseSettings& settings, long job,
                             int rank, const std::atomic<bool>& interrupt);

}  // namespace snake
