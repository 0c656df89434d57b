#pragma once
// 3-vectors, rotations, transforms, twists, wrenches and rigid-body inertias
// over the symbolic scalar (expression.hpp), with the conventions of
// modyn/math/spatial.hpp: motions and forces are [linear; angular], a
// Transform aTb holds R (b's axes in a) and p (b's origin in a). Small and
// explicit rather than Eigen over Sym: the generator's arithmetic should be
// what these lines say, so that the folding rules see every zero.
#include <array>

#include "codegen/expression.hpp"
#include "modyn/math/transform.hpp"

namespace modyn::codegen {

// Entry (r, c) of a row-major matrix with `cols` columns, in size_t arithmetic.
inline std::size_t flatIndex(int r, int cols, int c) {
  return static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c);
}

struct SVec3 {
  std::array<Sym, 3> x{};
  Sym& operator[](int i) { return x[static_cast<std::size_t>(i)]; }
  const Sym& operator[](int i) const { return x[static_cast<std::size_t>(i)]; }
  static SVec3 from(const Vector3& c) {
    SVec3 s;
    for (int i = 0; i < 3; ++i) s[i] = Sym(c[i]);
    return s;
  }
};

inline SVec3 operator+(const SVec3& a, const SVec3& b) {
  SVec3 r;
  for (int i = 0; i < 3; ++i) r[i] = a[i] + b[i];
  return r;
}
inline SVec3 operator-(const SVec3& a, const SVec3& b) {
  SVec3 r;
  for (int i = 0; i < 3; ++i) r[i] = a[i] - b[i];
  return r;
}
inline SVec3 operator-(const SVec3& a) {
  SVec3 r;
  for (int i = 0; i < 3; ++i) r[i] = -a[i];
  return r;
}
inline SVec3 operator*(const Sym& s, const SVec3& a) {
  SVec3 r;
  for (int i = 0; i < 3; ++i) r[i] = s * a[i];
  return r;
}
inline SVec3 cross(const SVec3& a, const SVec3& b) {
  SVec3 r;
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
  return r;
}
inline Sym dot(const SVec3& a, const SVec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Row-major 3x3.
struct SMat3 {
  std::array<Sym, 9> m{};
  Sym& operator()(int r, int c) { return m[flatIndex(r, 3, c)]; }
  const Sym& operator()(int r, int c) const { return m[flatIndex(r, 3, c)]; }
  static SMat3 from(const Matrix3& c) {
    SMat3 s;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) s(r, k) = Sym(c(r, k));
    return s;
  }
  static SMat3 identity() { return from(Matrix3::Identity()); }
};

inline SMat3 operator*(const SMat3& a, const SMat3& b) {
  SMat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = a(i, 0) * b(0, j) + a(i, 1) * b(1, j) + a(i, 2) * b(2, j);
  return r;
}
inline SVec3 operator*(const SMat3& a, const SVec3& v) {
  SVec3 r;
  for (int i = 0; i < 3; ++i) r[i] = a(i, 0) * v[0] + a(i, 1) * v[1] + a(i, 2) * v[2];
  return r;
}
// a^T v
inline SVec3 transposeTimes(const SMat3& a, const SVec3& v) {
  SVec3 r;
  for (int i = 0; i < 3; ++i) r[i] = a(0, i) * v[0] + a(1, i) * v[1] + a(2, i) * v[2];
  return r;
}
inline SMat3 operator+(const SMat3& a, const SMat3& b) {
  SMat3 r;
  for (std::size_t k = 0; k < 9; ++k) r.m[k] = a.m[k] + b.m[k];
  return r;
}

struct STransform {
  SMat3 R = SMat3::identity();
  SVec3 p;
  static STransform from(const Transform& t) { return {SMat3::from(t.R), SVec3::from(t.p)}; }
};

inline STransform operator*(const STransform& a, const STransform& b) {
  return {a.R * b.R, a.p + a.R * b.p};
}

struct SMotion {
  SVec3 v, w;
};
struct SForce {
  SVec3 f, n;
};

inline SMotion operator+(const SMotion& a, const SMotion& b) {
  return {a.v + b.v, a.w + b.w};
}
inline SForce operator+(const SForce& a, const SForce& b) {
  return {a.f + b.f, a.n + b.n};
}
inline SForce operator-(const SForce& a, const SForce& b) {
  return {a.f - b.f, a.n - b.n};
}
// a x b (motion cross product)
inline SMotion cross(const SMotion& a, const SMotion& b) {
  return {cross(a.w, b.v) + cross(a.v, b.w), cross(a.w, b.w)};
}
// a x* f (force cross product)
inline SForce crossForce(const SMotion& a, const SForce& f) {
  return {cross(a.w, f.f), cross(a.w, f.n) + cross(a.v, f.f)};
}
inline Sym dot(const SMotion& m, const SForce& f) {
  return dot(m.v, f.f) + dot(m.w, f.n);
}

// Motion given in a, in b's axes at b's origin (aTb given).
inline SMotion actInv(const STransform& X, const SMotion& m) {
  return {transposeTimes(X.R, m.v - cross(X.p, m.w)), transposeTimes(X.R, m.w)};
}
inline SMotion act(const STransform& X, const SMotion& m) {
  const SVec3 w = X.R * m.w;
  return {X.R * m.v + cross(X.p, w), w};
}
// Force given in b, in a's axes about a's origin.
inline SForce act(const STransform& X, const SForce& x) {
  const SVec3 f = X.R * x.f;
  return {f, X.R * x.n + cross(X.p, f)};
}

// A rigid body's inertia about a frame's origin, in its axes: mass, first
// moment h = m c and the rotational inertia about the origin (symmetric).
struct SInertia {
  Sym m;
  SVec3 h;
  SMat3 I;
  static SInertia from(double mass, const Vector3& com, const Matrix3& I_origin) {
    SInertia s;
    s.m = Sym(mass);
    s.h = SVec3::from(mass * com);
    s.I = SMat3::from(I_origin);
    return s;
  }
};

// Momentum I * m of a body moving with twist m.
inline SForce operator*(const SInertia& I, const SMotion& v) {
  const SVec3 f = I.m * v.v - cross(I.h, v.w);
  return {f, I.I * v.w + cross(I.h, v.v)};
}
inline SInertia operator+(const SInertia& a, const SInertia& b) {
  return {a.m + b.m, a.h + b.h, a.I + b.I};
}

// The inertia given in b, in a's frame (aTb given): h' = R h + m p and, with
// I_b about b's origin, I' = R I_b R^T - [p][R h] - [R h + m p][p]... written
// as R I_b R^T + m([p]^T[p]) + ([p]^T [Rh] + [Rh]^T [p]) through its action.
SInertia transformed(const STransform& X, const SInertia& I);

}  // namespace modyn::codegen
