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

bool plot_sweep(const std::string& sweep_dir, const std::string& out_dir,
                const std::string& basename, const SweepPlotOptions& options, std::string& error);

}  // namespace snake::io
