// Parallel robots as models (models/*.yaml), closed numerically, checked
// against closed forms of their stated geometry written here:
//  - the Delta (models/delta.yaml): inverse kinematics per arm (the elbow on
//    the circle of the upper arm, at the forearm's length from the platform
//    joint: A cos t + B sin t = C, the elbows-out root) and forward kinematics
//    by three-sphere intersection; the platform keeps its orientation;
//  - its dynamics by the power balance, ABA inverting RNEA, passive energy,
//    finite differences of G, and no allocation;
//  - position-only inverse kinematics through the loops (NumericalIk);
//  - the Stewart platform (models/stewart.yaml): leg lengths l_k = |p + R b_k
//    - a_k| from the platform pose (its closed-form inverse kinematics), its
//    dynamics by the same checks, and pose inverse kinematics through the loops.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "modyn/ik/analytic_ik.hpp"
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
    EXPECT_LT(test::powerBalanceError(m, d, q, v, a, tau), 1e-6);
    EXPECT_LT((crba(m, d, q) - crba(m, d, q).transpose()).norm(), 1e-14);
  }
  // Released at rest from an asymmetric pose it falls and swings, keeping its energy.
  Simulator sim(m, Integrator::RK4, 2e-4);
  sim.setState(Vector3(0.2, -0.1, 0.4), Vector3::Zero());
  const double e0 = test::totalEnergy(m, d, sim.q(), sim.v());
  for (int k = 0; k < 1000; ++k) sim.step();
  const double e1 = test::totalEnergy(m, d, sim.q(), sim.v());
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

// The geometry models/stewart.yaml states.
struct StewartGeometry {
  Vector3 a[6], b[6];  // base points (world), platform points (platform axes)
  StewartGeometry() {
    const double base[6] = {-12, 12, 108, 132, 228, 252}, top[6] = {-48, 48, 72, 168, 192, 288};
    for (int k = 0; k < 6; ++k) {
      const double s = base[k] * M_PI / 180.0, t = top[k] * M_PI / 180.0;
      a[k] = 0.5 * Vector3(std::cos(s), std::sin(s), 0.0);
      b[k] = 0.3 * Vector3(std::cos(t), std::sin(t), 0.0);
    }
  }
  static Transform home() { return Transform::Translation(Vector3(0, 0, 0.8)); }
  VectorX legs(const Transform& T) const {
    VectorX l(6);
    for (int k = 0; k < 6; ++k) l(k) = (T.act(b[k]) - a[k]).norm();
    return l;
  }
  // A pose within `dp` metres (per axis) and `dr` radians (about a random axis) of home.
  template <class Rng>
  Transform random(Rng& rng, double dp, double dr) const {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Vector3 axis = Vector3(u(rng), u(rng), u(rng)).normalized();
    const Vector3 offset(dp * u(rng), dp * u(rng), dp * u(rng));
    return Transform(expSO3(axis * dr * u(rng)), home().p + offset);
  }
};

std::unique_ptr<Manipulator> loadStewart() {
  return loadYaml(test::sourcePath("models/stewart.yaml"));
}

TEST(Stewart, TheModelIsSixLegsAndOneNumericBlock) {
  const auto robot = loadStewart();
  const Model& m = robot->model();
  EXPECT_EQ(m.jointNamesInOrder(),
            (std::vector<std::string>{"leg1", "leg2", "leg3", "leg4", "leg5", "leg6"}));
  ASSERT_EQ(m.closure_groups.size(), 1u);
  EXPECT_FALSE(m.closure_groups[0].analytic);
  EXPECT_EQ(m.closure_groups[0].nloops, 6);
  EXPECT_EQ(m.closure_groups[0].ndofs, 18);  // 6 x (2 universal angles) + the platform's 6
  EXPECT_EQ(m.closure_rows, 18);
  EXPECT_TRUE(m.warnings.empty());
  const StewartGeometry g;
  Data d(m);
  const VectorX home = g.legs(StewartGeometry::home());
  const Transform& T = framePlacement(m, d, home, m.frameId("platform"));
  EXPECT_LT((T.p - StewartGeometry::home().p).norm(), 1e-12);
  EXPECT_LT((T.R - Matrix3::Identity()).norm(), 1e-12);
}

