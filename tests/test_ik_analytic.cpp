// Closed-form IK: on random configurations every returned solution reproduces
// the forward-kinematics pose to 1e-10, and the generating configuration is
// among the solutions. UR type on the UR5 URDF; Pieper type on random
// spherical-wrist 6R arms built from components.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include <algorithm>
#include <cmath>

#include "modyn/ik/analytic_ik.hpp"
#include "modyn/ik/numerical_ik.hpp"
#include "modyn/modyn.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

double wrappedDistance(const VectorX& a, const VectorX& b) {
  double d = 0.0;
  for (int k = 0; k < a.size(); ++k)
    d = std::max(d, std::abs(std::remainder(a(k) - b(k), 2 * M_PI)));
  return d;
}

Matrix3 randomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

// A 6R arm with a spherical wrist and intersecting axes 1 and 2 (PUMA-like),
// otherwise random: joint frames turned at random, random link offsets.
std::unique_ptr<Manipulator> randomPieperArm(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> len(0.1, 0.6);
  auto robot = std::make_unique<Manipulator>("pieper_arm");
  const MassProperties mp{1.0, Vector3(0.0, 0.0, 0.05), Matrix3::Identity() * 0.01};
  auto& base = robot->add<Base>("base");
  // Offset to joint 1, then for each joint the link after it:
  //  1: along axis 1 only (so axis 2 meets axis 1), any rotation
  //  2, 3: arbitrary;  4, 5: rotation only (axes 4, 5, 6 meet);  6: the tool.
  std::vector<Transform> links = {
      Transform(randomRotation(rng), Vector3(0, 0, len(rng))),
      Transform(randomRotation(rng), Vector3(len(rng), len(rng) - 0.3, len(rng))),
      Transform(randomRotation(rng), Vector3(len(rng) - 0.3, len(rng), len(rng))),
      Transform(randomRotation(rng), Vector3::Zero()),
      Transform(randomRotation(rng), Vector3::Zero()),
      Transform(randomRotation(rng), Vector3(0.02, -0.03, len(rng)))};
  auto& l0 = robot->add<Link>(Transform(randomRotation(rng), Vector3(0.1, 0.2, 0.3)), mp, "l0");
  connect(base.frame_b, l0.frame_a);
  Connector* prev = &l0.frame_b;
  for (int k = 0; k < 6; ++k) {
    // Appended, not "j" + to_string: GCC 12 -O3 warns falsely on the latter
    // (-Wstringop-overflow in basic_string::insert).
    std::string jn = "j", ln = "l";
    jn += std::to_string(k + 1);
    ln += std::to_string(k + 1);
    auto& j = robot->add<RevoluteJoint>(Axis::Z, jn);
    auto& l = robot->add<Link>(links[k], mp, ln);
    connect(*prev, j.frame_a);
    connect(j.frame_b, l.frame_a);
    prev = &l.frame_b;
  }
  auto& tool =
      robot->add<Body>(MassProperties{0.1, Vector3::Zero(), Matrix3::Identity() * 1e-3}, "tool");
  connect(*prev, tool.frame_a);
  connect(*robot, base);
  robot->init();
  return robot;
}

VectorX randomQ(const Model& m, std::mt19937_64& rng) {
  return randomConfiguration(m, rng);
}

// Every solution reproduces the pose (1e-10), lies within the limits, and the
// generating configuration is among them. Returns the number of solutions.
int checkSolutions(AnalyticIk& ik, const VectorX& qgen) {
  const Model& m = ik.model();
  Data d(m);
  const Transform target = framePlacement(m, d, qgen, ik.frame());
  std::vector<VectorX> sols;
  const int n = ik.solveAll(target, sols);
  EXPECT_GE(n, 1);
  EXPECT_LE(n, 8);
  double nearest = 1e9;
  for (const VectorX& q : sols) {
    const Transform T = framePlacement(m, d, q, ik.frame());
    EXPECT_LE((T.p - target.p).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LE((T.R - target.R).cwiseAbs().maxCoeff(), 1e-10);
    for (int i = 1; i < m.nbodies; ++i) {
      EXPECT_GE(q(m.idx_q[i]), m.limits[i].lower);
      EXPECT_LE(q(m.idx_q[i]), m.limits[i].upper);
    }
    nearest = std::min(nearest, wrappedDistance(q, qgen));
  }
  EXPECT_LE(nearest, 1e-8) << "generating configuration not among the " << n << " solutions";
  return n;
}

}  // namespace

