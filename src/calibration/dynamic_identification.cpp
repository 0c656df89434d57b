// Dynamic identification: base parameters by two-pass weighted least squares,
// and the full parameter vector that reproduces them.
#include "modyn/calibration/dynamic_identification.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <random>

#include "calibration/consistent_fit.hpp"
#include "modyn/calibration/pseudo_inertia.hpp"
#include "modyn/errors.hpp"

namespace modyn {
namespace {

void checkSamples(const Model& m, const std::vector<TorqueSample>& samples) {
  for (size_t k = 0; k < samples.size(); ++k) {
    const TorqueSample& s = samples[k];
    const std::string where = "identifyDynamics: sample " + std::to_string(k) + ": ";
    if (s.q.size() != m.nq || s.v.size() != m.nv || s.a.size() != m.nv || s.tau.size() != m.nv)
      throw ArgumentError(where + "q, v, a, tau must have " + std::to_string(m.nq) + ", " +
                          std::to_string(m.nv) + ", " + std::to_string(m.nv) + ", " +
                          std::to_string(m.nv) + " entries (model '" + m.name + "')");
    if (!s.q.allFinite() || !s.v.allFinite() || !s.a.allFinite() || !s.tau.allFinite())
      throw ArgumentError(where + "a value is not finite");
  }
}

// Least squares of A x = b with columns scaled to unit norm; also the
// covariance factor (A^T A)^-1 when asked.
VectorX scaledLeastSquares(const MatrixX& A, const VectorX& b, MatrixX* inverse_normal) {
  VectorX d = A.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < d.size(); ++j) d(j) = d(j) > 0.0 ? 1.0 / d(j) : 1.0;
  const MatrixX As = A * d.asDiagonal();
  const Eigen::HouseholderQR<MatrixX> qr(As);
  const auto n = A.cols();
  const MatrixX R = qr.matrixQR().topRows(n).triangularView<Eigen::Upper>();
  const VectorX z = (qr.householderQ().transpose() * b).head(n);
  const VectorX xs = R.triangularView<Eigen::Upper>().solve(z);
  if (inverse_normal != nullptr) {
    const MatrixX Rinv = R.triangularView<Eigen::Upper>().solve(MatrixX::Identity(n, n));
    *inverse_normal = d.asDiagonal() * (Rinv * Rinv.transpose()) * d.asDiagonal();
  }
  return d.asDiagonal() * xs;
}

// Base parameters of the structure: the rank of the regressor at the data's
// configurations, moved a little at random (loops still close), with random
// velocities and accelerations: what rich data around these poses identifies.
int structuralRank(IdentificationRegressor& reg, const std::vector<TorqueSample>& samples,
                   double tolerance) {
  const Model& m = reg.model();
  const int count = std::max(20, 2 * reg.size() / std::max(1, m.nv) + 10);
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> g(0.0, 1.0);
  MatrixX W(static_cast<Eigen::Index>(count) * m.nv, reg.size()), rows;
  for (int k = 0; k < count; ++k) {
    const TorqueSample& s = samples[static_cast<size_t>(k) % samples.size()];
    VectorX q = s.q;
    const VectorX v = VectorX::NullaryExpr(m.nv, [&] { return g(rng); });
    const VectorX a = VectorX::NullaryExpr(m.nv, [&] { return g(rng); });
    if (m.nq == m.nv) q += 0.05 * VectorX::NullaryExpr(m.nq, [&] { return g(rng); });
    try {
      reg.compute(q, v, a, rows);
    } catch (const Error&) {  // a loop that does not close there
      reg.compute(s.q, v, a, rows);
    }
    W.middleRows(static_cast<Eigen::Index>(k) * m.nv, m.nv) = rows;
  }
  return identifiableCombinations(W, reg.names(), tolerance).rank();
}

double rms(const VectorX& r) {
  return r.size() == 0 ? 0.0 : std::sqrt(r.squaredNorm() / static_cast<double>(r.size()));
}

}  // namespace

std::string nonPhysicalBodies(const IdentificationRegressor& regressor, const VectorX& x) {
  const Model& m = regressor.model();
  std::string out;
  const auto add = [&](const std::string& name) { out += (out.empty() ? "" : ", ") + name; };
  for (int i = 1; i < m.nbodies; ++i) {
    const InertialParameters pi = x.segment<10>(10 * Eigen::Index{i - 1});
    if (pi.isZero(0.0)) continue;  // a massless frame
    if (!(pi(0) > 0.0) || !(pseudoInertiaMinEigenvalue(pi) > 0.0)) add(m.body_names[i]);
  }
  for (size_t k = 0; k < regressor.rods().size(); ++k)
    if (!(x(regressor.rodColumn() + static_cast<Eigen::Index>(k)) > 0.0))
      add(m.loops[static_cast<size_t>(regressor.rods()[k])].rod);
  return out;
}

