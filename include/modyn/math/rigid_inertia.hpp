#pragma once
// Rigid-body spatial inertia about the frame origin, (m, h = m c, I_o): the form
// in which composite inertias add and transform cheaply (CRBA, regressors).
#include "modyn/math/inertia.hpp"

namespace modyn {

struct RigidInertia {
  double m = 0.0;
  Vector3 h = Vector3::Zero();       // first moment of mass, m * com
  Matrix3 I = Matrix3::Zero();       // rotational inertia about the frame origin

  RigidInertia() = default;
  RigidInertia(double mass, const Vector3& first_moment, const Matrix3& I_origin)
      : m(mass), h(first_moment), I(I_origin) {}
  explicit RigidInertia(const Inertia& in) : m(in.mass), h(in.mass * in.com), I(in.I_origin()) {}

  RigidInertia& operator+=(const RigidInertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
    return *this;
  }
  // Momentum [m v - h x w; I w + h x v] of a body moving with twist t.
  Force operator*(const Motion& t) const { return Force(m * t.v - h.cross(t.w), I * t.w + h.cross(t.v)); }

  // The same inertia in frame a, given aTb (this one is in b):
  // h' = R h + m p,  I' = R I R^T - m [p]^2 - [p][Rh] - [Rh][p].
  RigidInertia transformed(const Transform& aTb) const {
    const Vector3 Rh = aTb.R * h;
    const Matrix3 P = skew(aTb.p), H = skew(Rh);
    return RigidInertia(m, Rh + m * aTb.p, aTb.R * I * aTb.R.transpose() - m * P * P - P * H - H * P);
  }
  Matrix6 matrix() const {
    Matrix6 M;
    M.topLeftCorner<3, 3>() = m * Matrix3::Identity();
    M.topRightCorner<3, 3>() = -skew(h);
    M.bottomLeftCorner<3, 3>() = skew(h);
    M.bottomRightCorner<3, 3>() = I;
    return M;
  }
};

}  // namespace modyn
