// Gauss-Newton / Levenberg-Marquardt over log-Cholesky body parameters. The
// weighted regressor is reduced once by a QR (A = Q R, z = Q^T b), so each
// iteration works on the p x p triangle: |A x - b|^2 = |R x - z|^2 + const.
#include "calibration/consistent_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>

#include "modyn/calibration/pseudo_inertia.hpp"

namespace modyn {
namespace {

// theta's layout: 10 per parametrised body, 1 per rod (log mass), then the
// friction block as it is.
struct Parametrisation {
  const IdentificationRegressor& reg;
  std::vector<int> bodies;  // parametrised bodies (their columns move something)
  Eigen::Index nfriction = 0;

  Eigen::Index size() const {
    return 10 * static_cast<Eigen::Index>(bodies.size()) +
           static_cast<Eigen::Index>(reg.rods().size()) + nfriction;
  }
  // x (starting from base, the nominal) and dx/dtheta.
  void evaluate(const VectorX& theta, const VectorX& base, VectorX& x, MatrixX& J) const {
    x = base;
    J.setZero(base.size(), size());
    Eigen::Index t = 0;
    for (int i : bodies) {
      const Eigen::Index c = 10 * Eigen::Index{i - 1};
      const LogCholesky th = theta.segment<10>(t);
      x.segment<10>(c) = logCholeskyParameters(th);
      J.block<10, 10>(c, t) = logCholeskyJacobian(th);
      t += 10;
    }
    for (size_t k = 0; k < reg.rods().size(); ++k, ++t) {
      const Eigen::Index c = reg.rodColumn() + static_cast<Eigen::Index>(k);
      x(c) = std::exp(theta(t));
      J(c, t) = x(c);
    }
    for (Eigen::Index k = 0; k < nfriction; ++k, ++t) {
      x(reg.frictionColumn() + k) = theta(t);
      J(reg.frictionColumn() + k, t) = 1.0;
    }
  }
};

}  // namespace

ConsistentFit consistentFit(const IdentificationRegressor& reg, const MatrixX& W, const VectorX& y,
                            const VectorX& w, const ConsistentFitOptions& options) {
  const Eigen::Index p = W.cols();
  Parametrisation par{reg, {}, p - reg.frictionColumn()};
  for (int i = 1; i < reg.model().nbodies; ++i)
    if (W.middleCols<10>(10 * Eigen::Index{i - 1}).cwiseAbs().maxCoeff() > 0.0)
      par.bodies.push_back(i);
  const VectorX x0 = reg.nominal();
  VectorX theta0(par.size());
  Eigen::Index t = 0;
  for (int i : par.bodies) {
    InertialParameters pi = x0.segment<10>(10 * Eigen::Index{i - 1});
    // A massless or non-physical nominal body starts from a small physical
    // one: its pseudo-inertia plus a multiple of the identity.
    Matrix4 J = pseudoInertia(pi);
    const double eps = 1e-6 * std::max(J.trace(), 1e-3);
    if (!(pseudoInertiaMinEigenvalue(pi) > 1e-9 * std::max(J.trace(), 1e-3)))
      pi = fromPseudoInertia(J + eps * Matrix4::Identity());
    theta0.segment<10>(t) = logCholeskyFromParameters(pi);
    t += 10;
  }
  for (size_t k = 0; k < reg.rods().size(); ++k, ++t)
    theta0(t) = std::log(x0(reg.rodColumn() + static_cast<Eigen::Index>(k)));
  theta0.tail(par.nfriction) = x0.tail(par.nfriction);

  const MatrixX A = w.asDiagonal() * W;
  const VectorX b = w.asDiagonal() * y;
  const Eigen::HouseholderQR<MatrixX> qr(A);
  const Eigen::Index m = std::min(A.rows(), p);
  const MatrixX R = qr.matrixQR().topRows(m).triangularView<Eigen::Upper>();
  const VectorX z = (qr.householderQ().transpose() * b).head(m);

  VectorX x;
  MatrixX Jx;
  par.evaluate(theta0, x0, x, Jx);
  MatrixX JR = R * Jx;
  const double lambda =
      options.regularization * JR.colwise().squaredNorm().sum() / static_cast<double>(par.size());
  const auto cost = [&](const VectorX& th, const VectorX& xx) {
    return (R * xx - z).squaredNorm() + lambda * (th - theta0).squaredNorm();
  };
  VectorX theta = theta0;
  double f = cost(theta, x);
  double mu = 1e-3;
  ConsistentFit out;
  for (int it = 0; it < options.max_iterations; ++it) {
    out.iterations = it + 1;
    JR = R * Jx;
    MatrixX H = JR.transpose() * JR;
    H.diagonal().array() += lambda;
    const VectorX g = JR.transpose() * (R * x - z) + lambda * (theta - theta0);
    const double mean_diagonal = H.diagonal().mean();
    bool accepted = false;
    while (mu < 1e12) {
      MatrixX Hd = H;
      // Marquardt's scaling plus a floor at the mean: directions the data
      // cannot see (curvature only from the small regulariser) are damped
      // like the others, so that steps do not run far along them.
      Hd.diagonal().array() += mu * (H.diagonal().array() + mean_diagonal);
      const VectorX step = -Hd.ldlt().solve(g);
      const VectorX tn = theta + step;
      VectorX xn;
      MatrixX Jn;
      par.evaluate(tn, x0, xn, Jn);
      const double fn = cost(tn, xn);
      if (std::isfinite(fn) && fn < f) {
        const double decrease = f - fn;
        theta = tn;
        x = xn;
        Jx = Jn;
        f = fn;
        mu = std::max(mu / 3.0, 1e-12);
        accepted = true;
        if (decrease < 1e-14 * f) it = options.max_iterations;  // converged
        break;
      }
      mu *= 4.0;
    }
    if (!accepted) break;
  }
  out.x = x;
  return out;
}

}  // namespace modyn