DynamicIdentificationResult identifyDynamics(const Model& model,
                                             const std::vector<TorqueSample>& samples,
                                             const DynamicIdentificationOptions& options) {
  checkSamples(model, samples);
  IdentificationRegressor reg(model, options.layout);
  Data data(model);
  const Eigen::Index nv = model.nv, p = reg.size();
  const auto N = static_cast<Eigen::Index>(samples.size());
  const Eigen::Index M = N * nv;
  if (M == 0) throw ArgumentError("identifyDynamics: no samples");
  DynamicIdentificationResult res;
  res.names = reg.names();
  res.nominal = reg.nominal();
  res.equations = static_cast<int>(M);
  MatrixX W(M, p), rows;
  VectorX y(M);
  for (Eigen::Index s = 0; s < N; ++s) {
    const TorqueSample& t = samples[static_cast<size_t>(s)];
    reg.compute(t.q, t.v, t.a, rows);
    W.middleRows(s * nv, nv) = rows;
    // y = tau - tau_known, tau_known = rnea(nominal) - W x0.
    y.segment(s * nv, nv) = t.tau - rnea(model, data, t.q, t.v, t.a) + rows * res.nominal;
  }
  res.rms_tau_before = rms(y - W * res.nominal);
  res.base = identifiableCombinations(W, res.names, options.rank_tolerance);
  const Eigen::Index r = res.base.rank();
  res.structural_rank = structuralRank(reg, samples, options.rank_tolerance);
  const Eigen::Index rs = res.structural_rank;
  if (M <= rs)
    throw ArgumentError("identifyDynamics: " + std::to_string(M) + " equations (" +
                        std::to_string(N) + " samples x " + std::to_string(nv) + " joints) for " +
                        std::to_string(rs) + " base parameters; give more than " +
                        std::to_string(rs / nv) + " samples");
  if (r == 0) throw ArgumentError("identifyDynamics: the data identifies no parameter (no motion)");
  if (r < rs)
    res.warning = "the data identifies " + std::to_string(r) + " of the " + std::to_string(rs) +
                  " base parameters that other motions would identify; ";
  MatrixX Wb(M, r);
  for (Eigen::Index k = 0; k < r; ++k)
    Wb.col(k) = W.col(res.base.independent[static_cast<size_t>(k)]);

  // Pass 1: ordinary least squares; the residual's standard deviation per joint.
  VectorX beta = scaledLeastSquares(Wb, y, nullptr);
  const VectorX r1 = y - Wb * beta;
  const double dof = M > r ? static_cast<double>(M - r) / static_cast<double>(nv) : 1.0;
  res.joint_noise = VectorX::Zero(nv);
  const double floor = 1e-12 * (rms(y) + 1e-300);  // noise-free data: equal weights
  for (Eigen::Index j = 0; j < nv; ++j) {
    double ss = 0.0;
    for (Eigen::Index s = 0; s < N; ++s) ss += r1(s * nv + j) * r1(s * nv + j);
    res.joint_noise(j) = std::max(std::sqrt(ss / dof), floor);
  }
  // Pass 2: rows weighted by 1 / sigma_j.
  VectorX w = VectorX::Ones(M);
  if (options.weighted)
    for (Eigen::Index s = 0; s < N; ++s)
      for (Eigen::Index j = 0; j < nv; ++j) w(s * nv + j) = 1.0 / res.joint_noise(j);
  const MatrixX A = w.asDiagonal() * Wb;
  const VectorX b = w.asDiagonal() * y;
  MatrixX inverse_normal;
  beta = scaledLeastSquares(A, b, &inverse_normal);
  const double s2 = M > r ? (b - A * beta).squaredNorm() / static_cast<double>(M - r) : 0.0;
  res.base_values = beta;
  res.base_standard_deviations = (s2 * inverse_normal.diagonal()).cwiseMax(0.0).cwiseSqrt();
  res.rms_tau_least_squares = rms(y - Wb * beta);

  // Condition number of the column-scaled base regressor.
  VectorX d = Wb.colwise().norm().transpose().cwiseInverse();
  const Eigen::JacobiSVD<MatrixX> svd(Eigen::HouseholderQR<MatrixX>(Wb * d.asDiagonal())
                                          .matrixQR()
                                          .topRows(r)
                                          .triangularView<Eigen::Upper>());
  const VectorX& sv = svd.singularValues();
  res.condition_number =
      sv(r - 1) > 0.0 ? sv(0) / sv(r - 1) : std::numeric_limits<double>::infinity();
  if (res.condition_number > options.warn_condition)
    res.warning += "the base regressor is poorly conditioned (condition number " +
                   std::to_string(res.condition_number) +
                   "): the data excites some parameter combinations little; use more exciting "
                   "trajectories (excitation_trajectory.hpp)";

  // The full x: the minimum-norm change from the nominal reproducing beta.
  const MatrixX& K = res.base.K;
  const Eigen::CompleteOrthogonalDecomposition<MatrixX> cod(K);
  res.parameters = res.nominal + cod.solve(VectorX(beta - K * res.nominal));
  if (options.consistent) {
    ConsistentFitOptions fit;
    fit.regularization = options.regularization;
    fit.max_iterations = options.max_iterations;
    const ConsistentFit c = consistentFit(reg, W, y, w, fit);
    res.parameters = c.x;
    res.iterations = c.iterations;
    res.consistent = true;
  }
  res.rms_tau_after = rms(y - W * res.parameters);
  res.non_physical = nonPhysicalBodies(reg, res.parameters);
  return res;
}

Model identifiedModel(const Model& model, const DynamicIdentificationResult& result,
                      const IdentificationLayout& layout) {
  return IdentificationRegressor(model, layout).apply(result.parameters);
}

double torqueRms(const Model& model, const std::vector<TorqueSample>& samples) {
  Data data(model);
  double ss = 0.0;
  Eigen::Index n = 0;
  for (const TorqueSample& s : samples) {
    ss += (rnea(model, data, s.q, s.v, s.a) - s.tau).squaredNorm();
    n += s.tau.size();
  }
  return n == 0 ? 0.0 : std::sqrt(ss / static_cast<double>(n));
}

}  // namespace modyn
