#pragma once
// Spatial inertia of a rigid body: mass, centre of mass and rotational inertia.
#include <string>

#include "modyn/math/spatial.hpp"

namespace modyn {

struct Inertia {
  double mass = 0.0;
  Vector3 com = Vector3::Zero();      // centre of mass in the body frame
  Matrix3 I_com = Matrix3::Zero();    // rotational inertia about the com, body axes

  Inertia() = default;
  Inertia(double m, const Vector3& c, const Matrix3& Ic) : mass(m), com(c), I_com(Ic) {}
  static Inertia Zero() { return Inertia(); }
  // Inertia tensor from its six independent entries.
  static Matrix3 Tensor(double ixx, double ixy, double ixz, double iyy, double iyz, double izz) {
    Matrix3 I;
    I << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
    return I;
  }

  // Rotational inertia about the frame origin (parallel axis theorem).
  Matrix3 I_origin() const {
    return I_com + mass * (com.squaredNorm() * Matrix3::Identity() - com * com.transpose());
  }
  // Momentum of the body moving with twist m (both at the frame origin).
  Force operator*(const Motion& m) const {
    const Vector3 f = mass * (m.v - com.cross(m.w));
    return Force(f, I_com * m.w + com.cross(f));
  }
  // The same inertia expressed in frame a, given aTb (this is in b).
  Inertia transformed(const Transform& aTb) const {
    return Inertia(mass, aTb.act(com), aTb.R * I_com * aTb.R.transpose());
  }
  // Rigidly combine two inertias given in the same frame.
  Inertia operator+(const Inertia& o) const;
  Matrix6 matrix() const;
  // The 10 standard parameters: m, m*c (3), I about origin (xx xy xz yy yz zz).
  Eigen::Matrix<double, 10, 1> parameters() const;
  static Inertia FromParameters(const Eigen::Matrix<double, 10, 1>& pi);
};

// Physical validity of inertial data: "" if valid, else what is wrong.
// Checks a non-negative, finite mass; a symmetric, positive semi-definite tensor
// (definite when the mass is positive); the triangle inequality of principal moments.
std::string checkInertia(double mass, const Matrix3& I_com, double tolerance = 1e-12);

}  // namespace modyn
