// plot-sweep: summary.csv to a line with bars or a heat map (figures/sweep_plot.hpp).
#include "figures/sweep_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "base/input_file.hpp"
#include "figures/gnuplot.hpp"
#include "figures/plot_common.hpp"
#include "output/output_file.hpp"
#include "sweep/sweep_results.hpp"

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

// A sweep folder's file, read as an input (regular files only, at most 1 GB:
// base/input_file.hpp); `why` says why not.
std::string read_text(const std::string& path, bool& ok, std::string* why = nullptr) {
  std::string text, error;
  ok = read_input_file(path, {std::uintmax_t{1} << 30, "sweep summaries"}, text, error);
  if (why) *why = error;
  return text;
}

// The README's name of a sweep axis with its unit ("gait amplitude A_h [deg]"); a key not in
// the table is itself, with the unit its suffix says.
std::string axis_label(const std::string& key) {
  static const std::map<std::string, std::string> names = {
      {"gait.amplitude_deg", "gait amplitude A_h [deg]"},
      {"gait.frequency_deg_per_s", "gait frequency omega_h [deg/s]"},
      {"gait.phase_offset_deg", "gait phase offset delta_h [deg]"},
      {"gait.direction_deg", "gait direction psi_h [deg]"},
      {"gait.vertical_amplitude_deg", "vertical amplitude A_v [deg]"},
      {"ground.friction", "ground friction mu [-]"},
      {"ground.friction_along", "friction along the link mu_a [-]"},
      {"ground.friction_across", "friction across the link mu_c [-]"},
      {"ground.slope_deg", "ground slope [deg]"},
      {"obstacle_field.density", "obstacle density [1/m^2]"},
      {"obstacle_field.spacing", "obstacle spacing [m]"},
      {"obstacle_field.clearance", "obstacle clearance [m]"},
      {"snake.links", "links n [-]"},
      {"snake.mass", "link mass m [kg]"},
      {"simulation.dt", "time step dt [s]"},
      {"control.kp_h", "horizontal joint gain k_p,h [N m/rad]"},
      {"control.kd_h", "horizontal joint damping k_d,h [N m s/rad]"}};
  const auto it = names.find(key);
  if (it != names.end()) return it->second;
  auto ends = [&](const std::string& e) {
    return key.size() > e.size() && key.compare(key.size() - e.size(), e.size(), e) == 0;
  };
  if (ends("_deg_per_s")) return key + " [deg/s]";
  if (ends("_deg")) return key + " [deg]";
  return key;
}

// The metric's axis label: the contract's columns by name and unit, any other column as it is.
std::string metric_label(const std::string& metric) {
  static const std::map<std::string, std::string> names = {
      {"distance", "CG distance [m]"},
      {"x_cg_end", "x_CG at the end [m]"},
      {"y_cg_end", "y_CG at the end [m]"},
      {"mean_speed", "mean speed [m/s]"},
      {"cost_of_transport", "cost of transport [-]"},
      {"max_penetration", "largest penetration [m]"},
      {"unconverged_steps", "unconverged steps [-]"},
      {"steps", "steps [-]"}};
  const auto it = names.find(metric);
  if (it != names.end()) return it->second;
  if (metric.rfind("progress_along:", 0) == 0)
    return "CG progress along " + metric.substr(15) + " deg [m]";
  return metric;
}

// The sweep's scene (sweep.json "scene") and its start position with the sweep's "set".
bool sweep_scene(const std::string& sweep_dir, std::string& scene, double& x0, double& y0) {
  bool ok = false;
  const std::string text = read_text(sweep_dir + "/sweep.json", ok);
  if (!ok) return false;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.contains("scene") || !j["scene"].is_string()) return false;
  scene = j["scene"].get<std::string>();
  x0 = y0 = 0.0;
  auto start_from = [&](const nlohmann::json& p) {
    if (p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number())
      x0 = p[0].get<double>(), y0 = p[1].get<double>();
  };
  const nlohmann::json s = nlohmann::json::parse(read_text(scene, ok), nullptr, false);
  if (ok && !s.is_discarded() && s.contains("snake") && s["snake"].contains("start") &&
      s["snake"]["start"].contains("position"))
    start_from(s["snake"]["start"]["position"]);
  if (j.contains("set") && j["set"].is_object() && j["set"].contains("snake.start.position"))
    start_from(j["set"]["snake.start.position"]);
  return true;
}