TEST(Subproblems, SolutionsSatisfyTheirEquations) {
  std::mt19937_64 rng(21);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI);
  auto rv = [&] { return Vector3(g(rng), g(rng), g(rng)); };
  for (int t = 0; t < 200; ++t) {
    const Vector3 w1 = rv().normalized(), w2 = rv().normalized(), u = rv(), d = rv(), a = rv();
    const double th1 = ang(rng), th2 = ang(rng);
    // 1
    EXPECT_NEAR(std::remainder(ik::subproblem1(w1, u, expSO3(w1 * th1) * u) - th1, 2 * M_PI), 0.0,
                1e-10);
    // 2
    const Vector3 v = expSO3(w1 * th1) * expSO3(w2 * th2) * u;
    double s1[2], s2[2];
    const int n2 = ik::subproblem2(w1, w2, u, v, s1, s2);
    ASSERT_GE(n2, 1);
    bool found = false;
    for (int k = 0; k < n2; ++k) {
      EXPECT_LT((expSO3(w1 * s1[k]) * expSO3(w2 * s2[k]) * u - v).norm(), 1e-10);
      found |= std::abs(std::remainder(s1[k] - th1, 2 * M_PI)) < 1e-8 &&
               std::abs(std::remainder(s2[k] - th2, 2 * M_PI)) < 1e-8;
    }
    EXPECT_TRUE(found);
    // 3
    const double delta = (expSO3(w1 * th1) * u - d).norm();
    double s3[2];
    const int n3 = ik::subproblem3(w1, u, d, delta, s3);
    ASSERT_GE(n3, 1);
    found = false;
    for (int k = 0; k < n3; ++k) {
      EXPECT_NEAR((expSO3(w1 * s3[k]) * u - d).norm(), delta, 1e-10);
      found |= std::abs(std::remainder(s3[k] - th1, 2 * M_PI)) < 1e-7;
    }
    EXPECT_TRUE(found);
    // 4
    const double c = a.dot(expSO3(w1 * th1) * u);
    double s4[2];
    const int n4 = ik::subproblem4(w1, a, u, c, s4);
    ASSERT_GE(n4, 1);
    found = false;
    for (int k = 0; k < n4; ++k) {
      EXPECT_NEAR(a.dot(expSO3(w1 * s4[k]) * u), c, 1e-10);
      found |= std::abs(std::remainder(s4[k] - th1, 2 * M_PI)) < 1e-7;
    }
    EXPECT_TRUE(found);
  }
  // No solution where there is none.
  double s[2];
  EXPECT_EQ(ik::subproblem3(Vector3::UnitZ(), Vector3(1, 0, 0), Vector3(0, 0, 0), 2.0, s), 0);
  EXPECT_EQ(ik::subproblem4(Vector3::UnitZ(), Vector3(1, 0, 0), Vector3(1, 0, 0), 2.0, s), 0);
}

