#pragma once
// Rigid transform aTb: maps coordinates in frame b to frame a, x_a = R x_b + p.
#include "modyn/math/types.hpp"

namespace modyn {

struct Transform {
  Matrix3 R = Matrix3::Identity();  // orientation of b in a
  Vector3 p = Vector3::Zero();      // origin of b in a

  Transform() = default;
  Transform(const Matrix3& rotation, const Vector3& translation) : R(rotation), p(translation) {}

  static Transform Identity() { return Transform(); }
  static Transform Translation(const Vector3& t) { return Transform(Matrix3::Identity(), t); }
  static Transform Rotation(const Matrix3& r) { return Transform(r, Vector3::Zero()); }
  // URDF convention: R = Rz(yaw) * Ry(pitch) * Rx(roll).
  static Transform FromXyzRpy(const Vector3& xyz, const Vector3& rpy);
  static Transform FromMatrix(const Matrix4& m) {
    return Transform(m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>());
  }

  Transform operator*(const Transform& b) const { return Transform(R * b.R, R * b.p + p); }
  Transform inverse() const { return Transform(R.transpose(), -(R.transpose() * p)); }
  // this^-1 * b, without forming the inverse.
  Transform inverseTimes(const Transform& b) const {
    return Transform(R.transpose() * b.R, R.transpose() * (b.p - p));
  }
  Vector3 act(const Vector3& x) const { return R * x + p; }
  Vector3 actInv(const Vector3& x) const { return R.transpose() * (x - p); }

  Matrix4 matrix() const {
    Matrix4 m = Matrix4::Identity();
    m.topLeftCorner<3, 3>() = R;
    m.topRightCorner<3, 1>() = p;
    return m;
  }
  bool isApprox(const Transform& o, double prec = 1e-12) const {
    return (R - o.R).cwiseAbs().maxCoeff() <= prec && (p - o.p).cwiseAbs().maxCoeff() <= prec;
  }
};

// Roll, pitch, yaw (URDF order) of a rotation matrix; pitch in [-pi/2, pi/2].
Vector3 rpyFromRotation(const Matrix3& R);

}  // namespace modyn
