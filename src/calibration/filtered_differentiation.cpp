// Savitzky-Golay differentiation of uniformly sampled positions.
#include "modyn/calibration/filtered_differentiation.hpp"

#include <Eigen/QR>
#include <cmath>

#include "modyn/errors.hpp"

namespace modyn {

VectorX savitzkyGolayWeights(int half_window, int order, int derivative, int at) {
  const int n = 2 * half_window + 1;
  if (half_window < 1 || order < 0 || order >= n || derivative < 0 || derivative > order ||
      at < 0 || at >= n)
    throw ArgumentError("savitzkyGolayWeights: need half_window >= 1, 0 <= derivative <= order < " +
                        std::to_string(n) + " (the window) and 0 <= at < the window");
  // Fit in x = (i - half_window) / half_window (well scaled), so the weights
  // of d^k/dt^k carry 1 / half_window^k.
  MatrixX V(n, order + 1);
  for (int i = 0; i < n; ++i) {
    const double x = static_cast<double>(i - half_window) / half_window;
    double p = 1.0;
    for (int k = 0; k <= order; ++k, p *= x) V(i, k) = p;
  }
  // d^derivative / dx^derivative of x^k at x0.
  const double x0 = static_cast<double>(at - half_window) / half_window;
  VectorX e = VectorX::Zero(order + 1);
  for (int k = derivative; k <= order; ++k) {
    double f = 1.0;
    for (int j = 0; j < derivative; ++j) f *= k - j;
    e(k) = f * std::pow(x0, k - derivative);
  }
  // Polynomial coefficients c = V^+ y, so the value is e^T V^+ y: weights (V^+)^T e.
  const Eigen::HouseholderQR<MatrixX> qr(V);
  const MatrixX R = qr.matrixQR().topRows(order + 1).triangularView<Eigen::Upper>();
  const VectorX z = R.transpose().triangularView<Eigen::Lower>().solve(e);
  VectorX w = VectorX::Zero(n);
  w.head(order + 1) = z;
  w = qr.householderQ() * w;
  return w / std::pow(static_cast<double>(half_window), derivative);
}

void differentiatePositions(const std::vector<double>& t, const MatrixX& q,
                            const SavitzkyGolayOptions& options, MatrixX& v, MatrixX& a) {
  const auto N = static_cast<Eigen::Index>(t.size());
  const int h = options.half_window;
  if (options.order < 2)
    throw ArgumentError("differentiatePositions: order must be >= 2 for accelerations");
  if (q.rows() != N)
    throw ArgumentError("differentiatePositions: " + std::to_string(q.rows()) +
                        " position rows for " + std::to_string(N) + " times");
  if (N < 2 * h + 1)
    throw ArgumentError("differentiatePositions: " + std::to_string(N) +
                        " samples; the window needs at least " + std::to_string(2 * h + 1) +
                        " (2 half_window + 1)");
  const double dt = (t.back() - t.front()) / static_cast<double>(N - 1);
  if (!(dt > 0.0)) throw ArgumentError("differentiatePositions: the times must increase");
  for (Eigen::Index k = 1; k < N; ++k) {
    const double step = t[static_cast<size_t>(k)] - t[static_cast<size_t>(k - 1)];
    if (!(std::abs(step - dt) <= 1e-6 * dt))
      throw ArgumentError("differentiatePositions: the sample step must be uniform; row " +
                          std::to_string(k) + " steps " + std::to_string(step) +
                          " s, the mean is " + std::to_string(dt) + " s");
  }
  // Weights per window position (centre for the interior, shifted at the ends).
  std::vector<VectorX> wv, wa;
  for (int at = 0; at <= 2 * h; ++at) {
    wv.emplace_back(savitzkyGolayWeights(h, options.order, 1, at) / dt);
    wa.emplace_back(savitzkyGolayWeights(h, options.order, 2, at) / (dt * dt));
  }
  v.resize(N, q.cols());
  a.resize(N, q.cols());
  for (Eigen::Index k = 0; k < N; ++k) {
    Eigen::Index start = k - h;
    int at = h;
    if (start < 0) {
      at = static_cast<int>(k);
      start = 0;
    } else if (k + h >= N) {
      start = N - 1 - 2 * Eigen::Index{h};
      at = static_cast<int>(k - start);
    }
    const auto window = q.middleRows(start, 2 * h + 1);
    v.row(k) = wv[static_cast<size_t>(at)].transpose() * window;
    a.row(k) = wa[static_cast<size_t>(at)].transpose() * window;
  }
}

std::vector<TorqueSample> samplesFromPositions(const std::vector<double>& t, const MatrixX& q,
                                               const MatrixX& tau,
                                               const SavitzkyGolayOptions& options) {
  if (tau.rows() != q.rows())
    throw ArgumentError("samplesFromPositions: " + std::to_string(tau.rows()) +
                        " torque rows for " + std::to_string(q.rows()) + " position rows");
  MatrixX v, a;
  differentiatePositions(t, q, options, v, a);
  std::vector<TorqueSample> out(t.size());
  for (size_t k = 0; k < t.size(); ++k) {
    const auto r = static_cast<Eigen::Index>(k);
    out[k] = {q.row(r).transpose(), v.row(r).transpose(), a.row(r).transpose(),
              tau.row(r).transpose()};
  }
  return out;
}

}  // namespace modyn
