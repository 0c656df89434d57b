// Configuration-independent closed-form dynamics (accessibility-matrix
// Newton-Euler on se(3)) against rnea/crba on random trees of random joints and
// on random modular assemblies; Mdot - 2C skew-symmetric with Mdot by finite
// differences along qd.
#include <gtest/gtest.h>

#include "modyn/modular/closed_form_dynamics.hpp"
#include "modyn/modular/model_builder.hpp"
#include "modyn/modyn.hpp"
#include "support/random_assembly.hpp"
#include "support/test_models.hpp"

using namespace modyn;
using namespace modyn::modular;

namespace {

// A random assembly's model and its POE form.
std::unique_ptr<Manipulator> randomAssembly(std::mt19937_64& rng, int njoints, PoeModel& poe) {
  const test::RandomAssembly r = test::randomAssembly(rng, njoints);
  const KinematicGraph g = buildKinematicGraph(r.catalogue, r.spec);
  poe = poeFromAssembly(r.catalogue, r.spec, g);
  return buildManipulator(planComponents(r.catalogue, r.spec, g));
}

// tau = M qdd + C qd + N + friction equals rnea, M equals crba, N the gravity.
void expectEqualsRnea(const Model& m, const PoeModel& poe, std::mt19937_64& rng) {
  Data d(m);
  for (int trial = 0; trial < 10; ++trial) {
    const VectorX q = 2.0 * test::randomVector(rng, m.nq), qd = 2.0 * test::randomVector(rng, m.nv),
                  qdd = 3.0 * test::randomVector(rng, m.nv);
    const ClosedFormDynamics cf = closedFormDynamics(poe, q, qd);
    const MatrixX M = crba(m, d, q);
    const double scale = std::max(1.0, M.cwiseAbs().maxCoeff());
    EXPECT_LT(test::maxAbsDiff(cf.M, M), 1e-12 * scale);
    const VectorX tau = rnea(m, d, q, qd, qdd);
    const VectorX mine = cf.M * qdd + cf.C * qd + cf.N + cf.friction;
    EXPECT_LT(test::maxAbsDiff(mine, tau), 1e-12 * std::max(1.0, tau.cwiseAbs().maxCoeff()))
        << mine.transpose() << "\n"
        << tau.transpose();
    const VectorX g = computeGeneralizedGravity(m, d, q);
    EXPECT_LT(test::maxAbsDiff(cf.N, g), 1e-12 * std::max(1.0, g.cwiseAbs().maxCoeff()));
  }
}

}  // namespace

TEST(ModularClosedForm, RandomTreesEqualRneaAndCrba) {
  std::mt19937_64 rng(43);
  for (int k = 0; k < 30; ++k) {
    test::RandomTreeOptions o;
    o.joints = 1 + k % 10;
    auto robot = test::randomTree(rng, o);
    expectEqualsRnea(robot->model(), poeFromModel(robot->model()), rng);
  }
}

TEST(ModularClosedForm, RandomAssembliesEqualRneaAndCrba) {
  std::mt19937_64 rng(47);
  for (int k = 0; k < 20; ++k) {
    PoeModel poe;
    auto robot = randomAssembly(rng, 1 + k % 8, poe);
    expectEqualsRnea(robot->model(), poe, rng);
  }
}

TEST(ModularClosedForm, ExamplesEqualRneaAndCrba) {
  std::mt19937_64 rng(53);
  for (const auto& [c, a] :
       {std::pair{"modules_catalog.yaml", "modular_6dof_assembly.yaml"},
        std::pair{"two_branch_catalog.yaml", "two_branch_aim_assembly.yaml"}}) {
    const Catalogue cat = loadCatalogue(test::sourcePath(std::string("models/") + c));
    const AssemblySpec spec = loadAssembly(test::sourcePath(std::string("models/") + a));
    const KinematicGraph g = buildKinematicGraph(cat, spec);
    auto robot = buildManipulator(planComponents(cat, spec, g));
    expectEqualsRnea(robot->model(), poeFromAssembly(cat, spec, g), rng);
  }
}

TEST(ModularClosedForm, MdotMinusTwoCIsSkewSymmetric) {
  std::mt19937_64 rng(59);
  for (int k = 0; k < 30; ++k) {
    PoeModel poe;
    std::unique_ptr<Manipulator> robot;
    if (k % 3 == 2) {  // every third a random assembly (with drives), else a random tree
      robot = randomAssembly(rng, 2 + k % 7, poe);
    } else {
      test::RandomTreeOptions o;
      o.joints = 2 + k % 8;
      robot = test::randomTree(rng, o);
      poe = poeFromModel(robot->model());
    }
    const int n = poe.size();
    const VectorX q = test::randomVector(rng, n), qd = test::randomVector(rng, n);
    const double h = 1e-6;
    const MatrixX Mdot =
        (closedFormDynamics(poe, q + h * qd, qd).M - closedFormDynamics(poe, q - h * qd, qd).M) /
        (2 * h);
    const MatrixX C = closedFormDynamics(poe, q, qd).C;
    const MatrixX K = Mdot - 2 * C;
    const double scale = std::max(1.0, Mdot.cwiseAbs().maxCoeff());
    EXPECT_LT((K + K.transpose()).cwiseAbs().maxCoeff(), 1e-7 * scale) << K;
    // The check tells C from other matrices with the same C qd: adding u w^T
    // with w^T qd = 0 keeps C qd and breaks the skew symmetry.
    if (n > 1) {
      const VectorX u = test::randomVector(rng, n);
      VectorX w = test::randomVector(rng, n);
      w -= w.dot(qd) / qd.squaredNorm() * qd;
      const MatrixX Kw = Mdot - 2 * (C + u * w.transpose());
      EXPECT_LT(((C + u * w.transpose()) * qd - C * qd).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_GT((Kw + Kw.transpose()).cwiseAbs().maxCoeff(), 1e-3);
    }
  }
}

TEST(ModularClosedForm, AccessibilityMatrixOfTheTwoBranchTree) {
  const Catalogue cat = loadCatalogue(test::sourcePath("models/two_branch_catalog.yaml"));
  const AssemblySpec spec = loadAssembly(test::sourcePath("models/two_branch_aim_assembly.yaml"));
  const PoeModel poe = poeFromAssembly(cat, spec, buildKinematicGraph(cat, spec));
  Eigen::MatrixXi A(7, 7);   // lift, left yaw/pitch/slide, right yaw/pitch/slide
  A << 1, 0, 0, 0, 0, 0, 0,  //
      1, 1, 0, 0, 0, 0, 0,   //
      1, 1, 1, 0, 0, 0, 0,   //
      1, 1, 1, 1, 0, 0, 0,   //
      1, 0, 0, 0, 1, 0, 0,   //
      1, 0, 0, 0, 1, 1, 0,   //
      1, 0, 0, 0, 1, 1, 1;
  EXPECT_EQ(accessibilityMatrix(poe), A);
  const ClosedFormDynamics cf = closedFormDynamics(poe, VectorX::Zero(7), VectorX::Zero(7));
  // The branches do not couple: the blocks of G between them are zero.
  EXPECT_EQ(cf.G.block(6 * 4, 6 * 1, 18, 18).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(cf.M.block(4, 1, 3, 3).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_THROW(closedFormDynamics(poe, VectorX::Zero(6), VectorX::Zero(7)), ArgumentError);
}
