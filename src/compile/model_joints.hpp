#pragma once
// The joint layer (src/joint/) addressed by body of a compiled Model: the
// kernels every stage after the layout uses (the loop closures, compile's
// initial configuration, the algorithms). Part of the layout layer: it reads
// only Model and the joint layer.
#include <string>

#include "joint/joint_motion.hpp"
#include "modyn/compile/model.hpp"
#include "modyn/errors.hpp"

namespace modyn::detail {

// The quaternion is the last four entries of the joint's q: after the position
// of a free-flyer, all of a spherical joint's.
[[noreturn]] inline void throwNonUnitQuaternion(const Model& m, int i) {
  const int first = m.idx_q[i] + m.nq_joint[i] - 4;
  throw ArgumentError(std::string(toString(m.joint_type[i])) + " joint '" + m.joint_names[i] +
                      "': quaternion (q[" + std::to_string(first) + ".." +
                      std::to_string(first + 3) + "]) is not of unit norm");
}

// parent_T_body = placement * X_J(q) of the joint into body i.
inline void jointPlacement(const Model& m, int i, const double* q, Transform& out) {
  if (!joint::placement(m.joint_type[i], m.axis[i], m.pitch[i], m.placement[i], q, out))
    throwNonUnitQuaternion(m, i);
}

// Motion of the joint, S * qdot, in body axes.
inline Motion jointMotion(const Model& m, int i, const double* qd) {
  return joint::velocity(m.joint_type[i], m.axis[i], m.pitch[i], qd);
}

// Column k of the motion subspace S of the joint into body i (body axes).
inline Motion jointAxisMotion(const Model& m, int i, int k) {
  return joint::subspaceColumn(m.joint_type[i], m.axis[i], m.pitch[i], k);
}

// tau_joint = S^T f for the joint into body i (writes nv_joint entries).
inline void jointForce(const Model& m, int i, const Force& f, double* tau) {
  joint::projectForce(m.joint_type[i], m.axis[i], m.pitch[i], f, tau);
}

// S of the joint into body i (6 x nv_joint).
inline joint::SubspaceMatrix jointSubspace(const Model& m, int i) {
  return joint::subspace(m.joint_type[i], m.axis[i], m.pitch[i]);
}

// Motion subspace S of a one-coordinate joint as a 6-vector [lin; ang].
inline Vector6 jointAxisVector(const Model& m, int i) {
  return jointAxisMotion(m, i, 0).vector();
}

}  // namespace modyn::detail
