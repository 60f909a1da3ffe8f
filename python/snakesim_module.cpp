// The Python module `snakesim` (pybind11): scenes, the Simulation facade (sim/simulation.hpp),
// its state as NumPy arrays, controllers written in Python, save/restore, run folders
// (sim/run_dir.hpp, the command line's writer) and frames (render/, the --frames renderer).
// Names, shapes and units: README.md, "Python". Arrays are returned as copies (float64, C
// order); every index is 0-based. step() and run() do the work in C++, with the GIL released
// unless a Python controller is plugged in; Ctrl-C is polled every 2 ms of work
// (PyErr_CheckSignals) and raises KeyboardInterrupt with the state at the last completed step.
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "engine/run.hpp"
#include "output/output_file.hpp"
#include "output/run_folder.hpp"
#include "render/osmesa_renderer.hpp"
#include "render/render_scene.hpp"
#include "scene/scene_limits.hpp"
#include "sim/run_dir.hpp"
#include "sim/simulation.hpp"

namespace py = pybind11;
using snake::Simulation;

namespace {

py::array_t<double> matrix(const double* data, py::ssize_t rows, py::ssize_t cols) {
  py::array_t<double> a({rows, cols});
  std::copy(data, data + rows * cols, a.mutable_data());
  return a;
}

// State vector of n links with k numbers each -> (n, k) array.
py::array_t<double> per_link(const Eigen::VectorXd& v, int n, int k) {
  return matrix(v.data(), n, k);
}

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d)
    s += std::to_string(a.shape(d)) + (a.ndim() == 1 ? "," : d + 1 < a.ndim() ? ", " : "");
  return s + ")";
}

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

// `value` as a float64 array of exactly `shape`; ValueError naming `what` and the expected shape.
Doubles shaped(const py::handle& value, const std::vector<py::ssize_t>& shape,
               const std::string& what) {
  std::string expected = "(";
  for (std::size_t d = 0; d < shape.size(); ++d)
    expected += std::to_string(shape[d]) + (shape.size() == 1      ? ","
                                            : d + 1 < shape.size() ? ", "
                                                                   : "");
  expected += ")";
  Doubles a = Doubles::ensure(value);
  if (!a) throw py::value_error(what + ": expected an array of numbers of shape " + expected);
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (std::size_t d = 0; ok && d < shape.size(); ++d) ok = a.shape(d) == shape[d];
  if (!ok) throw py::value_error(what + ": expected shape " + expected + ", got " + shape_text(a));
  return a;
}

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
PySim* pysim(py::handle self) {
  if (!py::isinstance<PySim>(self))
    throw py::type_error("expected a snakesim.Simulation, got " +
                         py::cast<std::string>(py::repr(py::type::of(self))));
  auto* inst = reinterpret_cast<py::detail::instance*>(self.ptr());
  const py::detail::value_and_holder vh =
      inst->get_value_and_holder(py::detail::get_type_info(typeid(PySim)));
  if (!vh || !vh.holder_constructed() || vh.value_ptr() == nullptr)
    throw std::runtime_error("Simulation: not initialised (create it with Simulation(scene))");
  PySim* p = static_cast<PySim*>(vh.value_ptr());
  if (!p->sim) throw std::runtime_error("Simulation: not initialised");
  return p;
}

Simulation& live(py::handle self) { return *pysim(self)->sim; }

// For the reading calls: RuntimeError while another thread's step()/run() changes the state.
// Reads from the stepping thread itself (a controller's command reading sim.q) are fine.
const Simulation& readable(py::handle self) {
  const Simulation& s = live(self);
  if (s.busy() && s.user() != std::this_thread::get_id())
    throw snake::SimulationBusy(
        "Simulation: in use by another thread's step() or run(): one call at a time");
  return s;
}

// Ctrl-C from inside the C++ loops: PyErr_CheckSignals with the GIL, at most every 2 ms.
bool python_signal_pending() {
  py::gil_scoped_acquire gil;
  return PyErr_CheckSignals() != 0;
}

void raise_if_stopped(const Simulation& sim, bool ok) {
  if (sim.interrupted() && PyErr_Occurred()) throw py::error_already_set();
  if (!ok) {
    const snake::RunResult r = sim.summary();
    throw std::runtime_error(std::string("simulation stopped (") +
                             snake::stop_reason_name(r.reason) + "): " + r.message);
  }
}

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

py::array strings(const std::vector<std::string>& v) {
  py::list l;
  for (const std::string& s : v) l.append(s);
  return py::module_::import("numpy").attr("array")(l, py::arg("dtype") = "U");
}

