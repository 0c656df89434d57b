// The spherical (ball) joint as a component of a model: a rigid body on a ball
// joint against Euler's equations about the fixed point (RNEA, CRBA, ABA), its
// coordinates in q and v, and the errors that name it (non-unit quaternion,
// a DEPENDENT one with no loop, coupling, numerical IK, URDF export).
#include <gtest/gtest.h>

#include "modyn/ik/numerical_ik.hpp"
#include "modyn/modyn.hpp"
#include "support/expect_error.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

// base (rotated and offset) -> ball joint "ball" -> link "bob" with its com off
// the joint centre; optionally a free-flyer "float" and a link "trunk" first.
struct BallRobot {
  Manipulator robot{"ball_robot"};
  SphericalJoint* ball = nullptr;
  Link* bob = nullptr;
  MassProperties mass{2.5, Vector3(0.1, -0.2, 0.3), Vector3(0.02, 0.03, 0.04).asDiagonal()};
  Transform base_placement;

  explicit BallRobot(bool floating = false, JointMode mode = DRIVEN) {
    std::mt19937_64 rng(7);
    base_placement = test::randomTransform(rng);
    auto& base = robot.add<Base>("base", base_placement);
    Connector* out = &base.frame_b;
    if (floating) {
      auto& ff = robot.add<FreeFlyerJoint>("float");
      auto& trunk = robot.add<Link>(Transform::Translation(Vector3(0, 0, 0.2)),
                                    test::randomMassProperties(rng), "trunk");
      connect(*out, ff.frame_a);
      connect(ff.frame_b, trunk.frame_a);
      out = &trunk.frame_b;
    }
    ball = &robot.add<SphericalJoint>(mode, "ball");
    bob = &robot.add<Link>(Transform::Identity(), mass, "bob");
    connect(*out, ball->frame_a);
    connect(ball->frame_b, bob->frame_a);
    connect(robot, base);
  }
};

Eigen::Quaterniond quaternionOf(const VectorX& q, int at) {
  return {q(at + 3), q(at), q(at + 1), q(at + 2)};
}

}  // namespace

TEST(SphericalJoint, CoordinatesFrameAndName) {
  BallRobot b;
  b.robot.init();
  const Model& m = b.robot.model();
  const int body = m.jointId("ball");
  EXPECT_EQ(m.joint_type[body], JointType::Spherical);
  EXPECT_EQ(m.nq, 4);
  EXPECT_EQ(m.nv, 3);
  EXPECT_EQ(m.nq_joint[body], 4);
  EXPECT_EQ(m.nv_joint[body], 3);
  EXPECT_EQ(b.ball->describe(), "spherical joint 'ball'");
  const VectorX q0 = neutralConfiguration(m);
  EXPECT_EQ(q0, Eigen::Vector4d(0, 0, 0, 1));
  // The frame of the joint turns by the quaternion about the joint centre.
  Data d(m);
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const VectorX q = randomConfiguration(m, rng);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    const Transform& T = framePlacement(m, d, q, m.frameId("ball"));
    EXPECT_LT((T.R - b.base_placement.R * quaternionOf(q, 0).toRotationMatrix()).norm(), 1e-14);
    EXPECT_LT((T.p - b.base_placement.p).norm(), 1e-15);
  }
}

// About the fixed joint centre, in body axes: tau = I w' + w x (I w) - c x (m R^T g)
// with I the inertia about the centre, w the body angular velocity (v) and w' its
// rate (the acceleration a); the mass matrix is I whatever the orientation.
TEST(SphericalJoint, DynamicsAreEulersEquationsAboutTheCentre) {
  BallRobot b;
  b.robot.init();
  const Model& m = b.robot.model();
  Data d(m);
  const Vector3 c = b.mass.com;
  const Matrix3 I =
      b.mass.inertia + b.mass.mass * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorX q = randomConfiguration(m, rng);
    const Vector3 w = test::randomVector(rng, 3) * 3.0, wd = test::randomVector(rng, 3) * 3.0;
    const Matrix3 R = b.base_placement.R * quaternionOf(q, 0).toRotationMatrix();
    const Vector3 g_body = R.transpose() * m.gravity;
    const Vector3 expected = I * wd + w.cross(I * w) - c.cross(b.mass.mass * g_body);
    const VectorX tau = rnea(m, d, q, w, wd);
    EXPECT_LT((tau - expected).norm(), 1e-12 * (1.0 + expected.norm())) << trial;
    EXPECT_LT((crba(m, d, q) - I).norm(), 1e-14);
    EXPECT_LT((aba(m, d, q, w, expected) - wd).norm(), 1e-10);
    // integrate moves along the body angular velocity: the FD of the frame is w.
    const double h = 1e-6;
    const Transform Tp = framePlacement(m, d, integrate(m, q, w * h), m.frameId("bob"));
    const Transform Tm = framePlacement(m, d, integrate(m, q, -w * h), m.frameId("bob"));
    const Vector3 fd = logSO3(Tm.R.transpose() * Tp.R) / (2 * h);
    EXPECT_LT((fd - w).norm(), 1e-6);
  }
}

