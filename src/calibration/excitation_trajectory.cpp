// Fourier excitation trajectories, scaled into the limits, optimised for the
// condition number of the base regressor.
#include "modyn/calibration/excitation_trajectory.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "modyn/errors.hpp"
#include "modyn/joint/joint_type.hpp"

namespace modyn {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

struct Limits {
  VectorX lower, upper, velocity, acceleration;
};

VectorX pick(const VectorX& given, const VectorX& fallback, const char* what, Eigen::Index n) {
  if (given.size() == 0) return fallback;
  if (given.size() != n)
    throw ArgumentError(std::string("ExcitationOptions: '") + what + "' has " +
                        std::to_string(given.size()) + " entries, the model " + std::to_string(n) +
                        " independent coordinates");
  return given;
}

Limits resolveLimits(const Model& model, const ExcitationOptions& o) {
  if (model.nq != model.nv)
    throw ArgumentError(
        "excitation trajectories: model '" + model.name +
        "' has joints of several coordinates; only one-coordinate joints are supported");
  const Eigen::Index n = model.nv;
  Limits d{VectorX::Constant(n, -o.default_range), VectorX::Constant(n, o.default_range),
           VectorX::Constant(n, o.default_velocity), VectorX::Constant(n, o.default_acceleration)};
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.isCoupled(i)) continue;
    const int iv = model.idx_v[static_cast<size_t>(i)];
    const JointLimits& l = model.limits[static_cast<size_t>(i)];
    if (std::isfinite(l.lower) && std::isfinite(l.upper)) {
      d.lower(iv) = l.lower;
      d.upper(iv) = l.upper;
    }
    if (std::isfinite(l.velocity) && l.velocity > 0) d.velocity(iv) = l.velocity;
  }
  Limits out{pick(o.lower, d.lower, "lower", n), pick(o.upper, d.upper, "upper", n),
             pick(o.velocity, d.velocity, "velocity", n),
             pick(o.acceleration, d.acceleration, "acceleration", n)};
  for (Eigen::Index j = 0; j < n; ++j)
    if (!(out.lower(j) < out.upper(j)) || !(out.velocity(j) > 0) || !(out.acceleration(j) > 0))
      throw ArgumentError("ExcitationOptions: coordinate " + std::to_string(j) +
                          " needs lower < upper and positive velocity and acceleration limits");
  return out;
}

// Scales each joint's oscillating part into the limits on the grid.
void fitIntoLimits(FourierTrajectory& tr, const Limits& lim, const std::vector<double>& times) {
  const Eigen::Index n = tr.a.rows();
  VectorX pmax = VectorX::Zero(n), pmin = VectorX::Zero(n), vmax = VectorX::Zero(n),
          amax = VectorX::Zero(n);
  VectorX q, v, a;
  for (double t : times) {
    tr.evaluate(t, q, v, a);
    const VectorX p = q - tr.q0;
    pmax = pmax.cwiseMax(p);
    pmin = pmin.cwiseMin(p);
    vmax = vmax.cwiseMax(v.cwiseAbs());
    amax = amax.cwiseMax(a.cwiseAbs());
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    double s = 1.0;
    if (pmax(j) > 0) s = std::min(s, (lim.upper(j) - tr.q0(j)) / pmax(j));
    if (pmin(j) < 0) s = std::min(s, (tr.q0(j) - lim.lower(j)) / -pmin(j));
    if (vmax(j) > 0) s = std::min(s, lim.velocity(j) / vmax(j));
    if (amax(j) > 0) s = std::min(s, lim.acceleration(j) / amax(j));
    s *= 1.0 - 1e-12;  // strictly inside after rounding
    tr.a.row(j) *= s;
    tr.b.row(j) *= s;
  }
}

VectorX coefficients(const FourierTrajectory& tr) {
  VectorX c(2 * tr.a.size());
  c << tr.a.reshaped(), tr.b.reshaped();
  return c;
}

void setCoefficients(FourierTrajectory& tr, const VectorX& c) {
  const Eigen::Index k = tr.a.size();
  tr.a = c.head(k).reshaped(tr.a.rows(), tr.a.cols());
  tr.b = c.tail(k).reshaped(tr.b.rows(), tr.b.cols());
}

double scaledCondition(const MatrixX& Wb) {
  VectorX d = Wb.colwise().norm().transpose();
  if (d.minCoeff() <= 0.0) return std::numeric_limits<double>::infinity();
  const Eigen::Index r = Wb.cols();
  const MatrixX R = Eigen::HouseholderQR<MatrixX>(Wb * d.cwiseInverse().asDiagonal())
                        .matrixQR()
                        .topRows(r)
                        .triangularView<Eigen::Upper>();
  const VectorX sv = Eigen::JacobiSVD<MatrixX>(R).singularValues();
  return sv(r - 1) > 0.0 ? sv(0) / sv(r - 1) : std::numeric_limits<double>::infinity();
}

MatrixX stackedRegressor(IdentificationRegressor& reg, const FourierTrajectory& tr,
                         const std::vector<double>& times) {
  const Eigen::Index nv = reg.model().nv;
  MatrixX W(static_cast<Eigen::Index>(times.size()) * nv, reg.size()), rows;
  VectorX q, v, a;
  for (size_t s = 0; s < times.size(); ++s) {
    tr.evaluate(times[s], q, v, a);
    reg.compute(q, v, a, rows);
    W.middleRows(static_cast<Eigen::Index>(s) * nv, nv) = rows;
  }
  return W;
}

