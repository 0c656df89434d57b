// Dynamics on random trees (fixed and floating base) against independent
// identities: RNEA = M a + h, ABA inverts RNEA, Cholesky = ABA, energy and power
// balance, gravity = dV/dq, external wrenches = -J^T f; closed-form pendulum.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

using test::randomVector;
double relErr(const VectorX& a, const VectorX& b) {
  return (a - b).norm() / (1.0 + b.norm());
}

// The trees of a case: fixed or floating base, with or without spherical joints.
struct DynamicsCase {
  bool free_flyer;
  bool spherical;
  int seed() const { return (free_flyer ? 1 : 0) + (spherical ? 2 : 0); }  // 0, 1 as before
};
test::RandomTreeOptions dynamicsTree(const DynamicsCase& c, int joints) {
  return {.joints = joints, .free_flyer = c.free_flyer, .spherical = c.spherical};
}

class DynamicsTrees : public ::testing::TestWithParam<DynamicsCase> {};

TEST_P(DynamicsTrees, RneaEqualsMassMatrixTimesAccelerationPlusNonlinearEffects) {
  std::mt19937_64 rng(100 + GetParam().seed());
  for (int trial = 0; trial < 30; ++trial) {
    auto robot = test::randomTree(rng, dynamicsTree(GetParam(), 1 + trial % 12));
    const Model& m = robot->model();
    Data d(m);
    const VectorX q = randomConfiguration(m, rng), v = randomVector(rng, m.nv),
                  a = randomVector(rng, m.nv);
    const VectorX tau = rnea(m, d, q, v, a);
    const MatrixX M = crba(m, d, q);
    const VectorX h = nonLinearEffects(m, d, q, v);
    EXPECT_LT(relErr(M * a + h, tau), 1e-12);
    EXPECT_LT(test::maxAbsDiff(M, M.transpose()), 1e-14);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixX>(M).eigenvalues().minCoeff(), 0.0);
    // Kinetic energy from the body recursion equals v^T M v / 2.
    EXPECT_NEAR(kineticEnergy(m, d, q, v), 0.5 * v.dot(M * v), 1e-12 * (1.0 + v.dot(M * v)));
    // Column k of M is rnea(q, 0, e_k) - g.
    const VectorX g = computeGeneralizedGravity(m, d, q);
    for (int k = 0; k < m.nv; ++k) {
      const VectorX e = VectorX::Unit(m.nv, k);
      EXPECT_LT(relErr(rnea(m, d, q, VectorX::Zero(m.nv), e) - g, M.col(k)), 1e-12);
    }
  }
}

TEST_P(DynamicsTrees, AbaInvertsRneaAndMatchesCholesky) {
  std::mt19937_64 rng(200 + GetParam().seed());
  for (int trial = 0; trial < 30; ++trial) {
    auto robot = test::randomTree(rng, dynamicsTree(GetParam(), 1 + trial % 12));
    const Model& m = robot->model();
    Data d(m);
    const VectorX q = randomConfiguration(m, rng), v = randomVector(rng, m.nv),
                  a = randomVector(rng, m.nv);
    const VectorX tau = rnea(m, d, q, v, a);
    EXPECT_LT(relErr(aba(m, d, q, v, tau), a), 1e-10);
    const VectorX tau2 = randomVector(rng, m.nv) * 10.0;
    const VectorX qdd_aba = aba(m, d, q, v, tau2);
    EXPECT_LT(relErr(forwardDynamicsCholesky(m, d, q, v, tau2), qdd_aba), 1e-10);
  }
}

TEST_P(DynamicsTrees, GravityIsGradientOfPotentialEnergy) {
  std::mt19937_64 rng(300 + GetParam().seed());
  for (int trial = 0; trial < 10; ++trial) {
    auto robot = test::randomTree(rng, dynamicsTree(GetParam(), 2 + trial));
    const Model& m = robot->model();
    Data d(m);
    const VectorX q = randomConfiguration(m, rng);
    const VectorX g = computeGeneralizedGravity(m, d, q);
    const double h = 1e-6;
    for (int k = 0; k < m.nv; ++k) {
      const VectorX e = VectorX::Unit(m.nv, k) * h;
      const double dV =
          (potentialEnergy(m, d, integrate(m, q, e)) - potentialEnergy(m, d, integrate(m, q, -e))) /
          (2 * h);
      EXPECT_NEAR(g(k), dV, 1e-6 * (1.0 + std::abs(dV)));
    }
  }
}

TEST_P(DynamicsTrees, PowerBalance) {
  // Along q(t) with velocity v + a t: tau . v = d/dt (T + V).
  std::mt19937_64 rng(400 + GetParam().seed());
  for (int trial = 0; trial < 20; ++trial) {
    auto robot = test::randomTree(rng, dynamicsTree(GetParam(), 1 + trial % 10));
    const Model& m = robot->model();
    Data d(m);
    const VectorX q = randomConfiguration(m, rng), v = randomVector(rng, m.nv),
                  a = randomVector(rng, m.nv);
    const double power = rnea(m, d, q, v, a).dot(v);
    const double h = 1e-5;
    auto energy = [&](double t) {
      const VectorX qt = integrate(m, q, v * t + 0.5 * a * t * t);
      const VectorX vt = v + a * t;
      return kineticEnergy(m, d, qt, vt) + potentialEnergy(m, d, qt);
    };
    const double dE = (energy(h) - energy(-h)) / (2 * h);
    EXPECT_NEAR(power, dE, 1e-6 * (1.0 + std::abs(power)));
  }
}

