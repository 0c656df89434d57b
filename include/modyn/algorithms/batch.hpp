#pragma once
// Many states at once, on several threads: one Data per thread, the Model
// shared read-only (the algorithms never write it). States are the columns of
// the input matrices; results go to the same columns of the outputs. Each
// state's result depends on that state alone (a closed loop's numeric
// closure starts from the model's reference, not from the state before:
// data.hpp, ClosureWork), so the results are bit for bit the same whatever
// the thread count.
#include <vector>

#include "modyn/compile/data.hpp"
#include "modyn/compile/model.hpp"

namespace modyn {

class BatchEvaluator {
 public:
  // threads: 0 for every core. The Data are made here, once.
  explicit BatchEvaluator(const Model& model, int threads = 0);

  const Model& model() const { return model_; }
  int threads() const { return static_cast<int>(data_.size()); }

  // tau(:, k) = rnea(Q(:, k), V(:, k), A(:, k)); Q is nq x N, V and A nv x N.
  void rnea(const MatrixX& Q, const MatrixX& V, const MatrixX& A, MatrixX& tau);
  // qdd(:, k) = aba(Q(:, k), V(:, k), tau(:, k)).
  void aba(const MatrixX& Q, const MatrixX& V, const MatrixX& tau, MatrixX& qdd);
  // M[k] = crba(Q(:, k)) (nv x nv each; M is resized to N).
  void crba(const MatrixX& Q, std::vector<MatrixX>& M);
  // poses[k] = world_T_frame at Q(:, k).
  void framePlacements(const MatrixX& Q, int frame, std::vector<Transform>& poses);
  // J[k] = the world-aligned 6 x nv Jacobian of the frame at Q(:, k).
  void frameJacobians(const MatrixX& Q, int frame, std::vector<Matrix6X>& J);

 private:
  // Runs eval(data, k) for k in [0, n), in contiguous blocks on the threads.
  template <class Eval>
  void forEachState(Eigen::Index n, Eval&& eval);
  void checkStates(const MatrixX& X, Eigen::Index rows, Eigen::Index n, const char* what) const;

  const Model& model_;
  std::vector<Data> data_;  // one per thread
};

}  // namespace modyn
