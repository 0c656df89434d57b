#pragma once
// Per-joint kernels shared by the algorithms, dispatched by switch on JointType.
#include <cmath>

#include "modyn/compile/model.hpp"
#include "modyn/errors.hpp"
#include "modyn/math/lie.hpp"

namespace modyn::detail {

// parent_T_body = placement * X_J(q), written out per joint type so that the
// axis-aligned joints cost only a sine, a cosine and two column updates.
inline void jointPlacement(const Model& m, int i, const double* q, Transform& out) {
  const Transform& P = m.placement[i];
  const Vector3& ax = m.axis[i];
  switch (m.joint_type[i]) {
    case JointType::RevoluteX: {
      const double c = std::cos(q[0]), s = std::sin(q[0]) * ax.x();
      out.R.col(0) = P.R.col(0);
      out.R.col(1) = c * P.R.col(1) + s * P.R.col(2);
      out.R.col(2) = c * P.R.col(2) - s * P.R.col(1);
      out.p = P.p;
      return;
    }
    case JointType::RevoluteY: {
      const double c = std::cos(q[0]), s = std::sin(q[0]) * ax.y();
      out.R.col(0) = c * P.R.col(0) - s * P.R.col(2);
      out.R.col(1) = P.R.col(1);
      out.R.col(2) = c * P.R.col(2) + s * P.R.col(0);
      out.p = P.p;
      return;
    }
    case JointType::RevoluteZ: {
      const double c = std::cos(q[0]), s = std::sin(q[0]) * ax.z();
      out.R.col(0) = c * P.R.col(0) + s * P.R.col(1);
      out.R.col(1) = c * P.R.col(1) - s * P.R.col(0);
      out.R.col(2) = P.R.col(2);
      out.p = P.p;
      return;
    }
    case JointType::Revolute:
      out.R.noalias() = P.R * expSO3(ax * q[0]);
      out.p = P.p;
      return;
    case JointType::PrismaticX:
    case JointType::PrismaticY:
    case JointType::PrismaticZ:
    case JointType::Prismatic:
      out.R = P.R;
      out.p = P.p + P.R * (ax * q[0]);
      return;
    case JointType::Screw:
      out.R.noalias() = P.R * expSO3(ax * q[0]);
      out.p = P.p + P.R * (ax * (m.pitch[i] * q[0]));
      return;
    case JointType::FreeFlyer: {
      const Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
      const double n2 = quat.squaredNorm();
      if (!(std::abs(n2 - 1.0) < 1e-6))
        throw ArgumentError("free-flyer joint '" + m.joint_names[i] +
                            "': quaternion (q[" + std::to_string(m.idx_q[i] + 3) + ".." +
                            std::to_string(m.idx_q[i] + 6) + "]) is not of unit norm");
      out.R.noalias() = P.R * quat.toRotationMatrix();
      out.p = P.p + P.R * Vector3(q[0], q[1], q[2]);
      return;
    }
    case JointType::Root:
      out = P;
      return;
  }
}

// Motion of the joint, S * qdot, in body axes.
inline Motion jointMotion(const Model& m, int i, const double* qd) {
  const Vector3& ax = m.axis[i];
  switch (m.joint_type[i]) {
    case JointType::RevoluteX:
    case JointType::RevoluteY:
    case JointType::RevoluteZ:
    case JointType::Revolute:
      return Motion(Vector3::Zero(), ax * qd[0]);
    case JointType::PrismaticX:
    case JointType::PrismaticY:
    case JointType::PrismaticZ:
    case JointType::Prismatic:
      return Motion(ax * qd[0], Vector3::Zero());
    case JointType::Screw:
      return Motion(ax * (m.pitch[i] * qd[0]), ax * qd[0]);
    case JointType::FreeFlyer:
      return Motion(Vector3(qd[0], qd[1], qd[2]), Vector3(qd[3], qd[4], qd[5]));
    case JointType::Root:
      break;
  }
  return Motion::Zero();
}

// Column k of the motion subspace S of the joint into body i (body axes).
inline Motion jointAxisMotion(const Model& m, int i, int k) {
  const Vector3& ax = m.axis[i];
  switch (m.joint_type[i]) {
    case JointType::FreeFlyer: {
      Vector6 e = Vector6::Zero();
      e(k) = 1.0;
      return Motion::FromVector(e);
    }
    case JointType::Root:
      return Motion::Zero();
    default:
      break;
  }
  if (isRevolute(m.joint_type[i])) return Motion(Vector3::Zero(), ax);
  if (isPrismatic(m.joint_type[i])) return Motion(ax, Vector3::Zero());
  return Motion(ax * m.pitch[i], ax);  // screw
}

// tau_joint = S^T f for the joint into body i (writes nv_joint entries).
inline void jointForce(const Model& m, int i, const Force& f, double* tau) {
  const Vector3& ax = m.axis[i];
  switch (m.joint_type[i]) {
    case JointType::RevoluteX:
    case JointType::RevoluteY:
    case JointType::RevoluteZ:
    case JointType::Revolute:
      tau[0] = ax.dot(f.n);
      return;
    case JointType::PrismaticX:
    case JointType::PrismaticY:
    case JointType::PrismaticZ:
    case JointType::Prismatic:
      tau[0] = ax.dot(f.f);
      return;
    case JointType::Screw:
      tau[0] = m.pitch[i] * ax.dot(f.f) + ax.dot(f.n);
      return;
    case JointType::FreeFlyer:
      for (int k = 0; k < 3; ++k) {
        tau[k] = f.f(k);
        tau[3 + k] = f.n(k);
      }
      return;
    case JointType::Root:
      return;
  }
}

// Motion subspace S of a one-coordinate joint as a 6-vector [lin; ang].
inline Vector6 jointAxisVector(const Model& m, int i) { return jointAxisMotion(m, i, 0).vector(); }

}  // namespace modyn::detail
