// Closed loops through connecting rods, solved analytically for one dependent
// joint per loop. Checked against
//  - a planar four-bar linkage: the rocker angle from the intersection of two
//    circles, its rate ratio from the vector loop, and the Lagrangian of the
//    one-coordinate system (massless coupler);
//  - a slider-crank: the slider position in closed form and its Lagrangian;
//  - finite differences of forward kinematics (Jacobians, accelerations), the
//    power balance tau . qdot = d/dt (T + V) along trajectories, ABA inverting
//    RNEA and energy-conserving passive simulation;
//  - every error of the loop analysis and of the closure, by message.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/expect_error.hpp"
#include "support/test_models.hpp"

using namespace modyn;
using modyn::test::expectInitError;

namespace {

constexpr double kG = 9.81;

using test::vec1;
Matrix3 rotZ(double a) {
  return Eigen::AngleAxisd(a, Vector3::UnitZ()).toRotationMatrix();
}
double wrap(double x) {
  return std::remainder(x, 2.0 * M_PI);
}
Vector3 perp(double x) {
  return {-std::sin(x), std::cos(x), 0.0};
}
Vector3 dir(double x) {
  return {std::cos(x), std::sin(x), 0.0};
}

struct FourBarVariant {
  JointMode crank = DRIVEN, rocker = DEPENDENT;
  bool rod_ends_on_crank = false;
  std::function<void(Manipulator&, Base&)> extra = nullptr;
};

// Four-bar in the vertical x-y plane (gravity -y): ground pivots O2 = 0 and
// O4 = (d, 0); crank a at absolute angle t2 + alpha0, rocker c at t4 + phi0; a
// massless coupler (the connecting rod) between their tips, its length taken
// from the zero configuration.
struct FourBar {
  double a = 0.2, c = 0.4, d = 0.5, alpha0 = 1.0, phi0 = 1.8;
  double m2 = 1.5, Izz2 = 0.004, m4 = 2.5, Izz4 = 0.03;
  double mc = 0.0;  // coupler (rod) mass: a uniform slender rod

  Vector3 A(double t2) const { return a * dir(t2 + alpha0); }
  Vector3 O4() const { return {d, 0.0, 0.0}; }
  double b() const { return (A(0.0) - O4() - c * dir(phi0)).norm(); }
  // Rocker angle: B on the circle |B - O4| = c and on |B - A| = b, on the side
  // (sign of the cross product) it starts on at t2 = 0.
  double t4(double t2) const {
    const auto solve = [&](double t, double side) -> Vector3 {
      const Vector3 e = A(t) - O4();
      const double D = e.norm(), l = (c * c - b() * b() + D * D) / (2.0 * D),
                   h = std::sqrt(c * c - l * l);
      const Vector3 u = e / D, n(-u.y(), u.x(), 0.0);
      return O4() + l * u + side * h * n;
    };
    const Vector3 B0 = O4() + c * dir(phi0);
    const double side = (solve(0.0, 1.0) - B0).norm() < (solve(0.0, -1.0) - B0).norm() ? 1.0 : -1.0;
    const Vector3 B = solve(t2, side) - O4();
    return wrap(std::atan2(B.y(), B.x()) - phi0);
  }
  // d t4 / d t2 from (A - B) . (dA - dB) = 0.
  double ratio(double t2) const {
    const double t = t4(t2);
    const Vector3 e = A(t2) - O4() - c * dir(t + phi0);
    return e.dot(a * perp(t2 + alpha0)) / e.dot(c * perp(t + phi0));
  }
  double dratio(double t2) const { return (ratio(t2 + 1e-5) - ratio(t2 - 1e-5)) / 2e-5; }
  double I2() const { return Izz2 + m2 * a * a / 4.0; }
  double I4() const { return Izz4 + m4 * c * c / 4.0; }
  // T = M qd^2 / 2 with the coupler's m/6 (|dA|^2 + |dB|^2 + dA . dB), dA = a perp(.) qd,
  // dB = c perp(.) g qd.
  double M(double t2) const {
    const double g = ratio(t2), t = t4(t2);
    return I2() + I4() * g * g +
           mc / 3.0 * (a * a + c * c * g * g + a * c * g * std::cos(t + phi0 - t2 - alpha0));
  }
  double V(double t2) const {
    const double yA = a * std::sin(t2 + alpha0), yB = c * std::sin(t4(t2) + phi0);
    return kG * (m2 * yA / 2.0 + m4 * yB / 2.0 + mc * (yA + yB) / 2.0);
  }
  double tau(double t2, double qd, double qdd) const {
    const double g = ratio(t2);
    const double dyA = a * std::cos(t2 + alpha0), dyB = c * std::cos(t4(t2) + phi0) * g;
    const double dV = kG * (m2 * dyA / 2.0 + m4 * dyB / 2.0 + mc * (dyA + dyB) / 2.0);
    const double dM = (M(t2 + 1e-5) - M(t2 - 1e-5)) / 2e-5;
    return M(t2) * qdd + 0.5 * dM * qd * qd + dV;
  }

