#include "modyn/math/inertia.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

namespace modyn {

Inertia Inertia::operator+(const Inertia& o) const {
  const double m = mass + o.mass;
  if (m <= 0.0) return Inertia(0.0, Vector3::Zero(), I_com + o.I_com);
  const Vector3 c = (mass * com + o.mass * o.com) / m;
  auto shift = [](double mi, const Vector3& d) {
    return mi * (d.squaredNorm() * Matrix3::Identity() - d * d.transpose());
  };
  return Inertia(m, c, I_com + shift(mass, com - c) + o.I_com + shift(o.mass, o.com - c));
}

Matrix6 Inertia::matrix() const {
  Matrix6 M;
  const Matrix3 C = skew(com);
  M.topLeftCorner<3, 3>() = mass * Matrix3::Identity();
  M.topRightCorner<3, 3>() = -mass * C;
  M.bottomLeftCorner<3, 3>() = mass * C;
  M.bottomRightCorner<3, 3>() = I_origin();
  return M;
}

Eigen::Matrix<double, 10, 1> Inertia::parameters() const {
  const Matrix3 I = I_origin();
  Eigen::Matrix<double, 10, 1> pi;
  pi << mass, mass * com, I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
  return pi;
}

Inertia Inertia::FromParameters(const Eigen::Matrix<double, 10, 1>& pi) {
  const double m = pi(0);
  const Vector3 c = m > 0.0 ? Vector3(pi.segment<3>(1) / m) : Vector3::Zero();
  const Matrix3 I = Tensor(pi(4), pi(5), pi(6), pi(7), pi(8), pi(9));
  return Inertia(m, c, I - m * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose()));
}

std::string checkInertia(double mass, const Matrix3& I, double tol) {
  std::ostringstream os;
  if (!std::isfinite(mass)) return "mass is not a finite number";
  if (mass < 0.0) {
    os << "mass " << mass << " kg is negative (must be >= 0)";
    return os.str();
  }
  if (!I.allFinite()) return "inertia tensor has non-finite entries";
  const double scale = std::max(1.0, I.cwiseAbs().maxCoeff());
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > tol * scale)
    return "inertia tensor is not symmetric";
  const Eigen::SelfAdjointEigenSolver<Matrix3> es(I, Eigen::EigenvaluesOnly);
  const Vector3& e = es.eigenvalues();  // ascending
  if (mass > 0.0 && e(0) <= 0.0 && I.cwiseAbs().maxCoeff() > 0.0) {
    os << "inertia tensor is not positive definite (principal moments " << e(0) << ", " << e(1)
       << ", " << e(2) << ")";
    return os.str();
  }
  if (e(0) < -tol * scale) {
    os << "inertia tensor has a negative principal moment " << e(0);
    return os.str();
  }
  // Triangle inequality: each principal moment at most the sum of the other two.
  if (e(2) > e(0) + e(1) + tol * scale) {
    os << "principal moments " << e(0) << ", " << e(1) << ", " << e(2)
       << " break the triangle inequality (" << e(2) << " > " << e(0) << " + " << e(1) << ")";
    return os.str();
  }
  return "";
}

}  // namespace modyn
