// One Model shared read-only by several threads, each with its own Data: every
// thread gets bit for bit the results of a single-threaded run (forward
// kinematics, RNEA, CRBA, ABA), on the UR5 and on the closed-loop palletizer.
// Built with -fsanitize=thread (scripts/tsan.sh) this also shows that the
// algorithms write nothing shared.
#include <gtest/gtest.h>

#include <latch>
#include <random>
#include <thread>
#include <vector>

#include "modyn/algorithms/dynamics.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/io/load.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

constexpr int kThreads = 4;
constexpr int kInputs = 200;

struct Input {
  VectorX q, v, a, tau;
};

// Everything a pass writes that we compare: body poses, frame poses, tau, M, ddq.
struct Results {
  std::vector<Matrix4> oMi, oMf;
  std::vector<VectorX> tau, ddq;
  std::vector<MatrixX> M;
};

// The inputs for one model; `q_range` keeps closed loops away from their
// singular poses.
std::vector<Input> makeInputs(const Model& model, double q_range, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<Input> inputs(kInputs);
  for (Input& in : inputs) {
    in.q = q_range * test::randomVector(rng, model.nq);
    in.v = test::randomVector(rng, model.nv);
    in.a = test::randomVector(rng, model.nv);
    in.tau = 10.0 * test::randomVector(rng, model.nv);
  }
  return inputs;
}

// All inputs in order through one fresh Data (closed loops warm-start from the
// previous solution kept in Data, so order and a fresh start matter).
Results evaluate(const Model& model, const std::vector<Input>& inputs) {
  Data data(model);
  Results r;
  for (const Input& in : inputs) {
    forwardKinematics(model, data, in.q, in.v, in.a);
    updateFramePlacements(model, data);
    for (const Transform& t : data.oMi) r.oMi.push_back(t.matrix());
    for (const Transform& t : data.oMf) r.oMf.push_back(t.matrix());
    r.tau.push_back(rnea(model, data, in.q, in.v, in.a));
    r.M.push_back(crba(model, data, in.q));
    r.ddq.push_back(aba(model, data, in.q, in.v, in.tau));
  }
  return r;
}

// Exact equality, entry by entry (no tolerance: the same code on the same
// inputs must give the same bits whichever thread runs it).
template <class T>
int countDifferent(const std::vector<T>& expected, const std::vector<T>& actual) {
  if (expected.size() != actual.size()) return static_cast<int>(expected.size());
  int different = 0;
  for (size_t i = 0; i < expected.size(); ++i) {
    if (expected[i].rows() != actual[i].rows() || expected[i].cols() != actual[i].cols() ||
        expected[i] != actual[i])
      ++different;
  }
  return different;
}

void expectSameInEveryThread(const Model& model, const std::vector<Input>& inputs) {
  const Results reference = evaluate(model, inputs);
  ASSERT_FALSE(reference.tau.empty());
  std::vector<Results> results(kThreads);
  std::latch start(kThreads);  // all threads run at the same time
  {
    std::vector<std::jthread> threads;
    for (int k = 0; k < kThreads; ++k) {
      threads.emplace_back([&, k] {
        start.arrive_and_wait();
        results[k] = evaluate(model, inputs);
      });
    }
  }
  for (int k = 0; k < kThreads; ++k) {
    SCOPED_TRACE("thread " + std::to_string(k));
    EXPECT_EQ(countDifferent(reference.oMi, results[k].oMi), 0);
    EXPECT_EQ(countDifferent(reference.oMf, results[k].oMf), 0);
    EXPECT_EQ(countDifferent(reference.tau, results[k].tau), 0);
    EXPECT_EQ(countDifferent(reference.M, results[k].M), 0);
    EXPECT_EQ(countDifferent(reference.ddq, results[k].ddq), 0);
  }
}

TEST(Threads, SharedUr5GivesTheSingleThreadedResults) {
  const auto robot = loadModel(test::sharedPath("robots/ur5.urdf"));
  const Model& model = robot->model();
  ASSERT_EQ(model.nv, 6);
  expectSameInEveryThread(model, makeInputs(model, 3.0, 1));
}

TEST(Threads, SharedClosedLoopPalletizerGivesTheSingleThreadedResults) {
  const auto robot = loadModel(test::sourcePath("models/palletizer.yaml"));
  const Model& model = robot->model();
  ASSERT_EQ(model.loops.size(), 2u);
  expectSameInEveryThread(model, makeInputs(model, 0.5, 2));
}

// The comparison itself can fail: a result computed from other inputs differs.
TEST(Threads, ComparisonSeesADifferentResult) {
  const auto robot = loadModel(test::sharedPath("robots/ur5.urdf"));
  const Model& model = robot->model();
  const std::vector<Input> inputs = makeInputs(model, 3.0, 1);
  std::vector<Input> changed = inputs;
  // Joint 2 (shoulder lift): the UR5's mass matrix does not depend on joint 1,
  // the base's turn about the vertical.
  changed[kInputs / 2].q[1] += 1e-12;
  const Results a = evaluate(model, inputs), b = evaluate(model, changed);
  EXPECT_GT(countDifferent(a.oMi, b.oMi), 0);
  EXPECT_GT(countDifferent(a.M, b.M), 0);
  EXPECT_EQ(countDifferent(a.tau, a.tau), 0);
}

}  // namespace
