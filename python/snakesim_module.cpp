// The Python module `snakesim` (pybind11): scenes, the Simulation facade (sim/simulation.hpp),
// its state as NumPy arrays. Names and shapes: README.md, "C++ package and Python
// module". Arrays are returned as copies (float64, C order); step() and run() do the work in
// C++, run() and multi-step calls with the GIL released.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "engine/run.hpp"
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

void raise_if_stopped(const Simulation& sim, bool ok) {
  if (!ok) {
    const snake::RunResult r = sim.summary();
    throw std::runtime_error(std::string("simulation stopped (") +
                             snake::stop_reason_name(r.reason) + "): " + r.message);
  }
}

py::dict contacts_dict(const Simulation& sim) {
  const std::vector<snake::io::ContactRow> cs = sim.contacts();
  const py::ssize_t m = static_cast<py::ssize_t>(cs.size());
  py::array_t<long> link(m);
  py::list target, mode;
  const char* names[] = {"x", "y", "z", "nx", "ny", "nz", "fn", "ft_x", "ft_y", "ft_z", "gap"};
  std::vector<py::array_t<double>> cols;
  for (int c = 0; c < 11; ++c) cols.emplace_back(m);
  for (py::ssize_t k = 0; k < m; ++k) {
    const snake::io::ContactRow& r = cs[static_cast<std::size_t>(k)];
    link.mutable_data()[k] = r.link + 1;
    target.append(snake::target_name(r.target));
    mode.append(snake::contact_mode_name(r.mode));
    const double v[11] = {r.point.x(),  r.point.y(),  r.point.z(), r.normal.x(),
                          r.normal.y(), r.normal.z(), r.fn,        r.ft.x(),
                          r.ft.y(),     r.ft.z(),     r.gap};
    for (int c = 0; c < 11; ++c) cols[static_cast<std::size_t>(c)].mutable_data()[k] = v[c];
  }
  py::dict d;
  d["t"] = sim.time();
  d["link"] = link;
  d["target"] = target;
  for (int c = 0; c < 11; ++c) d[names[c]] = cols[static_cast<std::size_t>(c)];
  d["mode"] = mode;
  return d;
}

}  // namespace

PYBIND11_MODULE(snakesim, m) {
  m.doc() = "snakesim: the non-smooth 3D snake robot simulator (Transeth et al.) from Python";
  m.attr("__version__") = SNAKESIM_VERSION;
  py::register_exception<snake::SceneError>(m, "SceneError", PyExc_ValueError);

  py::class_<snake::io::Scene>(m, "Scene", "A validated scene (load it with load_scene)")
      .def_property_readonly("path", [](const snake::io::Scene& s) { return s.path; })
      .def_property_readonly("links", [](const snake::io::Scene& s) { return s.model.n; })
      .def_property_readonly("obstacles",
                             [](const snake::io::Scene& s) { return s.model.obstacles.size(); })
      .def_property_readonly("dt", [](const snake::io::Scene& s) { return s.options.dt; })
      .def_property_readonly("duration",
                             [](const snake::io::Scene& s) { return s.options.duration; })
      .def_property_readonly("sample_rate",
                             [](const snake::io::Scene& s) { return s.options.sample_rate; })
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

  py::class_<Simulation>(m, "Simulation",
                         "A scene's snake, stepped by the Moreau midpoint scheme; the state after "
                         "k steps is the one `snakesim run` writes at t = k dt.")
      .def(py::init<snake::io::Scene, const std::string&>(), py::arg("scene"),
           py::arg("detector") = "fcl")
      .def(
          "step",
          [](Simulation& s, long n) {
            if (n < 0) throw py::value_error("step: n must be >= 0");
            bool ok;
            if (n == 1) {
              ok = s.step(1);  // the common call: no GIL round trip
            } else {
              py::gil_scoped_release release;
              ok = s.step(n);
            }
            raise_if_stopped(s, ok);
          },
          py::arg("n") = 1,
          "Advances n steps of dt. Raises RuntimeError when the run goes wrong (NaN, joint gap, "
          "penetration, unconverged steps: the stops of `snakesim run`); the state is then the "
          "last good one.")
      .def(
          "run",
          [](Simulation& s, double duration) {
            bool ok;
            {
              py::gil_scoped_release release;
              ok = s.run(duration);
            }
            raise_if_stopped(s, ok);
          },
          py::arg("duration"),
          "As `snakesim run --duration`: up to time + duration in C++ (steps ending at k dt, the "
          "last one cut to the end), with the GIL released.")
      .def_property_readonly("time", &Simulation::time, "t [s]")
      .def_property_readonly("next_midpoint", &Simulation::next_midpoint,
                             "t_M of the next step [s]: where the built-in gaits are evaluated")
      .def_property_readonly(
          "dt", [](const Simulation& s) { return s.options().dt; }, "dt [s]")
      .def_property_readonly("steps", &Simulation::steps)
      .def_property_readonly("links", [](const Simulation& s) { return s.model().n; })
      .def_property_readonly(
          "q", [](const Simulation& s) { return per_link(s.state().q, s.model().n, 7); },
          "(n, 7): x, y, z, e0, e1, e2, e3 of each link (CG in I [m], Euler parameters)")
      .def_property_readonly(
          "u", [](const Simulation& s) { return per_link(s.state().u, s.model().n, 6); },
          "(n, 6): v_G in I [m/s], omega in the link frame [rad/s]")
      .def_property_readonly(
          "cg",
          [](const Simulation& s) {
            const snake::Vec3 c = s.cg();
            py::array_t<double> a(3);
            std::copy(c.data(), c.data() + 3, a.mutable_data());
            return a;
          },
          "(3,): centre of gravity of the snake [m]")
      .def(
          "joint_angles",
          [](const Simulation& s) {
            const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> a = s.joint_angles();
            return matrix(a.data(), a.rows(), 2);
          },
          "(n-1, 2): alpha_h, alpha_v of each joint (eq. 53) [rad]")
      .def(
          "set_joint_reference",
          [](Simulation& s, py::array_t<double, py::array::c_style | py::array::forcecast> h,
             py::array_t<double, py::array::c_style | py::array::forcecast> v) {
            if (h.ndim() != 1 || v.ndim() != 1)
              throw py::value_error("set_joint_reference: alpha_h and alpha_v must be 1-D arrays");
            s.set_joint_reference(h.data(), static_cast<long>(h.size()), v.data(),
                                  static_cast<long>(v.size()));
          },
          py::arg("alpha_h"), py::arg("alpha_v"),
          "Joint references (n-1 each, radians) for every following step, replacing the "
          "scene's gait; the PD joints (61)-(62) track them unchanged.")
      .def("contacts", &contacts_dict,
           "The active contacts of the last step, as columns (the fields of contacts.csv): "
           "t, link (1-based), target, x, y, z, nx, ny, nz, fn, ft_x, ft_y, ft_z, gap, mode")
      .def(
          "summary",
          [](const Simulation& s) {
            return py::module_::import("json").attr("loads")(s.summary_json());
          },
          "The summary.json fields of the run so far, as a dict");
}
