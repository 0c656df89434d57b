#pragma once
// Spatial motion and force vectors, [linear; angular], and their algebra.
#include "modyn/math/transform.hpp"

namespace modyn {

struct Motion {
  Vector3 v = Vector3::Zero();  // linear velocity of the point at the frame origin
  Vector3 w = Vector3::Zero();  // angular velocity

  Motion() = default;
  Motion(const Vector3& lin, const Vector3& ang) : v(lin), w(ang) {}
  static Motion Zero() { return Motion(); }
  static Motion FromVector(const Vector6& x) { return Motion(x.head<3>(), x.tail<3>()); }
  Vector6 vector() const {
    Vector6 x;
    x << v, w;
    return x;
  }
  Motion operator+(const Motion& o) const { return Motion(v + o.v, w + o.w); }
  Motion operator-(const Motion& o) const { return Motion(v - o.v, w - o.w); }
  Motion operator*(double s) const { return Motion(v * s, w * s); }
  Motion& operator+=(const Motion& o) {
    v += o.v;
    w += o.w;
    return *this;
  }
  // Motion cross product (this x m), the derivative of m moving with this.
  Motion cross(const Motion& m) const { return Motion(w.cross(m.v) + v.cross(m.w), w.cross(m.w)); }
};

struct Force {
  Vector3 f = Vector3::Zero();  // force
  Vector3 n = Vector3::Zero();  // moment about the frame origin

  Force() = default;
  Force(const Vector3& force, const Vector3& moment) : f(force), n(moment) {}
  static Force Zero() { return Force(); }
  static Force FromVector(const Vector6& x) { return Force(x.head<3>(), x.tail<3>()); }
  Vector6 vector() const {
    Vector6 x;
    x << f, n;
    return x;
  }
  Force operator+(const Force& o) const { return Force(f + o.f, n + o.n); }
  Force operator-(const Force& o) const { return Force(f - o.f, n - o.n); }
  Force& operator+=(const Force& o) {
    f += o.f;
    n += o.n;
    return *this;
  }
  Force& operator-=(const Force& o) {
    f -= o.f;
    n -= o.n;
    return *this;
  }
};

// Dual cross product m x* f: rate of change of force f carried by motion m.
inline Force crossForce(const Motion& m, const Force& f) {
  return Force(m.w.cross(f.f), m.w.cross(f.n) + m.v.cross(f.f));
}
inline double dot(const Motion& m, const Force& f) { return m.v.dot(f.f) + m.w.dot(f.n); }

// aXb: motion given in b expressed in a.
inline Motion act(const Transform& aTb, const Motion& m) {
  const Vector3 w = aTb.R * m.w;
  return Motion(aTb.R * m.v + aTb.p.cross(w), w);
}
// Inverse of act: motion given in a expressed in b.
inline Motion actInv(const Transform& aTb, const Motion& m) {
  return Motion(aTb.R.transpose() * (m.v - aTb.p.cross(m.w)), aTb.R.transpose() * m.w);
}
inline Force act(const Transform& aTb, const Force& x) {
  const Vector3 f = aTb.R * x.f;
  return Force(f, aTb.R * x.n + aTb.p.cross(f));
}
inline Force actInv(const Transform& aTb, const Force& x) {
  return Force(aTb.R.transpose() * x.f, aTb.R.transpose() * (x.n - aTb.p.cross(x.f)));
}

// 6x6 adjoint of aTb acting on [linear; angular] motion vectors.
inline Matrix6 adjoint(const Transform& aTb) {
  Matrix6 X = Matrix6::Zero();
  X.topLeftCorner<3, 3>() = aTb.R;
  X.topRightCorner<3, 3>() = skew(aTb.p) * aTb.R;
  X.bottomRightCorner<3, 3>() = aTb.R;
  return X;
}
// 6x6 matrix of m x (.) on motion vectors.
inline Matrix6 crossMatrix(const Motion& m) {
  Matrix6 X = Matrix6::Zero();
  X.topLeftCorner<3, 3>() = skew(m.w);
  X.topRightCorner<3, 3>() = skew(m.v);
  X.bottomRightCorner<3, 3>() = skew(m.w);
  return X;
}

}  // namespace modyn
