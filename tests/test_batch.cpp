// BatchEvaluator: many states on several threads give, bit for bit, what a
// plain loop with one Data gives (UR5, a random tree, the closed-loop
// palletizer, the Stewart platform), for 1, 2 and 3 threads; inputs of the wrong size and a loop
// that cannot close (the Stewart platform's numeric closure) are clear errors.
#include "modyn/algorithms/batch.hpp"

#include <gtest/gtest.h>

#include <random>

#include "modyn/algorithms/configuration.hpp"
#include "modyn/algorithms/dynamics.hpp"
#include "modyn/algorithms/jacobian.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/errors.hpp"
#include "modyn/io/load.hpp"
#include "support/expect_error.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

// models/stewart.yaml: the legs' length where the platform is assembled, m
// (its coordinates are leg lengths, not offsets from it).
constexpr double kStewartLegLength = 0.8586587807083299;

struct BatchStates {
  MatrixX Q, V, A;
};

// States near the model's neutral configuration (q_range: how far), so that
// closed loops stay away from where they cannot close.
BatchStates batchStates(const Model& m, Eigen::Index n, double q_range, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BatchStates s{MatrixX(m.nq, n), MatrixX(m.nv, n), MatrixX(m.nv, n)};
  const VectorX q0 = neutralConfiguration(m);
  for (Eigen::Index k = 0; k < n; ++k) {
    for (Eigen::Index i = 0; i < m.nq; ++i) s.Q(i, k) = q0(i) + q_range * u(rng);
    for (Eigen::Index i = 0; i < m.nv; ++i) {
      s.V(i, k) = u(rng);
      s.A(i, k) = u(rng);
    }
  }
  return s;
}

// Every batch result equals the plain loop's exactly, for 1, 2 and 3 threads.
void expectBatchIsTheLoop(const Model& m, const BatchStates& s, int frame) {
  const Eigen::Index n = s.Q.cols();
  Data d(m);
  MatrixX tau(m.nv, n), qdd(m.nv, n);
  std::vector<MatrixX> M;
  std::vector<Transform> T;
  std::vector<Matrix6X> J;
  for (Eigen::Index k = 0; k < n; ++k) {
    tau.col(k) = rnea(m, d, s.Q.col(k), s.V.col(k), s.A.col(k));
    M.push_back(crba(m, d, s.Q.col(k)));
    T.push_back(framePlacement(m, d, s.Q.col(k), frame));
    J.push_back(computeFrameJacobian(m, d, s.Q.col(k), frame, ReferenceFrame::WorldAligned));
  }
  for (Eigen::Index k = 0; k < n; ++k) qdd.col(k) = aba(m, d, s.Q.col(k), s.V.col(k), tau.col(k));
  for (int threads : {1, 2, 3}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    BatchEvaluator batch(m, threads);
    EXPECT_EQ(batch.threads(), threads);
    MatrixX btau, bqdd;
    std::vector<MatrixX> bM;
    std::vector<Transform> bT;
    std::vector<Matrix6X> bJ;
    batch.rnea(s.Q, s.V, s.A, btau);
    batch.aba(s.Q, s.V, btau, bqdd);
    batch.crba(s.Q, bM);
    batch.framePlacements(s.Q, frame, bT);
    batch.frameJacobians(s.Q, frame, bJ);
    EXPECT_TRUE(btau == tau);
    EXPECT_TRUE(bqdd == qdd);
    ASSERT_EQ(bM.size(), static_cast<size_t>(n));
    for (Eigen::Index k = 0; k < n; ++k) {
      const auto i = static_cast<size_t>(k);
      EXPECT_TRUE(bM[i] == M[i]) << "state " << k;
      EXPECT_TRUE(bT[i].matrix() == T[i].matrix()) << "state " << k;
      EXPECT_TRUE(bJ[i] == J[i]) << "state " << k;
    }
    // And the dynamics are the dynamics: aba(rnea(a)) = a.
    EXPECT_LT((bqdd - s.A).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(Batch, Ur5StatesOnThreadsAreThePlainLoop) {
  const auto robot = loadModel(test::sharedPath("robots/ur5.urdf"));
  const Model& m = robot->model();
  expectBatchIsTheLoop(m, batchStates(m, 301, 3.0, 1), m.frameId("tool0"));
}

TEST(Batch, RandomTreeStatesOnThreadsAreThePlainLoop) {
  std::mt19937_64 rng(11);
  const auto robot = test::randomTree(rng);
  const Model& m = robot->model();
  expectBatchIsTheLoop(m, batchStates(m, 97, 2.0, 2), static_cast<int>(m.frames.size()) - 1);
}

TEST(Batch, PalletizerStatesOnThreadsAreThePlainLoop) {
  const auto robot = loadModel(test::sourcePath("models/palletizer.yaml"));
  const Model& m = robot->model();
  expectBatchIsTheLoop(m, batchStates(m, 120, 0.3, 3), m.frameId("flange"));
}

TEST(Batch, StewartStatesOnThreadsAreThePlainLoop) {
  // Numeric closure: Newton from the model's reference for every state.
  const auto robot = loadModel(test::sourcePath("models/stewart.yaml"));
  const Model& m = robot->model();
  BatchStates s = batchStates(m, 60, 0.02, 6);
  s.Q.array() += kStewartLegLength;
  expectBatchIsTheLoop(m, s, static_cast<int>(m.frames.size()) - 1);
}

TEST(Batch, BadInputIsAnArgumentError) {
  const auto robot = loadModel(test::sharedPath("robots/ur5.urdf"));
  const Model& m = robot->model();
  BatchEvaluator batch(m, 2);
  MatrixX tau;
  const BatchStates s = batchStates(m, 10, 1.0, 4);
  EXPECT_ERROR(batch.rnea(s.Q.topRows(5), s.V, s.A, tau), ArgumentError, "Q must be 6 x 10");
  EXPECT_ERROR(batch.rnea(s.Q, s.V.leftCols(9), s.A, tau), ArgumentError, "V must be 6 x 10");
  std::vector<Transform> T;
  EXPECT_ERROR(batch.framePlacements(s.Q, 999, T), ArgumentError, "frame index 999");
  EXPECT_ERROR(BatchEvaluator(m, -1), ArgumentError, "threads must be >= 0");
  // No states: nothing to do, empty results.
  batch.rnea(MatrixX(6, 0), MatrixX(6, 0), MatrixX(6, 0), tau);
  EXPECT_EQ(tau.cols(), 0);
}

TEST(Batch, ALoopThatCannotCloseStopsTheBatchWithItsError) {
  // The Stewart platform with one leg 2 m longer than the others: no pose
  // closes its six loops.
  const auto robot = loadModel(test::sourcePath("models/stewart.yaml"));
  const Model& m = robot->model();
  BatchStates s = batchStates(m, 40, 0.01, 5);
  s.Q.array() += kStewartLegLength;
  s.Q(0, 23) += 2.0;
  BatchEvaluator batch(m, 2);
  MatrixX tau;
  EXPECT_ERROR(batch.rnea(s.Q, s.V, s.A, tau), ClosureError, "did not close");
}

}  // namespace