TEST_P(DynamicsTrees, ExternalWrenchMapsThroughTransposedJacobian) {
  std::mt19937_64 rng(500 + GetParam().seed());
  for (int trial = 0; trial < 20; ++trial) {
    auto robot = test::randomTree(rng, dynamicsTree(GetParam(), 2 + trial % 10));
    const Model& m = robot->model();
    Data d(m);
    const VectorX q = randomConfiguration(m, rng), v = randomVector(rng, m.nv),
                  a = randomVector(rng, m.nv);
    const int frame = static_cast<int>(m.frames.size()) - 1;
    const Force w = Force::FromVector(Vector6(randomVector(rng, 6) * 5.0));
    forwardKinematics(m, d, q);
    ExternalForces fext(m);
    fext.addAtFrame(d, frame, w);
    const MatrixX J = computeFrameJacobian(m, d, q, frame);
    const VectorX expected = rnea(m, d, q, v, a) - J.transpose() * w.vector();
    EXPECT_LT(relErr(rnea(m, d, q, v, a, fext.bodyForces()), expected), 1e-12);
    // ABA with the same wrench inverts it.
    EXPECT_LT(relErr(aba(m, d, q, v, expected, fext.bodyForces()), a), 1e-10);
  }
}

INSTANTIATE_TEST_SUITE_P(Trees, DynamicsTrees,
                         ::testing::Values(DynamicsCase{false, false}, DynamicsCase{true, false},
                                           DynamicsCase{false, true}, DynamicsCase{true, true}),
                         [](const auto& info) {
                           return std::string(info.param.free_flyer ? "Floating" : "Fixed") +
                                  (info.param.spherical ? "Spherical" : "");
                         });

TEST(Dynamics, PendulumClosedForm) {
  // Mass m with its com at distance l on the x axis of a joint about +y (gravity
  // -z): the com is at (l cos q, 0, -l sin q), V = -m g l sin q, so
  // tau = (Iyy + m l^2) qdd - m g l cos q.
  const double mass = 2.0, l = 0.6, Iyy = 0.03, g = 9.81;
  Base base;
  RevoluteJoint r(Axis::Y, "r");
  Body bob(MassProperties{mass, Vector3(l, 0, 0), Vector3(0.02, Iyy, 0.02).asDiagonal()}, "bob");
  connect(base.frame_b, r.frame_a);
  connect(r.frame_b, bob.frame_a);
  Manipulator robot;
  connect(robot, base);
  robot.init();
  const Model& m = robot.model();
  Data d(m);
  for (double q : {-1.0, 0.0, 0.4, 2.5}) {
    const double qd = 0.7, qdd = -1.3;
    const VectorX Q = VectorX::Constant(1, q), V = VectorX::Constant(1, qd),
                  A = VectorX::Constant(1, qdd);
    const double expected = (Iyy + mass * l * l) * qdd - mass * g * l * std::cos(q);
    EXPECT_NEAR(rnea(m, d, Q, V, A)(0), expected, 1e-12);
    EXPECT_NEAR(crba(m, d, Q)(0, 0), Iyy + mass * l * l, 1e-14);
    EXPECT_NEAR(aba(m, d, Q, V, VectorX::Constant(1, expected))(0), qdd, 1e-12);
  }
}

TEST(Dynamics, BadInputsAreReported) {
  std::mt19937_64 rng(7);
  auto robot = test::randomTree(rng, {.joints = 3});
  const Model& m = robot->model();
  Data d(m);
  const VectorX q = neutralConfiguration(m), z = VectorX::Zero(m.nv);
  EXPECT_THROW(rnea(m, d, q, z, VectorX::Zero(m.nv + 1)), ArgumentError);
  EXPECT_THROW(aba(m, d, VectorX::Zero(m.nq + 2), z, z), ArgumentError);
  EXPECT_THROW(rnea(m, d, q, z, z, BodyForces(2)), ArgumentError);
  // A joint that moves no mass makes ABA singular: reported, not NaN.
  Base base;
  RevoluteJoint r(Axis::Z, "massless");
  connect(base.frame_b, r.frame_a);
  Manipulator empty;
  connect(empty, base);
  empty.init();
  Data de(empty.model());
  try {
    aba(empty.model(), de, VectorX::Zero(1), VectorX::Zero(1), VectorX::Zero(1));
    FAIL() << "expected an error";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'massless'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(forwardDynamicsCholesky(empty.model(), de, VectorX::Zero(1), VectorX::Zero(1),
                                       VectorX::Zero(1)),
               ArgumentError);
}

}  // namespace
