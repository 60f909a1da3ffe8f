// snakesim: the command line front end. Subcommands: run, validate, figures, plot.
#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"snakesim: non-smooth 3D snake robot among obstacles (Transeth et al.)"};
  app.require_subcommand(1);
  snake::app::add_run_command(app);
  snake::app::add_validate_command(app);
  snake::app::add_figures_command(app);
  snake::app::add_plot_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return snake::app::exit_code();
}
