// plot-sweep: summary.csv to a line with bars or a heat map (io/sweep_plot.hpp).
#include "io/sweep_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "io/gnuplot.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"
#include "io/plot_common.hpp"
#include "io/sweep_results.hpp"

namespace snake::io {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFont = "Sans,13";

std::string num(double v) {
  if (std::isnan(v)) return "NaN";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

bool is_number(const std::string& s, double& x) {
  if (s.empty()) return false;
  char* end = nullptr;
  x = std::strtod(s.c_str(), &end);
  return *end == '\0' && std::isfinite(x);
}

// The distinct values of one axis in order of appearance, and whether all are numbers and
// evenly spaced (then they are plotted at their values, else at their index).
struct AxisValues {
  std::string key;
  std::vector<std::string> labels;
  std::vector<double> x;  // where each is plotted
  bool numeric = true, even = true;
  int index(const std::string& v) const {
    return static_cast<int>(std::find(labels.begin(), labels.end(), v) - labels.begin());
  }
  void finish() {
    std::vector<double> v(labels.size());
    for (size_t k = 0; k < labels.size(); ++k) numeric = numeric && is_number(labels[k], v[k]);
    even = numeric;
    for (size_t k = 2; even && k < v.size(); ++k)
      even = std::abs((v[k] - v[k - 1]) - (v[1] - v[0])) <= 1e-9 * (std::abs(v[1] - v[0]) + 1e-300);
    for (size_t k = 1; even && k < v.size(); ++k) even = v[k] > v[k - 1];
    x.resize(labels.size());
    for (size_t k = 0; k < labels.size(); ++k) x[k] = even ? v[k] : static_cast<double>(k);
  }
  std::string tics(const char* which) const {
    if (even) return "";
    std::string s = std::string("set ") + which + " (";
    for (size_t k = 0; k < labels.size(); ++k)
      s += (k ? ", " : "") + gnuplot_quote(labels[k]) + " " + num(x[k]);
    return s + ")\n";
  }
};

}  // namespace

bool plot_sweep(const std::string& sweep_dir, const std::string& out_dir,
                const std::string& basename, const SweepPlotOptions& opt, std::string& error,
                SweepPlotReport* report) {
  SweepPlotReport local;
  SweepPlotReport& rep_out = report ? *report : local;
  rep_out = SweepPlotReport();
  if (opt.metric != "distance" && opt.metric != "x_cg_end") {
    error = "--metric: expected distance or x_cg_end, got " + opt.metric;
    return false;
  }
  if (opt.bars != "minmax" && opt.bars != "std") {
    error = "--bars: expected minmax or std, got " + opt.bars;
    return false;
  }
  const std::string summary = sweep_dir + "/summary.csv";
  std::string text;
  if (!read_input_file(summary, {std::uintmax_t{1} << 30, "sweep summaries"}, text, error)) {
    error = summary + ": " + error + " (is " + sweep_dir + " a finished sweep folder?)";
    return false;
  }
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  const std::vector<std::string> header = split_csv(line);
  const auto rep = std::find(header.begin(), header.end(), "repeats");
  const auto mean_col = std::find(header.begin(), header.end(), opt.metric + "_mean");
  if (rep == header.end() || mean_col == header.end() || mean_col + 3 >= header.end()) {
    error = summary + ": not a sweep summary (no repeats or " + opt.metric + "_mean column)";
    return false;
  }
  const size_t n_axes = static_cast<size_t>(rep - header.begin());
  const size_t m = static_cast<size_t>(mean_col - header.begin());
  if (n_axes < 1 || n_axes > 2) {
    error = summary + ": plot-sweep draws sweeps of one or two axes; this one has " +
            std::to_string(n_axes);
    return false;
  }
  std::vector<AxisValues> axes(n_axes);
  for (size_t a = 0; a < n_axes; ++a) axes[a].key = header[a];
  const auto miss = std::find(header.begin(), header.end(), "missing");
  std::vector<std::vector<std::string>> rows;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    std::vector<std::string> f = split_csv(line);
    if (f.size() != header.size()) {
      error = summary + ": a row with " + std::to_string(f.size()) + " cells, expected " +
              std::to_string(header.size());
      return false;
    }
    ++rep_out.cases;
    if (miss != header.end())
      rep_out.missing_runs +=
          std::strtol(f[static_cast<size_t>(miss - header.begin())].c_str(), nullptr, 10);
    // A case none of whose runs completed has no statistics (nan): a gap in the line, a
    // hole in the heat map; counted.
    if (std::strtol(f[n_axes].c_str(), nullptr, 10) < 1 ||
        !std::isfinite(std::strtod(f[m].c_str(), nullptr)))
      ++rep_out.cases_without_data;
    for (size_t a = 0; a < n_axes; ++a)
      if (axes[a].index(f[a]) == static_cast<int>(axes[a].labels.size()))
        axes[a].labels.push_back(f[a]);
    rows.push_back(std::move(f));
  }
  if (rows.empty()) {
    error = summary + ": no complete case yet";
    return false;
  }
  if (rep_out.cases_without_data == rep_out.cases) {  // gnuplot fails on all-undefined data
    error = summary + ": nothing to plot: none of the " + std::to_string(rep_out.cases) +
            " cases has a completed run (" + std::to_string(rep_out.missing_runs) +
            " runs missing: failed or invalid, see results.csv)";
    return false;
  }
  for (AxisValues& a : axes) a.finish();
  auto value = [](const std::string& s) { return std::strtod(s.c_str(), nullptr); };

