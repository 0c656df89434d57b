// The algorithms refuse what would read or write out of bounds or return NaN:
// a Data of another model (or of the model before a re-initialisation), frame
// indices out of range, NaN and infinity in the inputs. And a Data is small
// until an algorithm needs its large workspaces.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "modyn/algorithms/dynamics.hpp"
#include "modyn/algorithms/jacobian.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/algorithms/regressor.hpp"
#include "modyn/manipulator.hpp"
#include "support/expect_error.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

// A planar chain of n revolute joints about y, each followed by a link of
// length L along x carrying a point mass m at its end.
struct Chain {
  Base base;
  std::vector<std::unique_ptr<RevoluteJoint>> joints;
  std::vector<std::unique_ptr<Link>> links;
  Manipulator robot{"chain"};
  Chain(int n, double L, double m) {
    Connector* tip = &base.frame_b;
    const MassProperties mp{m, Vector3(L, 0, 0), Matrix3::Identity() * 1e-9};
    for (int k = 0; k < n; ++k) {
      const std::string index = std::to_string(k);
      joints.push_back(std::make_unique<RevoluteJoint>(Axis::Y, std::string("j").append(index)));
      links.push_back(std::make_unique<Link>(Transform::Translation(Vector3(L, 0, 0)), mp,
                                             std::string("l").append(index)));
      connect(*tip, joints.back()->frame_a);
      connect(joints.back()->frame_b, links.back()->frame_a);
      tip = &links.back()->frame_b;
    }
    connect(robot, base);
    robot.init();
  }
};

}  // namespace

TEST(DataChecks, DataOfAnotherModelIsRefused) {
  std::mt19937_64 rng(1);
  auto small = test::randomTree(rng, {.joints = 2});
  auto large = test::randomTree(rng, {.joints = 9});
  const Model& ms = small->model();
  const Model& ml = large->model();
  Data ds(ms);
  const VectorX q = neutralConfiguration(ml), v = VectorX::Zero(ml.nv);
  EXPECT_ERROR(rnea(ml, ds, q, v, v), ArgumentError, "made for another model");
  EXPECT_ERROR(crba(ml, ds, q), ArgumentError, "Data(model)");
  EXPECT_ERROR(aba(ml, ds, q, v, v), ArgumentError, "another model");
  EXPECT_ERROR(forwardKinematics(ml, ds, q), ArgumentError, "another model");
  EXPECT_ERROR(computeFrameJacobian(ml, ds, q, 0), ArgumentError, "another model");
  EXPECT_ERROR(jointTorqueRegressor(ml, ds, q, v, v), ArgumentError, "another model");
  // A copy of a model is the same model: its Data works with both.
  const Model copy = ml;
  Data dl(ml);
  EXPECT_NO_THROW(rnea(copy, dl, q, v, v));
}

TEST(DataChecks, DataKeptAcrossReinitialisationIsRefused) {
  Base base;
  RevoluteJoint r1(Axis::Z, "r1"), r2(Axis::Z, "r2");
  Link l1(Transform::Translation({0.5, 0, 0}), 1.0, Vector3(0.25, 0, 0), Matrix3::Identity() * 0.01,
          "l1");
  Link l2(Transform::Translation({0.5, 0, 0}), 1.0, Vector3(0.25, 0, 0), Matrix3::Identity() * 0.01,
          "l2");
  connect(base.frame_b, r1.frame_a);
  connect(r1.frame_b, l1.frame_a);
  Manipulator robot;
  connect(robot, base);
  robot.init();
  Data kept(robot.model());
  EXPECT_EQ(kept.tau.size(), 1);
  // Reconfigure: a second joint, then init() again.
  connect(l1.frame_b, r2.frame_a);
  connect(r2.frame_b, l2.frame_a);
  robot.init();
  const Model& m = robot.model();
  ASSERT_EQ(m.nv, 2);
  const VectorX z = VectorX::Zero(2);
  EXPECT_ERROR(rnea(m, kept, z, z, z), ArgumentError, "before it was re-initialised");
  // The robot's own Data follows the new model.
  EXPECT_EQ(rnea(m, robot.data(), z, z, z).size(), 2);
}

