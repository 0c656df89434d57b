// The planar 3-RRR parallel robot (models/three_rrr.yaml): three rods closing
// on a DEPENDENT planar platform chain (Px, Py, Rz), one numeric block, checked
// against what shares none of its code:
//  - kinematics against this file's closed-form inverse kinematics of the
//    stated geometry (per leg: the elbow where the crank's circle meets the
//    distal link's circle about the platform joint, on the model's side);
//    another assembly mode, closed form too, picked by `assembly:`;
//  - the frame Jacobian against central differences of the pose;
//  - RNEA against the Lagrangian built from the energies alone (central
//    differences), the power balance, ABA inverting RNEA;
//  - a passive RK4 simulation keeping its energy; position and pose IK
//    through the loops giving the closed form's crank angles.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "modyn/ik/numerical_ik.hpp"
#include "modyn/math/lie.hpp"
#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_models.hpp"
#include "support/three_rrr_geometry.hpp"

using namespace modyn;
using modyn::test::ThreeRrrGeometry;

namespace {

std::string rrrModelText() {
  std::ifstream f(test::sourcePath("models/three_rrr.yaml"));
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::unique_ptr<Manipulator> loadThreeRrr() {
  return loadYaml(test::sourcePath("models/three_rrr.yaml"));
}

// The same robot with gravity in its plane (-y), so that gravity does work.
std::unique_ptr<Manipulator> loadThreeRrrStanding() {
  return loadYamlString(rrrModelText() + "gravity: [0, -9.81, 0]\n", {}, "three_rrr_standing.yaml");
}

// (x, y, phi) of a planar pose; the out-of-plane parts into `off_plane`.
Vector3 rrrPlanarPose(const Transform& T, double& off_plane) {
  off_plane = std::max({std::abs(T.p.z()), std::abs(T.R(2, 2) - 1.0), T.R.row(2).head<2>().norm(),
                        T.R.col(2).head<2>().norm()});
  return {T.p.x(), T.p.y(), std::atan2(T.R(1, 0), T.R(0, 0))};
}

Transform rrrPoseTransform(const Vector3& pose) {
  Transform T;
  T.R = Eigen::AngleAxisd(pose.z(), Vector3::UnitZ()).toRotationMatrix();
  T.p = Vector3(pose.x(), pose.y(), 0.0);
  return T;
}

// Platform poses within 0.05 m and 0.2 rad of home.
Vector3 rrrRandomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> box(-0.05, 0.05), turn(-0.2, 0.2);
  Vector3 p(box(rng), box(rng), turn(rng));
  while (p.head<2>().norm() > 0.05) p.head<2>() = Eigen::Vector2d(box(rng), box(rng));
  return p;
}

TEST(ThreeRrr, TheModelIsThreeCranksAndOneNumericBlock) {
  const auto robot = loadThreeRrr();
  const Model& m = robot->model();
  EXPECT_EQ(m.jointNamesInOrder(), (std::vector<std::string>{"crank1", "crank2", "crank3"}));
  ASSERT_EQ(m.closure_groups.size(), 1u);
  EXPECT_FALSE(m.closure_groups[0].analytic);
  EXPECT_EQ(m.closure_groups[0].nloops, 3);
  EXPECT_EQ(m.closure_groups[0].ndofs, 3);
  EXPECT_TRUE(m.warnings.empty());
  // Home: every crank at 0, the platform centred and not turned (exact up to
  // the closure's rounding).
  Data d(m);
  const Transform& T = framePlacement(m, d, Vector3::Zero(), m.frameId("platform"));
  EXPECT_LT(T.p.norm(), 1e-15);
  EXPECT_LT((T.R - Matrix3::Identity()).norm(), 1e-15);
  Vector3 theta;
  ASSERT_TRUE(ThreeRrrGeometry().inverse(Vector3::Zero(), theta));
  EXPECT_LT(theta.norm(), 1e-14);  // the closed form's own rounding
}

TEST(ThreeRrr, ForwardKinematicsAgreesWithTheClosedFormInverse) {
  const auto robot = loadThreeRrr();
  const Model& m = robot->model();
  const ThreeRrrGeometry g;
  Data d(m);
  const int platform = m.frameId("platform");
  std::mt19937_64 rng(3);
  double worst_theta = 0.0, worst_pose = 0.0, worst_plane = 0.0;
  for (int k = 0; k < 300; ++k) {
    // Platform pose -> closed-form cranks -> the model's platform pose.
    const Vector3 pose = rrrRandomPose(rng);
    Vector3 theta;
    ASSERT_TRUE(g.inverse(pose, theta)) << pose.transpose();
    double off = 0.0;
    const Vector3 back = rrrPlanarPose(framePlacement(m, d, theta, platform), off);
    worst_pose = std::max(worst_pose, (back - pose).cwiseAbs().maxCoeff());
    worst_plane = std::max(worst_plane, off);
    // Cranks near home -> the model's pose -> closed-form cranks.
    std::uniform_real_distribution<double> angle(-0.25, 0.25);
    const Vector3 t(angle(rng), angle(rng), angle(rng));
    const Vector3 p = rrrPlanarPose(framePlacement(m, d, t, platform), off);
    worst_plane = std::max(worst_plane, off);
    Vector3 t_back;
    ASSERT_TRUE(g.inverse(p, t_back)) << t.transpose();
    worst_theta = std::max(worst_theta, (t_back - t).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_plane, 1e-15);  // the platform stays in the plane: nothing moves it out
  EXPECT_LT(worst_pose, 1e-9);
  EXPECT_LT(worst_theta, 1e-9);
}

// The `assembly:` values pick the assembly mode. With every crank at 0 the
// platform also fits centred and turned by phi2 = 2 (arg(elbow) - arg(pivot)):
// each platform joint's distance to its elbow is symmetric about the elbow's
// direction. A guess near phi2 closes there, and the loops keep that mode as
// the cranks move.
TEST(ThreeRrr, AssemblyValuesPickTheAssemblyMode) {
  const ThreeRrrGeometry g;
  const Eigen::Vector2d B = g.elbow(0, 0.0);
  const double phi2 =
      std::remainder(2.0 * (std::atan2(B.y(), B.x()) - ThreeRrrGeometry::legAngle(0)), 2.0 * M_PI);
  ASSERT_LT(phi2, -1.0);  // -1.378: far from home's 0
  const std::string from =
      "{name: platform_rz, type: revolute, axis: z, mode: dependent, assembly: 0.0}";
  std::string text = rrrModelText();
  text.replace(text.find(from), from.size(),
               "{name: platform_rz, type: revolute, axis: z, mode: dependent, assembly: -1.3}");
  const auto robot = loadYamlString(text, {}, "three_rrr_turned.yaml");
  const Model& m = robot->model();
  EXPECT_TRUE(m.warnings.empty());
  EXPECT_NEAR(m.assembly_q_tree(m.idx_q[m.jointId("platform_rz")]), phi2, 1e-12);
  Data d(m);
  const int platform = m.frameId("platform");
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-0.1, 0.1);
  double worst_rod = 0.0, worst_turn = 0.0;
  for (int k = 0; k < 50; ++k) {
    const Vector3 t(angle(rng), angle(rng), angle(rng));
    double off = 0.0;
    const Vector3 pose = rrrPlanarPose(framePlacement(m, d, t, platform), off);
    for (int i = 0; i < 3; ++i)
      worst_rod = std::max(worst_rod,
                           std::abs((g.elbow(i, t(i)) - g.platformJoint(i, pose)).norm() - g.L2));
    worst_turn = std::max(worst_turn, std::abs(pose.z() - phi2));
  }
  EXPECT_LT(worst_rod, 1e-12);  // every rod closes ...
  EXPECT_LT(worst_turn, 0.5);   // ... in the turned mode, not at home (1.38 rad away)
}

TEST(ThreeRrr, FrameJacobianIsTheDerivativeOfThePose) {
  const auto robot = loadThreeRrr();
  const Model& m = robot->model();
  Data d(m);
  const int platform = m.frameId("platform");
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-0.25, 0.25);
  double worst = 0.0;
  for (int k = 0; k < 20; ++k) {
    const Vector3 q(angle(rng), angle(rng), angle(rng));
    const Matrix6X J = computeFrameJacobian(m, d, q, platform);
    for (int c = 0; c < 3; ++c) {
      const double h = 1e-6;
      Vector3 qp = q, qm = q;
      qp(c) += h;
      qm(c) -= h;
      const Transform Tp = framePlacement(m, d, qp, platform);
      const Transform Tm = framePlacement(m, d, qm, platform);
      Vector6 fd;
      fd << (Tp.p - Tm.p) / (2 * h), logSO3(Tp.R * Tm.R.transpose()) / (2 * h);
      worst = std::max(worst, (fd - J.col(c)).cwiseAbs().maxCoeff());
    }
  }
  // Central differences: truncation h^2 |d3 pose| ~ 1e-12, rounding of the
  // closed configuration (~1e-16 m) over 2h ~ 1e-10.
  EXPECT_LT(worst, 1e-8);
}

