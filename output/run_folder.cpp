#include "output/run_folder.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "engine/kinematics.hpp"
#include "output/run_writers.hpp"
#include "output/version.hpp"

namespace snake::io {

namespace fs = std::filesystem;
using json = nlohmann::json;

bool parse_outputs(const std::string& list, OutputSelection& out, std::string& error) {
  OutputSelection o;
  o.trajectory = o.events = o.joints = o.contacts = o.energy = false;
  std::stringstream ss(list);
  std::string item;
  int count = 0;
  bool all = false;
  while (std::getline(ss, item, ',')) {
    ++count;
    if (item == "all")
      all = true;
    else if (item == "trajectory")
      o.trajectory = true;
    else if (item == "events")
      o.events = true;
    else if (item == "joints")
      o.joints = true;
    else if (item == "contacts")
      o.contacts = true;
    else if (item == "energy")
      o.energy = true;
    else {
      error = "--outputs: unknown output \"" + item +
              "\" (expected a comma list of trajectory, events, joints, contacts, energy, or all)";
      return false;
    }
  }
  if (count == 0) {
    error = "--outputs: empty list (expected trajectory, events, joints, contacts, energy, or all)";
    return false;
  }
  if (all && count > 1) {
    error = "--outputs: \"all\" cannot be combined with other outputs";
    return false;
  }
  if (all) o.trajectory = o.events = o.joints = o.contacts = o.energy = true;
  out = o;
  return true;
}

const std::vector<std::string>& owned_outputs() {
  static const std::vector<std::string> names = {
      "trajectory.csv", "events.csv",   "summary.json", "scene.json", "joints.csv", "contacts.csv",
      "energy.csv",     "columns.json", "frames",       "video.mp4",  "replay.html"};
  return names;
}

bool remove_owned_outputs(const std::string& dir, std::string& error) {
  for (const std::string& name : owned_outputs()) {
    const fs::path p = fs::path(dir) / name;
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(p, ec);
    if (ec || !fs::exists(st)) continue;
    if (fs::is_directory(st))
      fs::remove_all(p, ec);  // frames/: a real directory, not a link
    else
      fs::remove(p, ec);  // files and links (never followed)
    if (ec) {
      error = p.string() + ": cannot remove the output of an earlier run: " + ec.message();
      return false;
    }
  }
  return true;
}

namespace {

// The run's own fields of summary.json (the contract's, then status, stop_reason, message,
// t_end, distance, mean speed and solver.{longest_unconverged_run, max_residual_t}).
json result_fields(const Model& model, const Options& opt, const RunResult& r,
                   const std::string& scene_path, const WriteFailure* write_failure) {
  auto vec = [](const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); };
  json j;
  j["status"] = run_status(r);
  j["stop_reason"] = stop_reason_name(r.reason);
  j["message"] = r.message;
  j["scene"] = scene_path;
  j["links"] = model.n;
  j["obstacles"] = model.obstacles.size();
  j["dt"] = opt.step.dt;
  j["duration"] = opt.run.duration;
  j["t_end"] = r.t_end;
  j["steps"] = r.steps;
  j["wall_seconds"] = r.wall_seconds;
  j["step_microseconds"] = r.steps > 0 ? 1e6 * r.wall_seconds / r.steps : 0.0;
  j["max_penetration"] = r.max_penetration;
  j["max_joint_gap"] = r.max_joint_gap;
  j["solver"] = {{"max_residual", r.max_residual},
                 {"mean_iterations", r.mean_iterations},
                 {"max_iterations", r.max_iterations},
                 {"unconverged_steps", r.unconverged_steps},
                 {"longest_unconverged_run", r.longest_unconverged_run},
                 {"max_residual_t", r.max_residual_t},
                 {"fallback_steps", r.fallback_steps},
                 {"tolerance", opt.step.tolerance}};
  j["cg_start"] = vec(r.cg_start);
  j["cg_end"] = vec(r.cg_end);
  if (write_failure)
    j["write_error"] = {{"file", write_failure->file},
                        {"errno", write_failure->error_number},
                        {"message", write_failure->message}};
  const Vec3 d = r.cg_end - r.cg_start;
  j["distance"] = d.head<2>().norm();
  j["mean_speed"] = r.t_end > 0.0 ? d.head<2>().norm() / r.t_end : 0.0;
  return j;
}

}  // namespace

