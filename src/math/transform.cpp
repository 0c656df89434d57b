#include "modyn/math/transform.hpp"

#include <algorithm>
#include <cmath>

namespace modyn {

Transform Transform::FromXyzRpy(const Vector3& xyz, const Vector3& rpy) {
  const Matrix3 R = (Eigen::AngleAxisd(rpy.z(), Vector3::UnitZ()) *
                     Eigen::AngleAxisd(rpy.y(), Vector3::UnitY()) *
                     Eigen::AngleAxisd(rpy.x(), Vector3::UnitX()))
                        .toRotationMatrix();
  return Transform(R, xyz);
}

Vector3 rpyFromRotation(const Matrix3& R) {
  // R = Rz(y) Ry(p) Rx(r). Yaw first; roll and pitch then come from Rz(y)^T R,
  // which stays accurate at and near the gimbal lock (|pitch| = pi/2).
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  const double pitch = std::atan2(-R(2, 0), cy * R(0, 0) + sy * R(1, 0));
  const double roll = std::atan2(sy * R(0, 2) - cy * R(1, 2), cy * R(1, 1) - sy * R(0, 1));
  return Vector3(roll, pitch, yaw);
}

}  // namespace modyn
