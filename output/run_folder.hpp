// The run folder (README.md, "Outputs"): which outputs a run writes, the
// files it owns, and what it says about itself (summary.json beyond the run's result).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/ledger.hpp"
#include "engine/run.hpp"
#include "output/run_writers.hpp"
#include "scene/scene.hpp"

namespace snake::io {

/// The optional CSV outputs of `run --outputs`; summary.json and scene.json are always written.
struct OutputSelection {
  bool trajectory = true, events = true, joints = true, contacts = false, energy = true;
};

/// Parses a comma list of trajectory, events, joints, contacts, energy, or `all` (which may
/// not be combined with others). False and `error` naming the bad item otherwise.
bool parse_outputs(const std::string& list, OutputSelection& out, std::string& error);

/// The names a run owns in its folder: after a run none of them is left from an earlier one.
const std::vector<std::string>& owned_outputs();

/// Removes every owned output (files, and frames/ with its content) from `dir` before a run.
/// A symbolic link is removed itself, never followed. False and `error` on failure.
bool remove_owned_outputs(const std::string& dir, std::string& error);

/// What a run folder says about how it was made (summary.json).
struct RunInfo {
  std::string command_line;   // the command, arguments quoted where needed
  std::string scene_path;     // absolute path of the scene file ("" when none)
  double wall_seconds = 0.0;  // the whole command: load, run, outputs [s]
};

/// summary.json, built here once: the contract's fields (steps, wall_seconds, max_penetration,
/// max_joint_gap, solver.{max_residual, mean_iterations, max_iterations, unconverged_steps,
/// fallback_steps}, cg_start, cg_end) plus status (run_status), stop_reason, message, t_end,
/// mean_speed, solver.{longest_unconverged_run, max_residual_t} (the end time of the worst
/// step) and `write_error` {file, errno, message} with reason WriteFailed; then version,
/// command_line, scene (absolute), wall_seconds (whole run) and step_microseconds (physics alone),
/// distance (horizontal), distance_3d, energy (the ledger's totals), cost_of_transport, and
/// propulsion (per source: the ground and each obstacle).
nlohmann::json run_summary(const Scene& scene, const RunResult& r, const LedgerTotals& totals,
                           const RunInfo& info, const WriteFailure* write_failure = nullptr);

/// "a b 'c d'": argv joined with spaces, arguments quoted for a POSIX shell where needed.
std::string join_command_line(int argc, const char* const* argv);

}  // namespace snake::io