  std::unique_ptr<Manipulator> build(const FourBarVariant& variant = {}) const {
    auto robot = std::make_unique<Manipulator>("four_bar");
    auto& base = robot->add<Base>("ground");
    auto& crank_mount = robot->add<FixedJoint>(Transform::Rotation(rotZ(alpha0)));
    auto& crank_joint = robot->add<RevoluteJoint>(Axis::Z, variant.crank, "crank_joint");
    auto& crank = robot->add<Link>(
        Transform::Translation({a, 0, 0}),
        MassProperties{m2, Vector3(a / 2, 0, 0), Vector3(Izz2, Izz2, Izz2).asDiagonal()}, "crank");
    auto& rocker_mount = robot->add<FixedJoint>(Transform(rotZ(phi0), Vector3(d, 0, 0)));
    auto& rocker_joint = robot->add<RevoluteJoint>(Axis::Z, variant.rocker, "rocker_joint");
    auto& rocker = robot->add<Link>(
        Transform::Translation({c, 0, 0}),
        MassProperties{m4, Vector3(c / 2, 0, 0), Vector3(Izz4, Izz4, Izz4).asDiagonal()}, "rocker");
    auto& coupler = robot->add<ConnectingRod>(0.0, mc, "coupler");
    connect(base.frame_b, crank_mount.frame_a);
    connect(crank_mount.frame_b, crank_joint.frame_a);
    connect(crank_joint.frame_b, crank.frame_a);
    connect(base.frame_b, rocker_mount.frame_a);
    connect(rocker_mount.frame_b, rocker_joint.frame_a);
    connect(rocker_joint.frame_b, rocker.frame_a);
    connect(crank.frame_b, coupler.frame_a1);
    connect(variant.rod_ends_on_crank ? crank.frame_b : rocker.frame_b, coupler.frame_a2);
    if (variant.extra) variant.extra(*robot, base);
    connect(*robot, base);
    robot->options().gravity = Vector3(0, -kG, 0);
    return robot;
  }
};

double rockerAngle(const Model& m, Data& d, double t2) {
  forwardKinematics(m, d, vec1(t2));
  const Matrix3 R = d.oMi[m.jointId("rocker_joint")].R;
  return wrap(std::atan2(R(1, 0), R(0, 0)) - FourBar().phi0);
}

TEST(ClosedLoops, FourBarCompilesToOneCoordinate) {
  const FourBar fb;
  auto robot = fb.build();
  robot->init();
  const Model& m = robot->model();
  EXPECT_EQ(m.nq, 1);
  EXPECT_EQ(m.nq_tree, 2);
  EXPECT_EQ(m.jointNamesInOrder(), std::vector<std::string>{"crank_joint"});
  ASSERT_EQ(m.loops.size(), 1u);
  EXPECT_EQ(m.loops[0].rod, "coupler");
  EXPECT_EQ(m.joint_names[m.loops[0].joint], "rocker_joint");
  EXPECT_NEAR(m.loops[0].length, fb.b(), 1e-15);  // taken from the zero configuration
  EXPECT_TRUE(m.isDependent(m.jointId("rocker_joint")));
}

TEST(ClosedLoops, FourBarRockerAngleMatchesTheCircleIntersection) {
  const FourBar fb;
  auto robot = fb.build();
  robot->init();
  const Model& m = robot->model();
  Data d(m);
  const int tip = m.frameId("rocker"), crank_tip = m.frameId("crank");
  double worst = 0.0, worst_residual = 0.0;
  for (int k = 0; k <= 200; ++k) {
    const double t2 = -0.5 + 1.0 * k / 200.0;
    worst = std::max(worst, std::abs(wrap(rockerAngle(m, d, t2) - fb.t4(t2))));
    updateFramePlacements(m, d);
    worst_residual =
        std::max(worst_residual, std::abs((d.oMf[tip].p - d.oMf[crank_tip].p).norm() - fb.b()));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_residual, 1e-12);
}

TEST(ClosedLoops, FourBarJacobianAndAccelerationMatchFiniteDifferences) {
  const FourBar fb;
  auto robot = fb.build();
  robot->init();
  const Model& m = robot->model();
  Data d(m);
  const int tip = m.frameId("rocker");
  for (double t2 : {-0.45, -0.1, 0.2, 0.48}) {
    const double h = 1e-6;
    const Vector3 pp = framePlacement(m, d, vec1(t2 + h), tip).p;
    const Vector3 pm = framePlacement(m, d, vec1(t2 - h), tip).p;
    const Vector3 dp = (pp - pm) / (2 * h);
    const Matrix6X& J = computeFrameJacobian(m, d, vec1(t2), tip);
    ASSERT_EQ(J.cols(), 1);
    EXPECT_LT((J.col(0).head<3>() - dp).norm(), 1e-8);
    EXPECT_NEAR(J(5, 0), fb.ratio(t2), 1e-12);  // rocker angular rate per crank rate
    // Classical acceleration: finite difference of the frame velocity along
    // q(t) = t2 + v t + a t^2 / 2.
    const double v = 0.9, a = -1.7, dt = 1e-5;
    const auto velocityAt = [&](double t) {
      forwardKinematics(m, d, vec1(t2 + v * t + 0.5 * a * t * t), vec1(v + a * t));
      return frameVelocity(m, d, tip).vector();
    };
    const Vector6 acc_fd = (velocityAt(dt) - velocityAt(-dt)) / (2 * dt);
    forwardKinematics(m, d, vec1(t2), vec1(v), vec1(a));
    const Motion acc = frameClassicalAcceleration(m, d, tip);
    EXPECT_LT((acc.v - acc_fd.head<3>()).norm(), 1e-7);
    EXPECT_LT((acc.w - acc_fd.tail<3>()).norm(), 1e-7);
    // The bias is the acceleration at zero crank acceleration.
    forwardKinematics(m, d, vec1(t2), vec1(v), vec1(0.0));
    const Motion bias = frameClassicalAcceleration(m, d, tip);
    EXPECT_LT((frameAccelerationBias(m, d, vec1(t2), vec1(v), tip).vector() - bias.vector()).norm(),
              1e-14);
  }
}

class FourBarDynamics : public ::testing::TestWithParam<double> {};

TEST_P(FourBarDynamics, MatchTheLagrangian) {
  FourBar fb;
  fb.mc = GetParam();
  auto robot = fb.build();
  robot->init();
  const Model& m = robot->model();
  Data d(m);
  for (double t2 : {-0.5, -0.2, 0.0, 0.3, 0.5}) {
    // At rest the Lagrangian is exact in closed form (no derivative of the ratio).
    const double tau0 = fb.tau(t2, 0.0, 1.3);
    EXPECT_NEAR(rnea(m, d, vec1(t2), vec1(0.0), vec1(1.3))(0), tau0, 1e-12 * (1 + std::abs(tau0)));
    EXPECT_NEAR(crba(m, d, vec1(t2))(0, 0), fb.M(t2), 1e-13);
    EXPECT_NEAR(computeGeneralizedGravity(m, d, vec1(t2))(0), fb.tau(t2, 0.0, 0.0), 1e-12);
    EXPECT_NEAR(potentialEnergy(m, d, vec1(t2)), fb.V(t2), 1e-12);
    EXPECT_NEAR(kineticEnergy(m, d, vec1(t2), vec1(0.7)), 0.5 * fb.M(t2) * 0.49, 1e-13);
    // With velocity, M' comes from a central difference of the closed-form ratio.
    const double tau = fb.tau(t2, 1.1, -0.6);
    EXPECT_NEAR(rnea(m, d, vec1(t2), vec1(1.1), vec1(-0.6))(0), tau, 1e-8 * (1 + std::abs(tau)));
    // Forward dynamics inverts it (ABA's Cholesky route and the explicit one).
    EXPECT_NEAR(aba(m, d, vec1(t2), vec1(1.1), vec1(tau))(0), -0.6, 1e-7);
    const double tau_m = rnea(m, d, vec1(t2), vec1(1.1), vec1(-0.6))(0);
    EXPECT_NEAR(aba(m, d, vec1(t2), vec1(1.1), vec1(tau_m))(0), -0.6, 1e-12);
    EXPECT_NEAR(forwardDynamicsCholesky(m, d, vec1(t2), vec1(1.1), vec1(tau_m))(0), -0.6, 1e-12);
    // The torque regressor over the independent coordinate: tau = Y pi (massless
    // coupler); with a massive one the rod's middle is no body's parameter.
    if (fb.mc == 0.0) {
      const MatrixX& Y = jointTorqueRegressor(m, d, vec1(t2), vec1(1.1), vec1(-0.6));
      EXPECT_NEAR((Y * inertialParameters(m))(0), tau_m, 1e-10 * (1 + std::abs(tau_m)));
    } else {
      EXPECT_THROW(jointTorqueRegressor(m, d, vec1(t2), vec1(1.1), vec1(-0.6)), ArgumentError);
    }
  }
}

TEST_P(FourBarDynamics, PowerBalanceAndPassiveSimulation) {
  FourBar fb;
  fb.mc = GetParam();
  auto robot = fb.build();
  robot->init();
  const Model& m = robot->model();
  Data d(m);
  // q(t) = 0.3 sin(2 t) + 0.1: tau . qdot = d/dt (T + V).
  const auto q = [](double t) { return 0.3 * std::sin(2 * t) + 0.1; };
  const auto qd = [](double t) { return 0.6 * std::cos(2 * t); };
  const auto qdd = [](double t) { return -1.2 * std::sin(2 * t); };
  const auto energy = [&](double t) {
    return kineticEnergy(m, d, vec1(q(t)), vec1(qd(t))) + potentialEnergy(m, d, vec1(q(t)));
  };
  for (double t : {0.1, 0.7, 1.3, 2.2}) {
    const double h = 1e-5;
    const double dE = (energy(t + h) - energy(t - h)) / (2 * h);
    const double power = rnea(m, d, vec1(q(t)), vec1(qd(t)), vec1(qdd(t)))(0) * qd(t);
    EXPECT_NEAR(power, dE, 1e-7 * (1 + std::abs(dE)));
  }
  // Released from the zero configuration, it swings and keeps its energy.
  Simulator sim(m, Integrator::RK4, 5e-4);
  sim.setState(vec1(0.0), vec1(0.0));
  const double e0 = kineticEnergy(m, d, sim.q(), sim.v()) + potentialEnergy(m, d, sim.q());
  double lo = 0.0, hi = 0.0;
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    lo = std::min(lo, sim.q()(0));
    hi = std::max(hi, sim.q()(0));
  }
  const double e1 = kineticEnergy(m, d, sim.q(), sim.v()) + potentialEnergy(m, d, sim.q());
  EXPECT_GT(hi - lo, 0.1);
  EXPECT_NEAR(e1, e0, 1e-8 * (1 + std::abs(e0)));
}