  // The data CSV and the gnuplot datablock.
  const std::string unit = " [m]";
  const std::string ylabel = (opt.metric == "distance" ? "CG distance" : "x_CG at the end") + unit;
  std::string csv, block;
  if (n_axes == 1) {
    csv = header[0] + ",x,repeats," + opt.metric + "_mean," + opt.metric + "_std," + opt.metric +
          "_min," + opt.metric + "_max\n";
    for (const auto& f : rows) {
      const double x = axes[0].x[static_cast<size_t>(axes[0].index(f[0]))];
      const std::string r = num(x) + "," + f[n_axes] + "," + num(value(f[m])) + "," +
                            num(value(f[m + 1])) + "," + num(value(f[m + 2])) + "," +
                            num(value(f[m + 3]));
      csv += f[0].find(',') == std::string::npos ? f[0] : "\"" + f[0] + "\"";
      csv += "," + r + "\n";
      block += num(x) + " " + num(value(f[m])) + " " + num(value(f[m + 1])) + " " +
               num(value(f[m + 2])) + " " + num(value(f[m + 3])) + "\n";
    }
  } else {
    csv = header[0] + "," + header[1] + ",x,y,repeats," + opt.metric + "_mean\n";
    for (const auto& f : rows) {
      const double x = axes[0].x[static_cast<size_t>(axes[0].index(f[0]))];
      const double y = axes[1].x[static_cast<size_t>(axes[1].index(f[1]))];
      csv += f[0] + "," + f[1] + "," + num(x) + "," + num(y) + "," + f[n_axes] + "," +
             num(value(f[m])) + "\n";
      block += num(x) + " " + num(y) + " " + num(value(f[m])) + "\n";
    }
  }
  const std::string title =
      opt.title.empty() ? fs::path(sweep_dir).lexically_normal().filename().string() : opt.title;
  std::string body = "reset\n$d << EOD\n" + block + "EOD\n";
  body += "set title " + gnuplot_quote(title) + "\nset grid\n";
  if (n_axes == 1) {
    body +=
        "set xlabel " + gnuplot_quote(axes[0].key) + "\nset ylabel " + gnuplot_quote(ylabel) + "\n";
    body += axes[0].tics("xtics");
    const double lo = axes[0].x.front(), hi = axes[0].x.back();
    const double pad = axes[0].x.size() > 1 ? 0.05 * (hi - lo) : 0.5;
    body +=
        "set xrange [" + num(std::min(lo, hi) - pad) + ":" + num(std::max(lo, hi) + pad) + "]\n";
    body += "set key top left\n";
    if (opt.bars == "minmax")
      body +=
          "plot $d using 1:2:4:5 with yerrorlines lw 2 pt 7 lc rgb '#1f4e99' title 'mean, bars: "
          "min-max over repeats'\n";
    else
      body +=
          "plot $d using 1:2:3 with yerrorlines lw 2 pt 7 lc rgb '#1f4e99' title 'mean, bars: +- "
          "std over repeats'\n";
  } else {
    body += "set xlabel " + gnuplot_quote(axes[0].key) + "\nset ylabel " +
            gnuplot_quote(axes[1].key) + "\n";
    body += "set cblabel " + gnuplot_quote("mean " + ylabel) + "\n";
    body += axes[0].tics("xtics") + axes[1].tics("ytics");
    body +=
        "set palette defined (0 '#440154', 1 '#31688e', 2 '#35b779', 3 '#fde725')\nunset grid\n";
    body += "set autoscale fix\n";
    body +=
        "plot $d using 1:2:3 with image notitle, $d using 1:2:(sprintf('%.2f', $3)) with labels "
        "tc rgb 'white' notitle\n";
  }
  // Files: every one under a temporary name first.
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  const std::string base = out_dir + "/" + basename;
  if (!gnuplot_path_ok(base, error)) return false;
  plot_detail::OutputSet files;  // the one temporary-name scheme (io/output_file.hpp)
  const std::string png = files.add(base + ".png"), svg = files.add(base + ".svg"),
                    pdf = files.add(base + ".pdf");
  std::string script;
  script += "set terminal pngcairo size 1280,720 noenhanced font '" + std::string(kFont) + "'\n";
  script += "set output " + gnuplot_quote(png) + "\n" + body + "set output\n";
  script += "set terminal svg size 1280,720 noenhanced font '" + std::string(kFont) +
            "' background rgb 'white'\n";
  script += "set output " + gnuplot_quote(svg) + "\n" + body + "set output\n";
  script += "set terminal pdfcairo size 16cm,9cm noenhanced font 'Sans,9'\n";
  script += "set output " + gnuplot_quote(pdf) + "\n" + body + "set output\n";
  std::string gp_error;
  if (!run_gnuplot(script, gp_error)) {
    error = base + ".png: " + gp_error;
    rep_out.tool_failed = true;
    return false;
  }
  if (!files.check(error)) {
    rep_out.tool_failed = true;  // gnuplot ended without writing its figures
    return false;
  }
  if (!write_file_atomic(base + ".csv", csv, error)) return false;
  if (!files.commit(error)) return false;
  return true;
}

}  // namespace snake::io
