// The subcommands of snakesim. Each adds itself to the CLI11 app; its callback sets the exit
// code returned by exit_code().
#pragma once

#include <CLI/CLI.hpp>

namespace snake::app {

void add_run_command(CLI::App& app);
void add_validate_command(CLI::App& app);
void add_figures_command(CLI::App& app);
void add_plot_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_plot_sweep_command(CLI::App& app);
void add_view_command(CLI::App& app);

/// Writes DIR/replay.html (render/replay.hpp) and prints where; 0, or the exit code: 2 bad
/// input (no run folder, no three.js), 3 the page could not be written.
int write_replay_or_report(const std::string& dir, bool quiet);

void set_exit_code(int code);
int exit_code();

}  // namespace snake::app