py::dict contacts_dict(py::handle self) {
  const Simulation& sim = readable(self);
  const std::vector<snake::io::ContactRow> cs = sim.contacts();
  const py::ssize_t m = static_cast<py::ssize_t>(cs.size());
  py::array_t<long> link(m);
  std::vector<std::string> target, mode;
  const char* names[] = {"x", "y", "z", "nx", "ny", "nz", "fn", "ft_x", "ft_y", "ft_z", "gap"};
  std::vector<py::array_t<double>> cols;
  for (int c = 0; c < 11; ++c) cols.emplace_back(m);
  for (py::ssize_t k = 0; k < m; ++k) {
    const snake::io::ContactRow& r = cs[static_cast<std::size_t>(k)];
    link.mutable_data()[k] = r.link;  // 0-based, as every index in Python
    target.push_back(snake::target_name(r.target));
    mode.push_back(snake::contact_mode_name(r.mode));
    const double v[11] = {r.point.x(),  r.point.y(),  r.point.z(), r.normal.x(),
                          r.normal.y(), r.normal.z(), r.fn,        r.ft.x(),
                          r.ft.y(),     r.ft.z(),     r.gap};
    for (int c = 0; c < 11; ++c) cols[static_cast<std::size_t>(c)].mutable_data()[k] = v[c];
  }
  py::array_t<double> t(m);  // every row at the last step's end, as contacts.csv's t
  std::fill(t.mutable_data(), t.mutable_data() + m, sim.time());
  py::dict d;
  d["t"] = t;
  d["link"] = link;
  d["target"] = strings(target);
  for (int c = 0; c < 11; ++c) d[names[c]] = cols[static_cast<std::size_t>(c)];
  d["mode"] = strings(mode);
  return d;
}

// render()'s options: the --frames defaults and names (apps/cmd_run.cpp).
snake::render::RenderOptions render_options(const snake::io::Scene& scene,
                                            const std::string& camera, int width, int height,
                                            bool show_forces, bool timestamp,
                                            const py::object& camera_position,
                                            const py::object& camera_target) {
  snake::render::RenderOptions ro;
  if (width < 1 || height < 1) throw py::value_error("render: width and height must be >= 1 [px]");
  ro.width = width;
  ro.height = height;
  ro.show_forces = show_forces;
  ro.show_timestamp = timestamp;
  if (!snake::render::camera_from_name(camera, ro.camera))
    throw py::value_error("render: camera: unknown camera \"" + camera +
                          "\" (expected follow, top, side, fixed)");
  if (camera != "fixed" && (!camera_position.is_none() || !camera_target.is_none()))
    throw py::value_error("render: camera_position and camera_target need camera=\"fixed\"");
  if (camera == "fixed") {
    if (camera_position.is_none())
      throw py::value_error("render: camera=\"fixed\" needs camera_position (x, y, z) [m]");
    const Doubles e = shaped(camera_position, {3}, "render: camera_position");
    ro.fixed_eye = snake::Vec3(e.data()[0], e.data()[1], e.data()[2]);
  }
  ro.fixed_target = snake::Vec3(scene.start.position.x(), scene.start.position.y(), 0.0);
  if (!camera_target.is_none()) {
    const Doubles c = shaped(camera_target, {3}, "render: camera_target");
    ro.fixed_target = snake::Vec3(c.data()[0], c.data()[1], c.data()[2]);
  }
  std::string err;
  if (!snake::render::OsmesaRenderer::check_frame_size(width, height, err))
    throw py::value_error("render: " + err);
  return ro;
}

py::array_t<std::uint8_t> render_frame(py::handle self, const std::string& camera, int width,
                                       int height, bool show_forces, bool timestamp,
                                       const py::object& camera_position,
                                       const py::object& camera_target) {
  const Simulation& sim = readable(self);
  const snake::render::RenderOptions ro = render_options(
      sim.scene(), camera, width, height, show_forces, timestamp, camera_position, camera_target);
  Frames& f = pysim(self)->frames;
  std::vector<std::uint8_t> rgb;
  {
    py::gil_scoped_release release;  // GL work in C++ (the simulation is not stepped meanwhile)
    if (!f.renderer || f.renderer->width() != width || f.renderer->height() != height ||
        f.thread != std::this_thread::get_id()) {
      f.renderer.reset();
      f.renderer = std::make_unique<snake::render::OsmesaRenderer>(width, height);
      f.thread = std::this_thread::get_id();
    }
    if (!f.have_resources) {
      f.resources = snake::render::make_scene_resources(sim.model());
      f.have_resources = true;
    }
    const snake::render::RenderScene scene =
        snake::render::build_render_scene(sim.model(), sim.state(), sim.forces(), ro, &f.resources);
    f.renderer->render(scene, rgb);
  }
  py::array_t<std::uint8_t> img({static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width),
                                 static_cast<py::ssize_t>(3)});
  std::copy(rgb.begin(), rgb.end(), img.mutable_data());
  return img;
}

