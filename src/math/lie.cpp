#include "modyn/math/lie.hpp"

#include <cmath>

namespace modyn {

namespace {
// Coefficients of Rodrigues-type formulas, with Taylor series below a small angle.
struct RodriguesCoefficients {
  double a;  // sin(t)/t
  double b;  // (1 - cos t)/t^2
  double c;  // (t - sin t)/t^3
};
RodriguesCoefficients rodrigues(double t2) {
  if (t2 < 1e-8) {
    return {1.0 - t2 / 6.0, 0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0};
  }
  const double t = std::sqrt(t2);
  const double s = std::sin(t), co = std::cos(t);
  return {s / t, (1.0 - co) / t2, (t - s) / (t2 * t)};
}
}  // namespace

Matrix3 expSO3(const Vector3& w) {
  const auto k = rodrigues(w.squaredNorm());
  const Matrix3 W = skew(w);
  return Matrix3::Identity() + k.a * W + k.b * W * W;
}

Vector3 logSO3(const Matrix3& R) {
  // Through the unit quaternion (Shepperd's method in Eigen), which stays
  // well conditioned at every angle, including 0 and pi.
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  const Vector3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-10) return 2.0 * v / q.w();  // theta ~ 2 s, first order is exact to 1e-20
  const double theta = 2.0 * std::atan2(s, q.w());
  return v * (theta / s);
}

Matrix3 leftJacobianSO3(const Vector3& w) {
  const auto k = rodrigues(w.squaredNorm());
  const Matrix3 W = skew(w);
  return Matrix3::Identity() + k.b * W + k.c * W * W;
}

Transform expSE3(const Motion& twist) {
  return Transform(expSO3(twist.w), leftJacobianSO3(twist.w) * twist.v);
}

Motion logSE3(const Transform& T) {
  const Vector3 w = logSO3(T.R);
  const double t2 = w.squaredNorm();
  // Inverse of the left Jacobian: I - W/2 + d W^2, d = (1 - t sin t / (2 (1 - cos t))) / t^2.
  double d;
  if (t2 < 1e-6) {
    d = 1.0 / 12.0 + t2 / 720.0;
  } else {
    const double t = std::sqrt(t2);
    d = (1.0 - t * std::sin(t) / (2.0 * (1.0 - std::cos(t)))) / t2;
  }
  const Matrix3 W = skew(w);
  const Matrix3 Jinv = Matrix3::Identity() - 0.5 * W + d * W * W;
  return Motion(Jinv * T.p, w);
}

}  // namespace modyn
