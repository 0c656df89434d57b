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
#include <cstring>
#include <functional>
#include <optional>
#include <random>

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
  ClosureMethod method = ClosureMethod::Auto;
  std::optional<double> crank_assembly = std::nullopt;
  double coupler_length = 0.0;  // 0: from the assembly configuration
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
    auto& coupler = robot->add<ConnectingRod>(variant.coupler_length, mc, "coupler");
    if (variant.crank_assembly) crank_joint.setAssembly(*variant.crank_assembly);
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
    robot->options().closure_method = variant.method;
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

// Coupler mass, and how the loop is closed: every test of the closed form is
// also one of the numeric closure.
class FourBarDynamics : public ::testing::TestWithParam<std::tuple<double, ClosureMethod>> {};

TEST_P(FourBarDynamics, MatchTheLagrangian) {
  FourBar fb;
  fb.mc = std::get<0>(GetParam());
  auto robot = fb.build({.method = std::get<1>(GetParam())});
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
  fb.mc = std::get<0>(GetParam());
  auto robot = fb.build({.method = std::get<1>(GetParam())});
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
INSTANTIATE_TEST_SUITE_P(
    CouplerMassAndMethod, FourBarDynamics,
    ::testing::Combine(::testing::Values(0.0, 1.2),
                       ::testing::Values(ClosureMethod::Auto, ClosureMethod::Numeric)),
    [](const auto& info) {
      return std::string(std::get<0>(info.param) > 0 ? "Massive" : "Massless") +
             (std::get<1>(info.param) == ClosureMethod::Numeric ? "Numeric" : "Analytic");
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
  std::unique_ptr<Manipulator> build(ClosureMethod method = ClosureMethod::Auto) const {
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
    robot->options().closure_method = method;
    robot->init();
    return robot;
  }
};

class SliderCrankMethods : public ::testing::TestWithParam<ClosureMethod> {};

TEST_P(SliderCrankMethods, MatchClosedForm) {
  const SliderCrank sc;
  auto robot = sc.build(GetParam());
  const Model& m = robot->model();
  Data d(m);
  d.closure.follow = true;  // the numeric closure follows the crank's turn
  const int slider = m.frameId("slider");
  double worst = 0.0;
  for (int k = 0; k <= 400; ++k) {  // a whole turn of the crank
    const double t = 2.0 * M_PI * k / 400.0;
    const Transform& T = framePlacement(m, d, vec1(t), slider);
    worst = std::max(worst, std::abs(T.p.x() - (sc.x0 + sc.s(t))));
    EXPECT_NEAR(T.p.y(), sc.e, 1e-15);
  }
  EXPECT_LT(worst, 1e-12);
  d.closure.follow = false;
  for (double t : {-2.0, -0.5, 0.0, 1.0, 2.5}) {
    Data fresh(m);  // from the assembly configuration (t = 0) in one jump
    EXPECT_NEAR(computeFrameJacobian(m, fresh, vec1(t), slider)(0, 0), sc.ds(t), 1e-12);
    const double tau0 = sc.tau(t, 0.0, 0.8);
    EXPECT_NEAR(rnea(m, fresh, vec1(t), vec1(0.0), vec1(0.8))(0), tau0,
                1e-12 * (1 + std::abs(tau0)));
    EXPECT_NEAR(crba(m, fresh, vec1(t))(0, 0), sc.I1() + sc.ms * sc.ds(t) * sc.ds(t), 1e-13);
    const double tau = sc.tau(t, 2.0, 0.8);
    EXPECT_NEAR(rnea(m, fresh, vec1(t), vec1(2.0), vec1(0.8))(0), tau, 1e-8 * (1 + std::abs(tau)));
  }
}

INSTANTIATE_TEST_SUITE_P(Closure, SliderCrankMethods,
                         ::testing::Values(ClosureMethod::Auto, ClosureMethod::Numeric),
                         [](const auto& info) {
                           return std::string(info.param == ClosureMethod::Numeric ? "Numeric"
                                                                                   : "Analytic");
                         });

// The numeric closure gives the closed form's answers: tree coordinates, G,
// the acceleration term, poses, Jacobians and dynamics.
TEST(NumericClosure, GivesTheClosedFormsAnswers) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-0.5, 0.5), rate(-2.0, 2.0);
  for (double mc : {0.0, 1.2}) {
    FourBar fb;
    fb.mc = mc;
    auto exact = fb.build();
    auto numeric = fb.build({.method = ClosureMethod::Numeric});
    exact->init();
    numeric->init();
    const Model& me = exact->model();
    const Model& mn = numeric->model();
    ASSERT_TRUE(me.closure_groups.at(0).analytic);
    ASSERT_FALSE(mn.closure_groups.at(0).analytic);
    Data de(me), dn(mn);
    const int tip = me.frameId("rocker");
    for (int k = 0; k < 50; ++k) {
      const VectorX q = vec1(angle(rng)), v = vec1(rate(rng)), a = vec1(rate(rng));
      forwardKinematics(me, de, q, v, a);
      forwardKinematics(mn, dn, q, v, a);
      EXPECT_LT((de.q_tree - dn.q_tree).norm(), 1e-12);
      EXPECT_LT((de.G_tree - dn.G_tree).norm(), 1e-12);
      EXPECT_LT((de.gamma_tree - dn.gamma_tree).norm(), 1e-11);
      EXPECT_LT((de.a_tree - dn.a_tree).norm(), 1e-11);
      for (int b = 1; b < me.nbodies; ++b)
        EXPECT_LT((de.oMi[b].p - dn.oMi[b].p).norm() + (de.oMi[b].R - dn.oMi[b].R).norm(), 1e-12);
      EXPECT_LT(
          (computeFrameJacobian(me, de, q, tip) - computeFrameJacobian(mn, dn, q, tip)).norm(),
          1e-12);
      const VectorX te = rnea(me, de, q, v, a), tn = rnea(mn, dn, q, v, a);
      EXPECT_LT((te - tn).norm(), 1e-12 * (1 + te.norm()));
      EXPECT_LT((crba(me, de, q) - crba(mn, dn, q)).norm(), 1e-12);
      EXPECT_LT((aba(me, de, q, v, te) - aba(mn, dn, q, v, te)).norm(), 1e-10);
    }
  }
}

