#include <iostream>

#include "apps/commands.hpp"

namespace snake::app {

void add_figures_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("figures", "Reproduce the paper's Fig. 6 and Fig. 7");
  auto out = std::make_shared<std::string>();
  cmd->add_option("--out", *out, "Output folder")->required();
  cmd->callback([] {
    std::cerr << "snakesim figures: not built yet\n";
    set_exit_code(1);
  });
}

void add_plot_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("plot", "Plot a run's output folder");
  auto dir = std::make_shared<std::string>();
  cmd->add_option("dir", *dir, "Run output folder")->required();
  cmd->callback([] {
    std::cerr << "snakesim plot: not built yet\n";
    set_exit_code(1);
  });
}

}  // namespace snake::app
