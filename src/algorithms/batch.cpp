// BatchEvaluator (modyn/algorithms/batch.hpp).
#include "modyn/algorithms/batch.hpp"

#include <string>

#include "math/parallel_chunks.hpp"
#include "modyn/algorithms/dynamics.hpp"
#include "modyn/algorithms/jacobian.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/errors.hpp"

namespace modyn {

BatchEvaluator::BatchEvaluator(const Model& model, int threads) : model_(model) {
  if (threads < 0) throw ArgumentError("BatchEvaluator: threads must be >= 0 (0: every core)");
  const int n = detail::threadCount(threads, static_cast<std::size_t>(1) << 20);
  data_.reserve(static_cast<std::size_t>(n));
  for (int t = 0; t < n; ++t) data_.emplace_back(model);
}

void BatchEvaluator::checkStates(const MatrixX& X, Eigen::Index rows, Eigen::Index n,
                                 const char* what) const {
  if (X.rows() != rows || X.cols() != n)
    throw ArgumentError(std::string("BatchEvaluator: ") + what + " must be " +
                        std::to_string(rows) + " x " + std::to_string(n) +
                        " (one column per state), got " + std::to_string(X.rows()) + " x " +
                        std::to_string(X.cols()));
}

template <class Eval>
void BatchEvaluator::forEachState(Eigen::Index n, Eval&& eval) {
  if (n == 0) return;
  // A few blocks per thread: even load when states cost differently (loops
  // that need continuation), few hand-outs.
  const int threads = detail::threadCount(this->threads(), static_cast<std::size_t>(n));
  if (threads == 1) {
    for (Eigen::Index k = 0; k < n; ++k) eval(data_[0], k);
    return;
  }
  const auto chunks =
      static_cast<std::size_t>(std::min<Eigen::Index>(n, 4 * static_cast<Eigen::Index>(threads)));
  detail::runChunks(
      chunks, threads,
      [&](std::size_t c, int w) {
        const Eigen::Index begin =
            n * static_cast<Eigen::Index>(c) / static_cast<Eigen::Index>(chunks);
        const Eigen::Index end =
            n * static_cast<Eigen::Index>(c + 1) / static_cast<Eigen::Index>(chunks);
        Data& d = data_[static_cast<std::size_t>(w)];
        for (Eigen::Index k = begin; k < end; ++k) eval(d, k);
      },
      nullptr);
}

void BatchEvaluator::rnea(const MatrixX& Q, const MatrixX& V, const MatrixX& A, MatrixX& tau) {
  const Eigen::Index n = Q.cols();
  checkStates(Q, model_.nq, n, "Q");
  checkStates(V, model_.nv, n, "V");
  checkStates(A, model_.nv, n, "A");
  tau.resize(model_.nv, n);
  forEachState(n, [&](Data& d, Eigen::Index k) {
    tau.col(k) = modyn::rnea(model_, d, Q.col(k), V.col(k), A.col(k));
  });
}

void BatchEvaluator::aba(const MatrixX& Q, const MatrixX& V, const MatrixX& tau, MatrixX& qdd) {
  const Eigen::Index n = Q.cols();
  checkStates(Q, model_.nq, n, "Q");
  checkStates(V, model_.nv, n, "V");
  checkStates(tau, model_.nv, n, "tau");
  qdd.resize(model_.nv, n);
  forEachState(n, [&](Data& d, Eigen::Index k) {
    qdd.col(k) = modyn::aba(model_, d, Q.col(k), V.col(k), tau.col(k));
  });
}

void BatchEvaluator::crba(const MatrixX& Q, std::vector<MatrixX>& M) {
  const Eigen::Index n = Q.cols();
  checkStates(Q, model_.nq, n, "Q");
  M.resize(static_cast<std::size_t>(n));
  for (MatrixX& m : M) m.resize(model_.nv, model_.nv);
  forEachState(n, [&](Data& d, Eigen::Index k) {
    M[static_cast<std::size_t>(k)] = modyn::crba(model_, d, Q.col(k));
  });
}

void BatchEvaluator::framePlacements(const MatrixX& Q, int frame, std::vector<Transform>& poses) {
  const Eigen::Index n = Q.cols();
  checkStates(Q, model_.nq, n, "Q");
  if (frame < 0 || frame >= static_cast<int>(model_.frames.size()))
    throw ArgumentError("BatchEvaluator: frame index " + std::to_string(frame) + " out of range");
  poses.resize(static_cast<std::size_t>(n));
  forEachState(n, [&](Data& d, Eigen::Index k) {
    poses[static_cast<std::size_t>(k)] = framePlacement(model_, d, Q.col(k), frame);
  });
}

void BatchEvaluator::frameJacobians(const MatrixX& Q, int frame, std::vector<Matrix6X>& J) {
  const Eigen::Index n = Q.cols();
  checkStates(Q, model_.nq, n, "Q");
  if (frame < 0 || frame >= static_cast<int>(model_.frames.size()))
    throw ArgumentError("BatchEvaluator: frame index " + std::to_string(frame) + " out of range");
  J.resize(static_cast<std::size_t>(n));
  forEachState(n, [&](Data& d, Eigen::Index k) {
    J[static_cast<std::size_t>(k)] =
        computeFrameJacobian(model_, d, Q.col(k), frame, ReferenceFrame::WorldAligned);
  });
}

}  // namespace modyn