// Base - j0 (driven) - l0 - j1 (dependent) - l1 - j2 (dependent) - l2, and two
// rods from l2 to the ground: each loop contains both dependent joints, so
// they are solved together (one block of two rods).
std::unique_ptr<Manipulator> coupledLoops(ClosureMethod method = ClosureMethod::Auto) {
  auto robot = std::make_unique<Manipulator>("coupled");
  auto& base = robot->add<Base>("ground");
  auto& j0 = robot->add<RevoluteJoint>(Axis::Z, DRIVEN, "j0");
  auto& l0 =
      robot->add<Link>(Transform::Translation({0.1, 0, 0}),
                       MassProperties{0.7, Vector3(0.05, 0, 0), Matrix3::Identity() * 1e-3}, "l0");
  auto& j1 = robot->add<RevoluteJoint>(Axis::Z, DEPENDENT, "j1");
  auto& l1 =
      robot->add<Link>(Transform::Translation({0.3, 0, 0}),
                       MassProperties{1.0, Vector3(0.15, 0, 0), Matrix3::Identity() * 1e-3}, "l1");
  auto& j2 = robot->add<RevoluteJoint>(Axis::Z, DEPENDENT, "j2");
  auto& l2 =
      robot->add<Link>(Transform::Translation({0.3, 0, 0}),
                       MassProperties{1.0, Vector3(0.15, 0, 0), Matrix3::Identity() * 1e-3}, "l2");
  l2.addPort("side", Transform::Translation({0.1, 0.1, 0}));
  auto& p1 = robot->add<FixedJoint>(Transform::Translation({0.7, 0.4, 0}), "p1");
  auto& p2 = robot->add<FixedJoint>(Transform::Translation({0.3, 0.5, 0}), "p2");
  auto& rod1 = robot->add<ConnectingRod>(0.0, 0.3, "rod1");
  auto& rod2 = robot->add<ConnectingRod>(0.0, 0.0, "rod2");
  connect(base.frame_b, j0.frame_a);
  connect(j0.frame_b, l0.frame_a);
  connect(l0.frame_b, j1.frame_a);
  connect(j1.frame_b, l1.frame_a);
  connect(l1.frame_b, j2.frame_a);
  connect(j2.frame_b, l2.frame_a);
  connect(base.frame_b, p1.frame_a);
  connect(base.frame_b, p2.frame_a);
  connect(l2.frame_b, rod1.frame_a1);
  connect(p1.frame_b, rod1.frame_a2);
  connect(l2.port("side"), rod2.frame_a1);
  connect(p2.frame_b, rod2.frame_a2);
  connect(*robot, base);
  robot->options().gravity = Vector3(0, -kG, 0);
  robot->options().closure_method = method;
  robot->init();
  return robot;
}