TEST(AnalyticIk, Ur5FromItsUrdf) {
  const auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const Model& m = robot->model();
  const int frame = m.frameId("tool0");
  auto ik = findAnalyticIk(m, frame);
  ASSERT_TRUE(ik);
  EXPECT_STREQ(ik->name(), "ur");
  std::mt19937_64 rng(22);
  int eight = 0;
  const int n = 500;
  for (int t = 0; t < n; ++t) eight += checkSolutions(*ik, randomQ(m, rng)) == 8;
  EXPECT_GT(eight, n / 2);  // 8 postures often; fewer when mirrored ones are out of reach
  // The count is right: the numerical solver, restarted many times, finds no
  // posture (modulo 2 pi) that the closed form missed, and finds them all.
  IkOptions o;
  o.time_budget = std::chrono::seconds(2);
  o.max_restarts = 400;
  // Tight: near wrist singularities joint-space errors are task errors / sin(q5).
  o.position_tolerance = o.orientation_tolerance = 1e-11;
  NumericalIk numerical(m, frame, o);
  Data d(m);
  int complete = 0;
  for (int t = 0; t < 10; ++t) {
    const Transform target = framePlacement(m, d, randomQ(m, rng), frame);
    std::vector<VectorX> closed;
    ik->solveAll(target, closed);
    std::vector<IkResult> found;
    numerical.solveMany(target, VectorX::Zero(m.nq), 64, found);
    std::vector<bool> hit(closed.size(), false);
    for (const IkResult& r : found) {
      bool among = false;
      for (size_t k = 0; k < closed.size(); ++k)
        if (wrappedDistance(r.q, closed[k]) < 1e-4) among = hit[k] = true;
      EXPECT_TRUE(among) << "numerical solution missing from the closed form: " << r.q.transpose()
                         << " perr " << r.position_error << " closed " << closed.size();
    }
    complete += std::count(hit.begin(), hit.end(), true) == static_cast<long>(closed.size());
  }
  EXPECT_GE(complete, 8);
  // Not a spherical wrist.
  EXPECT_THROW(makePieperIk(m, frame), ArgumentError);
}

// Joint offsets (a calibrated UR5's encoder offsets) fold into the
// placements: the closed form still applies, its solutions are q readings.
TEST(AnalyticIk, Ur5WithJointOffsets) {
  auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (const std::string& j : robot->model().jointNamesInOrder())
    static_cast<Joint*>(robot->find(j))->setOffset(u(rng));
  robot->init();
  const Model& m = robot->model();
  auto ik = findAnalyticIk(m, m.frameId("tool0"));
  ASSERT_TRUE(ik);
  int eight = 0;
  for (int t = 0; t < 100; ++t) eight += checkSolutions(*ik, randomQ(m, rng)) == 8;
  EXPECT_GT(eight, 50);
}

TEST(AnalyticIk, PieperOnRandomSphericalWristArms) {
  std::mt19937_64 rng(23);
  for (int arm = 0; arm < 8; ++arm) {
    const auto robot = randomPieperArm(rng);
    const Model& m = robot->model();
    const int frame = m.frameId("tool");
    auto ik = findAnalyticIk(m, frame);
    ASSERT_TRUE(ik);
    EXPECT_STREQ(ik->name(), "pieper");
    int total = 0;
    for (int t = 0; t < 100; ++t) total += checkSolutions(*ik, randomQ(m, rng));
    EXPECT_GT(total, 100 * 2);  // several postures per target
    try {
      makeUrIk(m, frame);
      FAIL() << "UR solver accepted a Pieper arm";
    } catch (const ArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find("not parallel"), std::string::npos) << e.what();
    }
  }
}

TEST(AnalyticIk, NearestSolutionAndUnreachableTarget) {
  const auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const Model& m = robot->model();
  const int frame = m.frameId("tool0");
  auto ik = makeUrIk(m, frame);
  Data d(m);
  std::mt19937_64 rng(24);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (int t = 0; t < 100; ++t) {
    const VectorX qgen = randomQ(m, rng);
    VectorX qnear = qgen;
    for (int k = 0; k < qnear.size(); ++k) qnear(k) += noise(rng);
    VectorX q;
    ASSERT_TRUE(ik->solveNearest(framePlacement(m, d, qgen, frame), qnear, q));
    EXPECT_LT((q - qgen).cwiseAbs().maxCoeff(), 1e-8);  // same branch and same 2 pi shift
  }
  std::vector<VectorX> sols;
  EXPECT_EQ(ik->solveAll(Transform::Translation({3.0, 0.0, 0.0}), sols), 0);
  VectorX q = VectorX::Zero(m.nq);
  EXPECT_FALSE(ik->solveNearest(Transform::Translation({3.0, 0.0, 0.0}), q, q));
}

