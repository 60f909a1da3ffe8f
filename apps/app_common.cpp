#include "apps/app_common.hpp"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>

#include "engine/kinematics.hpp"
#include "engine/runner.hpp"
#include "io/columns.hpp"
#include "io/joint_writer.hpp"
#include "io/ledger_writers.hpp"
#include "io/output_file.hpp"
#include "io/run_writers.hpp"
#include "io/scene_json.hpp"
#include "io/scene_override.hpp"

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

namespace {
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
extern "C" void on_stop_signal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}
}  // namespace

std::atomic<bool>& install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return g_stop;
}

std::atomic<bool>& stop_flag() { return g_stop; }

int stop_signal() { return g_signal.load(); }

int interrupted_exit_code() { return 128 + (g_signal.load() ? g_signal.load() : SIGINT); }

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

RunResult run_to_dir(const io::Scene& scene, const RunRequest& req, std::string& error,
                     std::atomic<bool>* stop, LedgerTotals* totals_out) {
  std::atomic<bool> local_stop{false};
  if (stop == nullptr) stop = &local_stop;
  const std::string dir = req.out_dir;
  const double rate = scene.options.sample_rate;
  const io::OutputSelection& out = req.outputs;
  std::string e;
  // summary.json is opened first with its space reserved: on a disk the other outputs fill,
  // it can still say write_failed.
  if (req.summary_file && req.summary_file->open(dir + "/summary.json", e))
    req.summary_file->reserve(64 * 1024);
  e.clear();
  // What made the folder, before the run: a run that stops early still explains itself.
  if (!io::write_file_atomic(dir + "/scene.json", io::scene_to_json(scene).dump(2) + "\n", e))
    error = e;
  if (!io::write_file_atomic(dir + "/columns.json",
                             io::columns_json(scene.model, out, req.velocities).dump(2) + "\n", e))
    error = e;
  std::unique_ptr<io::TrajectoryWriter> traj;
  std::unique_ptr<io::EventWriter> events;
  std::unique_ptr<io::JointWriter> joints;
  std::unique_ptr<io::ContactWriter> contacts;
  std::unique_ptr<io::EnergyWriter> energy;
  if (out.trajectory)
    traj = std::make_unique<io::TrajectoryWriter>(dir + "/trajectory.csv", rate, req.velocities);
  if (out.events) events = std::make_unique<io::EventWriter>(dir + "/events.csv");
  if (out.joints) joints = std::make_unique<io::JointWriter>(dir + "/joints.csv", rate);
  if (out.contacts) contacts = std::make_unique<io::ContactWriter>(dir + "/contacts.csv", rate);
  if (out.energy) energy = std::make_unique<io::EnergyWriter>(dir + "/energy.csv", rate);
  std::vector<io::CsvWriter*> writers;  // the selected ones, in this order
  for (io::CsvWriter* w : std::initializer_list<io::CsvWriter*>{
           traj.get(), events.get(), joints.get(), contacts.get(), energy.get()})
    if (w) writers.push_back(w);
  LedgerTotals totals;
  std::vector<RunObserver*> obs{&totals};
  for (io::CsvWriter* w : writers) {
    w->set_failure_flag(stop);
    obs.push_back(w);
  }
  obs.insert(obs.end(), req.extra_observers.begin(), req.extra_observers.end());
  std::unique_ptr<ObstacleDetector> det = make_detector(scene.model, req.detector);
  State state = initial_state(scene.model, scene.start);
  RunResult res = run(scene.model, scene.options, state, det.get(), obs, stop);
  // The first output that failed (the writers have committed what they could by now).
  io::WriteFailure wf;
  for (const io::CsvWriter* w : writers)
    if (wf.message.empty() && !w->error().empty()) wf = {w->path(), w->error_number(), w->error()};
  if (req.write_failure) *req.write_failure = wf;
  if (!wf.message.empty()) {
    if (wf.error_number != 0) {  // a write failed: the run stopped there (exit 3)
      res.reason = StopReason::WriteFailed;
      res.message = wf.message;
    }
    error = wf.message;
  }
  if (!req.defer_summary &&
      !write_summary(scene, req, res, totals, e, wf.message.empty() ? nullptr : &wf))
    error = error.empty() ? e : error + "; " + e;
  if (totals_out) *totals_out = totals;
  return res;
}

bool write_summary(const io::Scene& scene, const RunRequest& req, const RunResult& res,
                   const LedgerTotals& totals, std::string& error,
                   const io::WriteFailure* write_failure) {
  io::RunInfo info;
  info.command_line = g_command_line;
  std::error_code ec;
  if (!scene.path.empty()) {
    const std::filesystem::path abs = std::filesystem::absolute(scene.path, ec);
    info.scene_path = ec ? scene.path : abs.lexically_normal().string();
  }
  info.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - req.started).count();
  if (!write_failure && req.write_failure && !req.write_failure->message.empty())
    write_failure = req.write_failure.get();
  const std::string text = io::run_summary(scene, res, totals, info, write_failure).dump(2) + "\n";
  // Into the space reserved before the run when there is one (a full disk still gets it).
  if (req.summary_file && req.summary_file->is_open()) {
    if (req.summary_file->write(text) && req.summary_file->commit(error)) return true;
    if (error.empty()) error = req.summary_file->error();
    return false;
  }
  return io::write_file_atomic(req.out_dir + "/summary.json", text, error);
}

}  // namespace snake::app
