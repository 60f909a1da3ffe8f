// The figure of a sweep (`snakesim plot-sweep DIR`), drawn with gnuplot from DIR/summary.csv:
// one axis: the mean of a metric over the repeats against the axis value, with min-max or
// standard-deviation bars; two axes: a heat map of the mean (first axis along x, second
// along y, each cell labelled with its value). Numeric axes are spaced by index when their
// values are not evenly spaced (the tics show the values). Writes <basename>.png, .svg, .pdf
// and <basename>.csv (the plotted numbers) into out_dir, under temporary names renamed when
// all are complete.
#pragma once

#include <string>

namespace snake::io {

struct SweepPlotOptions {
  std::string metric = "distance";  // distance | x_cg_end (the summary.csv statistics)
  std::string bars = "minmax";      // minmax | std (one axis)
  std::string title;                // "" : the sweep folder's name
};

/// What plot_sweep found (for the command's message and exit code).
struct SweepPlotReport {
  long cases = 0;               // rows of summary.csv
  long cases_without_data = 0;  // of them, cases none of whose runs completed (gaps)
  long missing_runs = 0;        // summary.csv's `missing` summed: runs that did not complete
  bool tool_failed = false;     // gnuplot missing or failing (exit 3); else bad input (exit 2)
};

/// Draws DIR/summary.csv into out_dir/<basename>.png, .svg, .pdf and .csv. Cases without a
/// completed run are gaps (and counted in `report`); when no case has one it fails with
/// "nothing to plot".
bool plot_sweep(const std::string& sweep_dir, const std::string& out_dir,
                const std::string& basename, const SweepPlotOptions& options, std::string& error,
                SweepPlotReport* report = nullptr);

}  // namespace snake::io