// A massless coupler, and one of 1.2 kg (a uniform slender rod).
INSTANTIATE_TEST_SUITE_P(CouplerMass, FourBarDynamics, ::testing::Values(0.0, 1.2),
                         [](const auto& info) {
                           return info.param > 0 ? std::string("Massive") : std::string("Massless");
                         });

// Slider-crank: crank r from the origin at absolute angle t + alpha0; the slider
// moves along x at height e, its pin at x0 + s; connecting rod from the zero
// configuration.
struct SliderCrank {
  double r = 0.12, e = 0.03, x0 = 0.45, alpha0 = 0.8;
  double m1 = 0.8, Izz1 = 0.002, ms = 1.7;
  double l() const { return (r * dir(alpha0) - Vector3(x0, e, 0)).norm(); }
  double s(double t) const {
    const double f = t + alpha0, y = r * std::sin(f) - e;
    return r * std::cos(f) + std::sqrt(l() * l() - y * y) - x0;
  }
  double ds(double t) const {
    const double f = t + alpha0, y = r * std::sin(f) - e;
    return -r * std::sin(f) - y * r * std::cos(f) / std::sqrt(l() * l() - y * y);
  }
  double dds(double t) const { return (ds(t + 1e-5) - ds(t - 1e-5)) / 2e-5; }
  double I1() const { return Izz1 + m1 * r * r / 4.0; }
  double tau(double t, double qd, double qdd) const {
    return (I1() + ms * ds(t) * ds(t)) * qdd + ms * ds(t) * dds(t) * qd * qd +
           kG * m1 * r / 2.0 * std::cos(t + alpha0);
  }
  std::unique_ptr<Manipulator> build() const {
    auto robot = std::make_unique<Manipulator>("slider_crank");
    auto& base = robot->add<Base>("ground");
    auto& mount = robot->add<FixedJoint>(Transform::Rotation(rotZ(alpha0)));
    auto& crank_joint = robot->add<RevoluteJoint>(Axis::Z, DRIVEN, "crank_joint");
    auto& crank = robot->add<Link>(
        Transform::Translation({r, 0, 0}),
        MassProperties{m1, Vector3(r / 2, 0, 0), Vector3(Izz1, Izz1, Izz1).asDiagonal()}, "crank");
    auto& guide = robot->add<FixedJoint>(Transform::Translation({x0, e, 0}));
    auto& slide = robot->add<PrismaticJoint>(Axis::X, DEPENDENT, "slide");
    auto& slider = robot->add<Link>(
        Transform::Identity(),
        MassProperties{ms, Vector3::Zero(), Vector3(1e-3, 1e-3, 1e-3).asDiagonal()}, "slider");
    auto& rod = robot->add<ConnectingRod>(0.0, 0.0, "rod");
    connect(base.frame_b, mount.frame_a);
    connect(mount.frame_b, crank_joint.frame_a);
    connect(crank_joint.frame_b, crank.frame_a);
    connect(base.frame_b, guide.frame_a);
    connect(guide.frame_b, slide.frame_a);
    connect(slide.frame_b, slider.frame_a);
    connect(crank.frame_b, rod.frame_a1);
    connect(slider.frame_b, rod.frame_a2);
    connect(*robot, base);
    robot->options().gravity = Vector3(0, -kG, 0);
    robot->init();
    return robot;
  }
};

