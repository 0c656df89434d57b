#pragma once
// Poses, motions and point Jacobians along a loop's support paths, shared by
// the closed-form (loop_closure.cpp) and the numeric (numeric_closure.cpp)
// closures. Both take the joint placements from data.liMi.
#include <span>

#include "compile/model_joints.hpp"
#include "compile/support_path.hpp"

namespace modyn::detail {

// Poses of the bodies supporting `body` (root first) from the placements in
// data.liMi; with `from`, only that supporting body and those after it.
inline void composeSupport(const Model& m, Data& d, int body, int from = -1) {
  d.oMi[0] = Transform::Identity();
  const std::span<const int> support = supportRootFirst(m, d, body);
  size_t k = 0;
  if (from >= 0)
    while (support[k] != from) ++k;
  for (; k < support.size(); ++k) {
    const int i = support[k];
    d.oMi[i] = d.oMi[m.parent[i]] * d.liMi[i];
  }
}

// Poses (from data.liMi), body twists (body axes) and bias accelerations (zero
// joint accelerations) of the bodies supporting `body`, from data.v_tree.
inline void supportMotions(const Model& m, Data& d, int body) {
  d.oMi[0] = Transform::Identity();
  d.v[0] = Motion::Zero();
  d.a[0] = Motion::Zero();
  for (const int i : supportRootFirst(m, d, body)) {
    d.oMi[i] = d.oMi[m.parent[i]] * d.liMi[i];
    const Motion vj = jointMotion(m, i, d.v_tree.data() + m.idx_v[i]);
    d.v[i] = actInv(d.liMi[i], d.v[m.parent[i]]) + vj;
    d.a[i] = actInv(d.liMi[i], d.a[m.parent[i]]) + d.v[i].cross(vj);
  }
}

// World velocity of the world point p moving with body j, per unit rate of
// coordinate k of joint j (from data.oMi[j]).
inline Vector3 pointJacobianColumn(const Model& m, const Data& d, int j, int k, const Vector3& p) {
  const Motion S = jointAxisMotion(m, j, k);
  const Transform& T = d.oMi[j];
  return T.R * S.v + (T.R * S.w).cross(p - T.p);
}

// World position, velocity and acceleration (bias: zero joint accelerations)
// of the point r (body axes) of `body`, from data.oMi, data.v and data.a.
inline void endPointMotion(const Data& d, int body, const Vector3& r, Vector3& p, Vector3& vel,
                           Vector3& acc) {
  const Transform& T = d.oMi[body];
  const Motion& v = d.v[body];
  const Motion& ab = d.a[body];
  const Vector3 vl = v.v + v.w.cross(r);
  p = T.act(r);
  vel = T.R * vl;
  acc = T.R * (ab.v + ab.w.cross(r) + v.w.cross(vl));
}

}  // namespace modyn::detail
