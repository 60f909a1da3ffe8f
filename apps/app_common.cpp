#include "apps/app_common.hpp"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>

#include "base/stop_signals.hpp"
#include "output/output_file.hpp"
#include "output/run_writers.hpp"
#include "scene/scene_override.hpp"

namespace snake::app {

const CLI::Validator kPositiveFinite(
    [](std::string& s) {
      double v = 0.0;
      if (!CLI::detail::lexical_cast(s, v) || !std::isfinite(v) || v <= 0.0)
        return std::string("must be a finite number > 0, got ") + s;
      return std::string();
    },
    "POSITIVE");

const CLI::Validator kFinite(
    [](std::string& s) {
      double v = 0.0;
      if (!CLI::detail::lexical_cast(s, v) || !std::isfinite(v))
        return std::string("must be a finite number, got ") + s;
      return std::string();
    },
    "NUMBER");

const CLI::Validator kPositiveInt(
    [](std::string& s) {
      long long v = 0;
      if (!CLI::detail::lexical_cast(s, v) || v < 1 || v > std::numeric_limits<int>::max())
        return std::string("must be an integer >= 1, got ") + s;
      return std::string();
    },
    "INT>=1");

bool load_scene_or_report(const std::string& path, io::Scene& scene) {
  io::SceneLoad load = io::load_scene(path);
  if (!load.ok) {
    for (const std::string& e : load.errors) std::cerr << e << "\n";
    return false;
  }
  for (const std::string& w : load.warnings) std::cerr << "warning: " << w << "\n";
  scene = std::move(load.scene);
  return true;
}

bool load_scene_or_report(const std::string& path, const std::vector<std::string>& sets,
                          io::Scene& scene) {
  std::vector<io::SceneOverride> overrides;
  bool ok = true;
  for (const std::string& s : sets) {
    io::SceneOverride o;
    std::string e;
    if (io::parse_override(s, o, e)) {
      overrides.push_back(o);
    } else {
      std::cerr << e << "\n";
      ok = false;
    }
  }
  if (!ok) return false;
  io::SceneLoad load = io::load_scene(path, overrides);
  if (!load.ok) {
    for (const std::string& e : load.errors) std::cerr << e << "\n";
    return false;
  }
  for (const std::string& w : load.warnings) std::cerr << "warning: " << w << "\n";
  scene = std::move(load.scene);
  return true;
}

void add_set_option(CLI::App* cmd, std::vector<std::string>& sets) {
  cmd->add_option("--set", sets,
                  "KEY.PATH=VALUE: set a scene field (repeatable; VALUE is JSON, else a string; "
                  "array elements by index, e.g. obstacles.2.radius=0.1)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void add_detector_option(CLI::App* cmd, std::string& detector) {
  cmd->add_option("--detector", detector,
                  "Obstacle detection: auto (brute for up to " +
                      std::to_string(kAutoBruteMaxObstacles) +
                      " cylinders and boxes, else fcl), fcl or brute; the same contacts, only "
                      "the time differs")
      ->capture_default_str()
      ->check(CLI::IsMember(detector_kinds()));
}

std::atomic<bool>& install_stop_signals() {
  static io::StopSignalScope scope(/*restore=*/false);  // the whole process's
  return io::stop_flag();
}

std::atomic<bool>& stop_flag() { return io::stop_flag(); }

int stop_signal() { return io::stop_signal(); }

int interrupted_exit_code() { return 128 + (io::stop_signal() ? io::stop_signal() : SIGINT); }

bool make_dirs(const std::string& dir, std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error = dir + ": cannot create directory: " + ec.message();
    return false;
  }
  return true;
}

namespace {
std::string g_command_line;
}  // namespace

void set_command_line(int argc, const char* const* argv) {
  g_command_line = io::join_command_line(argc, argv);
}
const std::string& command_line() { return g_command_line; }

}  // namespace snake::app
