// Numerical inverse kinematics: targets are forward-kinematics poses of random
// configurations within the limits; every reported solution is re-checked with
// an independent forward kinematics call, and the solver must not allocate.
#include <gtest/gtest.h>

#include <cmath>

#include "modyn/ik/numerical_ik.hpp"
#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

struct RobotCase {
  const char* file;
  const char* frame;
};
const RobotCase kRobots[] = {
    {"ur5", "tool0"}, {"panda", "panda_hand_tcp"}, {"iiwa14", "iiwa_link_ee"}};

std::unique_ptr<Manipulator> load(const char* name) {
  return loadUrdf(test::sharedPath(std::string("robots/") + name + ".urdf"));
}

VectorX middle(const Model& m) {
  VectorX q = VectorX::Zero(m.nq);
  for (int i = 1; i < m.nbodies; ++i)
    if (std::isfinite(m.limits[i].lower) && std::isfinite(m.limits[i].upper))
      q(m.idx_q[i]) = 0.5 * (m.limits[i].lower + m.limits[i].upper);
  return q;
}

bool inLimits(const Model& m, const VectorX& q) {
  for (int i = 1; i < m.nbodies; ++i)
    if (q(m.idx_q[i]) < m.limits[i].lower || q(m.idx_q[i]) > m.limits[i].upper) return false;
  return true;
}

// Independent check of a solution: forward kinematics on a fresh Data.
void expectReaches(const Model& m, int frame, const Transform& target, const VectorX& q,
                   double ptol, double otol, bool orientation = true) {
  Data d(m);
  const Transform T = framePlacement(m, d, q, frame);
  EXPECT_LE((T.p - target.p).norm(), ptol);
  if (orientation) {
    const double angle = Eigen::AngleAxisd(target.R * T.R.transpose()).angle();
    EXPECT_LE(angle, otol);
  }
  EXPECT_TRUE(inLimits(m, q));
  EXPECT_TRUE(q.allFinite());
}

// Two-joint planar arm (links of 1 m) with given limits on both joints.
std::unique_ptr<Manipulator> planar2R(double lower, double upper) {
  auto robot = std::make_unique<Manipulator>("planar2r");
  auto& base = robot->add<Base>("base");
  auto& j1 = robot->add<RevoluteJoint>(Axis::Z, "j1");
  auto& l1 = robot->add<Link>(Transform::Translation({1, 0, 0}),
                              MassProperties{1.0, {0.5, 0, 0}, Matrix3::Identity() * 0.01}, "l1");
  auto& j2 = robot->add<RevoluteJoint>(Axis::Z, "j2");
  auto& l2 = robot->add<Link>(Transform::Identity(),
                              MassProperties{1.0, {0.5, 0, 0}, Matrix3::Identity() * 0.01}, "l2");
  Connector& tip = l2.addPort("tip", Transform::Translation({1, 0, 0}));
  auto& tool =
      robot->add<Body>(MassProperties{0.1, Vector3::Zero(), Matrix3::Identity() * 1e-3}, "tool");
  j1.setLimits({lower, upper});
  j2.setLimits({lower, upper});
  connect(base.frame_b, j1.frame_a);
  connect(j1.frame_b, l1.frame_a);
  connect(l1.frame_b, j2.frame_a);
  connect(j2.frame_b, l2.frame_a);
  connect(tip, tool.frame_a);
  connect(*robot, base);
  robot->init();
  return robot;
}

class NumericalIkRobots : public ::testing::TestWithParam<RobotCase> {};

