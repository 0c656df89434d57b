// Closed-form inverse kinematics from Python (docs/python.md):
// modyn.analytic_ik(model, frame).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "modyn/ik/analytic_ik.hpp"

namespace modyn::python {

namespace {

struct PyAnalyticIk {
  PyAnalyticIk(const Model& m, std::unique_ptr<AnalyticIk> s) : stamp(m), solver(std::move(s)) {}
  ModelStamp stamp;
  std::unique_ptr<AnalyticIk> solver;
  std::vector<VectorX> solutions;
  AnalyticIk& checked() {
    stamp.check(*stamp.model, "AnalyticIk");
    return *solver;
  }
};

}  // namespace

void bindAnalyticIk(py::module_& m) {
  py::class_<PyAnalyticIk>(m, "AnalyticIk", "A closed-form inverse kinematics solver of one frame")
      .def_property_readonly("name",
                             [](const PyAnalyticIk& s) { return std::string(s.solver->name()); })
      .def_property_readonly(
          "chain", [](const PyAnalyticIk& s) { return s.solver->chain(); },
          "the bodies whose joints it solves")
      .def(
          "solve_all",
          [](PyAnalyticIk& s, const Eigen::MatrixXd& target) {
            const int n = s.checked().solveAll(transform(target, "target"), s.solutions);
            return std::vector<VectorX>(s.solutions.begin(), s.solutions.begin() + n);
          },
          py::arg("target"),
          "every solution within the joint limits (list of q; empty when unreachable)")
      .def(
          "solve_nearest",
          [](PyAnalyticIk& s, const Eigen::MatrixXd& target,
             const VectorX& q_near) -> std::optional<VectorX> {
            VectorX q = q_near;
            if (!s.checked().solveNearest(transform(target, "target"), q_near, q))
              return std::nullopt;
            return q;
          },
          py::arg("target"), py::arg("q_near"), "the solution nearest to q_near, or None");
  m.def(
      "analytic_ik",
      [](const Model& model, const std::string& frame) -> std::unique_ptr<PyAnalyticIk> {
        std::unique_ptr<AnalyticIk> s = findAnalyticIk(model, model.frameId(frame));
        if (!s) return nullptr;
        return std::make_unique<PyAnalyticIk>(model, std::move(s));
      },
      py::arg("model"), py::arg("frame"), py::keep_alive<0, 1>(),
      "the closed-form solver that accepts the frame (UR-type 6R, spherical-wrist 6R, "
      "palletizer, Stewart platform), or None");
}

}  // namespace modyn::python
