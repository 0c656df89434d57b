#pragma once
// Fixed-size Eigen aliases used throughout modyn.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace modyn {

using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix3 = Eigen::Matrix3d;
using Matrix4 = Eigen::Matrix4d;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using VectorX = Eigen::VectorXd;
using MatrixX = Eigen::MatrixXd;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
// Read-only vector arguments of the algorithms (any contiguous double vector).
using ConstVectorRef = const Eigen::Ref<const VectorX>&;

// Skew-symmetric matrix [v]x such that skew(v) * w == v.cross(w).
inline Matrix3 skew(const Vector3& v) {
  Matrix3 s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

}  // namespace modyn
