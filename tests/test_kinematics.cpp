// Kinematics on random trees of random joints, against independent oracles:
// central finite differences of poses, J*qdot, and finite differences of velocities.
#include <gtest/gtest.h>

#include "modyn/modyn.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

// Twist of frame moving from T0 to T1 in time h, world-aligned at the origin.
Vector6 worldAlignedRate(const Transform& T0, const Transform& T1, double h) {
  Vector6 r;
  r.head<3>() = (T1.p - T0.p) / h;
  r.tail<3>() = logSO3(T1.R * T0.R.transpose()) / h;
  return r;
}

struct Case {
  bool free_flyer;
  bool general_axes;
  bool spherical = false;
};

class RandomTrees : public ::testing::TestWithParam<Case> {};

TEST_P(RandomTrees, JacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(11 + GetParam().free_flyer);
  for (int trial = 0; trial < 20; ++trial) {
    auto robot = test::randomTree(rng, {.joints = 3 + trial % 8,
                                        .free_flyer = GetParam().free_flyer,
                                        .general_axes = GetParam().general_axes,
                                        .spherical = GetParam().spherical});
    const Model& m = robot->model();
    Data d(m), d2(m);
    const VectorX q = randomConfiguration(m, rng);
    const double h = 1e-6;
    for (size_t f = 0; f < m.frames.size(); ++f) {
      const int fid = static_cast<int>(f);
      const Matrix6X J = computeFrameJacobian(m, d, q, fid);
      const Transform T = d.oMf[fid];
      MatrixX Jfd(6, m.nv);
      for (int k = 0; k < m.nv; ++k) {
        VectorX dv = VectorX::Zero(m.nv);
        dv(k) = h;
        const Transform Tp = framePlacement(m, d2, integrate(m, q, dv), fid);
        const Transform Tm = framePlacement(m, d2, integrate(m, q, -dv), fid);
        Jfd.col(k) = worldAlignedRate(Tm, Tp, 2 * h);
      }
      EXPECT_LT(test::maxAbsDiff(J, Jfd), 1e-7) << "frame " << m.frames[f].name;
      // Local and World variants are the same motion expressed differently.
      const Matrix6X Jl = frameJacobian(m, d, fid, ReferenceFrame::Local);
      const Matrix6X Jw = frameJacobian(m, d, fid, ReferenceFrame::World);
      for (int k = 0; k < m.nv; ++k) {
        const Motion wa = Motion::FromVector(J.col(k));
        EXPECT_LT(
            (Motion(T.R.transpose() * wa.v, T.R.transpose() * wa.w).vector() - Jl.col(k)).norm(),
            1e-12);
        EXPECT_LT((Motion(wa.v + T.p.cross(wa.w), wa.w).vector() - Jw.col(k)).norm(), 1e-12);
      }
    }
  }
}

TEST_P(RandomTrees, PartialAndFullKinematicsAgree) {
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    auto robot = test::randomTree(rng, {.joints = 2 + trial,
                                        .free_flyer = GetParam().free_flyer,
                                        .general_axes = GetParam().general_axes,
                                        .spherical = GetParam().spherical});
    const Model& m = robot->model();
    Data full(m), part(m);
    const VectorX q = randomConfiguration(m, rng);
    forwardKinematics(m, full, q);
    updateFramePlacements(m, full);
    for (size_t f = 0; f < m.frames.size(); ++f)
      EXPECT_TRUE(framePlacement(m, part, q, static_cast<int>(f)).isApprox(full.oMf[f], 1e-13));
  }
}

TEST_P(RandomTrees, VelocityIsJacobianTimesQdot) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    auto robot = test::randomTree(rng, {.joints = 2 + trial,
                                        .free_flyer = GetParam().free_flyer,
                                        .general_axes = GetParam().general_axes,
                                        .spherical = GetParam().spherical});
    const Model& m = robot->model();
    Data d(m);
    const VectorX q = randomConfiguration(m, rng);
    const VectorX v = VectorX::NullaryExpr(m.nv, [&] { return u(rng); });
    forwardKinematics(m, d, q, v);
    for (size_t f = 0; f < m.frames.size(); ++f) {
      const int fid = static_cast<int>(f);
      for (ReferenceFrame rf :
           {ReferenceFrame::WorldAligned, ReferenceFrame::Local, ReferenceFrame::World}) {
        const Vector6 Jv = frameJacobian(m, d, fid, rf) * v;
        EXPECT_LT((frameVelocity(m, d, fid, rf).vector() - Jv).norm(), 1e-12);
      }
    }
  }
}

