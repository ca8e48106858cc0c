#include "python/bind_planner.hpp"

#include <atomic>
#include <complex>
#include <stdexcept>
#include <string>

#include <pybind11/numpy.h>

namespace uavsec::python {
namespace {

// The exception type (PyExc_KeyboardInterrupt or PyExc_SystemExit: never
// freed) that a Python planner met during the current call, or null.
std::atomic<PyObject*> g_interrupt{nullptr};

py::array_t<double> Vec3(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  auto x = a.mutable_unchecked<1>();
  for (int i = 0; i < 3; ++i) x(i) = v[i];
  return a;
}

// "ValueError: the message": what a Python exception says, without the
// traceback pybind11 appends (the engine adds the planner and the slot).
// A KeyboardInterrupt or SystemExit is recorded to end the whole call.
std::string Describe(const py::error_already_set& e) {
  if (e.matches(PyExc_KeyboardInterrupt)) g_interrupt = PyExc_KeyboardInterrupt;
  if (e.matches(PyExc_SystemExit)) g_interrupt = PyExc_SystemExit;
  std::string type = "exception";
  try {
    type = py::str(e.type().attr("__name__")).cast<std::string>();
  } catch (const py::error_already_set&) {
  }
  return type + ": " + py::str(e.value()).cast<std::string>();
}

Eigen::Vector3d Vec3From(const py::handle& x, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(x);
  if (!a || a.ndim() != 1 || a.shape(0) != 3) {
    throw std::invalid_argument(std::string("command() returned ") + what + " = " +
                                py::repr(x).cast<std::string>() + ": 3 numbers expected");
  }
  return {a.at(0), a.at(1), a.at(2)};
}

class PythonPlanner final : public Planner {
 public:
  PythonPlanner(py::object obj, std::string name) : Planner(std::move(name)), obj_(std::move(obj)) {}
  ~PythonPlanner() override {
    py::gil_scoped_acquire gil;
    obj_ = py::object();
  }

 private:
  void DoStart(const World& world) override {
    py::gil_scoped_acquire gil;
    if (g_interrupt) throw std::runtime_error("interrupted");
    try {
      obj_.attr("start")(PyScenario(world, world.scenario().name));
    } catch (const py::error_already_set& e) {
      throw std::runtime_error(Describe(e));
    }
  }

  SlotCommand DoCommand(const Observation& o) override {
    py::gil_scoped_acquire gil;
    if (g_interrupt) throw std::runtime_error("interrupted");
    try {
      const py::object out = obj_.attr("command")(o);
      py::object q, phi, w;
      if (py::isinstance<py::dict>(out)) {
        const py::dict d = out.cast<py::dict>();
        if (!d.contains("q") || !d.contains("phi") || !d.contains("w")) {
          throw std::invalid_argument("command() returned a dict without the keys q, phi and w");
        }
        q = d["q"], phi = d["phi"], w = d["w"];
      } else if (py::isinstance<py::tuple>(out) && py::len(out) == 3) {
        const py::tuple t = out.cast<py::tuple>();
        q = t[0], phi = t[1], w = t[2];
      } else {
        throw std::invalid_argument("command() returned " + py::repr(out).cast<std::string>() +
                                    ": a tuple (q, phi, w) or a dict with q, phi and w is expected");
      }
      SlotCommand c;
      c.q_m = Vec3From(q, "q");
      c.phi_rad = Vec3From(phi, "phi");
      const auto beam = py::array_t<std::complex<double>, py::array::c_style | py::array::forcecast>::ensure(w);
      if (!beam || beam.ndim() != 1) throw std::invalid_argument("command() returned a w that is not a 1-D array of K numbers");
      c.w.resize(beam.shape(0));
      for (py::ssize_t e = 0; e < beam.shape(0); ++e) c.w[e] = beam.at(e);
      return c;
    } catch (const py::error_already_set& e) {
      throw std::runtime_error(Describe(e));
    }
  }

  py::object obj_;
};

class ReplayPlanner final : public Planner {
 public:
  ReplayPlanner(Plan plan, std::string name) : Planner(std::move(name)), plan_(std::move(plan)) {}

 private:
  void DoStart(const World&) override {}
  SlotCommand DoCommand(const Observation& o) override {
    const PlanRow& r = plan_.rows.at(static_cast<std::size_t>(o.slot));
    return {r.q_m, r.phi_rad, r.w};
  }
  Plan plan_;
};

}  // namespace

void ResetInterrupt() { g_interrupt = nullptr; }

void RaiseIfInterrupted() {
  PyObject* type = g_interrupt.exchange(nullptr);
  if (!type) return;
  PyErr_SetString(type, "in a Python planner");
  throw py::error_already_set();
}

bool IsPythonPlanner(const py::handle& obj) {
  return !py::isinstance<py::str>(obj) && py::hasattr(obj, "start") && py::hasattr(obj, "command");
}

std::string PythonPlannerName(const py::handle& obj) {
  if (py::hasattr(obj, "name")) {
    const py::object n = obj.attr("name");
    if (py::isinstance<py::str>(n) && !n.cast<std::string>().empty()) return n.cast<std::string>();
  }
  return py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>();
}

std::unique_ptr<Planner> MakePythonPlanner(py::handle obj) {
  py::gil_scoped_acquire gil;
  return std::make_unique<PythonPlanner>(py::reinterpret_borrow<py::object>(obj), PythonPlannerName(obj));
}

std::unique_ptr<Planner> MakeReplayPlanner(Plan plan, std::string name) {
  return std::make_unique<ReplayPlanner>(std::move(plan), std::move(name));
}

void BindPlanner(py::module_& m) {
  py::class_<Observation>(m, "Observation", "What a planner sees at the start of slot n: the state reached at the end of slot n - 1.")
      .def_readonly("slot", &Observation::slot, "n = 1..N")
      .def_readonly("t_s", &Observation::t_s)
      .def_property_readonly("q", [](const Observation& o) { return Vec3(o.q_m); }, "position [m]")
      .def_property_readonly("v", [](const Observation& o) { return Vec3(o.v_mps); }, "velocity [m/s]")
      .def_property_readonly("phi", [](const Observation& o) { return Vec3(o.phi_rad); }, "panel angles [rad]")
      .def("__repr__", [](const Observation& o) {
        return "<uavsec.Observation slot " + std::to_string(o.slot) + ", t " + std::to_string(o.t_s) + " s>";
      });
}

}  // namespace uavsec::python
