#include "modyn/analysis/singularity.hpp"

#include <cmath>
#include <random>

#include "closure/loop_closure.hpp"
#include "ik/moving_joints.hpp"
#include "modyn/algorithms/configuration.hpp"
#include "modyn/algorithms/jacobian.hpp"
#include "modyn/errors.hpp"

namespace modyn {

const char* toString(TaskSpace s) {
  switch (s) {
    case TaskSpace::Full:
      return "full";
    case TaskSpace::Position:
      return "position";
    case TaskSpace::Orientation:
      return "orientation";
  }
  return "?";
}

const char* toString(SingularityType t) {
  switch (t) {
    case SingularityType::None:
      return "none";
    case SingularityType::Serial:
      return "serial";
    case SingularityType::Parallel:
      return "parallel";
  }
  return "?";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Relative threshold of the rank decisions made at construction, at generic
// configurations (far from singular ones, whose distances are ~1e-16).
constexpr double kRankThreshold = 1e-9;
// Configurations drawn for the generic rank and the task basis, and the most
// draws tried for them (a parallel robot's loops do not close everywhere).
constexpr int kGenericSamples = 8;
constexpr int kMaxDraws = 200;
constexpr std::uint64_t kSeed = 20261219;

int rankOf(const Eigen::JacobiSVD<MatrixX>& svd) {
  const VectorX& s = svd.singularValues();
  if (s.size() == 0 || !(s(0) > 1e-12)) return 0;
  int r = 0;
  while (r < s.size() && s(r) > kRankThreshold * s(0)) ++r;
  return r;
}

}  // namespace

SingularityAnalyzer::SingularityAnalyzer(const Model& model, const std::string& frame,
                                         const SingularityOptions& options)
    : SingularityAnalyzer(model, model.frameId(frame), options) {}

SingularityAnalyzer::SingularityAnalyzer(const Model& model, int frame,
                                         const SingularityOptions& options)
    : model_(model), frame_(frame), options_(options), data_(model) {
  checkFrame(model, frame, "SingularityAnalyzer");
  const std::string who = "singularity analysis of frame '" + model.frames[frame].name + "'";
  if (!(options.length_scale > 0.0) || !std::isfinite(options.length_scale))
    throw ArgumentError(who + ": length_scale is " + std::to_string(options.length_scale) +
                        "; it must be a positive length in m");
  if (!(options.tolerance > 0.0 && options.tolerance < 1.0))
    throw ArgumentError(who + ": tolerance is " + std::to_string(options.tolerance) +
                        "; it must lie in (0, 1) (a distance is at most 1)");
  row0_ = options.space == TaskSpace::Orientation ? 3 : 0;
  rows_ = options.space == TaskSpace::Full ? 6 : 3;
  for (int b : detail::ikMovingJoints(model, frame))
    for (int k = 0; k < model.nv_joint[b]; ++k) columns_.push_back(model.idx_v[b] + k);
  if (columns_.empty())
    throw ArgumentError(who + ": no independent joint moves it (it is fixed to body '" +
                        model.body_names[model.frames[frame].body] + "')");
  const int c = static_cast<int>(columns_.size());
  task_.resize(rows_, c);

  // The generic rank and the task directions, from configurations drawn
  // within the limits, after the assembly configuration (where the loops
  // close by construction; the neutral one without loops).
  std::mt19937_64 rng(kSeed);
  MatrixX stacked(rows_, 0);
  VectorX q = model.loops.empty() ? neutralConfiguration(model)
                                  : VectorX(model.assembly_q_tree.head(model.nq));
  for (int draw = 0, kept = 0; draw < kMaxDraws && kept < kGenericSamples; ++draw) {
    if (draw > 0) q = randomConfiguration(model, rng);
    if (!kinematicsAt(q) || !task_.allFinite()) continue;
    ++kept;
    const Eigen::JacobiSVD<MatrixX> svd(task_);
    rank_ = std::max(rank_, rankOf(svd));
    stacked.conservativeResize(rows_, stacked.cols() + c);
    stacked.rightCols(c) = task_;
  }
  if (rank_ == 0)
    throw ArgumentError(who + ": the frame does not move in the " +
                        std::string(toString(options.space)) +
                        " task space (its task Jacobian is zero at every configuration tried)");
  const Eigen::JacobiSVD<MatrixX> all(stacked, Eigen::ComputeFullU);
  const int s = rankOf(all);
  basis_ = all.matrixU().leftCols(s);
  signed_ = s == rank_ && rank_ == c;
  reduced_.resize(s, c);
  if (c > 6) {
    reduced_t_.resize(c, s);
    qr_ = Eigen::HouseholderQR<MatrixX>(c, s);
  }
  small_.resize(s, c > 6 ? s : c);
  // svd_small_ needs no sizing: its storage is fixed (at most 6 x 6).
  const int nd = model.closure_dofs;
  if (nd > 0) {
    k_norm_.resize(nd, nd);
    svd_loops_ = Eigen::JacobiSVD<MatrixX>(nd, nd);
    lu_loops_ = Eigen::PartialPivLU<MatrixX>(nd);
  }
}

bool SingularityAnalyzer::kinematicsAt(ConstVectorRef q) {
  checkConfiguration(model_, q);
  if (model_.loops.empty()) {
    framePlacement(model_, data_, q, frame_);
  } else {
    try {
      forwardKinematics(model_, data_, q);
    } catch (const ClosureError&) {
      return false;
    }
    detail::loopConstraintRows(model_, data_);
  }
  frameJacobian(model_, data_, frame_);
  taskJacobian();
  return true;
}

void SingularityAnalyzer::taskJacobian() {
  for (size_t j = 0; j < columns_.size(); ++j)
    task_.col(static_cast<Eigen::Index>(j)) = data_.J.col(columns_[j]).segment(row0_, rows_);
  if (options_.space == TaskSpace::Full) task_.bottomRows(3) *= options_.length_scale;
  if (options_.space == TaskSpace::Orientation) task_ *= options_.length_scale;
}

void SingularityAnalyzer::serialMeasures(SingularityMeasures& out) {
  const Eigen::Index s = basis_.cols(), c = task_.cols();
  reduced_.noalias() = basis_.transpose() * task_;
  if (c <= 6) {
    small_ = reduced_;
  } else {
    // B^T J = R^T Q^T: the singular values of the s x s factor R^T.
    reduced_t_ = reduced_.transpose();
    qr_.compute(reduced_t_);
    small_ = qr_.matrixQR().topRows(s).triangularView<Eigen::Upper>().transpose();
  }
  svd_small_.compute(small_);
  const auto& sv = svd_small_.singularValues();
  const int r = rank_;
  out.count = r;
  out.sigma.setZero();
  out.manipulability = 1.0;
  for (int k = 0; k < r; ++k) {
    out.sigma(k) = sv(k);
    out.manipulability *= sv(k);
  }
  const double s1 = sv(0), sr = sv(r - 1);
  double d = s1 > 0.0 ? sr / s1 : 0.0;
  if (signed_ && d > 0.0 && small_.determinant() < 0.0) d = -d;
  out.serial_distance = d;
  out.condition = std::abs(d) < options_.tolerance ? kInf : s1 / sr;
}

void SingularityAnalyzer::parallelMeasure(SingularityMeasures& out) {
  out.parallel_distance = 1.0;
  if (model_.closure_dofs == 0) return;
  k_norm_ = data_.K_dep;
  for (Eigen::Index i = 0; i < k_norm_.rows(); ++i) {
    const double n = k_norm_.row(i).norm();
    if (n > 0.0) k_norm_.row(i) /= n;
  }
  if (!k_norm_.allFinite()) {
    out.parallel_distance = 0.0;
    return;
  }
  svd_loops_.compute(k_norm_);
  const auto& sv = svd_loops_.singularValues();
  double d = sv(0) > 0.0 ? sv(sv.size() - 1) / sv(0) : 0.0;
  lu_loops_.compute(k_norm_);
  if (d > 0.0 && lu_loops_.determinant() < 0.0) d = -d;
  out.parallel_distance = d;
}

bool SingularityAnalyzer::measure(ConstVectorRef q, SingularityMeasures& out) {
  if (!kinematicsAt(q)) return false;
  parallelMeasure(out);
  if (std::abs(out.parallel_distance) < options_.tolerance || !task_.allFinite()) {
    // Type II: G, and so J, is meaningless there (see the header).
    out.count = 0;
    out.sigma.setZero();
    out.manipulability = 0.0;
    out.condition = kInf;
    out.serial_distance = 0.0;
    return true;
  }
  serialMeasures(out);
  return true;
}

SingularityReport SingularityAnalyzer::analyze(ConstVectorRef q) {
  checkConfiguration(model_, q);
  if (!model_.loops.empty()) forwardKinematics(model_, data_, q);  // throws the ClosureError
  SingularityReport rep;
  measure(q, rep);
  const double tol = options_.tolerance;
  const bool parallel = model_.closure_dofs > 0 && std::abs(rep.parallel_distance) < tol;
  const bool serial = rep.count > 0 && std::abs(rep.serial_distance) < tol;
  // (At a type II singularity measure() computes no serial measures: count 0.)
  rep.type = parallel ? SingularityType::Parallel
             : serial ? SingularityType::Serial
                      : SingularityType::None;
  if (serial) {
    const Eigen::JacobiSVD<MatrixX> svd(reduced_, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const VectorX& sv = svd.singularValues();
    for (int k = 0; k < rep.count; ++k) {
      if (sv(k) >= tol * sv(0)) continue;
      Vector6 u = Vector6::Zero();
      u.segment(row0_, rows_) = basis_ * svd.matrixU().col(k);
      rep.lost_directions.push_back(u.normalized());
      VectorX n = VectorX::Zero(model_.nv);
      for (size_t j = 0; j < columns_.size(); ++j)
        n(columns_[j]) = svd.matrixV()(static_cast<Eigen::Index>(j), k);
      rep.null_motions.push_back(n.normalized());
    }
  }
  if (parallel) {
    const Eigen::JacobiSVD<MatrixX> svd(k_norm_, Eigen::ComputeFullV);
    const VectorX& sv = svd.singularValues();
    for (Eigen::Index k = 0; k < sv.size(); ++k)
      if (sv(k) < tol * sv(0) || !(sv(0) > 0.0))
        rep.null_motions.emplace_back(svd.matrixV().col(k));
  }
  return rep;
}

}  // namespace modyn