// snakesim.run's SIGINT/SIGTERM while the run is in C++: a flag the run loop polls, as the
// command line's handler does; the previous handlers come back afterwards.
std::atomic<bool> g_run_stop{false};
std::atomic<int> g_run_signal{0};
extern "C" void on_run_signal(int sig) {
  g_run_signal.store(sig);
  g_run_stop.store(true);
}

class SignalScope {
 public:
  SignalScope() {
    active_ = PyGILState_Check() && std::this_thread::get_id() == main_thread();
    if (!active_) return;
    struct sigaction sa {};
    sa.sa_handler = on_run_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalScope() {
    if (!active_) return;
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  static std::thread::id& main_thread() {
    static std::thread::id id;
    return id;
  }

 private:
  bool active_ = false;
  struct sigaction old_int_ {
  }, old_term_{};
};

snake::io::Scene scene_arg(const py::object& scene) {
  if (py::isinstance<snake::io::Scene>(scene)) return py::cast<snake::io::Scene>(scene);
  if (py::isinstance<py::str>(scene) || py::hasattr(scene, "__fspath__"))
    return snake::load_scene_or_throw(py::cast<std::string>(py::str(scene)));
  throw py::type_error("run: scene: expected a snakesim.Scene or a scene file path");
}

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
  g_run_stop.store(false);
  g_run_signal.store(0);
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
        g_run_stop.store(true);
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
      r = snake::run_to_dir(scene, req, error, &g_run_stop);
    } else {
      py::gil_scoped_release release;
      r = snake::run_to_dir(scene, req, error, &g_run_stop);
    }
  }
  if (raised) throw std::move(*raised);
  if (r.reason == snake::StopReason::Interrupted && g_run_signal.load() != 0) {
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

const char* kControllerPy = R"py(
class Controller:
    """A joint controller written in Python, called once per step at its midpoint t_M.

    kind: "references" (command returns alpha_h, alpha_v in rad, tracked by the PD law
    (61)-(62)) or "torques" (tau_h, tau_v in N m, applied as they are).
    command(t, q, u): t the midpoint t_M [s]; q (n, 7) the links' x, y, z [m] and Euler
    parameters e0..e3 at q_M; u (n, 6) their v_G in I [m/s] and omega in B_i [rad/s] at the
    step's start. Returns two arrays of n - 1 values, joint j between links j and j + 1.
    """
    kind = "references"

    def command(self, t, q, u):
        raise NotImplementedError("Controller.command(t, q, u) must return (h, v)")
)py";

}  // namespace

