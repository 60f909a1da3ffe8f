// The standard figures of one run folder (snakesim plot DIR).
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "figures/plot.hpp"
#include "figures/plot_common.hpp"

namespace snake::io {
using namespace plot_detail;
namespace fs = std::filesystem;

namespace {
bool plot_run_impl(const std::string& run_dir, const std::string& out_dir,
                   const RunPlotOptions& options, std::string& error,
                   std::vector<std::string>* written, std::vector<std::string>* skipped) {
  const std::string trajectory = join(run_dir, "trajectory.csv");
  const std::string events = join(run_dir, "events.csv");
  CgSeries cg;
  if (!read_cg_series(trajectory, cg, error)) return false;
  std::vector<ContactEvent> probe;
  if (!read_events(events, probe, error)) return false;

  std::string title = options.title;
  if (title.empty()) {
    std::error_code ec;
    title = fs::weakly_canonical(fs::absolute(run_dir), ec).filename().string();
  }
  const int n_links = options.n_links > 0 ? options.n_links : cg.n_links;
  const int n_obstacles = options.n_obstacles >= 0    ? options.n_obstacles
                          : options.obstacles.empty() ? -1
                                                      : static_cast<int>(options.obstacles.size());

  if (!plot_cg(trajectory, out_dir, "cg", "Centre of gravity: " + title, error)) return false;
  if (!plot_cg_paths({{title, trajectory}}, out_dir, "cg_path", error, options.obstacles,
                     "Path of the centre of gravity: " + title, options.terrain)) {
    return false;
  }
  if (!plot_contact_timeline(events, n_links, n_obstacles, cg.t.back(), out_dir, "contacts",
                             error)) {
    return false;
  }
  std::vector<std::string> made{"cg", "cg_path", "contacts"};
  std::error_code ec;
  auto have = [&](const char* name) { return fs::is_regular_file(join(run_dir, name), ec); };
  auto skip = [&](const std::string& what) {
    if (skipped != nullptr) skipped->push_back(what);
  };
  if (have("joints.csv")) {
    if (!plot_joint_angles(join(run_dir, "joints.csv"), out_dir, "joint_angles",
                           "Joint angles and their references: " + title, error))
      return false;
    made.push_back("joint_angles");
  } else {
    skip("joint_angles (no joints.csv)");
  }
  const std::string summary = join(run_dir, "summary.json");
  double dir_x = 1.0, dir_y = 0.0;
  bool have_dir = false;
  if (have("summary.json")) {
    std::ifstream in(summary, std::ios::binary);
    const nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
    if (!s.is_discarded() && s.contains("propulsion") && s["propulsion"].contains("direction")) {
      const auto& d = s["propulsion"]["direction"];
      if (d.is_array() && d.size() == 2 && d[0].is_number() && d[1].is_number()) {
        dir_x = d[0].get<double>();
        dir_y = d[1].get<double>();
        have_dir = true;
      }
    }
  }
  if (have("contacts.csv") && have_dir) {
    if (!plot_propulsion(join(run_dir, "contacts.csv"), dir_x, dir_y, out_dir, "propulsion",
                         "Obstacle forces along the direction of travel: " + title, error))
      return false;
    made.push_back("propulsion");
  } else {
    skip("propulsion (needs contacts.csv, --outputs all, and summary.json with propulsion)");
  }
  if (have_dir) {
    if (!plot_propulsion_impulse(summary, out_dir, "propulsion_impulse",
                                 "Impulse along the direction of travel: " + title, error))
      return false;
    made.push_back("propulsion_impulse");
  } else {
    skip("propulsion_impulse (no summary.json with propulsion)");
  }
  if (have("energy.csv")) {
    if (!plot_energy(join(run_dir, "energy.csv"), out_dir, "energy", "Energy ledger: " + title,
                     error))
      return false;
    made.push_back("energy");
  } else {
    skip("energy (no energy.csv)");
  }
  if (written != nullptr) {
    for (const std::string& base : made) {
      for (const char* ext : {".png", ".svg", ".pdf", ".csv"}) {
        written->push_back(join(out_dir, base + ext));
      }
    }
  }
  return true;
}

}  // namespace

bool plot_run(const std::string& run_dir, const std::string& out_dir, const RunPlotOptions& options,
              std::string& error, std::vector<std::string>* written,
              std::vector<std::string>* skipped, bool* tool_failed) {
  gnuplot_failed() = false;
  const bool ok = plot_run_impl(run_dir, out_dir, options, error, written, skipped);
  if (tool_failed) *tool_failed = !ok && gnuplot_failed();
  return ok;
}

bool plot_run(const std::string& run_dir, const std::string& out_dir, int n_links, int n_obstacles,
              std::string& error) {
  RunPlotOptions options;
  options.n_links = n_links;
  options.n_obstacles = n_obstacles;
  return plot_run(run_dir, out_dir, options, error);
}

}  // namespace snake::io
