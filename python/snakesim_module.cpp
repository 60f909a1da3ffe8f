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

#include <string>
#include <vector>

#include "engine/run.hpp"
#include "python/module_common.hpp"

namespace py = pybind11;
using namespace snakesim_py;

namespace {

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
  set_main_thread();  // imported from the main thread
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
        std::vector<snake::SceneSet> sets;
        if (!overrides.is_none()) {
          py::object dumps = py::module_::import("json").attr("dumps");
          for (auto item : py::cast<py::dict>(overrides))
            sets.emplace_back(py::cast<std::string>(item.first),
                              py::cast<std::string>(dumps(item.second)));
        }
        // Validated like `--set KEY.PATH=VALUE`; an override's problem is named
        // "overrides.KEY.PATH: ...".
        std::vector<std::string> warnings;
        snake::io::Scene scene = snake::load_scene_or_throw(path, sets, &warnings, "overrides.");
        // The loader's warnings (what `snakesim validate` prints as "warning: ...").
        for (const std::string& w : warnings)
          if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
        return scene;
      },
      py::arg("path"), py::arg("overrides") = py::none(),
      "Reads and validates a scene file. overrides: {\"gait.amplitude_deg\": 20, ...}, as "
      "`--set KEY.PATH=VALUE` (values are written as JSON). A bad scene raises ValueError "
      "(snakesim.SceneError) with the messages of `snakesim validate`, one per line (an "
      "override's problem named overrides.KEY.PATH); its warnings come as UserWarning.");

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
           py::arg("scene"), py::arg("detector") = "auto")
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
