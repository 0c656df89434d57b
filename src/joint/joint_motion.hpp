#pragma once
// Motion of one joint: its placement X_J(q), its motion subspace S and the
// projection of a wrench onto it, per joint kind. Private to modyn (compile,
// the loop closures and the algorithms include it). The placement switches on
// the kind (the axis-aligned kinds have their own kernels), the rest on the
// family, which is all they depend on; no switch has a `default:`.
//
// Conventions: S maps the joint's rates to the twist of the child body
// relative to the parent, in child-body axes at the child origin, as a spatial
// motion [linear; angular]. The free-flyer's rates are that body twist itself
// (S = identity); its q is position (3) and quaternion x y z w (4). The
// spherical joint's rates are the angular velocity of the child in child axes
// (S = [0; I3]); its q is the quaternion x y z w (4), the origin stays put.
#include <cmath>

#include "modyn/joint/joint_type.hpp"
#include "modyn/math/lie.hpp"

namespace modyn::joint {

// out = P * X_J(q): the child body in the parent, given the joint frame P in
// the parent. Axis-aligned kinds cost a sine, a cosine and two column updates.
// Returns false only for a free-flyer or spherical joint whose quaternion is
// not of unit norm (out is then unspecified); callers name the joint in their
// error.
inline bool placement(JointType t, const Vector3& ax, double pitch, const Transform& P,
                      const double* q, Transform& out) {
  switch (t) {
    case JointType::RevoluteX: {
      const double c = std::cos(q[0]), s = std::sin(q[0]) * ax.x();
      out.R.col(0) = P.R.col(0);
      out.R.col(1) = c * P.R.col(1) + s * P.R.col(2);
      out.R.col(2) = c * P.R.col(2) - s * P.R.col(1);
      out.p = P.p;
      return true;
    }
    case JointType::RevoluteY: {
      const double c = std::cos(q[0]), s = std::sin(q[0]) * ax.y();
      out.R.col(0) = c * P.R.col(0) - s * P.R.col(2);
      out.R.col(1) = P.R.col(1);
      out.R.col(2) = c * P.R.col(2) + s * P.R.col(0);
      out.p = P.p;
      return true;
    }
    case JointType::RevoluteZ: {
      const double c = std::cos(q[0]), s = std::sin(q[0]) * ax.z();
      out.R.col(0) = c * P.R.col(0) + s * P.R.col(1);
      out.R.col(1) = c * P.R.col(1) - s * P.R.col(0);
      out.R.col(2) = P.R.col(2);
      out.p = P.p;
      return true;
    }
    case JointType::Revolute:
      out.R.noalias() = P.R * expSO3(ax * q[0]);
      out.p = P.p;
      return true;
    case JointType::PrismaticX:
    case JointType::PrismaticY:
    case JointType::PrismaticZ:
    case JointType::Prismatic:
      out.R = P.R;
      out.p = P.p + P.R * (ax * q[0]);
      return true;
    case JointType::Screw:
      out.R.noalias() = P.R * expSO3(ax * q[0]);
      out.p = P.p + P.R * (ax * (pitch * q[0]));
      return true;
    case JointType::FreeFlyer: {
      const Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
      if (!(std::abs(quat.squaredNorm() - 1.0) < 1e-6)) return false;
      out.R.noalias() = P.R * quat.toRotationMatrix();
      out.p = P.p + P.R * Vector3(q[0], q[1], q[2]);
      return true;
    }
    case JointType::Spherical: {
      const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
      if (!(std::abs(quat.squaredNorm() - 1.0) < 1e-6)) return false;
      out.R.noalias() = P.R * quat.toRotationMatrix();
      out.p = P.p;
      return true;
    }
    case JointType::Root:
      out = P;
      return true;
  }
  return true;
}

// Column k of S (k < nvOf(t)).
inline Motion subspaceColumn(JointType t, const Vector3& ax, double pitch, int k) {
  switch (family(t)) {
    case JointFamily::None:
      return Motion::Zero();
    case JointFamily::Revolute:
      return Motion(Vector3::Zero(), ax);
    case JointFamily::Prismatic:
      return Motion(ax, Vector3::Zero());
    case JointFamily::Screw:
      return Motion(ax * pitch, ax);
    case JointFamily::Free: {
      Vector6 e = Vector6::Zero();
      e(k) = 1.0;
      return Motion::FromVector(e);
    }
    case JointFamily::Spherical:
      return Motion(Vector3::Zero(), Vector3::Unit(k));
  }
  return Motion::Zero();
}

// S * qdot.
inline Motion velocity(JointType t, const Vector3& ax, double pitch, const double* qd) {
  switch (family(t)) {
    case JointFamily::None:
      return Motion::Zero();
    case JointFamily::Revolute:
      return Motion(Vector3::Zero(), ax * qd[0]);
    case JointFamily::Prismatic:
      return Motion(ax * qd[0], Vector3::Zero());
    case JointFamily::Screw:
      return Motion(ax * (pitch * qd[0]), ax * qd[0]);
    case JointFamily::Free:
      return Motion(Vector3(qd[0], qd[1], qd[2]), Vector3(qd[3], qd[4], qd[5]));
    case JointFamily::Spherical:
      return Motion(Vector3::Zero(), Vector3(qd[0], qd[1], qd[2]));
  }
  return Motion::Zero();
}

// tau = S^T f (writes nvOf(t) entries).
inline void projectForce(JointType t, const Vector3& ax, double pitch, const Force& f,
                         double* tau) {
  switch (family(t)) {
    case JointFamily::None:
      return;
    case JointFamily::Revolute:
      tau[0] = ax.dot(f.n);
      return;
    case JointFamily::Prismatic:
      tau[0] = ax.dot(f.f);
      return;
    case JointFamily::Screw:
      tau[0] = pitch * ax.dot(f.f) + ax.dot(f.n);
      return;
    case JointFamily::Free:
      for (int k = 0; k < 3; ++k) {
        tau[k] = f.f(k);
        tau[3 + k] = f.n(k);
      }
      return;
    case JointFamily::Spherical:
      for (int k = 0; k < 3; ++k) tau[k] = f.n(k);
      return;
  }
}

// S as a 6 x nv matrix (nv <= kMaxJointNv), for the multi-coordinate paths.
using SubspaceMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJointNv>;
inline SubspaceMatrix subspace(JointType t, const Vector3& ax, double pitch) {
  SubspaceMatrix S(6, nvOf(t));
  for (int k = 0; k < nvOf(t); ++k) S.col(k) = subspaceColumn(t, ax, pitch, k).vector();
  return S;
}

}  // namespace modyn::joint
