#pragma once
// The planar 3-RRR of models/three_rrr.yaml in closed form, for the tests
// (test_three_rrr.cpp, test_pose_workspace.cpp): what the file states, and
// its inverse kinematics, sharing no code with modyn.
#include <cmath>

#include "modyn/math/types.hpp"

namespace modyn::test {

// The geometry models/three_rrr.yaml states; a platform pose is (x, y, phi).
struct ThreeRrrGeometry {
  double Rb = 0.30, L1 = 0.20, L2 = 0.20, rp = 0.15;
  static Eigen::Vector2d direction(double a) { return {std::cos(a), std::sin(a)}; }
  // Leg k (0, 1, 2): pivot and platform joint at 90 + 120 k degrees.
  static double legAngle(int k) { return M_PI / 2 + 2.0 * M_PI * k / 3.0; }
  // The crank at 0 (home: the platform centred, not turned) points at the
  // elbow of the home triangle, beta counterclockwise from pivot -> centre.
  double crankZero(int k) const {
    const double d = Rb - rp, a = (L1 * L1 - L2 * L2 + d * d) / (2.0 * d);
    return legAngle(k) + M_PI + std::atan2(std::sqrt(L1 * L1 - a * a), a);
  }
  Eigen::Vector2d pivot(int k) const { return Rb * direction(legAngle(k)); }
  Eigen::Vector2d elbow(int k, double theta) const {
    return pivot(k) + L1 * direction(crankZero(k) + theta);
  }
  Eigen::Vector2d platformJoint(int k, const Vector3& pose) const {
    return pose.head<2>() + rp * direction(legAngle(k) + pose.z());
  }
  // Crank k's angle for the platform at `pose`: the elbow at L1 from the pivot
  // and L2 from the platform joint, on the left of pivot -> joint (the
  // model's branch); false when the leg cannot reach.
  bool inverse(int k, const Vector3& pose, double& theta) const {
    const Eigen::Vector2d A = pivot(k), C = platformJoint(k, pose);
    const double d = (C - A).norm();
    if (d >= L1 + L2 || d <= std::abs(L1 - L2)) return false;
    const Eigen::Vector2d e = (C - A) / d, left(-e.y(), e.x());
    const double a = (L1 * L1 - L2 * L2 + d * d) / (2.0 * d);
    const Eigen::Vector2d B = A + a * e + std::sqrt(L1 * L1 - a * a) * left;
    theta = std::remainder(std::atan2(B.y() - A.y(), B.x() - A.x()) - crankZero(k), 2.0 * M_PI);
    return true;
  }
  // The determinant of the rods' constraint rows over the platform's (x, y,
  // phi) rates at `pose` with cranks `theta`: rod k's unit vector u from its
  // elbow to its platform joint C, row [u, u . (z x (C - centre))]. It is zero
  // where the platform moves with the cranks locked (type II).
  double platformDeterminant(const Vector3& pose, const Vector3& theta) const {
    Eigen::Matrix3d K;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d C = platformJoint(k, pose), u = (C - elbow(k, theta(k))) / L2;
      const Eigen::Vector2d r = C - pose.head<2>();
      K.row(k) << u.x(), u.y(), u.x() * -r.y() + u.y() * r.x();
    }
    return K.determinant();
  }
  bool inverse(const Vector3& pose, Vector3& theta) const {
    for (int k = 0; k < 3; ++k)
      if (!inverse(k, pose, theta(k))) return false;
    return true;
  }
};

}  // namespace modyn::test
