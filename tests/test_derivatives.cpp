// Analytic derivatives of the dynamics (computeRneaDerivatives,
// computeAbaDerivatives) against central finite differences of rnea and aba
// on the configuration manifold (q (+) h e_k, integrate), on the shared robots,
// random trees of every joint kind, a universal joint, mimic couplings, joint
// drives and springs, linear springs, loads and external wrenches; d tau / d a
// = M (crba), d qdd / d tau = M^-1; no allocation; closed loops refused.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

using test::randomVector;

constexpr double kDerivStep = 1e-6;  // central differences: truncation ~h^2, rounding ~1e-16/h

struct DerivFd {
  MatrixX dq, dv, dx;  // dx: d / d a (rnea) or d / d tau (aba)
};

// Central differences of f(q, v, x) (an nv-vector) along the tangent of q, v and x.
template <class F>
DerivFd derivCentral(const Model& m, const VectorX& q, const VectorX& v, const VectorX& x, F f) {
  DerivFd out{MatrixX(m.nv, m.nv), MatrixX(m.nv, m.nv), MatrixX(m.nv, m.nv)};
  const double h = kDerivStep;
  for (int k = 0; k < m.nv; ++k) {
    const VectorX e = VectorX::Unit(m.nv, k);
    out.dq.col(k) = (f(integrate(m, q, e * h), v, x) - f(integrate(m, q, e * -h), v, x)) / (2 * h);
    out.dv.col(k) = (f(q, v + e * h, x) - f(q, v - e * h, x)) / (2 * h);
    out.dx.col(k) = (f(q, v, x + e * h) - f(q, v, x - e * h)) / (2 * h);
  }
  return out;
}

// Max abs difference relative to 1 + the largest entry of the finite differences.
double derivErr(const MatrixX& analytic, const MatrixX& fd) {
  return test::maxAbsDiff(analytic, fd) / (1.0 + fd.cwiseAbs().maxCoeff());
}

// Checks both derivative functions at (q, v, a) against finite differences;
// returns the largest error seen (relative, see derivErr).
double derivCheck(const Model& m, const VectorX& q, const VectorX& v, const VectorX& a,
                  const BodyForces* fext = nullptr) {
  Data d(m), dfd(m);
  auto tauOf = [&](const VectorX& qq, const VectorX& vv, const VectorX& aa) -> VectorX {
    return fext != nullptr ? rnea(m, dfd, qq, vv, aa, *fext) : rnea(m, dfd, qq, vv, aa);
  };
  const DerivFd fd = derivCentral(m, q, v, a, tauOf);
  if (fext != nullptr)
    computeRneaDerivatives(m, d, q, v, a, *fext);
  else
    computeRneaDerivatives(m, d, q, v, a);
  double worst = std::max(derivErr(d.dtau_dq, fd.dq), derivErr(d.dtau_dv, fd.dv));
  EXPECT_LT(derivErr(d.dtau_dq, fd.dq), 1e-6) << m.name << " d tau / d q";
  EXPECT_LT(derivErr(d.dtau_dv, fd.dv), 1e-6) << m.name << " d tau / d v";
  // d tau / d a is M: the one computed along, crba's, and the differences'.
  const MatrixX M = d.M;
  EXPECT_LT(test::maxAbsDiff(M, crba(m, dfd, q)), 1e-12 * (1.0 + M.norm())) << m.name;
  EXPECT_LT(derivErr(M, fd.dx), 1e-6) << m.name << " d tau / d a";

  const VectorX tau = tauOf(q, v, a);
  auto qddOf = [&](const VectorX& qq, const VectorX& vv, const VectorX& tt) -> VectorX {
    return fext != nullptr ? aba(m, dfd, qq, vv, tt, *fext) : aba(m, dfd, qq, vv, tt);
  };
  const DerivFd fa = derivCentral(m, q, v, tau, qddOf);
  if (fext != nullptr)
    computeAbaDerivatives(m, d, q, v, tau, *fext);
  else
    computeAbaDerivatives(m, d, q, v, tau);
  EXPECT_LT((d.ddq - a).norm(), 1e-8 * (1.0 + a.norm())) << m.name << " qdd = aba";
  EXPECT_LT(derivErr(d.ddq_dq, fa.dq), 1e-6) << m.name << " d qdd / d q";
  EXPECT_LT(derivErr(d.ddq_dv, fa.dv), 1e-6) << m.name << " d qdd / d v";
  EXPECT_LT(derivErr(d.ddq_dtau, fa.dx), 1e-6) << m.name << " d qdd / d tau";
  EXPECT_LT(test::maxAbsDiff(d.ddq_dtau * M, MatrixX::Identity(m.nv, m.nv)), 1e-9) << m.name;
  worst = std::max(
      {worst, derivErr(d.ddq_dq, fa.dq), derivErr(d.ddq_dv, fa.dv), derivErr(d.ddq_dtau, fa.dx)});
  // MODYN_DERIV_VERBOSE=1: the sizes of the derivatives and the largest error, per check.
  if (std::getenv("MODYN_DERIV_VERBOSE") != nullptr)
    std::printf("%s nv %d: |dtau_dq| %.3g |dtau_dv| %.3g |ddq_dq| %.3g, worst error %.2e\n",
                m.name.c_str(), m.nv, fd.dq.cwiseAbs().maxCoeff(), fd.dv.cwiseAbs().maxCoeff(),
                fa.dq.cwiseAbs().maxCoeff(), worst);
  return worst;
}

