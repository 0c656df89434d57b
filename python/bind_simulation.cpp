// Simulation from Python (docs/python.md, "Simulation"): modyn's Simulator,
// with a Python controller called at every evaluation of the dynamics, and
// run() recording a trajectory into numpy arrays.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>

#include "bindings.hpp"
#include "modyn/algorithms/simulation.hpp"

namespace modyn::python {

namespace {

// The simulator and the model it keeps a reference to.
struct PySimulator {
  PySimulator(const Model& m, Integrator integrator, double dt, const SimulatorOptions& o)
      : stamp(m), sim(m, integrator, dt, o) {}
  ModelStamp stamp;
  Simulator sim;
  py::object controller = py::none();
  Simulator& checked() {
    stamp.check(*stamp.model, "Simulator");
    return sim;
  }
};

// A read-only numpy view of a vector the simulator owns (no copy): it changes
// with the next step, and keeps the simulator alive.
py::array_t<double> view(const VectorX& x, py::handle owner) {
  py::array_t<double> a({x.size()}, {static_cast<py::ssize_t>(sizeof(double))}, x.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

Integrator integratorFrom(const std::string& s) {
  if (s == "rk4") return Integrator::RK4;
  if (s == "euler") return Integrator::SemiImplicitEuler;
  throw ArgumentError("integrator must be 'rk4' or 'euler', not '" + s + "'");
}

}  // namespace

void bindSimulation(py::module_& m) {
  py::class_<PySimulator>(m, "Simulator",
                          "Fixed-step forward-dynamics simulation (RK4 or semi-implicit Euler); "
                          "joint limits act as spring-dampers unless limits='off'")
      .def(py::init([](const Model& model, double dt, const std::string& integrator,
                       const std::string& limits, double limit_frequency,
                       double limit_damping_ratio) {
             if (!(dt > 0.0) || !std::isfinite(dt))
               throw ArgumentError("dt must be a positive, finite number of seconds");
             SimulatorOptions o;
             if (limits == "springs")
               o.limits.mode = JointLimitMode::Springs;
             else if (limits == "off")
               o.limits.mode = JointLimitMode::Off;
             else
               throw ArgumentError("limits must be 'springs' or 'off', not '" + limits + "'");
             o.limits.frequency = limit_frequency;
             o.limits.damping_ratio = limit_damping_ratio;
             return std::make_unique<PySimulator>(model, integratorFrom(integrator), dt, o);
           }),
           py::arg("model"), py::arg("dt") = 1e-3, py::arg("integrator") = "rk4",
           py::arg("limits") = "springs", py::arg("limit_frequency") = 50.0,
           py::arg("limit_damping_ratio") = 0.2, py::keep_alive<1, 2>())
      .def(
          "set_state",
          [](PySimulator& s, const VectorX& q, const VectorX& v, double t) {
            s.checked().setState(q, v, t);
          },
          py::arg("q"), py::arg("v"), py::arg("t") = 0.0)
      .def(
          "set_controller",
          [](PySimulator& s, py::object controller) {
            const int nv = s.stamp.model->nv;
            s.controller = controller;
            if (controller.is_none()) {
              s.sim.setController(nullptr);
              return;
            }
            // Called with the GIL held (the simulator runs in the caller's thread).
            py::object* fn = &s.controller;
            s.sim.setController(
                [fn, nv](double t, const VectorX& q, const VectorX& v, VectorX& tau) {
                  const py::object r = (*fn)(t, q, v);
                  const auto out = r.cast<Eigen::VectorXd>();
                  if (out.size() != nv)
                    throw ArgumentError("the controller returned " + std::to_string(out.size()) +
                                        " torques; the model has nv = " + std::to_string(nv));
                  if (!out.allFinite())
                    throw ArgumentError("the controller returned a non-finite torque");
                  tau = out;
                });
          },
          py::arg("controller"),
          "controller(t, q, v) -> tau (nv), called at every evaluation of the dynamics (4 per "
          "RK4 step); None: zero torque")
      .def("step", [](PySimulator& s) { s.checked().step(); })
      .def(
          "step_to", [](PySimulator& s, double t) { s.checked().stepTo(t); }, py::arg("t"),
          "one step that ends exactly at t (> time)")
      .def(
          "run",
          [](PySimulator& s, double duration, int record_every) {
            Simulator& sim = s.checked();
            if (!(duration > 0.0) || !std::isfinite(duration))
              throw ArgumentError("duration must be a positive, finite number of seconds");
            if (record_every < 1) throw ArgumentError("record_every must be >= 1");
            const double t_end = sim.time() + duration;
            const auto steps = static_cast<long>(std::ceil(duration / sim.dt() - 1e-9));
            const long rows = steps / record_every + 1;
            const Model& model = *s.stamp.model;
            Eigen::MatrixXd Q(rows, model.nq), V(rows, model.nv);
            Eigen::VectorXd T(rows);
            long row = 0;
            auto record = [&] {
              if (row >= rows) return;
              T(row) = sim.time();
              Q.row(row) = sim.q().transpose();
              V.row(row) = sim.v().transpose();
              ++row;
            };
            record();
            for (long k = 1; k <= steps; ++k) {
              sim.stepTo(k == steps ? t_end : std::min(t_end, sim.time() + sim.dt()));
              if (k % record_every == 0) record();
            }
            py::dict out;
            out["t"] = Eigen::VectorXd(T.head(row));
            out["q"] = Eigen::MatrixXd(Q.topRows(row));
            out["v"] = Eigen::MatrixXd(V.topRows(row));
            return out;
          },
          py::arg("duration"), py::arg("record_every") = 1,
          "step for `duration` s (the last step landing on the end time); returns {'t', 'q', "
          "'v'}: the start and every record_every-th step")
      .def_property_readonly("time", [](const PySimulator& s) { return s.sim.time(); })
      .def_property_readonly("dt", [](const PySimulator& s) { return s.sim.dt(); })
      .def_property_readonly(
          "q", [](py::object self) { return view(self.cast<PySimulator&>().sim.q(), self); },
          "the configuration (a read-only view: it changes with the next step)")
      .def_property_readonly(
          "v", [](py::object self) { return view(self.cast<PySimulator&>().sim.v(), self); })
      .def_property_readonly(
          "a", [](py::object self) { return view(self.cast<PySimulator&>().sim.a(), self); },
          "the acceleration at the start of the last step")
      .def_property_readonly(
          "tau", [](py::object self) { return view(self.cast<PySimulator&>().sim.tau(), self); },
          "the controller's torque at the start of the last step")
      .def(
          "energy", [](PySimulator& s) { return s.checked().energy(); },
          "kinetic + potential (gravity, springs, limit springs), J");
}

}  // namespace modyn::python