TEST_P(RandomTrees, AccelerationMatchesFiniteDifferenceOfVelocity) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    auto robot = test::randomTree(rng, {.joints = 2 + trial,
                                        .free_flyer = GetParam().free_flyer,
                                        .general_axes = GetParam().general_axes,
                                        .spherical = GetParam().spherical});
    const Model& m = robot->model();
    Data d(m), dp(m), dm(m), dj(m);
    const VectorX q = randomConfiguration(m, rng);
    const VectorX v = VectorX::NullaryExpr(m.nv, [&] { return u(rng); });
    const VectorX a = VectorX::NullaryExpr(m.nv, [&] { return u(rng); });
    const double h = 1e-6;
    // Move along q(t) with qdot = v + a t (in the tangent space, for a free-flyer
    // its body twist), so velocities at t = +-h differ by the acceleration.
    forwardKinematics(m, d, q, v, a);
    forwardKinematics(m, dp, integrate(m, q, v * h + 0.5 * a * h * h), v + a * h);
    forwardKinematics(m, dm, integrate(m, q, -v * h + 0.5 * a * h * h), v - a * h);
    for (size_t f = 0; f < m.frames.size(); ++f) {
      const int fid = static_cast<int>(f);
      const Motion vp = frameVelocity(m, dp, fid), vm = frameVelocity(m, dm, fid);
      const Vector6 fd = (vp.vector() - vm.vector()) / (2 * h);
      const Motion acc = frameClassicalAcceleration(m, d, fid);
      EXPECT_LT((acc.vector() - fd).norm(), 2e-6 * (1.0 + fd.norm())) << m.frames[f].name;
      // Classical acceleration = J a + bias.
      const Vector6 Ja = computeFrameJacobian(m, dj, q, fid) * a;
      const Motion bias = frameAccelerationBias(m, dj, q, v, fid);
      EXPECT_LT((acc.vector() - Ja - bias.vector()).norm(), 1e-11);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Trees, RandomTrees,
                         ::testing::Values(Case{false, false}, Case{false, true}, Case{true, true},
                                           Case{false, true, true}, Case{true, true, true}),
                         [](const auto& info) {
                           return std::string(info.param.free_flyer ? "Floating" : "Fixed") +
                                  (info.param.general_axes ? "GeneralAxes" : "AlignedAxes") +
                                  (info.param.spherical ? "Spherical" : "");
                         });

TEST(Kinematics, TwoLinkPlanarArmClosedForm) {
  Base base;
  RevoluteJoint r1(Axis::Z, "r1");
  Link l1(Transform::Translation(Vector3(0.7, 0, 0)), {}, "l1");
  RevoluteJoint r2(Axis::Z, "r2");
  Link l2(Transform::Translation(Vector3(0.4, 0, 0)), {}, "tool");
  connect(base.frame_b, r1.frame_a);
  connect(r1.frame_b, l1.frame_a);
  connect(l1.frame_b, r2.frame_a);
  connect(r2.frame_b, l2.frame_a);
  Manipulator robot;
  connect(robot, base);
  robot.init();
  const Model& m = robot.model();
  Data d(m);
  const double q1 = 0.3, q2 = -1.1;
  const Transform& T = framePlacement(m, d, Eigen::Vector2d(q1, q2), m.frameId("tool"));
  EXPECT_NEAR(T.p.x(), 0.7 * std::cos(q1) + 0.4 * std::cos(q1 + q2), 1e-15);
  EXPECT_NEAR(T.p.y(), 0.7 * std::sin(q1) + 0.4 * std::sin(q1 + q2), 1e-15);
  const Matrix6X& J = frameJacobian(m, d, m.frameId("tool"));
  EXPECT_NEAR(J(0, 0), -0.7 * std::sin(q1) - 0.4 * std::sin(q1 + q2), 1e-15);
  EXPECT_NEAR(J(1, 1), 0.4 * std::cos(q1 + q2), 1e-15);
  EXPECT_EQ(J(5, 0), 1.0);
}

}  // namespace
