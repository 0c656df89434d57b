// The 4-axis palletizer (models/palletizer.yaml, examples/palletizer.hpp): two
// coupled parallelogram loops, R6 solved from the lower one, then R4 from the
// upper one. Checked: the C++ and YAML models are the same; over 10,000 random
// independent configurations the rods close to 1e-12, the flange's z axis stays
// vertical to 1e-12 and the dependent angles equal the parallelogram's closed
// form (R6 = -R2, R4 = -R2 - R3); Jacobians against finite differences; the
// dynamics by the power balance and ABA inverting RNEA.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <random>

#include "../examples/palletizer.hpp"
#include "modyn/ik/numerical_ik.hpp"
#include "modyn/math/lie.hpp"
#include "modyn/modyn.hpp"
#include "support/sanitizers.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

std::unique_ptr<Manipulator> loadPalletizer() {
  return loadYaml(test::sourcePath("models/palletizer.yaml"));
}

// q = [R1, R2, R3, R5]: R1, R5 any angle, R2 and R3 within +-0.5 rad of the zero pose.
VectorX randomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> any(-M_PI, M_PI), mid(-0.5, 0.5);
  VectorX q(4);
  q << any(rng), mid(rng), mid(rng), any(rng);
  return q;
}

TEST(Palletizer, LoopsAndSolutionOrder) {
  const auto robot = loadPalletizer();
  const Model& m = robot->model();
  EXPECT_EQ(m.jointNamesInOrder(), (std::vector<std::string>{"R1", "R2", "R3", "R5"}));
  ASSERT_EQ(m.loops.size(), 2u);
  EXPECT_EQ(m.loops[0].rod, "lower_rod");
  EXPECT_EQ(m.joint_names[m.loops[0].joint], "R6");  // loop 1 gives R6,
  EXPECT_EQ(m.loops[1].rod, "upper_rod");
  EXPECT_EQ(m.joint_names[m.loops[1].joint], "R4");  // then loop 2 gives R4
  EXPECT_NEAR(m.loops[0].length, 1.25, 1e-15);
  EXPECT_NEAR(m.loops[1].length, 1.40, 1e-15);
  EXPECT_TRUE(m.hasFrame("flange"));
}

TEST(Palletizer, CppAndYamlAreTheSameModel) {
  const auto yaml = loadPalletizer();
  const auto cpp = examples::buildPalletizer();
  const Model& a = yaml->model();
  const Model& b = cpp->model();
  ASSERT_EQ(a.jointNamesInOrder(), b.jointNamesInOrder());
  Data da(a), db(b);
  std::mt19937_64 rng(1);
  for (int t = 0; t < 20; ++t) {
    const VectorX q = randomPose(rng), v = test::randomVector(rng, 4),
                  acc = test::randomVector(rng, 4);
    forwardKinematics(a, da, q);
    forwardKinematics(b, db, q);
    updateFramePlacements(a, da);
    updateFramePlacements(b, db);
    for (size_t f = 0; f < a.frames.size(); ++f) {
      if (!b.hasFrame(a.frames[f].name)) continue;
      const int fb = b.frameId(a.frames[f].name);
      EXPECT_LT((da.oMf[f].matrix() - db.oMf[fb].matrix()).norm(), 1e-12) << a.frames[f].name;
    }
    EXPECT_LT((rnea(a, da, q, v, acc) - rnea(b, db, q, v, acc)).norm(), 1e-9);
    EXPECT_LT(test::maxAbsDiff(crba(a, da, q), crba(b, db, q)), 1e-10);
  }
}

TEST(Palletizer, TenThousandPosesCloseWithTheFlangeLevel) {
  const auto robot = loadPalletizer();
  const Model& m = robot->model();
  Data d(m);
  const int flange = m.frameId("flange");
  const int R2 = m.jointId("R2"), R3 = m.jointId("R3"), R4 = m.jointId("R4"), R6 = m.jointId("R6");
  std::mt19937_64 rng(2);
  double residual = 0.0, level = 0.0, r6 = 0.0, r4 = 0.0;
  for (int t = 0; t < 10000; ++t) {
    const VectorX q = randomPose(rng);
    forwardKinematics(m, d, q);
    for (const LoopClosure& l : m.loops) {
      const double L = (d.oMi[l.body_a].act(l.point_a) - d.oMi[l.body_b].act(l.point_b)).norm();
      residual = std::max(residual, std::abs(L - l.length));
    }
    const Transform& T = updateFramePlacement(m, d, flange);
    level = std::max(level, (T.R.col(2) - Vector3::UnitZ()).norm());
    const double q2 = d.q_tree(m.idx_q[R2]), q3 = d.q_tree(m.idx_q[R3]);
    r6 = std::max(r6, std::abs(std::remainder(d.q_tree(m.idx_q[R6]) + q2, 2 * M_PI)));
    r4 = std::max(r4, std::abs(std::remainder(d.q_tree(m.idx_q[R4]) + q2 + q3, 2 * M_PI)));
  }
  EXPECT_LT(residual, 1e-12);
  EXPECT_LT(level, 1e-12);
  EXPECT_LT(r6, 1e-12);
  EXPECT_LT(r4, 1e-12);
  std::printf(
      "palletizer, 10000 poses: rod residual %.1e m, flange z tilt %.1e, R6 %.1e, R4 %.1e rad\n",
      residual, level, r6, r4);
}

