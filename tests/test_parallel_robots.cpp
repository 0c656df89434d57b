// Parallel robots as models (models/*.yaml), closed numerically, checked
// against closed forms of their stated geometry written here:
//  - the Delta (models/delta.yaml): inverse kinematics per arm (the elbow on
//    the circle of the upper arm, at the forearm's length from the platform
//    joint: A cos t + B sin t = C, the elbows-out root) and forward kinematics
//    by three-sphere intersection; the platform keeps its orientation;
//  - its dynamics by the power balance, ABA inverting RNEA, passive energy,
//    finite differences of G, and no allocation;
//  - position-only inverse kinematics through the loops (NumericalIk).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "modyn/ik/numerical_ik.hpp"
#include "modyn/math/lie.hpp"
#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

// The geometry models/delta.yaml states.
struct DeltaGeometry {
  double R = 0.20, L1 = 0.30, L2 = 0.80, r = 0.05;
  static Vector3 radial(int i) {
    const double phi = 2.0 * M_PI * i / 3.0;
    return {std::cos(phi), std::sin(phi), 0.0};
  }
  Vector3 elbow(int i, double t) const {
    return R * radial(i) + L1 * (std::cos(t) * radial(i) - std::sin(t) * Vector3::UnitZ());
  }
  double home() const { return -std::sqrt(L2 * L2 - (R + L1 - r) * (R + L1 - r)); }
  // Arm i's angle for the platform centre at p (orientation identity), elbows
  // out; false when the arm cannot reach.
  bool inverse(int i, const Vector3& p, double& t) const {
    const Vector3 c = p + (r - R) * radial(i);
    const double A = radial(i).dot(c), B = -c.z();
    const double C = (L1 * L1 + c.squaredNorm() - L2 * L2) / (2.0 * L1);
    const double rho = std::hypot(A, B);
    if (std::abs(C) > rho) return false;
    t = std::remainder(std::atan2(B, A) - std::acos(C / rho), 2.0 * M_PI);
    return true;
  }
  // The platform centre from the three angles: the spheres of radius L2 about
  // the elbows moved in by r meet there (the lower point).
  Vector3 forward(const Vector3& t) const {
    Vector3 s[3];
    for (int i = 0; i < 3; ++i) s[i] = elbow(i, t(i)) - r * radial(i);
    Eigen::Matrix<double, 2, 3> Aeq;
    Eigen::Vector2d beq;
    for (int j = 1; j < 3; ++j) {
      Aeq.row(j - 1) = 2.0 * (s[j] - s[0]).transpose();
      beq(j - 1) = s[j].squaredNorm() - s[0].squaredNorm();
    }
    const Vector3 p0 = Aeq.transpose() * (Aeq * Aeq.transpose()).inverse() * beq;
    const Vector3 n = (s[1] - s[0]).cross(s[2] - s[0]).normalized();
    const Vector3 d = p0 - s[0];
    // |d + k n|^2 = L2^2
    const double b = d.dot(n), c = d.squaredNorm() - L2 * L2;
    const double k1 = -b + std::sqrt(b * b - c), k2 = -b - std::sqrt(b * b - c);
    const Vector3 q1 = p0 + k1 * n, q2 = p0 + k2 * n;
    return q1.z() < q2.z() ? q1 : q2;
  }
};

std::unique_ptr<Manipulator> loadDelta() {
  return loadYaml(test::sourcePath("models/delta.yaml"));
}

TEST(Delta, TheModelIsThreeMotorsAndOneNumericBlock) {
  const auto robot = loadDelta();
  const Model& m = robot->model();
  EXPECT_EQ(m.jointNamesInOrder(), (std::vector<std::string>{"motor1", "motor2", "motor3"}));
  ASSERT_EQ(m.closure_groups.size(), 1u);
  EXPECT_FALSE(m.closure_groups[0].analytic);
  EXPECT_EQ(m.closure_groups[0].nloops, 6);
  EXPECT_EQ(m.closure_groups[0].ndofs, 6);
  EXPECT_TRUE(m.warnings.empty());
  Data d(m);
  const Transform& T = framePlacement(m, d, Vector3::Zero(), m.frameId("platform"));
  EXPECT_LT((T.p - Vector3(0, 0, DeltaGeometry().home())).norm(), 1e-15);
}

TEST(Delta, ForwardKinematicsMatchesTheClosedForms) {
  const auto robot = loadDelta();
  const Model& m = robot->model();
  const DeltaGeometry g;
  Data d(m);
  const int platform = m.frameId("platform");
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> angle(-0.6, 1.0);
  double worst_p = 0.0, worst_R = 0.0, worst_t = 0.0;
  for (int k = 0; k < 300; ++k) {
    const Vector3 t(angle(rng), angle(rng), angle(rng));
    const Transform& T = framePlacement(m, d, t, platform);
    worst_R = std::max(worst_R, (T.R - Matrix3::Identity()).norm());
    worst_p = std::max(worst_p, (T.p - g.forward(t)).norm());
    for (int i = 0; i < 3; ++i) {
      double ti = 0.0;
      ASSERT_TRUE(g.inverse(i, T.p, ti));
      worst_t = std::max(worst_t, std::abs(ti - t(i)));
    }
  }
  EXPECT_LT(worst_R, 1e-12);  // the parallelograms keep the platform level
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_t, 1e-9);
}