TEST(Stewart, ForwardKinematicsReproducesTheLegLengthsOfThePose) {
  const auto robot = loadStewart();
  const Model& m = robot->model();
  const StewartGeometry g;
  Data d(m);
  const int platform = m.frameId("platform");
  std::mt19937_64 rng(3);
  double worst_p = 0.0, worst_R = 0.0, worst_l = 0.0;
  for (int k = 0; k < 300; ++k) {
    const Transform target = g.random(rng, 0.08, 10.0 * M_PI / 180.0);
    const VectorX l = g.legs(target);
    const Transform T = framePlacement(m, d, l, platform);
    worst_p = std::max(worst_p, (T.p - target.p).norm());
    worst_R = std::max(worst_R, (T.R - target.R).norm());
    worst_l = std::max(worst_l, (g.legs(T) - l).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_l, 1e-9);
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_R, 1e-9);
  // The closure is a function of the configuration and the reference alone:
  // a reused Data gives the bits of a fresh one.
  Data reused(m);
  int differing = 0;
  for (int k = 0; k < 50; ++k) {
    const VectorX q = g.legs(g.random(rng, 0.08, 0.17)), v = VectorX::Constant(6, 0.1 * k);
    Data fresh(m);
    const VectorX& r = rnea(m, reused, q, v, v);
    const VectorX& f = rnea(m, fresh, q, v, v);
    differing += std::memcmp(r.data(), f.data(), sizeof(double) * 6) != 0;
  }
  EXPECT_EQ(differing, 0);
}

TEST(Stewart, DynamicsPassTheChecksOfTheClosedForms) {
  const auto robot = loadStewart();
  const Model& m = robot->model();
  const StewartGeometry g;
  Data d(m);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> rate(-0.3, 0.3);
  const int platform = m.frameId("platform");
  for (int k = 0; k < 10; ++k) {
    const VectorX q = g.legs(g.random(rng, 0.06, 0.12));
    VectorX v(6), a(6);
    for (int i = 0; i < 6; ++i) {
      v(i) = rate(rng);
      a(i) = rate(rng);
    }
    // The platform Jacobian against finite differences of its pose.
    const Matrix6X J = computeFrameJacobian(m, d, q, platform, ReferenceFrame::WorldAligned);
    for (int c = 0; c < 6; ++c) {
      const double h = 1e-6;
      VectorX qp = q, qm = q;
      qp(c) += h;
      qm(c) -= h;
      const Transform Tp = framePlacement(m, d, qp, platform);
      const Transform Tm = framePlacement(m, d, qm, platform);
      Vector6 fd;
      fd.head<3>() = (Tp.p - Tm.p) / (2 * h);
      fd.tail<3>() = logSO3(Tp.R * Tm.R.transpose()) / (2 * h);
      EXPECT_LT((fd - J.col(c)).norm(), 1e-7 * (1 + J.col(c).norm()));
    }
    const VectorX tau = rnea(m, d, q, v, a);
    EXPECT_LT((aba(m, d, q, v, tau) - a).norm(), 1e-8 * (1 + a.norm()));
    EXPECT_LT(test::powerBalanceError(m, d, q, v, a, tau), 1e-6);
    const MatrixX M = crba(m, d, q);
    EXPECT_LT((M - M.transpose()).norm(), 1e-12 * M.norm());
    // Static: the leg forces hold the platform's and legs' weight; their
    // virtual work over any leg motion is the potential's change.
    const VectorX g_tau = computeGeneralizedGravity(m, d, q);
    for (int c = 0; c < 6; ++c) {
      VectorX qp = q, qm = q;
      qp(c) += 1e-6;
      qm(c) -= 1e-6;
      EXPECT_NEAR(g_tau(c), (potentialEnergy(m, d, qp) - potentialEnergy(m, d, qm)) / 2e-6, 1e-5);
    }
  }
  // Released (legs passive) from a tilted pose it moves, keeping its energy.
  Simulator sim(m, Integrator::RK4, 2e-4);
  sim.setState(g.legs(g.random(rng, 0.03, 0.05)), VectorX::Zero(6));
  const double e0 = test::totalEnergy(m, d, sim.q(), sim.v());
  for (int k = 0; k < 500; ++k) sim.step();
  const double e1 = test::totalEnergy(m, d, sim.q(), sim.v());
  EXPECT_GT(sim.v().norm(), 0.05);
  EXPECT_NEAR(e1, e0, 1e-8 * std::abs(e0));
  const VectorX q = g.legs(StewartGeometry::home()), v = VectorX::Constant(6, 0.1),
                a = VectorX::Constant(6, -0.2);
  const auto calls = [&] {
    rnea(m, d, q, v, a);
    crba(m, d, q);
    aba(m, d, q, v, a);
    constraintForces(m, d, q, v, a);
    computeFrameJacobian(m, d, q, platform);
  };
  test::allocationsDuring(calls);
  EXPECT_EQ(test::allocationsDuring(calls), 0u);
}