// summary.csv's layout (axes, repeats, <metric>_mean, _std, _min, _max) for any numeric
// column of results.csv, or for progress_along:DEG (the end CG minus the sweep scene's start
// position, along the direction DEG from e_x), over the runs that completed (status ok or
// unconverged), per case in case order.
bool metric_from_results(const std::string& sweep_dir, const std::string& metric,
                         std::vector<std::string>& header,
                         std::vector<std::vector<std::string>>& rows, std::string& error) {
  const std::string results = sweep_dir + "/results.csv";
  bool ok = false;
  std::string why;
  const std::string text = read_text(results, ok, &why);
  if (!ok) {
    error = results + ": " + why + " (is " + sweep_dir + " a sweep folder?)";
    return false;
  }
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  const std::vector<std::string> h = split_csv(line);
  auto col = [&](const std::string& name) {
    return int(std::find(h.begin(), h.end(), name) - h.begin());
  };
  const int ic = col("case"), ist = col("status"), n = int(h.size());
  const bool along = metric.rfind("progress_along:", 0) == 0;
  double dir = 0.0, x0 = 0.0, y0 = 0.0;
  int im = col(metric), ix = col("x_cg_end"), iy = col("y_cg_end");
  if (along) {
    std::string scene;
    if (!is_number(metric.substr(15), dir)) {
      error = "--metric " + metric + ": expected progress_along:DEG with DEG a number";
      return false;
    }
    if (!sweep_scene(sweep_dir, scene, x0, y0)) {
      error = sweep_dir + "/sweep.json: cannot read the sweep's scene (needed by " + metric + ")";
      return false;
    }
    im = ix;
  }
  if (ic >= n || ist >= n || ic + 2 > ist || im >= n || ix >= n || iy >= n) {
    error = results + ": " +
            (im >= n ? "no column " + metric + " (--metric takes a numeric column of it)"
                     : std::string("not a sweep's results (case, repeat, status columns)"));
    return false;
  }
  header.assign(h.begin() + ic + 2, h.begin() + ist);  // the axes
  const std::size_t n_axes = header.size();
  for (const char* c : {"repeats", "_mean", "_std", "_min", "_max"})
    header.push_back(c[0] == '_' ? metric + c : std::string(c));
  const double c = std::cos(dir * 3.14159265358979323846 / 180.0),
               sn = std::sin(dir * 3.14159265358979323846 / 180.0);
  std::map<long, std::pair<std::vector<std::string>, std::vector<double>>> cases;
  std::vector<long> order;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> f = split_csv(line);
    if (int(f.size()) != n) continue;  // an incomplete last line
    double k = 0.0, v = 0.0, x = 0.0, y = 0.0;
    if (!is_number(f[std::size_t(ic)], k)) continue;
    auto& entry = cases[long(k)];
    if (entry.first.empty()) {
      entry.first.assign(f.begin() + ic + 2, f.begin() + ist);
      order.push_back(long(k));
    }
    const std::string& status = f[std::size_t(ist)];
    if (status != "ok" && status != "unconverged") continue;
    if (along) {
      if (is_number(f[std::size_t(ix)], x) && is_number(f[std::size_t(iy)], y))
        entry.second.push_back((x - x0) * c + (y - y0) * sn);
    } else if (is_number(f[std::size_t(im)], v)) {
      entry.second.push_back(v);
    } else if (f[std::size_t(im)] != "nan") {
      error = results + ": column " + metric + " is not numeric (\"" + f[std::size_t(im)] + "\")";
      return false;
    }
  }
  rows.clear();
  for (long k : order) {
    const auto& [axes, v] = cases[k];
    if (axes.size() != n_axes) continue;
    double mean = 0.0, var = 0.0, lo = NAN, hi = NAN;
    for (double x : v) mean += x / double(v.size());
    for (double x : v) {
      var += v.size() > 1 ? (x - mean) * (x - mean) / double(v.size() - 1) : 0.0;
      lo = std::isnan(lo) ? x : std::min(lo, x);
      hi = std::isnan(hi) ? x : std::max(hi, x);
    }
    std::vector<std::string> r = axes;
    for (double x : {double(v.size()), v.empty() ? NAN : mean, std::sqrt(var), lo, hi})
      r.push_back(num(x));
    rows.push_back(std::move(r));
  }
  return true;
}

}  // namespace

bool plot_sweep(const std::string& sweep_dir, const std::string& out_dir,
                const std::string& basename, const SweepPlotOptions& opt, std::string& error,
                SweepPlotReport* report) {
  SweepPlotReport local;
  SweepPlotReport& rep_out = report ? *report : local;
  rep_out = SweepPlotReport();
  if (opt.bars != "minmax" && opt.bars != "std") {
    error = "--bars: expected minmax or std, got " + opt.bars;
    return false;
  }
  // distance and x_cg_end from summary.csv; any other metric from results.csv, in the same
  // layout.
  const bool from_summary = opt.metric == "distance" || opt.metric == "x_cg_end";
  const std::string summary = sweep_dir + (from_summary ? "/summary.csv" : "/results.csv");
  std::string text, line;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> given;
  if (from_summary) {
    bool ok = false;
    std::string why;
    text = read_text(summary, ok, &why);
    if (!ok) {
      error = summary + ": " + why + " (is " + sweep_dir + " a finished sweep folder?)";
      return false;
    }
  } else if (!metric_from_results(sweep_dir, opt.metric, header, given, error)) {
    return false;
  }
  std::istringstream lines(text);
  if (from_summary) {
    std::getline(lines, line);
    header = split_csv(line);
  }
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
  std::size_t next_given = 0;
  while (from_summary ? bool(std::getline(lines, line)) : next_given < given.size()) {
    if (from_summary && line.empty()) continue;
    std::vector<std::string> f = from_summary ? split_csv(line) : std::move(given[next_given++]);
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
  const std::string ylabel = metric_label(opt.metric);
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
  // The title names the sweep's folder and its scene (from sweep.json) unless given.
  std::string title = opt.title, scene;
  double sx = 0.0, sy = 0.0;
  if (title.empty()) {
    title = "sweep " + fs::path(sweep_dir).lexically_normal().filename().string();
    if (sweep_scene(sweep_dir, scene, sx, sy))
      title += " (scene " + fs::path(scene).filename().string() + ")";
  }
  std::string body = "reset\n$d << EOD\n" + block + "EOD\n";
  body += "set title " + gnuplot_quote(title) + "\nset grid\n";
  if (n_axes == 1) {
    body += "set xlabel " + gnuplot_quote(axis_label(axes[0].key)) + "\nset ylabel " +
            gnuplot_quote(ylabel) + "\n";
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
    body += "set xlabel " + gnuplot_quote(axis_label(axes[0].key)) + "\nset ylabel " +
            gnuplot_quote(axis_label(axes[1].key)) + "\n";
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
  plot_detail::OutputSet files;  // the one temporary-name scheme (output/output_file.hpp)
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