TEST(NumericClosure, CoupledLoopsCloseAndTheirRatesMatchFiniteDifferences) {
  const auto robot = coupledLoops();
  const Model& m = robot->model();
  ASSERT_EQ(m.closure_groups.size(), 1u);
  EXPECT_FALSE(m.closure_groups[0].analytic);
  EXPECT_EQ(m.closure_groups[0].nloops, 2);
  EXPECT_EQ(m.nq, 1);
  Data d(m);
  const int l2 = m.jointId("j2");
  const Vector3 side(0.1, 0.1, 0), end(0.3, 0, 0), p1(0.7, 0.4, 0), p2(0.3, 0.5, 0);
  for (double q0 : {-0.3, -0.1, 0.0, 0.15, 0.3}) {
    const double v0 = 0.8, a0 = -1.3;
    forwardKinematics(m, d, vec1(q0), vec1(v0), vec1(a0));
    // The oracle: the rods' lengths (taken at q = 0).
    EXPECT_NEAR((d.oMi[l2].act(end) - p1).norm(), m.loops[0].length, 1e-14);
    EXPECT_NEAR((d.oMi[l2].act(side) - p2).norm(), m.loops[1].length, 1e-14);
    const VectorX q_tree = d.q_tree, a_tree = d.a_tree;
    const MatrixX G = d.G_tree;
    // G = d q_tree / d q and a_tree = d/dt v_tree along q + v t + a t^2 / 2.
    const double h = 1e-6;
    const auto treeAt = [&](double t) -> VectorX {
      forwardKinematics(m, d, vec1(q0 + v0 * t + 0.5 * a0 * t * t), vec1(v0 + a0 * t));
      return d.q_tree;
    };
    const auto ratesAt = [&](double t) -> VectorX {
      treeAt(t);
      return d.v_tree;
    };
    EXPECT_LT(((treeAt(h) - treeAt(-h)) / (2 * h) - G * vec1(v0)).norm(), 1e-8);
    EXPECT_LT(((ratesAt(h) - ratesAt(-h)) / (2 * h) - a_tree).norm(), 1e-7);
    // Power balance: tau . v = d/dt (T + V).
    const auto energy = [&](double t) {
      const VectorX qs = vec1(q0 + v0 * t + 0.5 * a0 * t * t), vs = vec1(v0 + a0 * t);
      return kineticEnergy(m, d, qs, vs) + potentialEnergy(m, d, qs);
    };
    const double dE = (energy(1e-5) - energy(-1e-5)) / 2e-5;
    const VectorX tau = rnea(m, d, vec1(q0), vec1(v0), vec1(a0));
    EXPECT_NEAR(tau(0) * v0, dE, 1e-7 * (1 + std::abs(dE)));
    EXPECT_NEAR(aba(m, d, vec1(q0), vec1(v0), tau)(0), a0, 1e-9);
    (void)q_tree;
  }
  // Released at rest it swings, keeping its energy and both rods' lengths.
  Simulator sim(m, Integrator::RK4, 5e-4);
  sim.setState(vec1(0.2), vec1(0.0));
  const double e0 = kineticEnergy(m, d, sim.q(), sim.v()) + potentialEnergy(m, d, sim.q());
  for (int k = 0; k < 1000; ++k) sim.step();
  const double e1 = kineticEnergy(m, d, sim.q(), sim.v()) + potentialEnergy(m, d, sim.q());
  EXPECT_NEAR(e1, e0, 1e-8 * (1 + std::abs(e0)));
  EXPECT_GT(std::abs(sim.q()(0) - 0.2), 1e-3);
}