TEST(DataChecks, FrameIndexOutOfRangeIsRefused) {
  std::mt19937_64 rng(2);
  auto robot = test::randomTree(rng, {.joints = 4});
  const Model& m = robot->model();
  Data d(m);
  const VectorX q = neutralConfiguration(m);
  const int n = static_cast<int>(m.frames.size());
  for (int bad : {-1, n, 100000}) {
    EXPECT_ERROR(computeFrameJacobian(m, d, q, bad), ArgumentError,
                 "frame index " + std::to_string(bad));
    EXPECT_ERROR(framePlacement(m, d, q, bad), ArgumentError, "is out of range");
    EXPECT_ERROR(updateFramePlacement(m, d, bad), ArgumentError,
                 "frames 0.." + std::to_string(n - 1));
    EXPECT_ERROR(frameJacobian(m, d, bad), ArgumentError, "out of range");
    EXPECT_ERROR(frameVelocity(m, d, bad), ArgumentError, "out of range");
    EXPECT_ERROR(frameAcceleration(m, d, bad), ArgumentError, "out of range");
  }
  EXPECT_NO_THROW(computeFrameJacobian(m, d, q, n - 1));
}

TEST(DataChecks, NonFiniteInputsAreRefused) {
  std::mt19937_64 rng(3);
  auto robot = test::randomTree(rng, {.joints = 5});
  const Model& m = robot->model();
  Data d(m);
  const VectorX q = neutralConfiguration(m), z = VectorX::Zero(m.nv);
  VectorX qn = q;
  qn(2) = std::numeric_limits<double>::quiet_NaN();
  VectorX vi = z;
  vi(1) = std::numeric_limits<double>::infinity();
  EXPECT_ERROR(forwardKinematics(m, d, qn), ArgumentError, "q[2] is nan");
  EXPECT_ERROR(rnea(m, d, q, vi, z), ArgumentError, "v[1] is inf");
  EXPECT_ERROR(rnea(m, d, q, z, vi), ArgumentError, "a[1] is inf");
  EXPECT_ERROR(aba(m, d, q, z, vi), ArgumentError, "tau[1] is inf");
  EXPECT_ERROR(crba(m, d, qn), ArgumentError, "q[2]");
  EXPECT_ERROR(computeFrameJacobian(m, d, qn, 0), ArgumentError, "q[2]");
  EXPECT_ERROR(kineticEnergy(m, d, q, vi), ArgumentError, "v[1]");
}

TEST(DataChecks, FramePoseBeforeInitIsAnError) {
  Manipulator robot("unready");
  EXPECT_ERROR(robot.framePose("tool"), ModelError, "call init() first");
}

TEST(DataChecks, LargeWorkspacesAreSizedByTheirFirstUse) {
  std::mt19937_64 rng(4);
  auto robot = test::randomTree(rng, {.joints = 6});
  const Model& m = robot->model();
  Data d(m);
  EXPECT_EQ(d.M.size(), 0);
  EXPECT_EQ(d.Y.size(), 0);
  const VectorX q = randomConfiguration(m, rng), v = test::randomVector(rng, m.nv);
  crba(m, d, q);
  EXPECT_EQ(d.M.rows(), m.nv);
  EXPECT_EQ(d.M.cols(), m.nv);
  EXPECT_EQ(d.Y.size(), 0);
  jointTorqueRegressor(m, d, q, v, v);
  EXPECT_EQ(d.Y.rows(), m.nv);
  EXPECT_EQ(d.Y.cols(), 10 * (m.nbodies - 1));
  // The lazily sized results are the same as a Data that computed them before.
  Data fresh(m);
  EXPECT_EQ(crba(m, fresh, q), d.M);
}

// A 10,000-joint chain compiles, gets a Data without its O(n^2) workspaces,
// and evaluates: the gravity torques of the horizontal chain have the closed
// form tau_k = -m g L (n - k)(n - k + 1) / 2 (joint k of 0..n-1 about +y, mass
// j at x = (j + 1) L: the weight at lever arm x turns the chain about +y by
// +x m g, and the joint must hold it with the opposite torque).
TEST(DataChecks, TenThousandJointChainEvaluates) {
  const int n = 10000;
  const double L = 1e-3, mass = 1e-3, g = 9.81;
  Chain chain(n, L, mass);
  const Model& m = chain.robot.model();
  ASSERT_EQ(m.nv, n);
  Data d(m);
  EXPECT_EQ(d.M.size(), 0);
  EXPECT_EQ(d.Y.size(), 0);
  const VectorX q = VectorX::Zero(n);
  const VectorX& tau = computeGeneralizedGravity(m, d, q);
  double worst = 0.0;
  for (int k = 0; k < n; ++k) {
    const double r = n - k;
    const double expected = -mass * g * L * r * (r + 1.0) / 2.0;
    worst = std::max(worst, std::abs(tau(k) - expected) / std::abs(expected));
  }
  EXPECT_LT(worst, 1e-9);
  forwardKinematics(m, d, q);
  // Joint k (body k + 1) sits at x = k L.
  EXPECT_NEAR(d.oMi[m.nbodies - 1].p.x(), (n - 1) * L, 1e-9);
  EXPECT_NEAR(framePlacement(m, d, q, m.frameId("l9999")).p.x(), n * L, 1e-9);
}