TEST(Stewart, CutForcesHoldThePlatformAndMatchTheLegForces) {
  const auto robot = loadStewart();
  const Model& m = robot->model();
  const StewartGeometry g;
  Data d(m);
  std::mt19937_64 rng(6);
  const Transform T = g.random(rng, 0.05, 0.1);
  const VectorX q = g.legs(T), z = VectorX::Zero(6);
  const VectorX F = constraintForces(m, d, q, z, z);
  // Static balance of the platform: the six cut forces on it (their frame_a2
  // end) carry its weight and no moment about its centre.
  Vector3 force = Vector3::Zero(), moment = Vector3::Zero();
  for (int k = 0; k < 6; ++k) {
    const LoopClosure& l = m.loops[static_cast<size_t>(k)];
    const Vector3 f = F.segment<3>(l.row);
    force += f;
    moment += (T.act(g.b[k]) - T.p).cross(f);
  }
  const double mass = m.inertia[m.jointId("platform_joint")].mass;
  EXPECT_LT((force + mass * m.gravity).norm(), 1e-9 * mass * m.gravity.norm());
  EXPECT_LT(moment.norm(), 1e-9 * mass * m.gravity.norm());
  // Each piston: its actuator force along the leg plus its weight and the
  // cut's reaction (minus the force on the platform) balance along the leg.
  const VectorX tau = computeGeneralizedGravity(m, d, q);
  for (int k = 0; k < 6; ++k) {
    const LoopClosure& l = m.loops[static_cast<size_t>(k)];
    const Vector3 n = (T.act(g.b[k]) - g.a[k]).normalized();
    const int piston = l.body_a;
    const double w = m.inertia[piston].mass * m.gravity.dot(n);
    EXPECT_NEAR(tau(k) + w - F.segment<3>(l.row).dot(n), 0.0, 1e-9 * (1 + std::abs(tau(k))));
  }
}

TEST(Stewart, PoseIkThroughTheLoopsGivesTheLegLengths) {
  const auto robot = loadStewart();
  const Model& m = robot->model();
  const StewartGeometry g;
  IkOptions o;
  o.position_tolerance = 1e-10;
  o.orientation_tolerance = 1e-10;
  o.time_budget = std::chrono::seconds(10);  // restarts bounded by count, not by the load
  o.max_restarts = 20;
  NumericalIk ik(m, "platform", o);
  std::mt19937_64 rng(9);
  IkResult r;
  double worst = 0.0;
  int solved = 0;
  const int n = 100;
  for (int k = 0; k < n; ++k) {
    const Transform T = g.random(rng, 0.08, 10.0 * M_PI / 180.0);
    if (!ik.solve(T, g.legs(StewartGeometry::home()), r)) continue;
    ++solved;
    worst = std::max(worst, (r.q - g.legs(T)).cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(solved, n);
  EXPECT_LT(worst, 1e-6);
}

TEST(Stewart, ClosedFormIkIsFoundAndGivesTheLegLengths) {
  const auto robot = loadStewart();
  const Model& m = robot->model();
  const StewartGeometry g;
  const std::unique_ptr<AnalyticIk> ik = findAnalyticIk(m, m.frameId("platform"));
  ASSERT_NE(ik, nullptr);
  EXPECT_STREQ(ik->name(), "stewart");
  std::mt19937_64 rng(10);
  std::vector<VectorX> all;
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const Transform T = g.random(rng, 0.08, 10.0 * M_PI / 180.0);
    ASSERT_EQ(ik->solveAll(T, all), 1);  // each checked by forward kinematics inside
    worst = std::max(worst, (all[0] - g.legs(T)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-12);
  // Out of reach (a leg beyond its limits): no solution.
  EXPECT_EQ(ik->solveAll(Transform::Translation(Vector3(0, 0, 1.3)), all), 0);
  // Not a Stewart platform: the Delta's motors are revolute.
  const auto delta = loadDelta();
  EXPECT_THROW(makeStewartIk(delta->model(), delta->model().frameId("platform")), ArgumentError);
}

}  // namespace
