#include "python/module_common.hpp"

#include <algorithm>

#include "engine/run.hpp"

namespace snakesim_py {

py::array_t<double> matrix(const double* data, py::ssize_t rows, py::ssize_t cols) {
  py::array_t<double> a({rows, cols});
  std::copy(data, data + rows * cols, a.mutable_data());
  return a;
}

py::array_t<double> per_link(const Eigen::VectorXd& v, int n, int k) {
  return matrix(v.data(), n, k);
}

static std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d)
    s += std::to_string(a.shape(d)) + (a.ndim() == 1 ? "," : d + 1 < a.ndim() ? ", " : "");
  return s + ")";
}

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

const Simulation& readable(py::handle self) {
  const Simulation& s = live(self);
  if (s.busy() && s.user() != std::this_thread::get_id())
    throw snake::SimulationBusy(
        "Simulation: in use by another thread's step() or run(): one call at a time");
  return s;
}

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

}  // namespace snakesim_py
