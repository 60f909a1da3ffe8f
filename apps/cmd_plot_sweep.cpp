// snakesim plot-sweep DIR: the figure of a sweep folder (figures/sweep_plot.hpp).
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "figures/sweep_plot.hpp"

namespace snake::app {

void add_plot_sweep_command(CLI::App& app) {
  struct Args {
    std::string dir, out, name = "sweep_plot";
    io::SweepPlotOptions opt;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "plot-sweep", "Plot a sweep folder: a line with bars (one axis) or a heat map (two axes)");
  cmd->add_option("dir", a->dir, "Sweep output folder (with summary.csv)")->required();
  cmd->add_option("--out", a->out, "Folder for the figure (default: DIR)");
  cmd->add_option("--name", a->name, "File name without extension")->capture_default_str();
  cmd->add_option("--metric", a->opt.metric,
                  "A numeric column of results.csv (distance, x_cg_end, mean_speed, "
                  "cost_of_transport, ...) or progress_along:DEG (the CG's progress along DEG "
                  "from e_x, e.g. uphill)")
      ->capture_default_str();
  cmd->add_option("--bars", a->opt.bars, "One axis: minmax or std over the repeats")
      ->capture_default_str()
      ->check(CLI::IsMember({"minmax", "std"}));
  cmd->add_option("--title", a->opt.title, "Title (default: the folder's name and its scene)");
  cmd->callback([a] {
    const std::string out = a->out.empty() ? a->dir : a->out;
    std::string error;
    io::SweepPlotReport report;
    if (!io::plot_sweep(a->dir, out, a->name, a->opt, error, &report)) {
      std::cerr << "snakesim plot-sweep: " << error << "\n";
      // Nothing to plot or a bad summary.csv: 2; gnuplot missing or failing: 3.
      set_exit_code(report.tool_failed ? 3 : 2);
      return;
    }
    if (report.missing_runs > 0 || report.cases_without_data > 0)
      std::fprintf(stderr,
                   "snakesim plot-sweep: %ld runs missing (failed or invalid); %ld of %ld cases "
                   "have no completed run (gaps in the figure)\n",
                   report.missing_runs, report.cases_without_data, report.cases);
    std::printf("%s/%s.png, .svg, .pdf, .csv\n", out.c_str(), a->name.c_str());
  });
}

}  // namespace snake::app
