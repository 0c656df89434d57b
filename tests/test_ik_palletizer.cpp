// Closed-form IK of the palletizer (models/palletizer.yaml): found by
// findAnalyticIk as "palletizer"; on 10,000 flange poses of random
// configurations within the limits where the loops close with the flange level
// (the parallelogram branch), at least 99.9 % are solved, every solution reproduces the target on a
// fresh Data to 1e-9 and the generating configuration is among the solutions; solveNearest returns
// it when it is the nearest. Configurations where the loops close on the crossed branch (|R2 + R3|
// past about pi / 2: the flange tilts) have no solution; they are counted apart. Models of another
// kind are declined.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "../examples/palletizer.hpp"
#include "modyn/ik/analytic_ik.hpp"
#include "modyn/math/lie.hpp"
#include "modyn/modyn.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

std::string palletizerYamlText() {
  std::ifstream f(test::sourcePath("models/palletizer.yaml"));
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

double palletizerPoseError(const Transform& a, const Transform& b) {
  return (a.p - b.p).norm() + logSO3(a.R * b.R.transpose()).norm();
}

// Max wrapped angle difference.
double palletizerAngleDistance(const VectorX& a, const VectorX& b) {
  double d = 0.0;
  for (int k = 0; k < a.size(); ++k)
    d = std::max(d, std::abs(std::remainder(a(k) - b(k), 2 * M_PI)));
  return d;
}

TEST(PalletizerIk, FoundByFindAnalyticIk) {
  const auto robot = loadYaml(test::sourcePath("models/palletizer.yaml"));
  const Model& m = robot->model();
  const auto ik = findAnalyticIk(m, m.frameId("flange"));
  ASSERT_NE(ik, nullptr);
  EXPECT_STREQ(ik->name(), "palletizer");
  ASSERT_EQ(ik->size(), 4);
  std::vector<std::string> names;
  for (int b : ik->chain()) names.push_back(m.joint_names[b]);
  EXPECT_EQ(names, (std::vector<std::string>{"R1", "R2", "R3", "R5"}));
  // The C++ twin (examples/palletizer.hpp) is found alike and gives the same answers.
  const auto cpp = examples::buildPalletizer();
  const Model& mc = cpp->model();
  const auto ikc = findAnalyticIk(mc, mc.frameId("flange"));
  ASSERT_NE(ikc, nullptr);
  EXPECT_STREQ(ikc->name(), "palletizer");
  Data d(m);
  VectorX q(4), a(4), b(4);
  q << 0.3, -0.2, 0.4, 1.0;
  const Transform target = framePlacement(m, d, q, m.frameId("flange"));
  ASSERT_TRUE(ik->solveNearest(target, VectorX::Zero(4), a));
  ASSERT_TRUE(ikc->solveNearest(target, VectorX::Zero(4), b));
  EXPECT_LT((a - q).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((b - q).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(PalletizerIk, SolvesTenThousandReachableFlangePoses) {
  const auto robot = loadYaml(test::sourcePath("models/palletizer.yaml"));
  const Model& m = robot->model();
  const int flange = m.frameId("flange");
  const auto ik = makePalletizerIk(m, flange);
  std::mt19937_64 rng(29);
  Data d(m);
  std::vector<VectorX> sols;
  int tried = 0, crossed = 0, solved = 0, generating = 0, nearest_ok = 0, nearest_tried = 0;
  double worst = 0.0;
  size_t most = 0;
  while (tried < 10000) {
    VectorX q;
    Transform target;
    test::randomPalletizerFlangeTarget(m, d, flange, rng, q, target);
    const bool level = (target.R.col(2) - Vector3::UnitZ()).norm() < 1e-9;
    const int n = ik->solveAll(target, sols);
    if (!level) {
      // The loops closed on the crossed branch (nearest root past the switch):
      // the flange tilts, no closed-form solution.
      ++crossed;
      EXPECT_EQ(n, 0);
      continue;
    }
    ++tried;
    if (n == 0) continue;
    ++solved;
    most = std::max(most, sols.size());
    double nearest = 1e9;
    for (const VectorX& s : sols) {
      Data fresh(m);
      worst = std::max(worst, palletizerPoseError(framePlacement(m, fresh, s, flange), target));
      for (int b : ik->chain()) {
        EXPECT_GE(s(m.idx_q[b]), m.limits[b].lower);
        EXPECT_LE(s(m.idx_q[b]), m.limits[b].upper);
      }
      nearest = std::min(nearest, palletizerAngleDistance(s, q));
    }
    generating += nearest < 1e-8;
    // solveNearest from the generating configuration gives it back (R5 may
    // be q5 + 2 pi m within its +-6.28 limits: the nearest is q5 itself).
    if (tried % 10 == 0) {
      ++nearest_tried;
      VectorX qn;
      if (ik->solveNearest(target, q, qn) && (qn - q).cwiseAbs().maxCoeff() < 1e-8) ++nearest_ok;
    }
  }
  EXPECT_GE(solved, 9990) << "of " << tried;
  EXPECT_GE(generating, 9990) << "of " << tried;
  EXPECT_EQ(nearest_ok, nearest_tried);
  EXPECT_LT(worst, 1e-9);
  EXPECT_LE(most, 4u);
  EXPECT_LT(crossed, tried / 20);
  std::printf(
      "palletizer closed form: %d/%d level targets solved, generating q found %d, worst %.1e; "
      "%d tilted targets (crossed branch) declined\n",
      solved, tried, generating, worst, crossed);
}

TEST(PalletizerIk, UnreachableAndTiltedTargetsHaveNoSolution) {
  const auto robot = loadYaml(test::sourcePath("models/palletizer.yaml"));
  const Model& m = robot->model();
  const int flange = m.frameId("flange");
  const auto ik = makePalletizerIk(m, flange);
  Data d(m);
  const Transform level = framePlacement(m, d, VectorX::Zero(4), flange);
  std::vector<VectorX> sols;
  EXPECT_GE(ik->solveAll(level, sols), 1);
  Transform far = level;
  far.p = Vector3(10.0, 0.0, 1.0);
  EXPECT_EQ(ik->solveAll(far, sols), 0);
  Transform tilted = level;
  tilted.R = expSO3(Vector3(0.2, 0.0, 0.0)) * level.R;
  EXPECT_EQ(ik->solveAll(tilted, sols), 0);
  VectorX q = VectorX::Constant(4, 0.123);
  EXPECT_FALSE(ik->solveNearest(tilted, VectorX::Zero(4), q));
  EXPECT_EQ(q, VectorX::Constant(4, 0.123));
}

TEST(PalletizerIk, DeclinesOtherModels) {
  // Serial arms: no loops.
  const auto ur5 = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  EXPECT_THROW(makePalletizerIk(ur5->model(), ur5->model().frameId("tool0")), ArgumentError);
  EXPECT_STREQ(findAnalyticIk(ur5->model(), ur5->model().frameId("tool0"))->name(), "ur");
  // The palletizer's chain as a serial 4R arm (the open-chain twin).
  {
    std::string text = R"(name: four_r
components:
  - {name: base, type: base}
  - {name: R1, type: revolute, axis: z}
  - {name: turret, type: link, placement: {xyz: [0.35, 0, 0.75]}, mass: 1.0}
  - {name: R2, type: revolute, axis: y}
  - {name: lower_arm, type: link, placement: {xyz: [0, 0, 1.25]}, mass: 1.0}
  - {name: R3, type: revolute, axis: y}
  - {name: upper_arm, type: link, placement: {xyz: [1.40, 0, -0.25]}, mass: 1.0}
  - {name: R5, type: revolute, axis: z}
  - {name: flange, type: link, mass: 1.0}
connect:
  - [base, R1, turret, R2, lower_arm, R3, upper_arm, R5, flange]
)";
    const auto four = loadYamlString(text);
    const Model& m = four->model();
    EXPECT_THROW(makePalletizerIk(m, m.frameId("flange")), ArgumentError);
    EXPECT_EQ(findAnalyticIk(m, m.frameId("flange")), nullptr);
  }
  // The palletizer itself, at a frame three joints move.
  const auto pal = loadYaml(test::sourcePath("models/palletizer.yaml"));
  const Model& pm = pal->model();
  EXPECT_EQ(findAnalyticIk(pm, pm.frameId("upper_arm")), nullptr);
  // The palletizer with its last axis horizontal (x): not vertical, and R5 tilts the flange.
  std::string text = palletizerYamlText();
  const std::string r5 = "{name: R5, type: revolute, axis: z";
  text.replace(text.find(r5), r5.size(), "{name: R5, type: revolute, axis: x");
  const auto tilted = loadYamlString(text);
  const Model& tm = tilted->model();
  EXPECT_THROW(makePalletizerIk(tm, tm.frameId("flange")), ArgumentError);
  EXPECT_EQ(findAnalyticIk(tm, tm.frameId("flange")), nullptr);
  // Upper parallelogram broken (the rod pivot on the wrist moved): the loops
  // still close but no longer keep the flange level.
  text = palletizerYamlText();
  const std::string pivot = "rod_pivot: {xyz: [0, 0, 0.25]}";
  text.replace(text.find(pivot), pivot.size(), "rod_pivot: {xyz: [0.05, 0, 0.25]}");
  const auto broken = loadYamlString(text);
  const Model& bm = broken->model();
  EXPECT_THROW(makePalletizerIk(bm, bm.frameId("flange")), ArgumentError);
  EXPECT_EQ(findAnalyticIk(bm, bm.frameId("flange")), nullptr);
}

}  // namespace
