// Kinematic calibration by Gauss-Newton with Levenberg-Marquardt damping over
// the identifiable subspace of the component parameters.
#include "modyn/calibration/kinematic_calibration.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "modyn/algorithms/kinematics.hpp"
#include "modyn/algorithms/parameter_jacobian.hpp"
#include "modyn/errors.hpp"
#include "modyn/math/lie.hpp"

namespace modyn {
namespace {

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < 12; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > 12) s += ", ...";
  return s;
}

void checkMeasurements(const Manipulator& robot, const std::vector<PoseMeasurement>& ms,
                       const char* set, bool position_only) {
  const Model& m = robot.model();
  for (size_t k = 0; k < ms.size(); ++k) {
    const std::string where = std::string("calibrateKinematics: measurement ") + std::to_string(k) +
                              " of the " + set + " set: ";
    const PoseMeasurement& s = ms[k];
    if (s.q.size() != m.nq)
      throw ArgumentError(where + "q has " + std::to_string(s.q.size()) + " entries; robot '" +
                          robot.name() + "' has " + std::to_string(m.nq) + " independent joints (" +
                          joinNames(m.jointNamesInOrder()) + ")");
    for (Eigen::Index i = 0; i < s.q.size(); ++i)
      if (!std::isfinite(s.q(i)))
        throw ArgumentError(where + "q[" + std::to_string(i) + "] (joint '" +
                            m.jointNamesInOrder()[static_cast<size_t>(i)] + "') is not finite");
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(s.pose.p(i)))
        throw ArgumentError(where + "position coordinate " + "xyz"[i] + " is not finite");
    if (position_only) continue;
    if (!s.pose.R.allFinite()) throw ArgumentError(where + "the measured rotation is not finite");
    const double orth =
        (s.pose.R.transpose() * s.pose.R - Matrix3::Identity()).cwiseAbs().maxCoeff();
    if (orth > 1e-6 || s.pose.R.determinant() < 0)
      throw ArgumentError(
          where + "the measured rotation is not a rotation (|R^T R - I| = " + std::to_string(orth) +
          ", det " + std::to_string(s.pose.R.determinant()) + ")");
  }
}

// The frame of each measurement: its own, or the calibration's.
std::vector<int> measuredFrames(const Model& m, int frame, const std::vector<PoseMeasurement>& ms,
                                const char* set) {
  std::vector<int> ids;
  ids.reserve(ms.size());
  for (size_t k = 0; k < ms.size(); ++k) {
    if (ms[k].frame.empty()) {
      ids.push_back(frame);
      continue;
    }
    if (!m.hasFrame(ms[k].frame))
      throw ArgumentError(std::string("calibrateKinematics: measurement ") + std::to_string(k) +
                          " of the " + set + " set: robot '" + m.name + "' has no frame '" +
                          ms[k].frame + "'");
    ids.push_back(m.frameId(ms[k].frame));
  }
  return ids;
}

// Residual of one measurement: [p_meas - p; w log(R_meas R^T)] (3 rows if position only).
void residual(const Transform& meas, const Transform& pred, bool position_only, double w,
              Eigen::Ref<VectorX> r) {
  r.head<3>() = meas.p - pred.p;
  if (!position_only) r.tail<3>() = w * logSO3(meas.R * pred.R.transpose());
}

