// The run folder a scene run writes (README.md, "Outputs"): the CSVs, scene.json, columns.json
// and summary.json of `snakesim run`, written by one function for the command line (apps/), the
// sweep's --keep-runs and Python's snakesim.run (python/), so all give the same bytes for the
// same scene. The run itself is a Simulation (sim/simulation.hpp) with the writers as observers.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "engine/contact.hpp"
#include "engine/controller.hpp"
#include "engine/ledger.hpp"
#include "engine/run.hpp"
#include "output/output_file.hpp"
#include "output/run_folder.hpp"
#include "output/run_writers.hpp"
#include "scene/scene.hpp"

namespace snake {

struct RunRequest {
  std::string out_dir;
  std::string detector = "auto";
  std::vector<RunObserver*> extra_observers;  // e.g. a frame recorder, a progress bar
  io::OutputSelection outputs;                // the CSVs to write (--outputs)
  bool velocities = false;                    // trajectory.csv with u (--velocities)
  // When the command started (summary.json wall_seconds covers the whole command).
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  bool defer_summary = false;  // the caller writes summary.json (write_summary) when done
  // summary.json, opened with its space reserved by run_to_dir before the run (shared so a
  // const request can carry it to write_summary).
  std::shared_ptr<io::OutputFile> summary_file = std::make_shared<io::OutputFile>();
  // The first output that could not be written (filled by run_to_dir; empty message if none).
  std::shared_ptr<io::WriteFailure> write_failure = std::make_shared<io::WriteFailure>();
  std::string command_line;  // summary.json command_line ("" from Python)
  // An external controller driving the joints instead of the scene's gait (not owned), and
  // what scene.json and summary.json say about it (`external_controller`: kind and name).
  Controller* controller = nullptr;
  std::string controller_name;
};

/// Runs the scene, writing the CSVs of req.outputs, scene.json, columns.json and (unless
/// deferred) summary.json into out_dir. Returns the run's result; `error` is set when an output
/// could not be written. `stop` (e.g. the flag a signal handler sets) ends the run cleanly when
/// set; the writers raise it too when a write fails, and the result's reason is then
/// StopReason::WriteFailed (summary.json says write_failed with the file and errno).
/// `totals` (may be null) receives the ledger totals of the run.
RunResult run_to_dir(const io::Scene& scene, const RunRequest& req, std::string& error,
                     std::atomic<bool>* stop = nullptr, LedgerTotals* totals = nullptr);

/// What summary.json says beside the run's result and ledger: the command line ("" from Python
/// and the facade), the wall time [s], the output that could not be written, the external
/// controller.
struct SummaryContext {
  std::string command_line;
  double wall_seconds = 0.0;
  const io::WriteFailure* write_failure = nullptr;
  const Controller* controller = nullptr;
  std::string controller_name;
};
/// summary.json's text (io::run_summary), the one place it is made: the scene's path made
/// absolute, as `snakesim run` writes it. Used by write_summary and Simulation::summary_json.
std::string summary_text(const io::Scene& scene, const RunResult& res, const LedgerTotals& totals,
                         const SummaryContext& context);

/// Writes DIR/summary.json (summary_text) with wall_seconds from req.started to now.
/// `write_failure` (may be null): the output that could not be written.
bool write_summary(const io::Scene& scene, const RunRequest& req, const RunResult& res,
                   const LedgerTotals& totals, std::string& error,
                   const io::WriteFailure* write_failure = nullptr);

}  // namespace snake