TEST(ClosedLoops, SliderCrankMatchesClosedForm) {
  const SliderCrank sc;
  auto robot = sc.build();
  const Model& m = robot->model();
  Data d(m);
  const int slider = m.frameId("slider");
  double worst = 0.0;
  for (int k = 0; k <= 400; ++k) {  // whole turns of the crank
    const double t = -M_PI + 2.0 * M_PI * k / 400.0;
    const Transform& T = framePlacement(m, d, vec1(t), slider);
    worst = std::max(worst, std::abs(T.p.x() - (sc.x0 + sc.s(t))));
    EXPECT_NEAR(T.p.y(), sc.e, 1e-15);
  }
  EXPECT_LT(worst, 1e-12);
  for (double t : {-2.0, -0.5, 0.0, 1.0, 2.5}) {
    EXPECT_NEAR(computeFrameJacobian(m, d, vec1(t), slider)(0, 0), sc.ds(t), 1e-12);
    const double tau0 = sc.tau(t, 0.0, 0.8);
    EXPECT_NEAR(rnea(m, d, vec1(t), vec1(0.0), vec1(0.8))(0), tau0, 1e-12 * (1 + std::abs(tau0)));
    EXPECT_NEAR(crba(m, d, vec1(t))(0, 0), sc.I1() + sc.ms * sc.ds(t) * sc.ds(t), 1e-13);
    const double tau = sc.tau(t, 2.0, 0.8);
    EXPECT_NEAR(rnea(m, d, vec1(t), vec1(2.0), vec1(0.8))(0), tau, 1e-8 * (1 + std::abs(tau)));
  }
}