TEST(Palletizer, JacobianAndDynamics) {
  const auto robot = loadPalletizer();
  const Model& m = robot->model();
  Data d(m);
  const int flange = m.frameId("flange");
  std::mt19937_64 rng(3);
  for (int t = 0; t < 10; ++t) {
    const VectorX q = randomPose(rng), v = test::randomVector(rng, 4),
                  a = test::randomVector(rng, 4);
    const MatrixX J = computeFrameJacobian(m, d, q, flange);
    for (int k = 0; k < 4; ++k) {
      const double h = 1e-6;
      VectorX qp = q, qm = q;
      qp(k) += h;
      qm(k) -= h;
      const Vector3 pp =
          framePlacement(m, d, qp, flange).p;  // a copy: the next call overwrites data.oMf
      const Vector3 pm = framePlacement(m, d, qm, flange).p;
      const Vector3 dp = (pp - pm) / (2 * h);
      EXPECT_LT((J.col(k).head<3>() - dp).norm(), 1e-7) << "column " << k;
    }
    // The flange turns about z only.
    EXPECT_LT(J.block(3, 0, 2, 4).norm(), 1e-12);
    const VectorX tau = rnea(m, d, q, v, a);
    EXPECT_LT((aba(m, d, q, v, tau) - a).norm(), 1e-9);
    // Power balance along q(s) = q + v s + a s^2 / 2 at s = 0.
    const auto energy = [&](double s) {
      const VectorX qs = q + v * s + 0.5 * a * s * s, vs = v + a * s;
      return kineticEnergy(m, d, qs, vs) + potentialEnergy(m, d, qs);
    };
    const double h = 1e-5, dE = (energy(h) - energy(-h)) / (2 * h);
    EXPECT_NEAR(tau.dot(v), dE, 1e-6 * (1 + std::abs(dE)));
  }
}

// Closed-loop results are a function of the inputs alone: a Data that has
// evaluated other states before gives the same bits as a fresh one.
TEST(Palletizer, ReusedAndFreshDataAgreeBitwise) {
  const auto robot = loadPalletizer();
  const Model& m = robot->model();
  Data reused(m);
  const int flange = m.frameId("flange");
  std::mt19937_64 rng(11);
  const auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), sizeof(double) * x.size()) == 0;
  };
  int differing = 0;
  for (int t = 0; t < 192; ++t) {
    const VectorX q = randomPose(rng), v = test::randomVector(rng, 4),
                  a = test::randomVector(rng, 4);
    Data fresh(m);
    differing += !same(rnea(m, reused, q, v, a), rnea(m, fresh, q, v, a));
    const VectorX tau = rnea(m, fresh, q, v, a);
    Data fresh2(m);
    differing += !same(aba(m, reused, q, v, tau), aba(m, fresh2, q, v, tau));
    Data fresh3(m);
    differing += !same(crba(m, reused, q), crba(m, fresh3, q));
    Data fresh4(m);
    differing += !same(computeFrameJacobian(m, reused, q, flange),
                       computeFrameJacobian(m, fresh4, q, flange));
  }
  EXPECT_EQ(differing, 0);
}

// The numeric closure gives the closed forms' answers on both loops (the
// upper one needs the lower one's R6), and its results too are the same
// bitwise from a reused Data as from a fresh one.
TEST(Palletizer, NumericClosureGivesTheClosedFormsAnswers) {
  const auto exact = loadPalletizer();
  auto numeric = loadPalletizer();
  numeric->options().closure_method = ClosureMethod::Numeric;
  numeric->init();
  const Model& me = exact->model();
  const Model& mn = numeric->model();
  ASSERT_EQ(mn.closure_groups.size(), 2u);
  EXPECT_FALSE(mn.closure_groups[0].analytic);
  EXPECT_EQ(mn.joint_names[mn.loops[0].joint], "R6");
  Data de(me), dn(mn), reused(mn);
  const int flange = me.frameId("flange");
  std::mt19937_64 rng(21);
  int differing = 0;
  for (int t = 0; t < 200; ++t) {
    const VectorX q = randomPose(rng), v = test::randomVector(rng, 4),
                  a = test::randomVector(rng, 4);
    forwardKinematics(me, de, q, v, a);
    forwardKinematics(mn, dn, q, v, a);
    EXPECT_LT((de.q_tree - dn.q_tree).norm(), 1e-12);
    EXPECT_LT((de.G_tree - dn.G_tree).norm(), 1e-12);
    EXPECT_LT((de.a_tree - dn.a_tree).norm(), 1e-11 * (1 + de.a_tree.norm()));
    EXPECT_LT(
        (computeFrameJacobian(me, de, q, flange) - computeFrameJacobian(mn, dn, q, flange)).norm(),
        1e-12);
    const VectorX te = rnea(me, de, q, v, a), tn = rnea(mn, dn, q, v, a);
    EXPECT_LT((te - tn).norm(), 1e-12 * (1 + te.norm()));
    EXPECT_LT((crba(me, de, q) - crba(mn, dn, q)).norm(), 1e-12 * (1 + crba(me, de, q).norm()));
    Data fresh(mn);
    const VectorX& r = rnea(mn, reused, q, v, a);
    const VectorX& f = rnea(mn, fresh, q, v, a);
    differing += std::memcmp(r.data(), f.data(), sizeof(double) * 4) != 0;
  }
  EXPECT_EQ(differing, 0);
}