TEST(ThreeRrr, RneaIsTheLagrangianOfTheEnergies) {
  const auto robot = loadThreeRrrStanding();
  const Model& m = robot->model();
  Data d(m);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-0.2, 0.2), rate(-1.5, 1.5);
  const auto lagrangian = [&](const Vector3& q, const Vector3& v) {
    return kineticEnergy(m, d, q, v) - potentialEnergy(m, d, q);
  };
  // dL/dv_i: L is quadratic in v, so a central difference is exact up to rounding.
  const auto momentum = [&](const Vector3& q, const Vector3& v) {
    Vector3 p;
    for (int i = 0; i < 3; ++i) {
      const double h = 1e-2;
      Vector3 vp = v, vm = v;
      vp(i) += h;
      vm(i) -= h;
      p(i) = (lagrangian(q, vp) - lagrangian(q, vm)) / (2 * h);
    }
    return p;
  };
  double worst_lagrange = 0.0, worst_power = 0.0, worst_aba = 0.0, scale = 0.0;
  for (int k = 0; k < 10; ++k) {
    const Vector3 q(angle(rng), angle(rng), angle(rng));
    const Vector3 v(rate(rng), rate(rng), rate(rng)), a(rate(rng), rate(rng), rate(rng));
    const VectorX tau = rnea(m, d, q, v, a);
    scale = std::max(scale, tau.cwiseAbs().maxCoeff());
    // tau = d/dt dL/dv - dL/dq along q(s) = q + v s + a s^2 / 2.
    const double h = 1e-4;
    const auto qs = [&](double s) -> Vector3 { return q + v * s + 0.5 * a * s * s; };
    const auto vs = [&](double s) -> Vector3 { return v + a * s; };
    const Vector3 dp = (momentum(qs(h), vs(h)) - momentum(qs(-h), vs(-h))) / (2 * h);
    Vector3 dLdq;
    for (int i = 0; i < 3; ++i) {
      Vector3 qp = q, qm = q;
      qp(i) += h;
      qm(i) -= h;
      dLdq(i) = (lagrangian(qp, v) - lagrangian(qm, v)) / (2 * h);
    }
    worst_lagrange = std::max(worst_lagrange, (tau - (dp - dLdq)).cwiseAbs().maxCoeff());
    // The power balance: tau . v = dE/dt.
    const auto energy = [&](double s) {
      return kineticEnergy(m, d, qs(s), vs(s)) + potentialEnergy(m, d, qs(s));
    };
    const double dE = (energy(h) - energy(-h)) / (2 * h);
    worst_power = std::max(worst_power, std::abs(tau.dot(v) - dE));
    worst_aba = std::max(worst_aba, (aba(m, d, q, v, tau) - a).cwiseAbs().maxCoeff());
    EXPECT_LT((crba(m, d, q) - crba(m, d, q).transpose()).norm(), 1e-15);
  }
  ASSERT_GT(scale, 0.1);  // the torques are not all gravity-free zeros
  // Central differences in time of step 1e-4: truncation ~1e-8 of the
  // torques (third derivatives of order 1 on this scale); rounding of the
  // energies (~1e-16 J) over the steps ~1e-10.
  EXPECT_LT(worst_lagrange, 1e-6 * scale);
  EXPECT_LT(worst_power, 1e-6 * scale);
  EXPECT_LT(worst_aba, 1e-12);  // rounding of the 3 x 3 solve
}

