#include "sim/run_dir.hpp"

#include <algorithm>
#include <filesystem>

#include "base/json_text.hpp"
#include "output/columns.hpp"
#include "output/joint_writer.hpp"
#include "output/ledger_writers.hpp"
#include "scene/scene_json.hpp"
#include "sim/simulation.hpp"

namespace snake {

namespace {

// scene.json's and summary.json's `external_controller`: what drove the joints instead of the
// scene's gait, so that nobody takes the folder for a plain run of the scene.
nlohmann::json external_controller_json(const Controller& controller, const std::string& name) {
  return {{"kind", controller.kind() == Controller::Kind::Torques ? "torques" : "references"},
          {"name", name},
          {"note",
           "the joints were driven by an external controller, not by this scene's gait: the "
           "scene alone does not repeat the run"}};
}

}  // namespace

RunResult run_to_dir(const io::Scene& scene, const RunRequest& req, std::string& error,
                     std::atomic<bool>* stop, LedgerTotals* totals_out) {
  std::atomic<bool> local_stop{false};
  if (stop == nullptr) stop = &local_stop;
  const std::string dir = req.out_dir;
  const double rate = scene.options.run.sample_rate;
  const io::OutputSelection& out = req.outputs;
  std::string e;
  // summary.json is opened first with its space reserved: on a disk the other outputs fill,
  // it can still say write_failed.
  if (req.summary_file && req.summary_file->open(dir + "/summary.json", e))
    req.summary_file->reserve(64 * 1024);
  e.clear();
  // What made the folder, before the run: a run that stops early still explains itself.
  nlohmann::json scene_json = io::scene_to_json(scene);
  if (req.controller)
    scene_json["external_controller"] =
        external_controller_json(*req.controller, req.controller_name);
  if (!io::write_file_atomic(dir + "/scene.json", io::json_text(scene_json, 2) + "\n", e))
    error = e;
  if (!io::write_file_atomic(
          dir + "/columns.json",
          io::json_text(io::columns_json(scene.model, out, req.velocities), 2) + "\n", e))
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
  Simulation sim(scene, req.detector);
  if (req.controller) sim.set_controller(req.controller);
  sim.set_stop_flag(stop);
  for (io::CsvWriter* w : writers) {
    w->set_failure_flag(stop);
    sim.add_observer(w);
  }
  for (RunObserver* o : req.extra_observers) sim.add_observer(o);
  // The step ledger's contact list only for contacts.csv (or an extra observer of the ledger).
  bool list_contacts = out.contacts;
  for (const RunObserver* o : req.extra_observers) list_contacts |= o->wants_ledger();
  sim.set_ledger_contacts(list_contacts);
  sim.run(std::max(0.0, scene.options.run.duration - sim.time()));  // to the scene's end time
  RunResult res = sim.finish();
  const LedgerTotals& totals = sim.totals();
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

std::string summary_text(const io::Scene& scene, const RunResult& res, const LedgerTotals& totals,
                         const SummaryContext& context) {
  io::RunInfo info;
  info.command_line = context.command_line;
  if (!scene.path.empty()) {  // absolute, as `snakesim run` writes it
    std::error_code ec;
    const std::filesystem::path abs = std::filesystem::absolute(scene.path, ec);
    info.scene_path = ec ? scene.path : abs.lexically_normal().string();
  }
  info.wall_seconds = context.wall_seconds;
  nlohmann::json summary = io::run_summary(scene, res, totals, info, context.write_failure);
  if (context.controller)
    summary["external_controller"] =
        external_controller_json(*context.controller, context.controller_name);
  return io::json_text(summary, 2) + "\n";
}

bool write_summary(const io::Scene& scene, const RunRequest& req, const RunResult& res,
                   const LedgerTotals& totals, std::string& error,
                   const io::WriteFailure* write_failure) {
  SummaryContext context;
  context.command_line = req.command_line;
  context.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - req.started).count();
  if (!write_failure && req.write_failure && !req.write_failure->message.empty())
    write_failure = req.write_failure.get();
  context.write_failure = write_failure;
  context.controller = req.controller;
  context.controller_name = req.controller_name;
  const std::string text = summary_text(scene, res, totals, context);
  // Into the space reserved before the run when there is one (a full disk still gets it).
  if (req.summary_file && req.summary_file->is_open()) {
    if (req.summary_file->write(text) && req.summary_file->commit_whole(error)) return true;
    if (error.empty()) error = req.summary_file->error();
    return false;
  }
  return io::write_file_atomic(req.out_dir + "/summary.json", text, error);
}

}  // namespace snake
