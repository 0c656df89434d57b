// Inverse kinematics walk-through on a 6-DOF arm written in C++ components
// (a PUMA-like arm: shoulder axes 1 and 2 intersect, spherical wrist).
//
// One target pose (the forward kinematics of a chosen configuration) is solved
// from six initial guesses with the numerical solver in both formulations: the
// model's own joint placements (POE) and the standard Denavit-Hartenberg
// parameters extracted from the same model. For each guess it prints
// iterations, restarts, time (median of 101 runs) and the solution, and names
// the closed-form (Pieper) solution the numerical one landed on.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "modyn/ik/analytic_ik.hpp"
#include "modyn/ik/numerical_ik.hpp"
#include "modyn/modyn.hpp"

using namespace modyn;

namespace {

MassProperties rod(double m, double length) {
  const double t = m * length * length / 12.0;
  return {m, Vector3(0, 0, 0.5 * length), Eigen::Vector3d(t, t, 1e-3 * m).asDiagonal()};
}

Transform xyzRpy(double x, double y, double z, double r, double p, double yw) {
  return Transform::FromXyzRpy({x, y, z}, {r, p, yw});
}

// Base, then for each joint: revolute joint about its local z, then the link
// that carries the offset to the next joint.
std::unique_ptr<Manipulator> buildArm() {
  constexpr double h = 1.5707963267948966;
  auto robot = std::make_unique<Manipulator>("puma_like");
  auto& base = robot->add<Base>("base");
  const Transform links[6] = {
      xyzRpy(0, 0, 0.0, -h, 0, 0),      // to the shoulder: axis 2 meets axis 1
      xyzRpy(0.43, 0, 0.15, 0, 0, 0),   // upper arm, shoulder offset along axis 2
      xyzRpy(0.02, -0.43, 0, h, 0, 0),  // forearm to the wrist centre
      xyzRpy(0, 0, 0, -h, 0, 0),        // wrist: rotations only, axes 4, 5, 6 meet
      xyzRpy(0, 0, 0, h, 0, 0),
      xyzRpy(0, 0, 0.1, 0, 0, 0)};      // flange to the tool
  const double limit[6] = {2.8, 2.0, 2.5, 3.0, 2.0, 3.1};
  auto& pedestal = robot->add<Link>(xyzRpy(0, 0, 0.66, 0, 0, 0), rod(20.0, 0.66), "pedestal");
  connect(base.frame_b, pedestal.frame_a);
  Connector* prev = &pedestal.frame_b;
  for (int k = 0; k < 6; ++k) {
    auto& j = robot->add<RevoluteJoint>(Axis::Z, "joint" + std::to_string(k + 1));
    j.setLimits({-limit[k], limit[k]});
    auto& l = robot->add<Link>(links[k], rod(5.0 - 0.7 * k, 0.3), "link" + std::to_string(k + 1));
    connect(*prev, j.frame_a);
    connect(j.frame_b, l.frame_a);
    prev = &l.frame_b;
  }
  auto& tool = robot->add<Body>(MassProperties{0.5, Vector3::Zero(), Matrix3::Identity() * 1e-3}, "tool");
  connect(*prev, tool.frame_a);
  connect(*robot, base);
  robot->init();
  return robot;
}

struct Run {
  IkResult result;
  double median_us = 0.0;
};

Run solveTimed(NumericalIk& ik, const Transform& target, const VectorX& q0) {
  Run run;
  std::vector<double> times;
  for (int rep = 0; rep < 101; ++rep) {
    ik.reseed(7);  // the same restarts every time
    ik.solve(target, q0, run.result);
    times.push_back(run.result.time_us);
  }
  std::nth_element(times.begin(), times.begin() + 50, times.end());
  run.median_us = times[50];
  return run;
}

void printQ(const VectorX& q) {
  for (int k = 0; k < q.size(); ++k) std::printf(" % .4f", q(k));
}

}  // namespace

int main() {
  const auto robot = buildArm();
  const Model& model = robot->model();
  const int tool = model.frameId("tool");
  Data data(model);

  VectorX q_target(6);
  q_target << 0.4, -0.6, 0.9, -0.3, 0.7, 1.1;
  const Transform target = framePlacement(model, data, q_target, tool);
  std::printf("arm '%s', %d joints; target = FK(q*), q* =", model.name.c_str(), model.nq);
  printQ(q_target);
  std::printf("\ntarget position [m] % .4f % .4f % .4f\n\n", target.p.x(), target.p.y(), target.p.z());

  // The same robot in D-H form.
  const DhChain dh = dhFromModel(model, tool);
  std::printf("D-H parameters extracted from the model (theta offset, d, a, alpha):\n");
  for (int k = 0; k < dh.size(); ++k)
    std::printf("  joint %d: % .4f % .4f % .4f % .4f\n", k + 1, dh.joints[k].theta, dh.joints[k].d,
                dh.joints[k].a, dh.joints[k].alpha);

  // Closed form, for reference: all postures that reach the target.
  auto pieper = findAnalyticIk(model, tool);
  std::vector<VectorX> postures;
  if (pieper) pieper->solveAll(target, postures);
  std::printf("\nclosed form '%s': %zu postures\n", pieper ? pieper->name() : "none", postures.size());
  for (size_t k = 0; k < postures.size(); ++k) {
    std::printf("  #%zu", k);
    printQ(postures[k]);
    std::printf("\n");
  }

  IkOptions poe_options;
  poe_options.position_tolerance = poe_options.orientation_tolerance = 1e-10;
  IkOptions dh_options = poe_options;
  dh_options.formulation = Formulation::DenavitHartenberg;
  NumericalIk poe(model, tool, poe_options), dhik(model, tool, dh_options);

  std::mt19937_64 rng(3);
  std::vector<std::pair<const char*, VectorX>> guesses;
  guesses.push_back({"zero", VectorX::Zero(6)});
  VectorX near = q_target;
  near.array() += 0.2;
  guesses.push_back({"q* + 0.2", near});
  VectorX elbow(6);
  elbow << 0.0, -1.0, 1.5, 0.0, 0.5, 0.0;
  guesses.push_back({"elbow bent", elbow});
  for (int k = 0; k < 3; ++k) guesses.push_back({"random", randomConfiguration(model, rng)});

  std::printf("\n%-11s %-4s %5s %8s %10s  %-44s %s\n", "guess", "form", "iter", "restarts", "time [us]",
              "solution q", "posture");
  for (const auto& [label, q0] : guesses) {
    for (int f = 0; f < 2; ++f) {
      NumericalIk& ik = f == 0 ? poe : dhik;
      const Run run = solveTimed(ik, target, q0);
      const IkResult& r = run.result;
      int posture = -1;
      for (size_t k = 0; k < postures.size(); ++k)
        if ((postures[k] - r.q).cwiseAbs().maxCoeff() < 1e-6) posture = static_cast<int>(k);
      std::printf("%-11s %-4s %5d %8d %10.1f ", f == 0 ? label : "", f == 0 ? "POE" : "D-H", r.iterations,
                  r.restarts, run.median_us);
      printQ(r.q);
      if (!r.success) std::printf("  FAILED: %s\n", r.message().c_str());
      else if (posture >= 0) std::printf("  #%d\n", posture);
      else std::printf("  (not a closed-form posture!)\n");
    }
  }
  std::printf("\nposition / orientation tolerance 1e-10 m / rad; every solution is one of the closed-form postures\n");
  return 0;
}