TEST(AnalyticIk, SevenJointArmsHaveNoBuiltInClosedForm) {
  for (const char* r : {"panda", "iiwa14"}) {
    const auto robot = loadUrdf(test::sharedPath(std::string("robots/") + r + ".urdf"));
    const Model& m = robot->model();
    const int frame = static_cast<int>(m.frames.size()) - 1;
    EXPECT_FALSE(findAnalyticIk(m, frame)) << r;
    try {
      makePieperIk(m, frame);
      FAIL();
    } catch (const ArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find("exactly 6"), std::string::npos) << e.what();
    }
  }
}

namespace {
// A plug-in: a solver that knows one answer (stands for an assembly's own closed form).
class OneAnswerIk final : public AnalyticIk {
 public:
  OneAnswerIk(const Model& m, int f, std::array<double, 6> q) : AnalyticIk(m, f, "one"), q_(q) {}
  const char* name() const override { return "one-answer"; }

 protected:
  void candidates(const Transform&, std::vector<std::array<double, 6>>& out) const override {
    out.push_back(q_);
    out.push_back({9, 9, 9, 9, 9, 9});  // wrong: must be filtered out by the FK check
  }

 private:
  std::array<double, 6> q_;
};
}  // namespace

TEST(AnalyticIk, RegisteredPluginIsFoundFirstAndChecked) {
  std::mt19937_64 rng(25);
  const auto robot = randomPieperArm(rng);
  const Model& m = robot->model();
  const int frame = m.frameId("tool");
  const VectorX qgen = randomQ(m, rng);
  std::array<double, 6> qa;
  for (int k = 0; k < 6; ++k) qa[k] = qgen(k);
  registerAnalyticIk("one-answer", [qa](const Model& model, int f) -> std::unique_ptr<AnalyticIk> {
    if (model.name != "pieper_arm") return nullptr;
    return std::make_unique<OneAnswerIk>(model, f, qa);
  });
  auto ik = findAnalyticIk(m, frame);
  ASSERT_TRUE(ik);
  EXPECT_STREQ(ik->name(), "one-answer");
  Data d(m);
  std::vector<VectorX> sols;
  ASSERT_EQ(ik->solveAll(framePlacement(m, d, qgen, frame), sols), 1);
  EXPECT_LT(wrappedDistance(sols[0], qgen), 1e-12);
  // Other models still get the built-in solvers.
  const auto ur5 = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  EXPECT_STREQ(findAnalyticIk(ur5->model(), ur5->model().frameId("tool0"))->name(), "ur");
}

// Outlives the test: the factories registered below stay in the registry.
std::atomic<int> g_declined{0};

TEST(AnalyticIk, RegistryIsSafeFromSeveralThreads) {
  // Threads register factories and look solvers up at the same time; every
  // lookup must give the built-in UR solver (the factories decline UR5), and
  // nothing may crash (run under the sanitizer build, races are reported).
  const auto ur5 = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const Model& m = ur5->model();
  const int frame = m.frameId("tool0");
  std::atomic<int> found{0};
  const int declined_before = g_declined.load();
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < 50; ++k) {
        registerAnalyticIk("decline-" + std::to_string(t) + "-" + std::to_string(k),
                           [](const Model&, int) -> std::unique_ptr<AnalyticIk> {
                             ++g_declined;
                             return nullptr;
                           });
        auto ik = findAnalyticIk(m, frame);
        if (ik && std::string(ik->name()) == "ur") ++found;
      }
    });
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(found.load(), 200);
  // Each lookup tried at least the factory its own thread had just registered.
  EXPECT_GE(g_declined.load() - declined_before, 200);
  EXPECT_THROW(registerAnalyticIk("empty", AnalyticIkFactory()), ArgumentError);
}