// The null directions of the scaled Jacobian (rows of Ns, scaled
// coordinates), named: first the parameters whose columns are zero (`blind`),
// each alone; then the others reduced (pivots by magnitude in scaled
// coordinates) so that each is led by one parameter of coefficient 1, the
// other coefficients in parameter units (the scaled ones times scale_p / scale_j).
std::vector<std::string> nameNullDirections(MatrixX Ns, const VectorX& scale,
                                            const std::vector<bool>& blind,
                                            const std::vector<std::string>& names,
                                            const std::vector<int>& free,
                                            std::vector<std::string>& leading) {
  std::vector<std::string> out;
  const auto name = [&](Eigen::Index j) -> const std::string& {
    return names[static_cast<size_t>(free[static_cast<size_t>(j)])];
  };
  for (Eigen::Index j = 0; j < Ns.cols(); ++j)
    if (blind[static_cast<size_t>(j)]) {
      out.push_back(name(j));
      leading.push_back(name(j));
      Ns.col(j).setZero();
    }
  // Gauss-Jordan with full pivoting, as many pivots as directions remain
  // once the blind ones are out (the data give that dimension exactly).
  Eigen::Index wanted = Ns.rows();
  for (bool b : blind) wanted -= b ? 1 : 0;
  std::vector<bool> used(static_cast<size_t>(Ns.cols()), false),
      done(static_cast<size_t>(Ns.rows()), false);
  std::vector<Eigen::Index> pivot(static_cast<size_t>(Ns.rows()), -1);
  for (Eigen::Index n = 0; n < wanted; ++n) {
    Eigen::Index bi = -1, bj = -1;
    double big = 0;
    for (Eigen::Index i = 0; i < Ns.rows(); ++i)
      for (Eigen::Index j = 0; j < Ns.cols(); ++j)
        if (!done[static_cast<size_t>(i)] && !used[static_cast<size_t>(j)] &&
            std::abs(Ns(i, j)) > big) {
          big = std::abs(Ns(i, j));
          bi = i;
          bj = j;
        }
    if (bi < 0) break;
    done[static_cast<size_t>(bi)] = used[static_cast<size_t>(bj)] = true;
    pivot[static_cast<size_t>(bi)] = bj;
    Ns.row(bi) /= Ns(bi, bj);
    for (Eigen::Index k = 0; k < Ns.rows(); ++k)
      if (k != bi) Ns.row(k) -= Ns(k, bj) * Ns.row(bi);
  }
  for (Eigen::Index i = 0; i < Ns.rows(); ++i) {
    const Eigen::Index p = pivot[static_cast<size_t>(i)];
    if (p < 0) continue;
    std::string s = name(p);
    leading.push_back(s);
    int terms = 0;
    for (Eigen::Index j = 0; j < Ns.cols(); ++j) {
      const double c = Ns(i, j) * scale(p) / scale(j);
      if (j == p || std::abs(Ns(i, j)) < 1e-6) continue;
      if (++terms > 8) {
        s += " + ...";
        break;
      }
      char buf[32];
      std::snprintf(buf, sizeof buf, " %c %.4g ", c < 0 ? '-' : '+', std::abs(c));
      s += buf + name(j);
    }
    out.push_back(s);
  }
  return out;
}

// The stacked residual (and Jacobian d residual / dx if J != nullptr) of the
// robot at nominal (+) x.
double evaluate(ComponentParameterEditor& editor, const VectorX& x, const std::vector<int>& frame,
                const std::vector<PoseMeasurement>& ms, const CalibrationOptions& o, VectorX& r,
                MatrixX* J) {
  editor.apply(x);
  const Model& m = editor.robot().model();
  Data d(m);
  const int rows = o.position_only ? 3 : 6;
  r.resize(rows * static_cast<Eigen::Index>(ms.size()));
  if (J != nullptr) J->resize(r.size(), x.size());
  Matrix6X Jk;
  for (size_t k = 0; k < ms.size(); ++k) {
    const Eigen::Index row = rows * static_cast<Eigen::Index>(k);
    const Transform pred = framePlacement(m, d, ms[k].q, frame[k]);
    residual(ms[k].pose, pred, o.position_only, o.length_scale, r.segment(row, rows));
    if (J == nullptr) continue;
    Jk = frameComponentParameterJacobian(m, d, ms[k].q, frame[k]);
    editor.chainToOffsets(x, Jk);
    // d residual = -d prediction (the orientation's to first order).
    J->middleRows(row, 3) = -Jk.topRows<3>();
    if (!o.position_only) J->middleRows(row + 3, 3) = -o.length_scale * Jk.bottomRows<3>();
  }
  return r.squaredNorm();
}

}  // namespace

PoseErrorStatistics poseErrors(const Model& model, const std::string& frame,
                               const std::vector<PoseMeasurement>& measurements,
                               bool position_only) {
  PoseErrorStatistics s;
  if (measurements.empty()) return s;
  Data d(model);
  const std::vector<int> f = measuredFrames(model, model.frameId(frame), measurements, "given");
  double sp = 0, sp2 = 0, so = 0, so2 = 0;
  for (size_t k = 0; k < measurements.size(); ++k) {
    const PoseMeasurement& m = measurements[k];
    const Transform& T = framePlacement(model, d, m.q, f[k]);
    const double ep = (m.pose.p - T.p).norm();
    const double eo = position_only ? 0.0 : logSO3(m.pose.R * T.R.transpose()).norm();
    sp += ep;
    sp2 += ep * ep;
    so += eo;
    so2 += eo * eo;
    s.max_position = std::max(s.max_position, ep);
    s.max_orientation = std::max(s.max_orientation, eo);
  }
  const double n = static_cast<double>(measurements.size());
  s.count = static_cast<int>(measurements.size());
  s.mean_position = sp / n;
  s.rms_position = std::sqrt(sp2 / n);
  s.mean_orientation = so / n;
  s.rms_orientation = std::sqrt(so2 / n);
  return s;
}