TEST(ClosedLoops, AlgorithmsAllocateNothing) {
  auto robot = FourBar().build();
  robot->init();
  const Model& m = robot->model();
  Data d(m);
  const int tip = m.frameId("rocker");
  const VectorX q = vec1(0.2), v = vec1(0.5), a = vec1(-0.3);
  const VectorX tau = rnea(m, d, q, v, a);
  const auto calls = [&] {
    forwardKinematics(m, d, q, v, a);
    framePlacement(m, d, q, tip);
    computeFrameJacobian(m, d, q, tip);
    frameAccelerationBias(m, d, q, v, tip);
    rnea(m, d, q, v, a);
    crba(m, d, q);
    aba(m, d, q, v, tau);
    jointTorqueRegressor(m, d, q, v, a);
  };
  // The first calls size the mass-matrix and regressor workspaces (set-up,
  // Data::reserveMassMatrix / reserveRegressor); later calls allocate nothing.
  const std::size_t first = test::allocationsDuring(calls);
  if (test::countsMalloc()) {  // Eigen allocates through malloc
    EXPECT_GT(first, 0u);
  }
  const std::size_t n = test::allocationsDuring(calls);
  EXPECT_EQ(n, 0u);
}

// --- errors ---

TEST(ClosedLoopErrors, ClosureThatCannotCloseIsAClosureError) {
  // A long crank (not a Grashof crank-rocker): pointing away from the rocker
  // pivot, the coupler cannot reach the rocker.
  FourBar fb;
  fb.a = 0.35;
  fb.c = 0.2;
  fb.alpha0 = 1.5;
  auto robot = fb.build();
  robot->init();
  const Model& m = robot->model();
  Data d(m);
  ASSERT_GT(fb.d + fb.a, fb.b() + fb.c);
  try {
    forwardKinematics(m, d, vec1(M_PI - fb.alpha0));
    ADD_FAILURE() << "closed an impossible configuration";
  } catch (const ClosureError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "loop closed by connecting rod 'coupler' (dependent joint 'rocker_joint') "
                  "cannot close at this configuration"),
              std::string::npos)
        << e.what();
  }
  // After the error the model is usable again.
  EXPECT_NO_THROW(forwardKinematics(m, d, vec1(0.1)));
}

