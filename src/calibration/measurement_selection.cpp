// Measurement configurations chosen by the observability index O1 (greedy
// additions, then exchange passes).
#include "modyn/calibration/measurement_selection.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "modyn/algorithms/parameter_jacobian.hpp"
#include "modyn/errors.hpp"

namespace modyn {
namespace {

void checkConfigurations(const Model& m, const std::vector<VectorX>& qs, const char* what) {
  for (size_t k = 0; k < qs.size(); ++k) {
    if (qs[k].size() != m.nq)
      throw ArgumentError(std::string(what) + ": configuration " + std::to_string(k) + " has " +
                          std::to_string(qs[k].size()) + " entries; the model has " +
                          std::to_string(m.nq) + " independent joints");
    if (!qs[k].allFinite())
      throw ArgumentError(std::string(what) + ": configuration " + std::to_string(k) +
                          " is not finite");
  }
}

// The identification Jacobian d pose / d x at nominal, stacked (3 or 6 rows
// per configuration, the orientation rows times the length scale).
MatrixX identificationJacobian(Manipulator& robot, const std::string& frame,
                               const std::vector<VectorX>& qs,
                               const MeasurementSelectionOptions& o) {
  ComponentParameterEditor editor(robot);
  const Model& m = robot.model();
  const int f = m.frameId(frame);
  Data d(m);
  const int rows = o.position_only ? 3 : 6;
  const VectorX x0 = VectorX::Zero(editor.size());
  MatrixX J(rows * static_cast<Eigen::Index>(qs.size()), editor.size());
  Matrix6X Jk;
  for (size_t k = 0; k < qs.size(); ++k) {
    Jk = frameComponentParameterJacobian(m, d, qs[k], f);
    editor.chainToOffsets(x0, Jk);
    const Eigen::Index row = rows * static_cast<Eigen::Index>(k);
    J.middleRows(row, 3) = Jk.topRows<3>();
    if (!o.position_only) J.middleRows(row + 3, 3) = o.length_scale * Jk.bottomRows<3>();
  }
  return J;
}

// Columns scaled to unit norm; columns that are zero everywhere dropped.
MatrixX scaledColumns(const MatrixX& J) {
  std::vector<Eigen::Index> keep;
  for (Eigen::Index j = 0; j < J.cols(); ++j)
    if (J.col(j).norm() > 0) keep.push_back(j);
  MatrixX S(J.rows(), static_cast<Eigen::Index>(keep.size()));
  for (size_t i = 0; i < keep.size(); ++i)
    S.col(static_cast<Eigen::Index>(i)) = J.col(keep[i]) / J.col(keep[i]).norm();
  return S;
}

ObservabilityIndex indexOf(const MatrixX& scaled, Eigen::Index configurations, double tol) {
  ObservabilityIndex out;
  if (scaled.cols() == 0) return out;
  const VectorX s = Eigen::JacobiSVD<MatrixX>(scaled).singularValues();
  double log_sum = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s(i) > tol * s(0)) {
      log_sum += std::log(s(i));
      ++out.rank;
    }
  if (out.rank == 0) return out;
  out.o1 = std::exp(log_sum / out.rank) / std::sqrt(static_cast<double>(configurations));
  out.condition_number = s(0) / s(out.rank - 1);
  return out;
}

double logDet(const MatrixX& M) {
  const Eigen::LDLT<MatrixX> ldlt(M);
  double s = 0;
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    const double v = ldlt.vectorD()(i);
    if (!(v > 0)) return -std::numeric_limits<double>::infinity();
    s += std::log(v);
  }
  return s;
}

}  // namespace

ObservabilityIndex observabilityIndex(Manipulator& robot, const std::string& frame,
                                      const std::vector<VectorX>& configurations,
                                      const MeasurementSelectionOptions& options) {
  if (!robot.initialized()) robot.init();
  checkConfigurations(robot.model(), configurations, "observabilityIndex");
  if (configurations.empty()) return {};
  return indexOf(scaledColumns(identificationJacobian(robot, frame, configurations, options)),
                 static_cast<Eigen::Index>(configurations.size()), options.rank_tolerance);
}