TEST(ThreeRrr, PassiveSimulationKeepsItsEnergy) {
  const auto robot = loadThreeRrrStanding();
  const Model& m = robot->model();
  Data d(m);
  const auto energy = [&](const VectorX& q, const VectorX& v) {
    return kineticEnergy(m, d, q, v) + potentialEnergy(m, d, q);
  };
  // Released at rest from an asymmetric pose it falls under in-plane gravity;
  // the energy error against the kinetic energy it gains.
  Simulator sim(m, Integrator::RK4, 1e-4);
  sim.setState(Vector3(0.15, -0.1, 0.05), Vector3::Zero());
  const double e0 = energy(sim.q(), sim.v());
  double drift = 0.0, kinetic = 0.0;
  for (int k = 0; k < 1000; ++k) {
    sim.step();
    drift = std::max(drift, std::abs(energy(sim.q(), sim.v()) - e0));
    kinetic = std::max(kinetic, kineticEnergy(m, d, sim.q(), sim.v()));
  }
  EXPECT_GT(kinetic, 1e-3);  // it moved
  EXPECT_LT(drift, 1e-8 * kinetic);
  // Nothing allocates after the first calls.
  const Vector3 q(0.1, 0.2, -0.1), v(0.5, -0.2, 0.1), a(0.3, 0.3, -0.4);
  const int platform = m.frameId("platform");
  const auto calls = [&] {
    rnea(m, d, q, v, a);
    crba(m, d, q);
    aba(m, d, q, v, a);
    computeFrameJacobian(m, d, q, platform);
  };
  test::allocationsDuring(calls);
  EXPECT_EQ(test::allocationsDuring(calls), 0u);
}

TEST(ThreeRrr, IkThroughTheLoopsGivesTheClosedFormCranks) {
  const auto robot = loadThreeRrr();
  const Model& m = robot->model();
  const ThreeRrrGeometry g;
  IkOptions o;
  o.position_tolerance = 1e-9;
  o.orientation_tolerance = 1e-9;
  o.time_budget = std::chrono::seconds(10);  // restarts bounded by count, not by the load
  o.max_restarts = 20;
  NumericalIk ik(m, "platform", o);
  std::mt19937_64 rng(9);
  IkResult r;
  double worst = 0.0;
  int solved = 0;
  const int n = 100;
  for (int k = 0; k < n; ++k) {
    const Vector3 pose = rrrRandomPose(rng);
    Vector3 theta;
    ASSERT_TRUE(g.inverse(pose, theta));
    if (!ik.solve(rrrPoseTransform(pose), Vector3::Zero(), r)) continue;
    ++solved;
    worst = std::max(worst, (r.q - theta).cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(solved, n);
  // Pose within 1e-9: the cranks within that over the Jacobian's smallest
  // singular value (about 0.1 m/rad here).
  EXPECT_LT(worst, 1e-7);
}

}  // namespace