TEST(ClosedLoopErrors, RodTooLongForTheInitialConfiguration) {
  // The four-bar with a given coupler length that no rocker angle reaches.
  Manipulator robot;
  auto& base = robot.add<Base>("ground");
  auto& j1 = robot.add<RevoluteJoint>(Axis::Z, DRIVEN, "j1");
  auto& l1 =
      robot.add<Link>(Transform::Translation({0.2, 0, 0}),
                      MassProperties{1.0, Vector3(0.1, 0, 0), Matrix3::Identity() * 1e-3}, "l1");
  auto& mount = robot.add<FixedJoint>(Transform::Translation({0.5, 0, 0}));
  auto& j2 = robot.add<RevoluteJoint>(Axis::Z, DEPENDENT, "j2");
  auto& l2 =
      robot.add<Link>(Transform::Translation({0.1, 0, 0}),
                      MassProperties{1.0, Vector3(0.05, 0, 0), Matrix3::Identity() * 1e-3}, "l2");
  auto& rod = robot.add<ConnectingRod>(2.0, 0.0, "long_rod");
  connect(base.frame_b, j1.frame_a);
  connect(j1.frame_b, l1.frame_a);
  connect(base.frame_b, mount.frame_a);
  connect(mount.frame_b, j2.frame_a);
  connect(j2.frame_b, l2.frame_a);
  connect(l1.frame_b, rod.frame_a1);
  connect(l2.frame_b, rod.frame_a2);
  connect(robot, base);
  expectInitError<ClosureError>(
      robot,
      "connecting rod 'long_rod' (dependent joint 'j2') cannot close at this "
      "configuration: the rod of length 2.000000 m is too long");
  expectInitError<ClosureError>(robot, "(at the initial configuration, all joints at 0)");
}

TEST(ClosedLoopErrors, LoopAnalysisErrorsNameTheRodsAndJoints) {
  {
    auto robot = FourBar().build({.rocker = DRIVEN});
    expectInitError(*robot,
                    "connecting rod 'coupler' closes a loop with no DEPENDENT joint (its joints: "
                    "'crank_joint', 'rocker_joint')");
  }
  {
    // A dependent joint elsewhere, on no loop.
    auto robot = FourBar().build({.extra = [](Manipulator& r, Base& base) {
      auto& extra = r.add<RevoluteJoint>(Axis::X, DEPENDENT, "loose");
      auto& body =
          r.add<Body>(MassProperties{1.0, Vector3::Zero(), Matrix3::Identity() * 1e-3}, "weight");
      connect(base.frame_b, extra.frame_a);
      connect(extra.frame_b, body.frame_a);
    }});
    expectInitError(*robot,
                    "joint 'loose' is DEPENDENT but lies on no loop closed by a connecting rod");
  }
  {
    // Two dependent joints on the one loop.
    auto robot = FourBar().build({.crank = DEPENDENT});
    expectInitError(
        *robot,
        "the model has 2 DEPENDENT joint(s) ('crank_joint', 'rocker_joint') but 1 connecting "
        "rod(s)");
  }
  {
    // Both rod ends on the crank.
    auto robot = FourBar().build({.rod_ends_on_crank = true});
    expectInitError(*robot,
                    "connecting rod 'coupler': both ends are on the same rigid body 'crank'");
  }
}