TEST(Delta, DynamicsPassTheChecksOfTheClosedForms) {
  const auto robot = loadDelta();
  const Model& m = robot->model();
  Data d(m);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> angle(-0.4, 0.8), rate(-2.0, 2.0);
  for (int k = 0; k < 10; ++k) {
    const Vector3 q(angle(rng), angle(rng), angle(rng));
    const Vector3 v(rate(rng), rate(rng), rate(rng)), a(rate(rng), rate(rng), rate(rng));
    // G = d q_tree / d q (finite differences of the closure).
    forwardKinematics(m, d, q);
    const MatrixX G = d.G_tree;
    const VectorX qt = d.q_tree;
    for (int c = 0; c < 3; ++c) {
      const double h = 1e-6;
      Vector3 qp = q, qm = q;
      qp(c) += h;
      qm(c) -= h;
      forwardKinematics(m, d, qp);
      const VectorX tp = d.q_tree;
      forwardKinematics(m, d, qm);
      const VectorX tm = d.q_tree;
      // The platform's position entries (its rotation stays the identity).
      const int pq = m.idx_q[m.jointId("platform_joint")],
                pv = m.idx_v[m.jointId("platform_joint")];
      EXPECT_LT(((tp - tm).segment(pq, 3) / (2 * h) - G.col(c).segment(pv, 3)).norm(), 1e-7);
      EXPECT_LT(G.col(c).segment(pv + 3, 3).norm(), 1e-12);
    }
    (void)qt;
    const VectorX tau = rnea(m, d, q, v, a);
    EXPECT_LT((aba(m, d, q, v, tau) - a).norm(), 1e-8 * (1 + a.norm()));
    const auto energy = [&](double s) {
      const VectorX qs = q + v * s + 0.5 * a * s * s, vs = v + a * s;
      return kineticEnergy(m, d, qs, vs) + potentialEnergy(m, d, qs);
    };
    const double h = 1e-5, dE = (energy(h) - energy(-h)) / (2 * h);
    EXPECT_NEAR(tau.dot(v), dE, 1e-6 * (1 + std::abs(dE)));
    EXPECT_LT((crba(m, d, q) - crba(m, d, q).transpose()).norm(), 1e-14);
  }
  // Released at rest from an asymmetric pose it falls and swings, keeping its energy.
  Simulator sim(m, Integrator::RK4, 2e-4);
  sim.setState(Vector3(0.2, -0.1, 0.4), Vector3::Zero());
  const double e0 = kineticEnergy(m, d, sim.q(), sim.v()) + potentialEnergy(m, d, sim.q());
  for (int k = 0; k < 1000; ++k) sim.step();
  const double e1 = kineticEnergy(m, d, sim.q(), sim.v()) + potentialEnergy(m, d, sim.q());
  EXPECT_GT(sim.v().norm(), 0.1);
  EXPECT_NEAR(e1, e0, 1e-8 * std::abs(e0));
  // Nothing allocates after the first calls.
  const Vector3 q(0.1, 0.2, 0.3), v(0.5, -0.2, 0.1), a(0.3, 0.3, -0.4);
  const auto calls = [&] {
    rnea(m, d, q, v, a);
    crba(m, d, q);
    aba(m, d, q, v, a);
    computeFrameJacobian(m, d, q, m.frameId("platform"));
  };
  test::allocationsDuring(calls);
  EXPECT_EQ(test::allocationsDuring(calls), 0u);
}

TEST(Delta, PositionIkThroughTheLoopsGivesTheClosedFormAngles) {
  const auto robot = loadDelta();
  const Model& m = robot->model();
  const DeltaGeometry g;
  IkOptions o;
  o.target = IkTarget::Position;
  o.position_tolerance = 1e-9;
  o.time_budget = std::chrono::seconds(10);  // restarts bounded by count, not by the load
  o.max_restarts = 20;
  NumericalIk ik(m, "platform", o);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> box(-0.25, 0.25);
  // Home: every motor at 0.3 rad (models/delta.yaml); targets within 0.25 m of it.
  const Vector3 home = g.forward(Vector3::Constant(0.3));
  IkResult r;
  double worst = 0.0;
  int solved = 0;
  const int n = 200;
  for (int k = 0; k < n; ++k) {
    Vector3 offset(box(rng), box(rng), box(rng));
    while (offset.norm() > 0.25) offset = Vector3(box(rng), box(rng), box(rng));
    const Vector3 p = home + offset;
    Vector3 t;
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(g.inverse(i, p, t(i))) << p.transpose();
    if (!ik.solve(Transform::Translation(p), Vector3::Zero(), r)) continue;
    ++solved;
    worst = std::max(worst, (r.q - t).cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(solved, n);
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
