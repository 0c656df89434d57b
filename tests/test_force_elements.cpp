// Springs, drives (gear, rotor inertia, friction) and external loads: closed-form
// single-joint mechanisms, and on random trees the identities RNEA = M a + h,
// ABA inverts RNEA, power balance with spring potential energy.
#include <gtest/gtest.h>

#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

using test::vec1;

TEST(ForceElements, PendulumWithTorsionalSpring) {
  // tau = (Iyy + m l^2) qdd - m g l cos q + k (q - q0) + c qdot.
  const double mass = 2.0, l = 0.6, Iyy = 0.03, g = 9.81, k = 15.0, q0 = 0.2, c = 0.4;
  Base base;
  RevoluteJoint r(Axis::Y, "r");
  r.setSpring({.stiffness = k, .rest = q0, .damping = c});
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
    const double expected =
        (Iyy + mass * l * l) * qdd - mass * g * l * std::cos(q) + k * (q - q0) + c * qd;
    EXPECT_NEAR(rnea(m, d, vec1(q), vec1(qd), vec1(qdd))(0), expected, 1e-12);
    EXPECT_NEAR(aba(m, d, vec1(q), vec1(qd), vec1(expected))(0), qdd, 1e-12);
    // The spring is in the potential energy: V = -m g l sin q + k (q - q0)^2 / 2.
    EXPECT_NEAR(potentialEnergy(m, d, vec1(q)),
                -mass * g * l * std::sin(q) + 0.5 * k * (q - q0) * (q - q0), 1e-12);
  }
}

TEST(ForceElements, GearedJointReflectsRotorInertiaAndFriction) {
  // Horizontal rotor (axis z, gravity -z): tau = (Izz + r^2 J) qdd + b qdot + fc sign(qdot).
  const double Izz = 0.05, ratio = 50.0, J = 2e-5, b = 0.3, fc = 1.5;
  Base base;
  RevoluteJoint r(Axis::Z, "r");
  r.setGear({.ratio = ratio, .rotor_inertia = J, .viscous = b, .coulomb = fc});
  Body disc(MassProperties{1.0, Vector3::Zero(), Vector3(0.03, 0.03, Izz).asDiagonal()}, "disc");
  connect(base.frame_b, r.frame_a);
  connect(r.frame_b, disc.frame_a);
  Manipulator robot;
  connect(robot, base);
  robot.init();
  const Model& m = robot.model();
  Data d(m);
  EXPECT_DOUBLE_EQ(m.armature[1], ratio * ratio * J);
  EXPECT_NEAR(crba(m, d, vec1(0.3))(0, 0), Izz + ratio * ratio * J, 1e-15);
  for (double qd : {-2.0, 0.0, 0.5}) {
    const double qdd = 3.0;
    const double sign = qd > 0 ? 1.0 : (qd < 0 ? -1.0 : 0.0);
    const double expected = (Izz + ratio * ratio * J) * qdd + b * qd + fc * sign;
    EXPECT_NEAR(rnea(m, d, vec1(0.3), vec1(qd), vec1(qdd))(0), expected, 1e-12);
    EXPECT_NEAR(aba(m, d, vec1(0.3), vec1(qd), vec1(expected))(0), qdd, 1e-12);
    EXPECT_NEAR(forwardDynamicsCholesky(m, d, vec1(0.3), vec1(qd), vec1(expected))(0), qdd, 1e-12);
  }
  // A zero gear ratio is rejected.
  r.setGear({.ratio = 0.0});
  EXPECT_THROW(robot.init(), ModelError);
  r.setGear({.ratio = 2.0, .coulomb = -1.0});
  try {
    robot.init();
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("revolute joint 'r': rotor inertia and friction"),
              std::string::npos);
  }
}

TEST(ForceElements, LinearSpringOnASlider) {
  // A slider along x at x0 + q, tied to the world origin by a spring of rest
  // length L0: tau = m qdd + k (x0 + q - L0) + c qdot.
  const double mass = 3.0, k = 200.0, L0 = 0.25, x0 = 0.5, c = 2.0;
  Base base;
  FixedJoint offset(Transform::Translation(Vector3(x0, 0, 0)));
  PrismaticJoint slide(Axis::X, "slide");
  Body block(MassProperties{mass, Vector3::Zero(), Matrix3::Identity() * 0.01}, "block");
  Spring spring(k, L0, c, "spring");
  connect(base.frame_b, offset.frame_a);
  connect(offset.frame_b, slide.frame_a);
  connect(slide.frame_b, block.frame_a);
  connect(base.frame_b, spring.frame_a1);
  connect(slide.frame_b, spring.frame_a2);
  Manipulator robot;
  connect(robot, base);
  robot.init();
  const Model& m = robot.model();
  ASSERT_EQ(m.springs.size(), 1u);
  Data d(m);
  for (double q : {-0.1, 0.0, 0.3}) {
    const double qd = -0.4, qdd = 1.7;
    const double expected = mass * qdd + k * (x0 + q - L0) + c * qd;
    EXPECT_NEAR(rnea(m, d, vec1(q), vec1(qd), vec1(qdd))(0), expected, 1e-11);
    EXPECT_NEAR(aba(m, d, vec1(q), vec1(qd), vec1(expected))(0), qdd, 1e-11);
    EXPECT_NEAR(potentialEnergy(m, d, vec1(q)), 0.5 * k * (x0 + q - L0) * (x0 + q - L0), 1e-12);
  }
}