// Base - j1 (dependent) - l1 - j2 (dependent) - l2, and two rods from l2 to the
// ground: each loop contains both dependent joints, so neither loop can be
// solved before the other.
TEST(ClosedLoopErrors, LoopsThatMustBeSolvedTogetherAreOutsideTheAnalyticClass) {
  Manipulator robot;
  auto& base = robot.add<Base>("ground");
  auto& j1 = robot.add<RevoluteJoint>(Axis::Z, DEPENDENT, "j1");
  auto& l1 =
      robot.add<Link>(Transform::Translation({0.3, 0, 0}),
                      MassProperties{1.0, Vector3(0.15, 0, 0), Matrix3::Identity() * 1e-3}, "l1");
  auto& j2 = robot.add<RevoluteJoint>(Axis::Z, DEPENDENT, "j2");
  auto& l2 =
      robot.add<Link>(Transform::Translation({0.3, 0, 0}),
                      MassProperties{1.0, Vector3(0.15, 0, 0), Matrix3::Identity() * 1e-3}, "l2");
  l2.addPort("side", Transform::Translation({0.1, 0.1, 0}));
  auto& p1 = robot.add<FixedJoint>(Transform::Translation({0.6, 0.4, 0}), "p1");
  auto& p2 = robot.add<FixedJoint>(Transform::Translation({0.2, 0.5, 0}), "p2");
  auto& rod1 = robot.add<ConnectingRod>(0.0, 0.0, "rod1");
  auto& rod2 = robot.add<ConnectingRod>(0.0, 0.0, "rod2");
  connect(base.frame_b, j1.frame_a);
  connect(j1.frame_b, l1.frame_a);
  connect(l1.frame_b, j2.frame_a);
  connect(j2.frame_b, l2.frame_a);
  connect(base.frame_b, p1.frame_a);
  connect(base.frame_b, p2.frame_a);
  connect(l2.frame_b, rod1.frame_a1);
  connect(p1.frame_b, rod1.frame_a2);
  connect(l2.port("side"), rod2.frame_a1);
  connect(p2.frame_b, rod2.frame_a2);
  connect(robot, base);
  expectInitError(robot, "are coupled: each contains a dependent joint another one solves");
  expectInitError(robot, "outside the analytically solvable class");
}

TEST(ClosedLoopErrors, DependentScrewAndCoupledDependentJointsAreRefused) {
  {
    Manipulator robot;
    auto& base = robot.add<Base>("ground");
    auto& s = robot.add<ScrewJoint>(Vector3::UnitZ(), 0.01, DEPENDENT, "screw");
    auto& l =
        robot.add<Link>(Transform::Translation({0.1, 0, 0}),
                        MassProperties{1.0, Vector3::Zero(), Matrix3::Identity() * 1e-3}, "l");
    connect(base.frame_b, s.frame_a);
    connect(s.frame_b, l.frame_a);
    connect(robot, base);
    expectInitError(
        robot,
        "screw joint 'screw' is DEPENDENT; loop closures solve revolute and prismatic dependent "
        "joints only");
  }
  {
    auto robot = FourBar().build({.extra = [](Manipulator& r, Base& base) {
      auto& follower = r.add<RevoluteJoint>(Axis::X, DRIVEN, "follower");
      auto& body =
          r.add<Body>(MassProperties{1.0, Vector3::Zero(), Matrix3::Identity() * 1e-3}, "weight");
      connect(base.frame_b, follower.frame_a);
      connect(follower.frame_b, body.frame_a);
      r.options().mimics.push_back({"follower", "rocker_joint", 1.0, 0.0});
    }});
    expectInitError(*robot,
                    "joint 'follower' is coupled to joint 'rocker_joint', which is DEPENDENT");
  }
}

}  // namespace