CalibrationResult calibrateKinematics(Manipulator& robot, const std::string& frame_name,
                                      const std::vector<PoseMeasurement>& measurements,
                                      const std::vector<PoseMeasurement>& validation,
                                      const CalibrationOptions& options) {
  if (!robot.initialized()) robot.init();
  const int default_frame = robot.model().frameId(frame_name);
  const std::vector<int> frame =
      measuredFrames(robot.model(), default_frame, measurements, "identification");
  measuredFrames(robot.model(), default_frame, validation, "validation");  // its frames exist
  if (!(options.length_scale > 0) || !std::isfinite(options.length_scale))
    throw ArgumentError("calibrateKinematics: length_scale must be positive and finite");
  checkMeasurements(robot, measurements, "identification", options.position_only);
  checkMeasurements(robot, validation, "validation", options.position_only);
  ComponentParameterEditor editor(robot);
  const int n = editor.size();
  CalibrationResult res;
  res.names = editor.names();
  std::vector<bool> is_fixed(static_cast<size_t>(n), false);
  for (const std::string& f : options.fixed)
    is_fixed[static_cast<size_t>(robot.model().componentParameterId(f))] = true;
  std::vector<int> free;
  for (int j = 0; j < n; ++j)
    if (!is_fixed[static_cast<size_t>(j)]) free.push_back(j);
  res.parameters = static_cast<int>(free.size());
  const int rows = options.position_only ? 3 : 6;
  const long equations = rows * static_cast<long>(measurements.size());
  if (equations < res.parameters)
    throw ArgumentError("calibrateKinematics: " + std::to_string(measurements.size()) +
                        " measurements of '" + frame_name + "' give " + std::to_string(equations) +
                        " equations for " + std::to_string(res.parameters) +
                        " parameters of robot '" + robot.name() + "'; measure at least " +
                        std::to_string((res.parameters + rows - 1) / rows) +
                        " configurations or fix parameters (CalibrationOptions::fixed)");

  res.before = poseErrors(robot.model(), frame_name, measurements, options.position_only);
  res.validation_before = poseErrors(robot.model(), frame_name, validation, options.position_only);

  const auto nf = static_cast<Eigen::Index>(free.size());
  VectorX x = VectorX::Zero(n), r, r_try, scale(nf);
  MatrixX J, Js(static_cast<Eigen::Index>(equations), nf);
  std::vector<bool> blind(static_cast<size_t>(nf), false);

  // Iterations in phases. Each phase decides what the data can see at its
  // starting point (the identifiable subspace, basis B, of the scaled
  // Jacobian) and solves within it. Directions that a perturbed model shows
  // only weakly (a point on the last joint's axis at nominal; out-of-plane
  // offsets of a rod's pivots, which act on its loop at second order) join at
  // the next phase if the solution sees them; chasing them from the start
  // turns the problem into a narrow curved valley.
  MatrixX B, Jr;
  int rank = 0;
  Eigen::BDCSVD<MatrixX> svd;
  const auto scaledFree = [&]() {
    for (Eigen::Index j = 0; j < nf; ++j)
      if (blind[static_cast<size_t>(j)])
        Js.col(j).setZero();
      else
        Js.col(j) = J.col(free[static_cast<size_t>(j)]) / scale(j);
  };
  // The identifiable subspace at x (J evaluated there).
  const auto decideSubspace = [&]() {
    // Columns at rounding level (a tool's rotation seen through a point) are
    // zero: scaled to unit norm, their rounding would look identifiable.
    double biggest = 0;
    for (Eigen::Index j = 0; j < nf; ++j)
      biggest = std::max(biggest, J.col(free[static_cast<size_t>(j)]).norm());
    for (Eigen::Index j = 0; j < nf; ++j) {
      const double c = J.col(free[static_cast<size_t>(j)]).norm();
      blind[static_cast<size_t>(j)] = !(c > 1e-10 * biggest);
      scale(j) = blind[static_cast<size_t>(j)] ? 1.0 : c;
    }
    scaledFree();
    svd.compute(Js, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const VectorX& s = svd.singularValues();
    rank = 0;
    while (rank < s.size() && s(rank) > options.rank_tolerance * s(0)) ++rank;
    B = svd.matrixV().leftCols(rank);
  };
  // r and J always hold the residual and Jacobian at x (a trial step's go to
  // r_try; the robot itself may be left at the trial).
  // The Jacobian in the subspace's coordinates z, and its SVD; the cost at x.
  const auto project = [&]() {
    scaledFree();
    Jr.noalias() = Js * B;
    svd.compute(Jr, Eigen::ComputeThinU | Eigen::ComputeThinV);
    return r.squaredNorm();
  };
  // Linearise at a new x.
  const auto linearise = [&]() {
    evaluate(editor, x, frame, measurements, options, r, &J);
    return project();
  };
  const auto scaledNorm = [&]() {
    double s2 = 0;
    for (Eigen::Index j = 0; j < nf; ++j)
      s2 += std::pow(x(free[static_cast<size_t>(j)]) * scale(j), 2);
    return std::sqrt(s2);
  };
  evaluate(editor, x, frame, measurements, options, r, &J);
  decideSubspace();
  for (int phase = 0;; ++phase) {
    double cost = project();
    double lambda = 0.0;
    const double s0 = svd.singularValues().size() ? svd.singularValues()(0) : 0.0;
    bool converged = rank == 0;  // nothing to identify
    while (!converged && res.iterations < options.max_iterations) {
      // Damped least-squares step in the subspace: r + Jr dz = 0.
      const VectorX ur = svd.matrixU().transpose() * r;
      const VectorX& s = svd.singularValues();
      const VectorX dz =
          -(svd.matrixV() * (s.array() / (s.array().square() + lambda) * ur.array()).matrix());
      const VectorX dxs = B * dz;
      VectorX xt = x;
      for (Eigen::Index j = 0; j < nf; ++j) xt(free[static_cast<size_t>(j)]) += dxs(j) / scale(j);
      // A trial model whose loops cannot close (a step too long for the
      // linearisation) is a failed step: more damping.
      double cost_try = std::numeric_limits<double>::infinity();
      try {
        cost_try = evaluate(editor, xt, frame, measurements, options, r_try, nullptr);
      } catch (const ClosureError&) {
      }
      if (cost_try < cost) {
        x = xt;
        ++res.iterations;
        lambda = lambda / 10 < 1e-12 * s0 * s0 ? 0.0 : lambda / 10;
        const double previous = cost;
        cost = linearise();
        // A tiny step, or a decrease at rounding level (the noise floor reached).
        converged = dz.norm() <= options.step_tolerance * (1.0 + scaledNorm()) ||
                    previous - cost <= 1e-12 * previous;
      } else {
        // No decrease: at the minimum to rounding if the undamped step is tiny.
        const bool tiny =
            lambda == 0.0 && dz.norm() <= 10 * options.step_tolerance * (1.0 + scaledNorm());
        if (tiny || lambda > 1e8 * s0 * s0) {
          converged = tiny;
          break;
        }
        lambda = std::max(1e-6 * s0 * s0, 10 * lambda);
      }
    }
    const int phase_rank = rank;
    decideSubspace();  // at x
    res.converged = converged && rank == phase_rank;
    if (rank == phase_rank || res.iterations >= options.max_iterations || phase >= 4) break;
  }
  res.rank = rank;
  if (rank < nf) {
    res.unidentifiable = nameNullDirections(svd.matrixV().rightCols(nf - rank).transpose(), scale,
                                            blind, res.names, free, res.unidentifiable_leading);
  }
  editor.apply(x);  // the robot at x (not at the last trial), for the statistics
  project();

  // Conditioning and uncertainty at the solution, in the identifiable subspace.
  const VectorX& sv = svd.singularValues();
  res.condition_number =
      rank > 0 && sv(rank - 1) > 0 ? sv(0) / sv(rank - 1) : std::numeric_limits<double>::infinity();
  if (res.condition_number > options.warn_condition)
    res.warning =
        "calibrateKinematics: the identification is poorly conditioned (condition number " +
        std::to_string(res.condition_number) + " > " + std::to_string(options.warn_condition) +
        "): measure more varied configurations or fix parameters";
  res.values = x;
  res.standard_deviations = VectorX::Zero(n);
  const double dof = static_cast<double>(equations - rank);
  const double sigma2 = dof > 0 ? r.squaredNorm() / dof : 0.0;
  const MatrixX W = B * svd.matrixV() * sv.cwiseInverse().asDiagonal();
  for (Eigen::Index j = 0; j < nf; ++j)
    res.standard_deviations(free[static_cast<size_t>(j)]) =
        std::sqrt(sigma2 * W.row(j).squaredNorm()) / scale(j);
  res.after = poseErrors(robot.model(), frame_name, measurements, options.position_only);
  res.validation_after = poseErrors(robot.model(), frame_name, validation, options.position_only);
  editor.restore();
  return res;
}

void applyCalibration(Manipulator& robot, const CalibrationResult& result) {
  ComponentParameterEditor editor(robot);
  if (editor.names() != result.names)
    throw ArgumentError("applyCalibration: the result's parameters are not those of robot '" +
                        robot.name() + "'");
  editor.apply(result.values);
}

}  // namespace modyn