TEST_P(NumericalIkRobots, ReachesForwardKinematicsTargetsFromTheMiddleOfTheLimits) {
  const auto robot = load(GetParam().file);
  const Model& m = robot->model();
  const int frame = m.frameId(GetParam().frame);
  IkOptions o;
  o.position_tolerance = 1e-8;
  o.orientation_tolerance = 1e-8;
  // Bounded by restarts, not time: the outcome must not depend on machine speed
  // (sanitizer builds, loaded CI machines).
  o.max_restarts = 200;
  o.time_budget = std::chrono::seconds(60);
  NumericalIk ik(m, frame, o);
  Data d(m);
  std::mt19937_64 rng(11);
  const VectorX q0 = middle(m);
  IkResult r;
  int solved = 0;
  const int n = 200;
  for (int t = 0; t < n; ++t) {
    const VectorX qt = randomConfiguration(m, rng);
    const Transform target = framePlacement(m, d, qt, frame);
    if (ik.solve(target, q0, r)) {
      ++solved;
      expectReaches(m, frame, target, r.q, 1e-8, 1e-8);
      EXPECT_LE(r.position_error, 1e-8);
      EXPECT_LE(r.orientation_error, 1e-8);
      EXPECT_EQ(r.status, IkStatus::Success);
    }
  }
  EXPECT_EQ(solved, n) << GetParam().file;
}

TEST_P(NumericalIkRobots, PositionOnlyTargets) {
  const auto robot = load(GetParam().file);
  const Model& m = robot->model();
  const int frame = m.frameId(GetParam().frame);
  IkOptions o;
  o.target = IkTarget::Position;
  o.position_tolerance = 1e-9;
  // Bounded by restarts, not time: the outcome must not depend on machine speed
  // (sanitizer builds, loaded CI machines).
  o.max_restarts = 200;
  o.time_budget = std::chrono::seconds(60);
  NumericalIk ik(m, frame, o);
  Data d(m);
  std::mt19937_64 rng(12);
  IkResult r;
  for (int t = 0; t < 50; ++t) {
    const VectorX qt = randomConfiguration(m, rng);
    const Transform target = framePlacement(m, d, qt, frame);
    // Only the position is asked: a rotated target with the same origin is as good.
    const Transform rotated(expSO3(Vector3(0.3, -1.0, 2.0)) * target.R, target.p);
    ASSERT_TRUE(ik.solve(rotated, middle(m), r)) << r.message();
    expectReaches(m, frame, rotated, r.q, 1e-9, 0.0, false);
  }
}

