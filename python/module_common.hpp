// What the parts of the Python module share (python/): NumPy conversions with shape checks,
// the Python controller adapter (PyController), the object Python holds (PySim) and the calls
// that guard and run a step. One namespace, snakesim_py, internal to the module.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "render/osmesa_renderer.hpp"
#include "render/render_scene.hpp"
#include "sim/simulation.hpp"

namespace snakesim_py {

namespace py = pybind11;
using snake::Simulation;

py::array_t<double> matrix(const double* data, py::ssize_t rows, py::ssize_t cols);
// State vector of n links with k numbers each -> (n, k) array.
py::array_t<double> per_link(const Eigen::VectorXd& v, int n, int k);

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

// `value` as a float64 array of exactly `shape`; ValueError naming `what` and the expected shape.
Doubles shaped(const py::handle& value, const std::vector<py::ssize_t>& shape,
               const std::string& what);

// A Python snakesim.Controller behind the engine's Controller seam (engine/controller.hpp):
// command(t, q, u) at each step's midpoint, with the GIL held (the caller keeps it while a
// Python controller is plugged in). A Python exception propagates out of the step as itself.
class PyController final : public snake::Controller {
 public:
  PyController(py::object obj, int n) : obj_(std::move(obj)), n_(n) {
    const py::object kind = py::getattr(obj_, "kind", py::none());
    const std::string k = py::isinstance<py::str>(kind) ? py::cast<std::string>(kind) : "";
    if (k == "references") {
      kind_ = Kind::References;
    } else if (k == "torques") {
      kind_ = Kind::Torques;
    } else {
      throw py::value_error("Controller.kind: expected \"references\" or \"torques\", got " +
                            py::cast<std::string>(py::repr(kind)));
    }
    command_ = py::getattr(obj_, "command", py::none());
    if (command_.is_none() || !PyCallable_Check(command_.ptr()))
      throw py::type_error("set_controller: the controller has no callable command(t, q, u)");
    name_ = py::cast<std::string>(py::type::of(obj_).attr("__qualname__"));
  }
  Kind kind() const override { return kind_; }
  const std::string& name() const { return name_; }
  const py::object& object() const { return obj_; }

  void command(const snake::ControlInput& in, snake::JointCommand* out) override {
    const int n = n_, nj = n_ - 1;
    py::array_t<double> q({n, 7}), u({n, 6});
    double* qd = q.mutable_data();
    for (int i = 0; i < n; ++i) {
      const snake::LinkPose& P = in.P[i];
      for (int c = 0; c < 3; ++c) qd[7 * i + c] = P.r_G[c];
      for (int c = 0; c < 4; ++c) qd[7 * i + 3 + c] = P.p[c];
    }
    std::copy(in.u.data(), in.u.data() + 6 * n, u.mutable_data());
    const py::object result = command_(in.t, q, u);
    const bool torques = kind_ == Kind::Torques;
    const char* names[2] = {torques ? "tau_h" : "alpha_h", torques ? "tau_v" : "alpha_v"};
    if (!(py::isinstance<py::tuple>(result) || py::isinstance<py::list>(result)) ||
        py::len(result) != 2)
      throw py::value_error(std::string("Controller.command must return (") + names[0] + ", " +
                            names[1] + "): two arrays of shape (" + std::to_string(nj) + ",)");
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(result);
    const Doubles h = shaped(seq[0], {nj}, std::string("Controller.command: ") + names[0]);
    const Doubles v = shaped(seq[1], {nj}, std::string("Controller.command: ") + names[1]);
    for (int j = 0; j < nj; ++j) {
      if (!std::isfinite(h.data()[j]) || !std::isfinite(v.data()[j]))
        throw py::value_error("Controller.command: joint " + std::to_string(j) +
                              ": not a finite number");
      out[j] = {h.data()[j], v.data()[j]};
    }
  }

 private:
  py::object obj_, command_;
  int n_;
  Kind kind_ = Kind::References;
  std::string name_;
};

// The frame renderer of one Simulation, made on the first render() (a GL context per size).
struct Frames {
  std::unique_ptr<snake::render::OsmesaRenderer> renderer;
  std::thread::id thread;  // the renderer's GL context belongs to the thread that made it
  snake::render::SceneResources resources;
  bool have_resources = false;
};

// What Python holds: the Simulation, the Python controller plugged into it, the renderer.
struct PySim {
  std::unique_ptr<Simulation> sim;
  std::unique_ptr<PyController> controller;  // plugged in while non-null
  Frames frames;
};

// The PySim of an initialised Simulation object; RuntimeError for Simulation.__new__(Simulation)
// (whose C++ object was never constructed) and for objects of other types.
PySim* pysim(py::handle self);
inline Simulation& live(py::handle self) { return *pysim(self)->sim; }
// For the reading calls: RuntimeError while another thread's step()/run() changes the state.
// Reads from the stepping thread itself (a controller's command reading sim.q) are fine.
const Simulation& readable(py::handle self);
// Ctrl-C from inside the C++ loops: PyErr_CheckSignals with the GIL, at most every 2 ms.
bool python_signal_pending();
void raise_if_stopped(const Simulation& sim, bool ok);

// Runs f (a step or run of s) with the GIL released when no Python controller needs it.
template <class F>
bool stepping(py::handle self, F&& f) {
  Simulation& s = live(self);
  bool ok;
  if (pysim(self)->controller) {
    ok = f(s);  // the controller's command needs the GIL at every step
  } else {
    py::gil_scoped_release release;
    ok = f(s);
  }
  raise_if_stopped(s, ok);
  return ok;
}

// A NumPy array of strings.
py::array strings(const std::vector<std::string>& v);
// Simulation.contacts(): contacts.csv's columns of the last step.
py::dict contacts_dict(py::handle self);

// Simulation.render(): the frame as --frames draws it (python/render.cpp).
py::array_t<std::uint8_t> render_frame(py::handle self, const std::string& camera, int width,
                                       int height, bool show_forces, bool timestamp,
                                       const py::object& camera_position,
                                       const py::object& camera_target);

// snakesim.run (python/run_folder.cpp): a run folder, as `snakesim run` writes it.
py::object run_folder(const py::object& scene_obj, const py::object& out,
                      const py::object& controller, const py::object& duration,
                      const py::object& outputs);
// Remembers the importing thread: snakesim.run handles SIGINT/SIGTERM only there.
void set_main_thread();

}  // namespace snakesim_py