MeasurementSelection selectMeasurementConfigurations(Manipulator& robot, const std::string& frame,
                                                     const std::vector<VectorX>& candidates, int k,
                                                     const MeasurementSelectionOptions& options) {
  if (!robot.initialized()) robot.init();
  const int n = static_cast<int>(candidates.size());
  if (k < 1 || k > n)
    throw ArgumentError("selectMeasurementConfigurations: k = " + std::to_string(k) +
                        " must be between 1 and the " + std::to_string(n) + " candidates");
  checkConfigurations(robot.model(), candidates, "selectMeasurementConfigurations");
  const int rows = options.position_only ? 3 : 6;
  // Scaled by all candidates, projected on the directions they identify.
  const MatrixX S = scaledColumns(identificationJacobian(robot, frame, candidates, options));
  const Eigen::JacobiSVD<MatrixX> svd(S, Eigen::ComputeThinV);
  const VectorX& sv = svd.singularValues();
  Eigen::Index r = 0;
  while (r < sv.size() && sv(r) > options.rank_tolerance * sv(0)) ++r;
  if (static_cast<Eigen::Index>(k) * rows < r)
    throw ArgumentError("selectMeasurementConfigurations: " + std::to_string(k) +
                        " configurations give " + std::to_string(k * rows) +
                        " equations, fewer than the " + std::to_string(r) +
                        " directions the candidates identify");
  const MatrixX P = S * svd.matrixV().leftCols(r);    // (rows n) x r
  std::vector<MatrixX> info(static_cast<size_t>(n));  // B_c^T B_c of each candidate
  for (int c = 0; c < n; ++c) {
    const auto B = P.middleRows(static_cast<Eigen::Index>(c) * rows, rows);
    info[static_cast<size_t>(c)] = B.transpose() * B;
  }
  // Greedy additions, ranked by log det(M + eps I).
  const double eps = 1e-9 * (sv.head(r).squaredNorm() / static_cast<double>(n * r));
  const MatrixX ridge = eps * MatrixX::Identity(r, r);
  MatrixX M = MatrixX::Zero(r, r);
  std::vector<bool> in(static_cast<size_t>(n), false);
  MeasurementSelection sel;
  for (int step = 0; step < k; ++step) {
    int best = -1;
    double best_value = -std::numeric_limits<double>::infinity();
    for (int c = 0; c < n; ++c) {
      if (in[static_cast<size_t>(c)]) continue;
      const double v = logDet(M + info[static_cast<size_t>(c)] + ridge);
      if (best < 0 || v > best_value) {
        best = c;
        best_value = v;
      }
    }
    in[static_cast<size_t>(best)] = true;
    sel.chosen.push_back(best);
    M += info[static_cast<size_t>(best)];
  }
  // Exchange passes on log det(M): O1 for a fixed count.
  double current = logDet(M + ridge);
  for (int pass = 0; pass < options.max_exchange_passes; ++pass) {
    ++sel.passes;
    bool changed = false;
    for (int& i : sel.chosen) {
      const MatrixX without = M - info[static_cast<size_t>(i)];
      int best = -1;
      double best_value = current;
      for (int c = 0; c < n; ++c) {
        if (in[static_cast<size_t>(c)]) continue;
        const double v = logDet(without + info[static_cast<size_t>(c)] + ridge);
        if (v > best_value + 1e-12 * std::abs(best_value)) {
          best = c;
          best_value = v;
        }
      }
      if (best < 0) continue;
      in[static_cast<size_t>(i)] = false;
      in[static_cast<size_t>(best)] = true;
      i = best;
      M = without + info[static_cast<size_t>(best)];
      current = best_value;
      ++sel.exchanges;
      changed = true;
    }
    if (!changed) break;
  }
  std::sort(sel.chosen.begin(), sel.chosen.end());
  std::vector<VectorX> qs;
  qs.reserve(sel.chosen.size());
  for (int c : sel.chosen) qs.push_back(candidates[static_cast<size_t>(c)]);
  sel.index = observabilityIndex(robot, frame, qs, options);
  return sel;
}

}  // namespace modyn