TEST(SphericalJoint, NonUnitQuaternionNamesTheJointAndItsEntries) {
  BallRobot b(true);
  b.robot.init();
  const Model& m = b.robot.model();
  Data d(m);
  ASSERT_EQ(m.nq, 11);
  ASSERT_EQ(m.idx_q[m.jointId("ball")], 7);
  VectorX q = neutralConfiguration(m);
  q(10) = 2.0;
  EXPECT_ERROR(forwardKinematics(m, d, q), ArgumentError,
               "spherical joint 'ball': quaternion (q[7..10]) is not of unit norm");
  EXPECT_ERROR(rnea(m, d, q, VectorX::Zero(m.nv), VectorX::Zero(m.nv)), ArgumentError,
               "spherical joint 'ball': quaternion (q[7..10])");
  q = neutralConfiguration(m);
  q(6) = 0.5;
  EXPECT_ERROR(forwardKinematics(m, d, q), ArgumentError,
               "free-flyer joint 'float': quaternion (q[3..6]) is not of unit norm");
}

// A DEPENDENT ball joint or free-flyer is handed to the loop analysis as a
// DEPENDENT revolute joint is: without a loop, it is reported as on none.
TEST(SphericalJoint, DependentModeReachesTheLoopAnalysis) {
  {
    BallRobot b(false, DEPENDENT);
    EXPECT_EQ(b.ball->mode(), DEPENDENT);
    test::expectInitError(b.robot, "joint 'ball' is DEPENDENT but lies on no loop");
  }
  {
    Manipulator robot;
    auto& base = robot.add<Base>("base");
    auto& ff = robot.add<FreeFlyerJoint>(DEPENDENT, "float");
    auto& trunk =
        robot.add<Link>(Transform::Identity(),
                        MassProperties{1.0, Vector3::Zero(), Matrix3::Identity() * 1e-2}, "trunk");
    connect(base.frame_b, ff.frame_a);
    connect(ff.frame_b, trunk.frame_a);
    connect(robot, base);
    EXPECT_EQ(ff.mode(), DEPENDENT);
    test::expectInitError(robot, "joint 'float' is DEPENDENT but lies on no loop");
  }
  // The name-only constructors stay: a driven joint.
  EXPECT_EQ(FreeFlyerJoint("f").mode(), DRIVEN);
  EXPECT_EQ(FreeFlyerJoint().mode(), DRIVEN);
  EXPECT_EQ(SphericalJoint("s").mode(), DRIVEN);
  EXPECT_EQ(SphericalJoint("s").name(), "s");
}

// Couplings, IK and URDF take one-coordinate joints; each says so by name.
TEST(SphericalJoint, OneCoordinateFeaturesRefuseIt) {
  {
    BallRobot b;
    auto& r = b.robot.add<RevoluteJoint>(Axis::Z, DRIVEN, "r");
    auto& tip = b.robot.add<Link>(
        Transform::Identity(), MassProperties{1.0, Vector3(0.1, 0, 0), Matrix3::Identity() * 1e-2},
        "tip");
    connect(b.bob->frame_b, r.frame_a);
    connect(r.frame_b, tip.frame_a);
    b.robot.options().mimics.push_back({"r", "ball", 1.0, 0.0});
    test::expectInitError(b.robot, "joint 'ball' is a spherical joint; only one-coordinate joints");
  }
  BallRobot b;
  b.robot.init();
  const Model& m = b.robot.model();
  EXPECT_ERROR(NumericalIk(m, "bob"), ArgumentError,
               "joint 'ball' on the path to frame 'bob' is a spherical joint; only one-coordinate "
               "joints are supported");
  EXPECT_ERROR(toUrdf(m), Error,
               "joint 'ball' is a spherical joint, which URDF cannot express (URDF has no "
               "spherical joint)");
  // No axis to calibrate; the placement parameters move the body as for any joint.
  Data d(m);
  const VectorX q = neutralConfiguration(m);
  forwardKinematics(m, d, q);
  const int body = m.jointId("ball"), frame = m.frameId("bob");
  EXPECT_TRUE(frameParameterJacobian(m, d, q, frame, body, KinematicParameter::Axis).isZero(0.0));
  EXPECT_FALSE(
      frameParameterJacobian(m, d, q, frame, body, KinematicParameter::Translation).isZero(0.0));
}