nlohmann::json run_summary(const Scene& scene, const RunResult& r, const LedgerTotals& L,
                           const RunInfo& info, const WriteFailure* write_failure) {
  json j = result_fields(scene.model, scene.options, r, info.scene_path, write_failure);
  const Model& model = scene.model;
  j["version"] = version();
  j["command_line"] = info.command_line;
  j["scene"] = info.scene_path;
  j["wall_seconds"] = info.wall_seconds;
  j["step_microseconds"] = r.steps > 0 ? 1e6 * r.step_seconds / r.steps : 0.0;
  const Vec3 d = r.cg_end - r.cg_start;
  const double horizontal = d.head<2>().norm();
  j["distance"] = horizontal;
  j["distance_3d"] = d.norm();
  j["energy"] = {{"kinetic_start", L.kinetic_start},
                 {"kinetic_end", L.kinetic},
                 {"potential_start", L.potential_start},
                 {"potential_end", L.potential},
                 {"actuator_work", L.actuator_work},
                 {"actuator_energy", L.actuator_energy},
                 {"friction_loss", L.friction_loss},
                 {"impact_loss", L.impact_loss},
                 {"balance_error", L.balance_error},
                 {"max_abs_balance_error", L.max_balance_error},
                 {"max_abs_balance_error_relative",
                  L.actuator_energy > 0.0 ? L.max_balance_error / L.actuator_energy : 0.0}};
  const double cot = cost_of_transport(model, L.actuator_energy, horizontal);
  j["cost_of_transport"] = std::isfinite(cot) ? json(cot) : json(nullptr);
  // Propulsion: every source's impulse along the direction of travel (the unit horizontal
  // CG displacement), and its share of all horizontal impulse the snake received (the sum of
  // the magnitudes of every contact's horizontal impulse in every step, over all sources).
  const Eigen::Vector2d e =
      horizontal > 0.0 ? Eigen::Vector2d(d.head<2>() / horizontal) : Eigen::Vector2d::Zero();
  double gross = 0.0, forward = 0.0;
  for (double h : L.horizontal_impulse) gross += h;
  for (const Vec3& P : L.impulse) forward += std::max(0.0, P.head<2>().dot(e));
  json sources = json::array();
  double obstacles_along = 0.0;
  for (std::size_t s = 0; s < L.impulse.size(); ++s) {
    const double along = L.impulse[s].head<2>().dot(e);
    if (s > 0) obstacles_along += along;
    json src;
    src["source"] = s == 0 ? std::string("ground") : "obstacle_" + std::to_string(s);
    src["impulse_along_travel"] = along;
    src["horizontal_impulse"] = L.horizontal_impulse[s];
    src["share"] = gross > 0.0 ? along / gross : 0.0;
    src["forward_share"] = forward > 0.0 ? std::max(0.0, along) / forward : 0.0;
    sources.push_back(src);
  }
  j["propulsion"] = {{"direction", json::array({e.x(), e.y()})},
                     {"horizontal_impulse", gross},
                     {"obstacles_impulse_along_travel", obstacles_along},
                     {"obstacles_share", gross > 0.0 ? obstacles_along / gross : 0.0},
                     {"sources", sources}};
  return j;
}

std::string join_command_line(int argc, const char* const* argv) {
  std::string s;
  for (int k = 0; k < argc; ++k) {
    const std::string a = argv[k];
    if (k > 0) s += ' ';
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMN"
                                         "OPQRSTUVWXYZ0123456789_-+=/.,:@%") == std::string::npos;
    if (plain) {
      s += a;
    } else {
      s += '\'';
      for (char c : a) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
      s += '\'';
    }
  }
  return s;
}

}  // namespace snake::io