class DerivSharedRobots : public ::testing::TestWithParam<std::string> {};

TEST_P(DerivSharedRobots, MatchFiniteDifferences) {
  for (const bool floating : {false, true}) {
    auto robot =
        loadModel(test::sharedPath("robots/" + GetParam() + ".urdf"), {.floating_base = floating});
    const Model& m = robot->model();
    std::mt19937_64 rng(7);
    for (int trial = 0; trial < 3; ++trial) {
      const VectorX q = randomConfiguration(m, rng), v = randomVector(rng, m.nv),
                    a = randomVector(rng, m.nv);
      derivCheck(m, q, v, a);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, DerivSharedRobots,
                         ::testing::Values("ur5", "panda", "iiwa14", "solo12", "romeo_small"));

TEST(Derivatives, RandomTreesOfEveryJointKind) {
  // Revolute and prismatic (axis-aligned and general), screw, spherical and
  // free-flyer joints, fixed joints merged into their links.
  std::mt19937_64 rng(31);
  for (int trial = 0; trial < 24; ++trial) {
    auto robot = test::randomTree(
        rng, {.joints = 1 + trial % 9, .free_flyer = trial % 2 == 1, .spherical = trial % 3 != 0});
    const Model& m = robot->model();
    const VectorX q = randomConfiguration(m, rng), v = randomVector(rng, m.nv) * 2.0,
                  a = randomVector(rng, m.nv);
    derivCheck(m, q, v, a);
  }
}

TEST(Derivatives, UniversalJoint) {
  auto robot = std::make_unique<Manipulator>("uarm");
  auto& base = robot->add<Base>("base");
  auto& r0 = robot->add<RevoluteJoint>(Axis::Z, "r0");
  auto& l0 = robot->add<Link>(
      Transform(expSO3(Vector3(0.1, -0.2, 0.3)), Vector3(0.05, 0.0, 0.3)),
      MassProperties{2.0, Vector3(0.01, 0.02, 0.15), Vector3(0.03, 0.04, 0.02).asDiagonal()}, "l0");
  auto& u = robot->add<UniversalJoint>(Vector3(1.0, 0.2, -0.1).normalized(),
                                       Vector3(0.1, 1.0, 0.3).normalized(), DRIVEN, "U");
  auto& l1 = robot->add<Link>(
      Transform(expSO3(Vector3(-0.3, 0.1, 0.2)), Vector3(0.0, 0.1, 0.4)),
      MassProperties{1.5, Vector3(0.02, 0.05, 0.2), Vector3(0.02, 0.03, 0.01).asDiagonal()}, "l1");
  connect(base.frame_b, r0.frame_a);
  connect(r0.frame_b, l0.frame_a);
  connect(l0.frame_b, u.frame_a);
  connect(u.frame_b, l1.frame_a);
  connect(*robot, base);
  robot->init();
  const Model& m = robot->model();
  ASSERT_EQ(m.nv, 3);
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 5; ++trial)
    derivCheck(m, randomConfiguration(m, rng), randomVector(rng, m.nv), randomVector(rng, m.nv));
}

TEST(Derivatives, MimicCouplings) {
  std::mt19937_64 rng(41);
  for (int trial = 0; trial < 6; ++trial) {
    auto robot = test::randomTree(rng, {.joints = 4 + trial, .free_flyer = false});
    const Model& m0 = robot->model();
    // Couple the last joint to the first and the one before to the last (a chain).
    const int n = m0.nbodies - 1;
    robot->options().mimics.push_back({m0.joint_names[n], m0.joint_names[1], 1.7, 0.2});
    robot->options().mimics.push_back({m0.joint_names[n - 1], m0.joint_names[n], -0.6, -0.1});
    robot->init();
    const Model& m = robot->model();
    ASSERT_EQ(m.nv, n - 2);
    derivCheck(m, randomConfiguration(m, rng), randomVector(rng, m.nv), randomVector(rng, m.nv));
  }
}

TEST(Derivatives, DrivesSpringsLoadsAndExternalWrenches) {
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 8; ++trial) {
    auto robot = test::randomTree(
        rng, {.joints = 3 + trial % 5, .free_flyer = trial % 2 == 1, .spherical = trial % 4 == 3});
    for (auto& c : robot->ownedComponents())
      if (c->kind() == ComponentKind::Joint) {
        static_cast<Joint&>(*c)
            .setSpring({.stiffness = 5.0 * u(rng), .rest = u(rng), .damping = 0.5 * u(rng)})
            .setGear({.ratio = 1.0 + 10.0 * u(rng),
                      .rotor_inertia = 1e-3 * u(rng),
                      .viscous = 0.3 * u(rng),
                      .coulomb = 0.2 * u(rng)});
      }
    // A damped linear spring from the world-fixed base to a link and one
    // between two links; a load in world axes and one in the link's axes.
    auto& tie = robot->add<Spring>(30.0, 0.1, 0.7, "tie");
    auto& tie2 = robot->add<Spring>(12.0, 0.3, 0.4, "tie2");
    std::string other = "l";  // appended: see test_ik_analytic.cpp on GCC 12's warning
    other += std::to_string(1 + trial % 2);
    auto* l0 = static_cast<Link*>(robot->find("l0"));
    auto* lk = static_cast<Link*>(robot->find(other));
    connect(robot->base()->frame_b, tie.frame_a1);
    connect(lk->frame_b, tie.frame_a2);
    connect(l0->frame_b, tie2.frame_a1);
    connect(lk->frame_b, tie2.frame_a2);
    auto& push = robot->add<ExternalLoad>(Vector3(3, -2, 5), Vector3(0.5, 0.1, -0.2),
                                          ExternalLoad::Axes::World, "push");
    auto& thrust = robot->add<ExternalLoad>(Vector3(1, 1, 0), Vector3(0.0, 0.3, 0.1),
                                            ExternalLoad::Axes::Local, "thrust");
    connect(lk->frame_b, push.frame_a);
    connect(l0->frame_b, thrust.frame_a);
    robot->init();
    const Model& m = robot->model();
    // Velocities away from zero: Coulomb friction's sign(v) is constant nearby.
    VectorX v = randomVector(rng, m.nv);
    for (int k = 0; k < m.nv; ++k) v(k) += v(k) > 0 ? 0.2 : -0.2;
    const VectorX q = randomConfiguration(m, rng), a = randomVector(rng, m.nv);
    BodyForces fext(static_cast<size_t>(m.nbodies));
    for (Force& f : fext) f = Force::FromVector(Vector6(randomVector(rng, 6)));
    derivCheck(m, q, v, a);
    derivCheck(m, q, v, a, &fext);
  }
}

