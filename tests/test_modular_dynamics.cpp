// Configuration-independent closed-form dynamics (accessibility-matrix
// Newton-Euler on se(3)) against rnea/crba on random trees of random joints and
// on random modular assemblies; Mdot - 2C skew-symmetric with Mdot by finite
// differences along qd.
#include <gtest/gtest.h>

#include "modyn/modular/closed_form_dynamics.hpp"
#include "modyn/modular/model_builder.hpp"
#include "modyn/modyn.hpp"
#include "support/test_models.hpp"

using namespace modyn;
using namespace modyn::modular;

namespace {

// prefix + k, appended (GCC 12 warns falsely about "L" + std::to_string(k)).
std::string named(const char* prefix, int k) { return std::string(prefix).append(std::to_string(k)); }

// A random serial-or-branching assembly of random modules (as in test_modular_poe).
std::unique_ptr<Manipulator> randomAssembly(std::mt19937_64& rng, int njoints, PoeModel& poe) {
  Catalogue cat;
  cat.name = "random";
  LinkModule base;
  base.name = "BASE";
  base.kind = LinkModuleKind::Base;
  base.ports = {test::randomTransform(rng), test::randomTransform(rng)};
  cat.links.push_back(base);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 3; ++k) {
    LinkModule l;
    l.name = named("L", k);
    l.mass = test::randomMassProperties(rng);
    for (int p = 0; p < 3; ++p) l.ports.push_back(test::randomTransform(rng));
    cat.links.push_back(l);
    JointModule j;
    j.name = named("J", k);
    j.kind = k == 2 ? JointKind::Prismatic : JointKind::Revolute;
    j.axis = test::randomTransform(rng).R.col(1);
    j.input = test::randomTransform(rng);
    j.output = test::randomTransform(rng);
    j.housing = test::randomMassProperties(rng);
    j.rotor = test::randomMassProperties(rng);
    j.gear = Gear{1.0 + 50.0 * u(rng), 1e-4 * u(rng), 0.3 * u(rng), 0.2 * u(rng)};
    cat.joints.push_back(j);
  }
  AssemblySpec spec;
  spec.base = "b";
  spec.links.push_back({"b", "BASE", 0});
  std::vector<std::vector<bool>> used{{false, false}};
  std::vector<std::array<int, 3>> edges;  // parent row, parent port, child port
  for (int c = 0; c < njoints; ++c) {
    std::vector<std::pair<int, int>> free;
    for (size_t r = 0; r < used.size(); ++r)
      for (size_t p = 0; p < used[r].size(); ++p)
        if (!used[r][p]) free.emplace_back(static_cast<int>(r), static_cast<int>(p));
    const auto [row, port] = free[std::uniform_int_distribution<size_t>(0, free.size() - 1)(rng)];
    used[static_cast<size_t>(row)][static_cast<size_t>(port)] = true;
    const int in = std::uniform_int_distribution<int>(0, 2)(rng);
    std::vector<bool> mine(3, false);
    mine[static_cast<size_t>(in)] = true;
    used.push_back(mine);
    spec.links.push_back({named("l", c), named("L", std::uniform_int_distribution<int>(0, 2)(rng)), 0});
    spec.joints.push_back({named("j", c), named("J", std::uniform_int_distribution<int>(0, 2)(rng)), 0});
    edges.push_back({row, port + 1, in + 1});
  }
  spec.aim.setZero(spec.rows(), spec.cols());
  for (int c = 0; c < spec.cols(); ++c) {
    spec.aim(edges[static_cast<size_t>(c)][0], c) = edges[static_cast<size_t>(c)][1];
    spec.aim(c + 1, c) = edges[static_cast<size_t>(c)][2];
  }
  const KinematicGraph g = buildKinematicGraph(cat, spec);
  poe = poeFromAssembly(cat, spec, g);
  return buildManipulator(planComponents(cat, spec, g));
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
        << mine.transpose() << "\n" << tau.transpose();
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
  for (const auto& [c, a] : {std::pair{"modules_catalog.yaml", "modular_6dof_assembly.yaml"},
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
  for (int k = 0; k < 20; ++k) {
    test::RandomTreeOptions o;
    o.joints = 2 + k % 8;
    auto robot = test::randomTree(rng, o);
    const PoeModel poe = poeFromModel(robot->model());
    const int n = poe.size();
    const VectorX q = test::randomVector(rng, n), qd = test::randomVector(rng, n);
    const double h = 1e-6;
    const MatrixX Mdot =
        (closedFormDynamics(poe, q + h * qd, qd).M - closedFormDynamics(poe, q - h * qd, qd).M) / (2 * h);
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
  Eigen::MatrixXi A(7, 7);  // lift, left yaw/pitch/slide, right yaw/pitch/slide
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