// Inverse kinematics through the loops: the unknowns are R1, R2, R3 and R5
// (R2 and R3 move the flange through R4, which the loops solve). Targets are
// the flange poses of random configurations within the limits where the loops
// close; every solution is checked by forward kinematics on a fresh Data.
TEST(Palletizer, NumericalIkSolvesReachableFlangePoses) {
  const auto robot = loadPalletizer();
  const Model& m = robot->model();
  const int flange = m.frameId("flange");
  // Restarts bounded by count, not by time, so that the result does not
  // depend on the machine's load.
  IkOptions o;
  o.time_budget = std::chrono::seconds(10);
  o.max_restarts = 20;
  NumericalIk ik(m, flange, o);
  std::mt19937_64 rng(17);
  Data d(m), check(m);
  IkResult r;
  int tried = 0, solved = 0;
  double worst = 0.0;
  const int targets = test::releaseOr(10000, 1000);  // 1000 under the sanitizers
  while (tried < targets) {
    VectorX q;
    Transform target;
    test::randomPalletizerFlangeTarget(m, d, flange, rng, q, target);
    ++tried;
    if (!ik.solve(target, VectorX::Zero(4), r)) continue;
    ++solved;
    const Transform& T = framePlacement(m, check, r.q, flange);
    worst = std::max(worst, (T.p - target.p).norm() + logSO3(target.R * T.R.transpose()).norm());
    EXPECT_TRUE(ik.withinLimits(r.q, 1e-12));
  }
  EXPECT_GE(solved, tried - tried / 1000) << "of " << tried;  // at least 99.9 %
  std::printf("palletizer numerical IK: %d of %d flange poses solved\n", solved, tried);
  EXPECT_LT(worst, 3e-6);
}

// Partial kinematics solves only the loops a frame's pose needs: none for the
// turret, the lower one for the plate, both for the flange; the poses are
// those of full forward kinematics, bit for bit.
TEST(Palletizer, PartialKinematicsSolvesOnlyTheLoopsItNeeds) {
  const auto robot = loadPalletizer();
  const Model& m = robot->model();
  Data full(m), part(m);
  std::mt19937_64 rng(23);
  for (int t = 0; t < 20; ++t) {
    const VectorX q = randomPose(rng);
    forwardKinematics(m, full, q);
    updateFramePlacements(m, full);
    for (const auto& [frame, groups] :
         {std::pair<const char*, int>{"turret", 0}, {"plate", 1}, {"flange", 2}}) {
      const int f = m.frameId(frame);
      const Transform& T = framePlacement(m, part, q, f);
      EXPECT_EQ(part.groups_solved, groups) << frame;
      EXPECT_EQ(std::memcmp(T.p.data(), full.oMf[f].p.data(), sizeof(double) * 3), 0) << frame;
      EXPECT_EQ(std::memcmp(T.R.data(), full.oMf[f].R.data(), sizeof(double) * 9), 0) << frame;
      const MatrixX J = computeFrameJacobian(m, part, q, f);
      EXPECT_EQ(J, computeFrameJacobian(m, full, q, f)) << frame;
    }
  }
}

// Released from rest without its joint limits the palletizer falls until its
// upper parallelogram folds flat (a singular configuration, where the crossed
// branch meets it): the energy is held until then, and the simulation stops
// there with an error naming the rod instead of going on on either branch.
// (With the limits acting it bounces on them: test_simulation_limits.cpp.)
TEST(Palletizer, PassiveSimulationHoldsItsEnergyAndStopsAtTheSingularity) {
  const auto robot = loadPalletizer();
  const Model& m = robot->model();
  Data d(m);
  SimulatorOptions no_limits;
  no_limits.limits.mode = JointLimitMode::Off;
  Simulator sim(m, Integrator::RK4, 1e-4, no_limits);
  sim.setState(VectorX::Zero(4), VectorX::Zero(4));
  const double e0 = kineticEnergy(m, d, sim.q(), sim.v()) + potentialEnergy(m, d, sim.q());
  double worst = 0.0;
  try {
    for (int k = 0; k < 20000; ++k) {
      sim.step();
      const double e = kineticEnergy(m, d, sim.q(), sim.v()) + potentialEnergy(m, d, sim.q());
      worst = std::max(worst, std::abs(e - e0) / std::abs(e0));
    }
    ADD_FAILURE() << "no singular configuration in 2 s";
  } catch (const ClosureError& e) {
    EXPECT_NE(std::string(e.what()).find("connecting rod 'upper_rod' is at a singular"),
              std::string::npos)
        << e.what();
    EXPECT_GT(sim.time(), 0.5);
  }
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