TEST_P(NumericalIkRobots, DenavitHartenbergChainReproducesTheModel) {
  const auto robot = load(GetParam().file);
  const Model& m = robot->model();
  const int frame = m.frameId(GetParam().frame);
  const DhChain dh = dhFromModel(m, frame);
  const std::vector<int> bodies = chainJoints(m, frame);
  ASSERT_EQ(dh.size(), static_cast<int>(bodies.size()));
  Data d(m);
  std::mt19937_64 rng(13);
  Matrix6X J(6, dh.size());
  for (int t = 0; t < 50; ++t) {
    const VectorX q = randomConfiguration(m, rng);
    VectorX x(dh.size());
    for (int k = 0; k < dh.size(); ++k) x(k) = q(m.idx_q[bodies[k]]);
    Transform T;
    dh.poseAndJacobian(x.data(), T, J);
    const Matrix6X& Jm = computeFrameJacobian(m, d, q, frame);
    EXPECT_TRUE(T.isApprox(d.oMf[frame], 1e-12));
    EXPECT_TRUE(dh.pose(x.data()).isApprox(T, 1e-14));
    for (int k = 0; k < dh.size(); ++k)
      EXPECT_LT((J.col(k) - Jm.col(m.idx_v[bodies[k]])).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST_P(NumericalIkRobots, DenavitHartenbergAndSe3LogFormulationsSolve) {
  const auto robot = load(GetParam().file);
  const Model& m = robot->model();
  const int frame = m.frameId(GetParam().frame);
  for (int variant = 0; variant < 2; ++variant) {
    IkOptions o;
    if (variant == 0)
      o.formulation = Formulation::DenavitHartenberg;
    else
      o.error = ErrorModel::Se3Log;
    // Bounded by restarts, not time: the outcome must not depend on machine speed
    // (sanitizer builds, loaded CI machines).
    o.max_restarts = 200;
    o.time_budget = std::chrono::seconds(60);
    NumericalIk ik(m, frame, o);
    EXPECT_EQ(ik.dhChain() != nullptr, variant == 0);
    Data d(m);
    std::mt19937_64 rng(14);
    IkResult r;
    for (int t = 0; t < 50; ++t) {
      const Transform target = framePlacement(m, d, randomConfiguration(m, rng), frame);
      ASSERT_TRUE(ik.solve(target, middle(m), r)) << r.message();
      expectReaches(m, frame, target, r.q, 1e-6, 1e-6);
    }
  }
}

TEST_P(NumericalIkRobots, SolveAllocatesNothing) {
  const auto robot = load(GetParam().file);
  const Model& m = robot->model();
  const int frame = m.frameId(GetParam().frame);
  for (int variant = 0; variant < 4; ++variant) {
    IkOptions o;
    o.max_restarts = 20;  // deterministic work whatever the machine speed
    o.time_budget = std::chrono::seconds(60);
    if (variant == 1) o.target = IkTarget::Position;
    if (variant == 2) o.formulation = Formulation::DenavitHartenberg;
    if (variant == 3) o.error = ErrorModel::Se3Log;
    NumericalIk ik(m, frame, o);
    Data d(m);
    std::mt19937_64 rng(15);
    std::vector<Transform> targets;
    for (int t = 0; t < 20; ++t)
      targets.push_back(framePlacement(m, d, randomConfiguration(m, rng), frame));
    // Unreachable: the solver restarts until the budget is spent.
    targets.push_back(Transform::Translation({5.0, 0.0, 0.0}));
    const VectorX q0 = middle(m);
    IkResult r;
    r.q = q0;
    int iterations = 0, restarts = 0;
    const std::size_t allocs = test::allocationsDuring([&] {
      for (const Transform& target : targets) {
        ik.solve(target, q0, r);
        iterations += r.iterations;
        restarts += r.restarts;
      }
    });
    EXPECT_EQ(allocs, 0u) << "variant " << variant;
    EXPECT_GT(iterations, 0);
    EXPECT_GT(restarts, 0);  // the unreachable target went through restarts
  }
}

INSTANTIATE_TEST_SUITE_P(SharedRobots, NumericalIkRobots, ::testing::ValuesIn(kRobots),
                         [](const auto& info) { return std::string(info.param.file); });

TEST(NumericalIk, UnreachableTargetFailsWithReasonAndFiniteOutput) {
  const auto robot = load("ur5");
  const Model& m = robot->model();
  IkOptions o;
  o.time_budget = std::chrono::milliseconds(3);
  NumericalIk ik(m, "tool0", o);
  IkResult r;
  EXPECT_FALSE(ik.solve(Transform::Translation({3.0, 0.0, 0.5}), middle(m), r));
  EXPECT_NE(r.status, IkStatus::Success);
  EXPECT_TRUE(r.q.allFinite());
  EXPECT_TRUE(std::isfinite(r.position_error));
  EXPECT_GT(r.position_error, 1.0);  // UR5 reaches about 0.95 m
  EXPECT_GE(r.time_us, 3000.0);      // the whole budget was spent
  EXPECT_TRUE(inLimits(m, r.q));
  // With a restart limit instead of a time limit the count is deterministic.
  ik.options().max_restarts = 10;
  ik.options().time_budget = std::chrono::seconds(10);
  EXPECT_FALSE(ik.solve(Transform::Translation({3.0, 0.0, 0.5}), middle(m), r));
  EXPECT_EQ(r.restarts, 10);
  EXPECT_EQ(r.status, IkStatus::BudgetExhausted);
  EXPECT_NE(r.message().find("unreachable"), std::string::npos) << r.message();
  EXPECT_TRUE(r.q.allFinite());
}

TEST(NumericalIk, TargetBeyondJointLimitsIsReportedAsLimits) {
  // Tip at angle 1.0 rad with the elbow straight needs q1 = 1.0; limits [-0.5, 0.5].
  const auto robot = planar2R(-0.5, 0.5);
  const Model& m = robot->model();
  const int frame = m.frameId("tool");
  IkOptions o;
  o.target = IkTarget::Position;
  o.max_restarts = 20;  // deterministic: no time budget that a slow machine could exhaust
  o.time_budget = std::chrono::seconds(60);
  NumericalIk ik(m, frame, o);
  IkResult r;
  const Transform target = Transform::Translation({2.0 * std::cos(1.0), 2.0 * std::sin(1.0), 0.0});
  EXPECT_FALSE(ik.solve(target, VectorX::Zero(2), r));
  EXPECT_EQ(r.status, IkStatus::JointLimits) << r.message();
  EXPECT_NE(r.message().find("limits"), std::string::npos);
  EXPECT_TRUE(inLimits(m, r.q));
  EXPECT_NEAR(r.q(0), 0.5, 1e-9);  // pinned at the bound that is closest to the target
  // Within limits the arm is solved: of the two closed-form postures (0.3, 0.4)
  // and (0.7, -0.4), only the first is within the limits.
  const Transform inside =
      Transform::Translation({std::cos(0.3) + std::cos(0.7), std::sin(0.3) + std::sin(0.7), 0.0});
  ASSERT_TRUE(ik.solve(inside, VectorX::Zero(2), r));
  EXPECT_NEAR(r.q(0), 0.3, 1e-5);
  EXPECT_NEAR(r.q(1), 0.4, 1e-5);
}

TEST(NumericalIk, JointsWithoutLimitsWrapToMinusPiPi) {
  const auto robot =
      planar2R(-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  const Model& m = robot->model();
  const int frame = m.frameId("tool");
  IkOptions o;
  o.target = IkTarget::Position;
  o.max_restarts = 20;  // deterministic: not bounded by the default 5 ms budget
  o.time_budget = std::chrono::seconds(60);
  NumericalIk ik(m, frame, o);
  IkResult r;
  const Transform target = Transform::Translation(
      {std::cos(3.0) + std::cos(3.0 + 1.0), std::sin(3.0) + std::sin(3.0 + 1.0), 0.0});
  VectorX q0(2);
  q0 << 20.0, 0.5;  // far outside [-pi, pi]
  ASSERT_TRUE(ik.solve(target, q0, r)) << r.message();
  EXPECT_LE(std::abs(r.q(0)), M_PI);
  EXPECT_LE(std::abs(r.q(1)), M_PI);
  expectReaches(m, frame, target, r.q, 1e-6, 0.0, false);
}

TEST(NumericalIk, SeveralDistinctSolutions) {
  const auto robot = load("ur5");
  const Model& m = robot->model();
  const int frame = m.frameId("tool0");
  IkOptions o;
  // Bounded by restarts, not time: the outcome must not depend on machine speed
  // (sanitizer builds, loaded CI machines).
  o.max_restarts = 200;
  o.time_budget = std::chrono::seconds(60);
  NumericalIk ik(m, frame, o);
  Data d(m);
  std::mt19937_64 rng(16);
  const Transform target = framePlacement(m, d, randomConfiguration(m, rng), frame);
  std::vector<IkResult> sols;
  const int found = ik.solveMany(target, middle(m), 6, sols);
  EXPECT_EQ(found, 6);  // UR5: 8 postures, each with 2pi shifts within +-2pi limits
  for (size_t a = 0; a < sols.size(); ++a) {
    expectReaches(m, frame, target, sols[a].q, 1e-6, 1e-6);
    for (size_t b = 0; b < a; ++b) EXPECT_GT((sols[a].q - sols[b].q).cwiseAbs().maxCoeff(), 1e-3);
  }
}

TEST(NumericalIk, SeededRestartsAreReproducible) {
  const auto robot = load("panda");
  const Model& m = robot->model();
  IkOptions o;
  o.max_restarts = 50;
  o.time_budget = std::chrono::seconds(10);
  NumericalIk a(m, "panda_hand_tcp", o), b(m, "panda_hand_tcp", o);
  Data d(m);
  std::mt19937_64 rng(17);
  IkResult ra, rb;
  for (int t = 0; t < 20; ++t) {
    const Transform target =
        framePlacement(m, d, randomConfiguration(m, rng), m.frameId("panda_hand_tcp"));
    a.solve(target, middle(m), ra);
    b.solve(target, middle(m), rb);
    EXPECT_EQ(ra.q, rb.q);
    EXPECT_EQ(ra.iterations, rb.iterations);
  }
}

TEST(NumericalIk, HugeTimeBudgetDoesNotOverflowTheDeadline) {
  // 9.3e15 us (and the largest budget) overflow steady_clock's nanoseconds if
  // added naively; the deadline then lies in the past and nothing is tried.
  const auto robot = load("ur5");
  const Model& m = robot->model();
  const int frame = m.frameId("tool0");
  Data d(m);
  std::mt19937_64 rng(21);
  const Transform target = framePlacement(m, d, randomConfiguration(m, rng), frame);
  for (const std::chrono::microseconds budget :
       {std::chrono::microseconds(9'300'000'000'000'000LL), std::chrono::microseconds::max()}) {
    IkOptions o;
    o.time_budget = budget;
    o.max_restarts = 100;  // bounded by restarts, not by the budget
    NumericalIk ik(m, frame, o);
    IkResult r;
    EXPECT_TRUE(ik.solve(target, middle(m), r)) << r.message();
    EXPECT_GT(r.iterations, 0);
    std::vector<IkResult> sols;
    EXPECT_GE(ik.solveMany(target, middle(m), 2, sols), 1);
  }
}

TEST(NumericalIk, SolveManyRestoresTheOptionsWhenItThrows) {
  const auto robot = load("ur5");
  const Model& m = robot->model();
  IkOptions o;
  o.max_restarts = 7;
  o.time_budget = std::chrono::microseconds(1234);
  NumericalIk ik(m, "tool0", o);
  Transform nan = Transform::Identity();
  nan.p.y() = std::nan("");
  std::vector<IkResult> sols;
  EXPECT_THROW(ik.solveMany(nan, middle(m), 3, sols), ArgumentError);
  EXPECT_EQ(ik.options().max_restarts, 7);
  EXPECT_EQ(ik.options().time_budget, std::chrono::microseconds(1234));
  // And after a normal return.
  Data d(m);
  ik.solveMany(framePlacement(m, d, middle(m), ik.frame()), middle(m), 2, sols);
  EXPECT_EQ(ik.options().max_restarts, 7);
  EXPECT_EQ(ik.options().time_budget, std::chrono::microseconds(1234));
}

TEST(NumericalIk, BadInputIsAClearError) {
  const auto robot = load("ur5");
  const Model& m = robot->model();
  EXPECT_THROW(NumericalIk(m, "no_such_frame"), ArgumentError);
  NumericalIk ik(m, "tool0");
  IkResult r;
  try {
    ik.solve(Transform::Identity(), VectorX::Zero(3), r);
    FAIL() << "wrong q0 size accepted";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("q has 3 entries"), std::string::npos) << e.what();
  }
  Transform nan = Transform::Identity();
  nan.p.x() = std::nan("");
  try {
    ik.solve(nan, VectorX::Zero(m.nq), r);
    FAIL() << "NaN target accepted";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
  }
  // A frame on the base: nothing moves it.
  EXPECT_THROW(NumericalIk(m, m.frames[0].name), ArgumentError);
}

TEST(NumericalIk, RandomTreesOfRevolutePrismaticAndScrewJoints) {
  // General axes and joint kinds; targets are poses of random configurations,
  // so they are reachable; chains of any length to the frame.
  std::mt19937_64 rng(18);
  int solved = 0, total = 0;
  for (int tree = 0; tree < 10; ++tree) {
    auto robot = test::randomTree(rng, {.joints = 8});
    const Model& m = robot->model();
    const int frame = static_cast<int>(m.frames.size()) - 1;
    if (chainJoints(m, frame).empty()) continue;
    IkOptions o;
    // Bounded by restarts, not time: the outcome must not depend on machine speed
    // (sanitizer builds, loaded CI machines).
    o.max_restarts = 200;
    o.time_budget = std::chrono::seconds(60);
    NumericalIk ik(m, frame, o);
    Data d(m);
    IkResult r;
    for (int t = 0; t < 20; ++t) {
      const VectorX qt = randomConfiguration(m, rng);
      const Transform target = framePlacement(m, d, qt, frame);
      ++total;
      if (ik.solve(target, neutralConfiguration(m), r)) {
        ++solved;
        expectReaches(m, frame, target, r.q, 1e-6, 1e-6);
      }
    }
  }
  EXPECT_GT(total, 100);
  EXPECT_EQ(solved, total);
}

}  // namespace