PYBIND11_MODULE(snakesim, m) {
  m.doc() = "snakesim: the non-smooth 3D snake robot simulator (Transeth et al.) from Python";
  m.attr("__version__") = SNAKESIM_VERSION;
  SignalScope::main_thread() = std::this_thread::get_id();  // imported from the main thread
  py::register_exception<snake::SceneError>(m, "SceneError", PyExc_ValueError);
  py::register_exception<snake::SimulationBusy>(m, "SimulationBusy", PyExc_RuntimeError);
  py::exec(kControllerPy, m.attr("__dict__"));

  py::class_<snake::io::Scene>(m, "Scene", "A validated scene (load it with load_scene)")
      .def_property_readonly("path", [](const snake::io::Scene& s) { return s.path; })
      .def_property_readonly("links", [](const snake::io::Scene& s) { return s.model.n; })
      .def_property_readonly("obstacles",
                             [](const snake::io::Scene& s) { return s.model.obstacles.size(); })
      .def_property_readonly("dt", [](const snake::io::Scene& s) { return s.options.step.dt; })
      .def_property_readonly("duration",
                             [](const snake::io::Scene& s) { return s.options.run.duration; })
      .def_property_readonly("sample_rate",
                             [](const snake::io::Scene& s) { return s.options.run.sample_rate; })
      .def("__repr__", [](const snake::io::Scene& s) {
        return "<snakesim.Scene " + s.path + ": " + std::to_string(s.model.n) + " links, " +
               std::to_string(s.model.obstacles.size()) + " obstacles>";
      });

  m.def(
      "load_scene",
      [](const std::string& path, const py::object& overrides) {
        std::vector<std::pair<std::string, std::string>> sets;
        if (!overrides.is_none()) {
          py::object dumps = py::module_::import("json").attr("dumps");
          for (auto item : py::cast<py::dict>(overrides))
            sets.emplace_back(py::cast<std::string>(item.first),
                              py::cast<std::string>(dumps(item.second)));
        }
        std::vector<std::string> warnings;
        snake::io::Scene scene = snake::load_scene_or_throw(path, sets, &warnings);
        // The loader's warnings (what `snakesim validate` prints as "warning: ...").
        for (const std::string& w : warnings)
          if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
        return scene;
      },
      py::arg("path"), py::arg("overrides") = py::none(),
      "Reads and validates a scene file. overrides: {\"gait.amplitude_deg\": 20, ...}, as "
      "`--set KEY.PATH=VALUE` (values are written as JSON). A bad scene raises ValueError "
      "(snakesim.SceneError) with the messages of `snakesim validate`, one per line; its "
      "warnings come as UserWarning.");

  py::class_<Simulation::Snapshot>(m, "Snapshot",
                                   "Everything that decides the next steps (Simulation.save)")
      .def_property_readonly("time", &Simulation::Snapshot::time, "t [s]")
      .def_property_readonly("steps", &Simulation::Snapshot::steps);

  py::class_<PySim>(m, "Simulation",
                    "A scene's snake, stepped by the Moreau midpoint scheme; the state after k "
                    "steps is the one `snakesim run` writes at t = k dt.")
      .def(py::init([](const snake::io::Scene& scene, const std::string& detector) {
             auto p = std::make_unique<PySim>();
             p->sim = std::make_unique<Simulation>(scene, detector);
             p->sim->set_poll(&python_signal_pending, 0.002);
             return p;
           }),
           py::arg("scene"), py::arg("detector") = "fcl")
      .def(
          "step",
          [](py::handle self, long n) {
            if (n < 0) throw py::value_error("step: n must be >= 0");
            if (n == 1 && !pysim(self)->controller) {  // the common call: no GIL round trip
              Simulation& s = live(self);
              raise_if_stopped(s, s.step(1));
              return;
            }
            stepping(self, [n](Simulation& s) { return s.step(n); });
          },
          py::arg("n") = 1,
          "Advances n steps of dt. Raises RuntimeError when the run goes wrong (NaN, joint gap, "
          "penetration, unconverged steps: the stops of `snakesim run`); the state is then the "
          "last good one. Ctrl-C raises KeyboardInterrupt after the step under way.")
      .def(
          "run",
          [](py::handle self, double duration) {
            if (!std::isfinite(duration) || duration < 0.0)
              throw py::value_error("run: duration must be a finite number >= 0 [s], got " +
                                    py::cast<std::string>(py::repr(py::float_(duration))));
            stepping(self, [duration](Simulation& s) { return s.run(duration); });
          },
          py::arg("duration"),
          "As `snakesim run --duration`: up to time + duration [s] in C++ (steps ending at k dt, "
          "the last one cut to the end), with the GIL released unless a Python controller is "
          "plugged in.")
      .def_property_readonly(
          "time", [](py::handle self) { return readable(self).time(); }, "t [s]")
      .def_property_readonly(
          "next_midpoint", [](py::handle self) { return readable(self).next_midpoint(); },
          "t_M of the next step [s]: where controllers and the built-in gaits are evaluated")
      .def_property_readonly(
          "dt", [](py::handle self) { return readable(self).dt(); }, "dt [s]")
      .def_property_readonly("steps", [](py::handle self) { return readable(self).steps(); })
      .def_property_readonly(
          "links", [](py::handle self) { return readable(self).links(); },
          "n, the number of links (0 the tail, n - 1 the head)")
      .def_property_readonly(
          "q",
          [](py::handle self) {
            const Simulation& s = readable(self);
            return per_link(s.state().q, s.links(), 7);
          },
          "(n, 7): x, y, z, e0, e1, e2, e3 of each link (CG in I [m], Euler parameters)")
      .def_property_readonly(
          "u",
          [](py::handle self) {
            const Simulation& s = readable(self);
            return per_link(s.state().u, s.links(), 6);
          },
          "(n, 6): v_G in I [m/s], omega in the link frame [rad/s]")
      .def_property_readonly(
          "cg",
          [](py::handle self) {
            const snake::Vec3 c = readable(self).cg();
            py::array_t<double> a(3);
            std::copy(c.data(), c.data() + 3, a.mutable_data());
            return a;
          },
          "(3,): centre of gravity of the snake [m]")
      .def(
          "joint_angles",
          [](py::handle self) {
            const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> a =
                readable(self).joint_angles();
            return matrix(a.data(), a.rows(), 2);
          },
          "(n-1, 2): alpha_h, alpha_v of each joint (eq. 53) [rad]")
      .def(
          "set_joint_reference",
          [](py::handle self, const py::object& h, const py::object& v) {
            Simulation& s = live(self);
            const int nj = std::max(s.links() - 1, 0);
            const Doubles ah = shaped(h, {nj}, "set_joint_reference: alpha_h");
            const Doubles av = shaped(v, {nj}, "set_joint_reference: alpha_v");
            s.set_joint_reference(ah.data(), nj, av.data(), nj);
            pysim(self)->controller.reset();
          },
          py::arg("alpha_h"), py::arg("alpha_v"),
          "Joint references (n-1 each, radians) for every following step, replacing the "
          "scene's gait or controller; the PD joints (61)-(62) track them unchanged.")
      .def(
          "set_controller",
          [](py::handle self, const py::object& controller) {
            Simulation& s = live(self);
            if (controller.is_none()) {
              s.set_controller(nullptr);
              pysim(self)->controller.reset();
              return;
            }
            auto c = std::make_unique<PyController>(controller, s.links());
            s.set_controller(c.get());
            pysim(self)->controller = std::move(c);
          },
          py::arg("controller"),
          "Plugs a snakesim.Controller in from the next step on: its command(t, q, u) is called "
          "once per step at the midpoint; kind is read now. None: back to the scene's gait.")
      .def_property_readonly(
          "controller",
          [](py::handle self) -> py::object {
            live(self);
            return pysim(self)->controller ? pysim(self)->controller->object() : py::none();
          },
          "The Python controller plugged in, or None")
      .def(
          "save", [](py::handle self) { return readable(self).save(); },
          "A Snapshot of everything that decides the next steps (not the controller)")
      .def(
          "restore",
          [](py::handle self, const Simulation::Snapshot& snap) { live(self).restore(snap); },
          py::arg("snapshot"),
          "Back to a Snapshot: the steps after it repeat the ones after save() bit for bit")
      .def(
          "set_state",
          [](py::handle self, const py::object& q, const py::object& u, const py::object& t) {
            Simulation& s = live(self);
            const int n = s.links();
            const Doubles qa = shaped(q, {n, 7}, "set_state: q");
            const Doubles ua = shaped(u, {n, 6}, "set_state: u");
            const Eigen::VectorXd qv = Eigen::Map<const Eigen::VectorXd>(qa.data(), 7 * n);
            const Eigen::VectorXd uv = Eigen::Map<const Eigen::VectorXd>(ua.data(), 6 * n);
            if (t.is_none()) {
              s.set_state(qv, uv);
            } else {
              const double tt = py::cast<double>(t);
              s.set_state(qv, uv, &tt);
            }
          },
          py::arg("q"), py::arg("u"), py::arg("t") = py::none(),
          "Sets q (n, 7) and u (n, 6) (each link's Euler parameters normalised); t [s] unchanged "
          "unless given. Clears the warm starts and the stop; the energy ledger restarts here.")
      .def(
          "reset", [](py::handle self) { live(self).reset(); },
          "Back to the scene's start (the controller stays plugged in)")
      .def("contacts", &contacts_dict,
           "The active contacts of the last step, as columns (numpy arrays, the fields of "
           "contacts.csv), one entry a contact: t [s], link (0-based), target (str), x, y, z [m], "
           "nx, ny, nz, fn [N], "
           "ft_x, ft_y, ft_z [N], gap [m], mode (str)")
      .def("render", &render_frame, py::arg("camera") = "follow", py::arg("width") = 1280,
           py::arg("height") = 720, py::arg("show_forces") = false, py::arg("timestamp") = true,
           py::arg("camera_position") = py::none(), py::arg("camera_target") = py::none(),
           "The frame of `snakesim run --frames` at the current state: (height, width, 3) uint8, "
           "top row first. camera: follow, top, side, fixed (with camera_position [m]).")
      .def(
          "summary",
          [](py::handle self) {
            return py::module_::import("json").attr("loads")(readable(self).summary_json());
          },
          "The summary.json fields of the run so far, as a dict");

  m.def("run", &run_folder, py::arg("scene"), py::arg("out"), py::arg("controller") = py::none(),
        py::arg("duration") = py::none(), py::arg("outputs") = py::none(),
        "Runs a scene (a Scene or a path) into the run folder `out`, writing exactly the files "
        "of `snakesim run` (outputs: a comma list or a list, as --outputs; duration [s] as "
        "--duration). With a controller, scene.json and summary.json name it under "
        "external_controller. Returns summary.json as a dict. Ctrl-C stops the run (the folder "
        "keeps what was written) and raises KeyboardInterrupt.");
}