TEST(ForceElements, ExternalLoadIsMinusJacobianTransposeTimesWrench) {
  std::mt19937_64 rng(12);
  auto plain = test::randomTree(rng, {.joints = 6});
  const Model& m0 = plain->model();
  // Same tree with a world-fixed load and a local-axes load on the last link.
  std::mt19937_64 rng2(12);
  auto robot = test::randomTree(rng2, {.joints = 6});
  const Vector3 F(3, -2, 5), N(0.5, 0.1, -0.2), Floc(1, 1, 0);
  auto& load = robot->add<ExternalLoad>(F, N, ExternalLoad::Axes::World, "push");
  auto& local = robot->add<ExtForce>(Floc, ExternalLoad::Axes::Local, "thrust");
  auto* link = dynamic_cast<Link*>(robot->find("l5"));
  ASSERT_NE(link, nullptr);
  connect(link->frame_b, load.frame_a);
  connect(link->frame_b, local.frame_a);
  robot->init();
  const Model& m = robot->model();
  Data d0(m0), d(m);
  const VectorX q = randomConfiguration(m, rng), v = VectorX::Ones(m.nv), a = VectorX::Ones(m.nv);
  const int frame = m.frameId("push");
  const MatrixX J = computeFrameJacobian(m, d, q, frame);
  Vector6 w;
  w << F + d.oMf[frame].R * Floc, N;
  const VectorX expected = rnea(m0, d0, q, v, a) - J.transpose() * w;
  EXPECT_LT((rnea(m, d, q, v, a) - expected).norm(), 1e-11);
  EXPECT_LT((aba(m, d, q, v, expected) - a).norm(), 1e-9);
}

TEST(ForceElements, RandomTreesWithElementsKeepTheIdentities) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    // Build a tree, then give every joint a spring and a geared drive and tie
    // two links with a linear spring (no friction here: power balance needs it conservative).
    auto robot = test::randomTree(rng, {.joints = 3 + trial % 5});
    for (auto& c : robot->ownedComponents())
      if (c->kind() == ComponentKind::Joint)
        static_cast<Joint&>(*c)
            .setSpring({.stiffness = 5.0 * u(rng), .rest = u(rng)})
            .setGear({.ratio = 1.0 + 10.0 * u(rng), .rotor_inertia = 1e-3 * u(rng)});
    auto& sp = robot->add<Spring>(30.0, 0.1, 0.0, "tie");
    connect(static_cast<Link*>(robot->find("l0"))->frame_b, sp.frame_a1);
    std::string other = "l";  // appended: see test_ik_analytic.cpp on GCC 12's warning
    other += std::to_string(2 + trial % 5);
    connect(static_cast<Link*>(robot->find(other))->frame_b, sp.frame_a2);
    robot->init();
    const Model& m = robot->model();
    Data d(m);
    const VectorX q = randomConfiguration(m, rng);
    const VectorX v = VectorX::NullaryExpr(m.nv, [&] { return u(rng) - 0.5; });
    const VectorX a = VectorX::NullaryExpr(m.nv, [&] { return u(rng) - 0.5; });
    const VectorX tau = rnea(m, d, q, v, a);
    const MatrixX M = crba(m, d, q);
    EXPECT_LT((M * a + nonLinearEffects(m, d, q, v) - tau).norm(), 1e-10 * (1 + tau.norm()));
    EXPECT_LT((aba(m, d, q, v, tau) - a).norm(), 1e-9 * (1 + a.norm()));
    // Power balance: tau . v = d/dt (T + V) with the spring energies in V.
    const double h = 1e-5;
    auto energy = [&](double t) {
      const VectorX qt = integrate(m, q, v * t + 0.5 * a * t * t);
      return kineticEnergy(m, d, qt, v + a * t) + potentialEnergy(m, d, qt);
    };
    const double dE = (energy(h) - energy(-h)) / (2 * h);
    EXPECT_NEAR(tau.dot(v), dE, 1e-6 * (1.0 + std::abs(dE)));
  }
}

TEST(ForceElements, AllocateNothing) {
  Base base;
  RevoluteJoint r(Axis::Y, "r");
  r.setSpring({.stiffness = 1.0})
      .setGear({.ratio = 3.0, .rotor_inertia = 0.1, .viscous = 0.1, .coulomb = 0.1});
  Link l(Transform::Translation(Vector3(0.3, 0, 0)),
         MassProperties{1.0, Vector3(0.1, 0, 0), Matrix3::Identity() * 0.01}, "l");
  Spring s(10.0, 0.1, 0.5, "s");
  ExtForce f(Vector3(0, 0, 1), ExternalLoad::Axes::Local, "f");
  connect(base.frame_b, r.frame_a);
  connect(r.frame_b, l.frame_a);
  connect(base.frame_b, s.frame_a1);
  connect(l.frame_b, s.frame_a2);
  connect(l.frame_b, f.frame_a);
  Manipulator robot;
  connect(robot, base);
  robot.init();
  const Model& m = robot.model();
  Data d(m);
  const VectorX x = vec1(0.3);
  const auto calls = [&] {
    rnea(m, d, x, x, x);
    aba(m, d, x, x, x);
    crba(m, d, x);
    potentialEnergy(m, d, x);
  };
  calls();  // the first crba sizes the mass matrix (set-up)
  EXPECT_EQ(test::allocationsDuring(calls), 0u);
}

}  // namespace