MatrixX baseColumns(const MatrixX& W, const std::vector<int>& cols) {
  MatrixX Wb(W.rows(), static_cast<Eigen::Index>(cols.size()));
  for (size_t k = 0; k < cols.size(); ++k) Wb.col(static_cast<Eigen::Index>(k)) = W.col(cols[k]);
  return Wb;
}

}  // namespace

void FourierTrajectory::evaluate(double t, VectorX& q, VectorX& v, VectorX& acc) const {
  const double w = kTwoPi * base_frequency;
  q = q0;
  v = VectorX::Zero(a.rows());
  acc = VectorX::Zero(a.rows());
  for (int l = 1; l <= harmonics(); ++l) {
    const double wl = w * l, s = std::sin(wl * t), c = std::cos(wl * t);
    q += (a.col(l - 1) * s - b.col(l - 1) * c) / wl;
    v += a.col(l - 1) * c + b.col(l - 1) * s;
    acc += wl * (b.col(l - 1) * c - a.col(l - 1) * s);
  }
}

std::vector<double> uniformTimes(double duration, int samples) {
  std::vector<double> t(static_cast<size_t>(std::max(samples, 0)));
  for (int k = 0; k < samples; ++k) t[static_cast<size_t>(k)] = duration * k / samples;
  return t;
}

std::vector<TorqueSample> sampleTrajectory(const Model& model, const FourierTrajectory& trajectory,
                                           const std::vector<double>& times) {
  Data data(model);
  std::vector<TorqueSample> out(times.size());
  for (size_t s = 0; s < times.size(); ++s) {
    TorqueSample& x = out[s];
    trajectory.evaluate(times[s], x.q, x.v, x.a);
    x.tau = rnea(model, data, x.q, x.v, x.a);
  }
  return out;
}

double excitationCondition(const Model& model, const FourierTrajectory& trajectory,
                           const std::vector<double>& times, const IdentificationLayout& layout) {
  IdentificationRegressor reg(model, layout);
  const MatrixX W = stackedRegressor(reg, trajectory, times);
  const IdentifiableCombinations base = identifiableCombinations(W, reg.names());
  return scaledCondition(baseColumns(W, base.independent));
}

FourierTrajectory randomExcitation(const Model& model, const ExcitationOptions& options,
                                   std::mt19937_64& rng) {
  if (options.harmonics < 1 || options.samples < 1 || !(options.base_frequency > 0))
    throw ArgumentError(
        "ExcitationOptions: harmonics and samples must be >= 1, base_frequency > 0");
  const Limits lim = resolveLimits(model, options);
  FourierTrajectory tr;
  tr.base_frequency = options.base_frequency;
  tr.q0 = 0.5 * (lim.lower + lim.upper);
  std::normal_distribution<double> g(0.0, 1.0);
  tr.a = MatrixX::NullaryExpr(model.nv, options.harmonics, [&] { return g(rng); });
  tr.b = MatrixX::NullaryExpr(model.nv, options.harmonics, [&] { return g(rng); });
  fitIntoLimits(tr, lim, uniformTimes(1.0 / options.base_frequency, options.samples));
  return tr;
}

ExcitationResult optimizeExcitation(const Model& model, const ExcitationOptions& options) {
  std::mt19937_64 rng(options.seed);
  const Limits lim = resolveLimits(model, options);
  ExcitationResult res;
  res.times = uniformTimes(1.0 / options.base_frequency, options.samples);
  IdentificationRegressor reg(model, options.layout);
  // The condition number of each candidate's own base columns (as
  // excitationCondition); a candidate that identifies fewer base parameters
  // than the first random start is rejected.
  int rank = -1;
  const auto condition = [&](FourierTrajectory& tr) {
    fitIntoLimits(tr, lim, res.times);
    ++res.evaluations;
    if (options.progress) options.progress(res.evaluations, options.restarts + options.evaluations);
    const MatrixX W = stackedRegressor(reg, tr, res.times);
    const IdentifiableCombinations base = identifiableCombinations(W, reg.names());
    if (rank < 0) rank = base.rank();
    if (base.rank() < rank) return std::numeric_limits<double>::infinity();
    return scaledCondition(baseColumns(W, base.independent));
  };
  FourierTrajectory best = randomExcitation(model, options, rng);
  double fbest = condition(best);
  res.initial_condition = fbest;
  for (int k = 1; k < options.restarts; ++k) {
    FourierTrajectory tr = randomExcitation(model, options, rng);
    const double f = condition(tr);
    if (f < fbest) {
      fbest = f;
      best = tr;
    }
  }
  // Coordinate search: try +-h on each coefficient (relative to the
  // coefficients' RMS), keep improvements, halve h after a sweep without one.
  VectorX c = coefficients(best);
  double h = 0.5 * std::sqrt(c.squaredNorm() / static_cast<double>(c.size()));
  const double h_min = 1e-4 * h;
  int budget = options.evaluations;
  while (budget > 0 && h > h_min) {
    bool improved = false;
    for (Eigen::Index k = 0; k < c.size() && budget > 0; ++k) {
      for (double sign : {1.0, -1.0}) {
        FourierTrajectory tr = best;
        VectorX cn = coefficients(best);
        cn(k) += sign * h;
        setCoefficients(tr, cn);
        const double f = condition(tr);
        --budget;
        if (f < fbest) {
          fbest = f;
          best = tr;
          improved = true;
          break;
        }
        if (budget == 0) break;
      }
    }
    c = coefficients(best);
    if (!improved) h *= 0.5;
  }
  res.trajectory = best;
  res.condition = fbest;
  return res;
}

}  // namespace modyn
