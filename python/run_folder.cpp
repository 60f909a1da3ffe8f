// snakesim.run: a run folder written by the command line's writer (sim/run_dir.hpp), with
// the command line's folder handling, a Python controller and SIGINT/SIGTERM as KeyboardInterrupt.
#include "output/run_folder.hpp"

#include <atomic>
#include <csignal>
#include <optional>

#include "base/stop_signals.hpp"
#include "engine/run.hpp"
#include "output/output_file.hpp"
#include "python/module_common.hpp"
#include "scene/scene_limits.hpp"
#include "sim/run_dir.hpp"

namespace snakesim_py {

namespace {

// snakesim.run's SIGINT/SIGTERM while the run is in C++: the command line's handler
// (base/stop_signals.hpp), installed for the call when it comes from the main thread with the
// GIL; the previous handlers (Python's) come back afterwards.
class SignalScope {
 public:
  SignalScope() {
    if (PyGILState_Check() && std::this_thread::get_id() == main_thread()) scope_.emplace();
  }
  static std::thread::id& main_thread() {
    static std::thread::id id;
    return id;
  }

 private:
  std::optional<snake::io::StopSignalScope> scope_;
};

snake::io::Scene scene_arg(const py::object& scene) {
  if (py::isinstance<snake::io::Scene>(scene)) return py::cast<snake::io::Scene>(scene);
  if (py::isinstance<py::str>(scene) || py::hasattr(scene, "__fspath__"))
    return snake::load_scene_or_throw(py::cast<std::string>(py::str(scene)));
  throw py::type_error("run: scene: expected a snakesim.Scene or a scene file path");
}

}  // namespace

void set_main_thread() { SignalScope::main_thread() = std::this_thread::get_id(); }

py::object run_folder(const py::object& scene_obj, const py::object& out,
                      const py::object& controller, const py::object& duration,
                      const py::object& outputs) {
  snake::io::Scene scene = scene_arg(scene_obj);
  const std::string dir = py::cast<std::string>(py::str(out));
  if (!duration.is_none()) {
    const double d = py::cast<double>(duration);
    if (!std::isfinite(d) || d <= 0.0)
      throw py::value_error("run: duration: must be a finite number > 0 [s]");
    scene.options.run.duration = d;
  }
  if (scene.options.run.duration / scene.options.step.dt > 1e12)
    throw py::value_error("run: simulation.duration / simulation.dt: more than 1e12 steps");
  for (const auto& [field, message] : snake::io::check_scene_limits(scene))
    throw py::value_error("run: " + field + ": " + message);
  std::string list = "trajectory,events,joints,energy", err;
  if (py::isinstance<py::str>(outputs)) {
    list = py::cast<std::string>(outputs);
  } else if (!outputs.is_none()) {
    list.clear();
    for (const py::handle item : outputs)
      list += (list.empty() ? "" : ",") + py::cast<std::string>(item);
  }
  snake::RunRequest req;
  if (!snake::io::parse_outputs(list, req.outputs, err)) throw py::value_error("run: " + err);
  std::unique_ptr<PyController> adapter;
  if (!controller.is_none()) {
    adapter = std::make_unique<PyController>(controller, scene.model.n);
    req.controller = adapter.get();
    req.controller_name = "python: " + adapter->name();
  }
  // The command line's folder handling (apps/cmd_run.cpp): locked, created, the owned outputs
  // of an earlier run removed.
  snake::io::FolderLock lock;
  if (!lock.acquire(dir, err)) throw py::value_error("run: out: " + err);
  if (!snake::io::remove_owned_outputs(dir, err)) throw py::value_error("run: out: " + err);
  req.out_dir = dir;
  snake::RunResult r;
  std::string error;
  snake::io::clear_stop();
  // A Python exception in the controller: kept, the run stopped after that step (the folder
  // is finalised as an interrupted run), then raised.
  std::optional<py::error_already_set> raised;
  class Catching final : public snake::Controller {
   public:
    Catching(PyController& c, std::optional<py::error_already_set>& e) : c_(c), e_(e) {}
    Kind kind() const override { return c_.kind(); }
    void command(const snake::ControlInput& in, snake::JointCommand* out) override {
      if (!e_) {
        try {
          c_.command(in, out);
          last_.assign(out, out + in.model.n - 1);
          return;
        } catch (py::error_already_set& e) {
          e_.emplace(std::move(e));
        }
        snake::io::stop_flag().store(true);
      }
      // The step under way when it raised holds the last commands (zero at the first step).
      for (int j = 0; j + 1 < in.model.n; ++j)
        out[j] = j < static_cast<int>(last_.size()) ? last_[j] : snake::JointCommand{};
    }

   private:
    PyController& c_;
    std::optional<py::error_already_set>& e_;
    std::vector<snake::JointCommand> last_;
  };
  std::unique_ptr<Catching> catching;
  if (adapter) {
    catching = std::make_unique<Catching>(*adapter, raised);
    req.controller = catching.get();
  }
  {
    SignalScope signals;
    if (adapter) {
      r = snake::run_to_dir(scene, req, error, &snake::io::stop_flag());
    } else {
      py::gil_scoped_release release;
      r = snake::run_to_dir(scene, req, error, &snake::io::stop_flag());
    }
  }
  if (raised) throw std::move(*raised);
  if (r.reason == snake::StopReason::Interrupted && snake::io::stop_signal() != 0) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  if (!error.empty()) {
    PyErr_SetString(PyExc_OSError, ("run: " + error).c_str());
    throw py::error_already_set();
  }
  py::module_ json = py::module_::import("json");
  py::object summary = json.attr("loads")(
      py::module_::import("pathlib").attr("Path")(dir + "/summary.json").attr("read_text")());
  return summary;
}

}  // namespace snakesim_py
