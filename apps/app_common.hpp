// Shared pieces of the snakesim subcommands: loading a scene with messages, running it into an
// output folder with the contract's files.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "engine/contact.hpp"
#include "engine/ledger.hpp"
#include "engine/run.hpp"
#include "output/output_file.hpp"
#include "output/run_folder.hpp"
#include "output/run_writers.hpp"
#include "scene/scene.hpp"
#include "sim/detector.hpp"
#include "sim/run_dir.hpp"

namespace snake::app {

/// Option checks with short messages (CLI11's PositiveNumber prints its range with 300-digit
/// limits and lets nan and inf through). A failed check exits 2 (apps/main.cpp).
/// A finite number > 0 (--duration, --dt, --sample-rate).
extern const CLI::Validator kPositiveFinite;
/// A finite number (camera coordinates and angles).
extern const CLI::Validator kFinite;
/// An integer >= 1 (--fps, --width, --height).
extern const CLI::Validator kPositiveInt;

/// Loads a scene; on failure prints every problem to stderr and returns false. Warnings
/// (io::SceneLoad::warnings) go to stderr as "warning: <file>: <field>: ...".
bool load_scene_or_report(const std::string& path, io::Scene& scene);
/// The same with --set KEY.PATH=VALUE overrides (scene/scene_override.hpp), given as typed.
bool load_scene_or_report(const std::string& path, const std::vector<std::string>& sets,
                          io::Scene& scene);

/// Adds the repeatable `--set KEY.PATH=VALUE` option (one override per occurrence).
void add_set_option(CLI::App* cmd, std::vector<std::string>& sets);

/// Adds `--detector` (sim/detector.hpp's kinds; `detector` holds the default).
void add_detector_option(CLI::App* cmd, std::string& detector);

// make_detector(model, kind): sim/detector.hpp (shared with the Simulation facade).

// RunRequest, run_to_dir and write_summary (the run folder): sim/run_dir.hpp, shared with the
// Python module. The command line sets RunRequest::command_line from command_line().

/// The command line of this process (set by main), for summary.json.
void set_command_line(int argc, const char* const* argv);
const std::string& command_line();
/// SIGINT and SIGTERM set the returned flag (and nothing else) from now on; pass it as the
/// run's stop flag and poll it between stages. stop_signal() is the signal that set it (0 if
/// none), so the command exits 128 + it (130, 143).
std::atomic<bool>& install_stop_signals();
/// The same flag, without installing the handlers (for a file-scope reference to it).
std::atomic<bool>& stop_flag();
int stop_signal();
/// 128 + the signal that set the stop flag (SIGINT if unknown).
int interrupted_exit_code();

/// Creates a directory and its parents; false with `error` on failure.
bool make_dirs(const std::string& dir, std::string& error);

}  // namespace snake::app