TEST(NumericClosure, ResultsDependOnTheReferenceOnly) {
  const auto robot = coupledLoops();
  const Model& m = robot->model();
  Data reused(m);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> angle(-0.3, 0.3), rate(-2.0, 2.0);
  const auto same = [](const VectorX& x, const VectorX& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), sizeof(double) * x.size()) == 0;
  };
  int differing = 0;
  for (int k = 0; k < 100; ++k) {
    const VectorX q = vec1(angle(rng)), v = vec1(rate(rng)), a = vec1(rate(rng));
    Data fresh(m);
    differing += !same(rnea(m, reused, q, v, a), rnea(m, fresh, q, v, a));
  }
  EXPECT_EQ(differing, 0);
  // Accepting a solution moves the reference: the next solves start there.
  Data d(m);
  forwardKinematics(m, d, vec1(0.25));
  const int before = d.closure.iterations;
  acceptClosure(m, d);
  forwardKinematics(m, d, vec1(0.25));
  EXPECT_LT(d.closure.iterations, before);
  EXPECT_EQ(d.closure.iterations, 1);  // the polishing step only
}

TEST(NumericClosure, AConfigurationThatCannotCloseIsAClosureErrorWithTheResidual) {
  FourBar fb;
  fb.a = 0.35;
  fb.c = 0.2;
  fb.alpha0 = 1.5;
  auto robot = fb.build({.method = ClosureMethod::Numeric});
  robot->init();
  const Model& m = robot->model();
  Data d(m);
  try {
    forwardKinematics(m, d, vec1(M_PI - fb.alpha0));
    ADD_FAILURE() << "closed an impossible configuration";
  } catch (const ClosureError& e) {
    EXPECT_NE(std::string(e.what()).find("loop closed by connecting rod 'coupler' (dependent "
                                         "joint 'rocker_joint') did not close: residual "),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(" m after 30 Newton iterations"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(forwardKinematics(m, d, vec1(0.1)));
}

TEST(ClosedLoops, AlgorithmsAllocateNothing) {
  for (ClosureMethod method : {ClosureMethod::Auto, ClosureMethod::Numeric}) {
    auto robot = FourBar().build({.method = method});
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
  // The coupled block (two rods, two joints, solved together).
  const auto coupled = coupledLoops();
  const Model& m = coupled->model();
  Data d(m);
  const VectorX q = vec1(0.1), v = vec1(0.5), a = vec1(-0.3);
  const auto calls = [&] {
    rnea(m, d, q, v, a);
    crba(m, d, q);
    computeFrameJacobian(m, d, q, m.frameId("l2"));
  };
  test::allocationsDuring(calls);
  EXPECT_EQ(test::allocationsDuring(calls), 0u);
}

// A parallelogram drawn the natural way, every joint at 0 along +x: ground
// pivots O2 = 0 and O4 = (d, 0), crank and rocker of length a, the coupler
// between their tips. Its zero configuration is the flat one where the
// parallelogram and the crossed (anti-parallelogram) branches meet.
std::unique_ptr<Manipulator> parallelogram(std::optional<double> crank,
                                           std::optional<double> rocker,
                                           ClosureMethod method = ClosureMethod::Auto,
                                           double length = 0.0) {
  const double a = 0.2, d = 0.5;
  auto robot = std::make_unique<Manipulator>("parallelogram");
  auto& base = robot->add<Base>("ground");
  auto& crank_joint = robot->add<RevoluteJoint>(Axis::Z, DRIVEN, "crank");
  auto& crank_link = robot->add<Link>(
      Transform::Translation({a, 0, 0}),
      MassProperties{1.0, Vector3(a / 2, 0, 0), Matrix3::Identity() * 1e-3}, "crank_link");
  auto& mount = robot->add<FixedJoint>(Transform::Translation({d, 0, 0}));
  auto& rocker_joint = robot->add<RevoluteJoint>(Axis::Z, DEPENDENT, "rocker");
  auto& rocker_link = robot->add<Link>(
      Transform::Translation({a, 0, 0}),
      MassProperties{1.0, Vector3(a / 2, 0, 0), Matrix3::Identity() * 1e-3}, "rocker_link");
  auto& coupler = robot->add<ConnectingRod>(length, 0.0, "coupler");
  if (crank) crank_joint.setAssembly(*crank);
  if (rocker) rocker_joint.setAssembly(*rocker);
  connect(base.frame_b, crank_joint.frame_a);
  connect(crank_joint.frame_b, crank_link.frame_a);
  connect(base.frame_b, mount.frame_a);
  connect(mount.frame_b, rocker_joint.frame_a);
  connect(rocker_joint.frame_b, rocker_link.frame_a);
  connect(crank_link.frame_b, coupler.frame_a1);
  connect(rocker_link.frame_b, coupler.frame_a2);
  connect(*robot, base);
  robot->options().closure_method = method;
  robot->init();
  return robot;
}

bool warns(const Model& m, const std::string& part) {
  for (const std::string& w : m.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

TEST(AssemblyMode, ParallelogramDrawnFlatWarnsAndTheAssemblyPicksTheBranch) {
  // Flat: init() says so.
  {
    const auto robot = parallelogram(std::nullopt, std::nullopt);
    EXPECT_TRUE(warns(robot->model(),
                      "loop closed by connecting rod 'coupler' (dependent joint 'rocker') is at or "
                      "near a singular configuration where it is closed (at the initial "
                      "configuration, all joints at 0): its two branches meet there"))
        << (robot->model().warnings.empty() ? "" : robot->model().warnings.front());
  }
  const double a = 0.2, d = 0.5;
  // The crossed branch's rocker angle: the parallelogram's tip mirrored in the
  // line from the crank tip to O4.
  const auto crossed = [&](double t) {
    const Vector3 A = a * dir(t), O4(d, 0, 0), w = a * dir(t);
    const Vector3 u = (O4 - A).normalized();
    const Vector3 B = 2.0 * u.dot(w) * u - w;
    return std::atan2(B.y(), B.x());
  };
  for (ClosureMethod method : {ClosureMethod::Auto, ClosureMethod::Numeric}) {
    const auto open = parallelogram(0.3, 0.3, method);
    // A guess off the branch: the rod's length must then be given (it is
    // measured at the assembly configuration, guesses included).
    const auto cross = parallelogram(0.3, -0.4, method, d);
    for (const auto* r : {open.get(), cross.get()}) EXPECT_TRUE(r->model().warnings.empty());
    Data dopen(open->model()), dcross(cross->model());
    dopen.closure.follow = dcross.closure.follow = true;  // one sweep, followed
    double worst_open = 0.0, worst_cross = 0.0;
    for (int k = 0; k <= 100; ++k) {  // away from the flat poses at 0 and pi
      const double t = 0.3 + (k <= 50 ? 2.7 * k / 50.0 : -0.2 * (k - 50) / 50.0);
      forwardKinematics(open->model(), dopen, vec1(t));
      forwardKinematics(cross->model(), dcross, vec1(t));
      const int ro = open->model().jointId("rocker"), rc = cross->model().jointId("rocker");
      worst_open = std::max(worst_open, std::abs(wrap(dopen.q_tree(open->model().idx_q[ro]) - t)));
      worst_cross = std::max(worst_cross,
                             std::abs(wrap(dcross.q_tree(cross->model().idx_q[rc]) - crossed(t))));
    }
    EXPECT_LT(worst_open, 1e-12);
    EXPECT_LT(worst_cross, 1e-12);
  }
}

TEST(AssemblyMode, AnAssemblyWhereTheRodCannotCloseNamesIt) {
  // The long-crank four-bar with its coupler length given: pointing away from
  // the rocker's pivot, the crank's tip is out of the coupler's reach.
  FourBar fb;
  fb.a = 0.35;
  fb.c = 0.2;
  fb.alpha0 = 1.5;
  for (ClosureMethod method : {ClosureMethod::Auto, ClosureMethod::Numeric}) {
    auto robot =
        fb.build({.method = method, .crank_assembly = M_PI - fb.alpha0, .coupler_length = fb.b()});
    expectInitError<ClosureError>(*robot,
                                  "(at the assembly configuration: 'crank_joint' 1.64, the other "
                                  "joints at 0)");
  }
}

// Rod forces against free-body balances derived by hand: the four-bar's
// rocker about its pivot (I4 theta4'' = moment of the rod + gravity's), with
// theta4 and its rates from the closed form; the slider-crank's slider along
// its guide (m_s x'' = the rod's force along x). Tension positive.
TEST(RodForces, MatchTheFreeBodyBalances) {
  for (ClosureMethod method : {ClosureMethod::Auto, ClosureMethod::Numeric}) {
    const FourBar fb;
    auto robot = fb.build({.method = method});
    robot->init();
    const Model& m = robot->model();
    Data d(m);
    const Vector3 g(0, -kG, 0), O4 = fb.O4();
    for (double t2 : {-0.4, 0.0, 0.35}) {
      for (const auto& [qd, qdd] : {std::pair{0.0, 0.0}, std::pair{1.3, -0.7}}) {
        const double t4 = fb.t4(t2) + fb.phi0;
        const Vector3 A = fb.A(t2), B = O4 + fb.c * dir(t4), n = (A - B).normalized();
        const double t4dd = fb.ratio(t2) * qdd + fb.dratio(t2) * qd * qd;
        const Vector3 cm = O4 + 0.5 * fb.c * dir(t4);
        const double gravity = (cm - O4).cross(fb.m4 * g).z();
        const double F = (gravity - fb.I4() * t4dd) / (B - O4).cross(n).z();  // compression
        const double tension = rodForces(m, d, vec1(t2), vec1(qd), vec1(qdd))(0);
        EXPECT_NEAR(tension, -F, 1e-6 * (1 + std::abs(F))) << t2 << " " << qd;
      }
    }
  }
  const SliderCrank sc;
  for (ClosureMethod method : {ClosureMethod::Auto, ClosureMethod::Numeric}) {
    auto robot = sc.build(method);
    const Model& m = robot->model();
    Data d(m);
    for (double t : {-2.0, -0.5, 0.4, 2.5}) {
      const double qd = 2.0, qdd = 0.8;
      const Vector3 A = sc.r * dir(t + sc.alpha0), P(sc.x0 + sc.s(t), sc.e, 0);
      const Vector3 n = (A - P).normalized();
      const double xdd = sc.ds(t) * qdd + sc.dds(t) * qd * qd;
      const double tension = rodForces(m, d, vec1(t), vec1(qd), vec1(qdd))(0);
      EXPECT_NEAR(tension, sc.ms * xdd / n.x(), 1e-6 * (1 + std::abs(sc.ms * xdd))) << t;
    }
  }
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
    expectInitError(*robot,
                    "the model has 2 dependent coordinate(s) (DEPENDENT joints 'crank_joint', "
                    "'rocker_joint') but 1 loop constraint(s)");
  }
  {
    // Both rod ends on the crank.
    auto robot = FourBar().build({.rod_ends_on_crank = true});
    expectInitError(*robot,
                    "connecting rod 'coupler': both ends are on the same rigid body 'crank'");
  }
}

// A simulation driven into a configuration where the loop cannot close stops
// with a ClosureError naming the rod and the time, whichever closure.
TEST(ClosedLoopErrors, ASimulationThatCannotCloseSaysWhen) {
  FourBar fb;
  fb.a = 0.35;
  fb.c = 0.2;
  fb.alpha0 = 1.5;
  for (ClosureMethod method : {ClosureMethod::Auto, ClosureMethod::Numeric}) {
    auto robot = fb.build({.method = method});
    robot->init();
    const Model& m = robot->model();
    Simulator sim(m, Integrator::RK4, 1e-3);
    sim.setController([](double, const VectorX&, const VectorX&, VectorX& tau) { tau(0) = 20.0; });
    sim.setState(vec1(0.0), vec1(0.0));
    try {
      for (int k = 0; k < 5000; ++k) sim.step();
      ADD_FAILURE() << "the crank turned through a configuration the coupler cannot reach";
    } catch (const ClosureError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("Simulator: at t = "), std::string::npos) << what;
      EXPECT_NE(what.find("connecting rod 'coupler'"), std::string::npos) << what;
      EXPECT_EQ(e.component(), "coupler");
    }
  }
}

TEST(ClosedLoopErrors, LooseDependentScrewAndCoupledDependentJointsAreRefused) {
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
    expectInitError(robot, "joint 'screw' is DEPENDENT but lies on no loop");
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