TEST(Derivatives, AllocateNothingAfterTheFirstCall) {
  std::mt19937_64 rng(47);
  auto robot = test::randomTree(rng, {.joints = 10, .free_flyer = true, .spherical = true});
  const Model& m = robot->model();
  Data d(m);
  const VectorX q = randomConfiguration(m, rng), v = randomVector(rng, m.nv),
                a = randomVector(rng, m.nv);
  BodyForces fext(static_cast<size_t>(m.nbodies));
  computeRneaDerivatives(m, d, q, v, a);
  computeAbaDerivatives(m, d, q, v, a);
  EXPECT_EQ(test::allocationsDuring([&] {
              computeRneaDerivatives(m, d, q, v, a);
              computeRneaDerivatives(m, d, q, v, a, fext);
              computeAbaDerivatives(m, d, q, v, a);
              computeAbaDerivatives(m, d, q, v, a, fext);
            }),
            0u);
}

TEST(Derivatives, BadInputAndClosedLoopsAreRefused) {
  std::mt19937_64 rng(53);
  auto robot = test::randomTree(rng, {.joints = 4});
  const Model& m = robot->model();
  Data d(m);
  const VectorX q = randomConfiguration(m, rng), v = VectorX::Zero(m.nv);
  EXPECT_THROW(computeRneaDerivatives(m, d, q, VectorX::Zero(m.nv + 1), v), ArgumentError);
  EXPECT_THROW(computeAbaDerivatives(m, d, VectorX::Zero(m.nq + 2), v, v), ArgumentError);
  EXPECT_THROW(computeRneaDerivatives(m, d, q, v, v, BodyForces(2)), ArgumentError);
  auto other = test::randomTree(rng, {.joints = 4});
  Data wrong(other->model());
  EXPECT_THROW(computeRneaDerivatives(m, wrong, q, v, v), ArgumentError);
  // The palletizer closes loops: not supported yet, and said so.
  auto pal = loadModel(test::sourcePath("models/palletizer.yaml"));
  const Model& mp = pal->model();
  ASSERT_FALSE(mp.loops.empty());
  Data dp(mp);
  const VectorX qp = neutralConfiguration(mp), vp = VectorX::Zero(mp.nv);
  try {
    computeRneaDerivatives(mp, dp, qp, vp, vp);
    FAIL() << "closed loops accepted";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("closed loops"), std::string::npos) << e.what();
  }
  EXPECT_THROW(computeAbaDerivatives(mp, dp, qp, vp, vp), ArgumentError);
}

}  // namespace
