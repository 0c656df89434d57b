#include "joint_configuration.hpp"

#include <algorithm>
#include <cmath>

#include "modyn/math/lie.hpp"

namespace modyn::joint {

namespace {

// Span drawn within for an unlimited side of a one-coordinate joint.
double defaultSpan(JointType t) {
  return isPrismatic(t) ? 1.0 : M_PI;
}

Transform freePose(const double* q) {
  const Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
  return Transform(quat.normalized().toRotationMatrix(), Vector3(q[0], q[1], q[2]));
}

// The rotation of a spherical joint's quaternion (normalised: the rotation the
// placement takes, whatever small drift of the norm it passed).
Matrix3 sphericalRotation(const double* q) {
  return Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
}

// exp(w) as a unit quaternion: cos(|w|/2) + sin(|w|/2) w/|w|, with the series
// of sin(|w|/2)/|w| near 0.
Eigen::Quaterniond quaternionExp(const Vector3& w) {
  const double th = w.norm();
  const double s = th < 1e-4 ? 0.5 - th * th / 48.0 : std::sin(0.5 * th) / th;
  return {std::cos(0.5 * th), s * w.x(), s * w.y(), s * w.z()};
}

void setFreePose(const Transform& T, double* out) {
  Eigen::Quaterniond qn(T.R);
  qn.normalize();
  for (int k = 0; k < 3; ++k) out[k] = T.p(k);
  out[3] = qn.x();
  out[4] = qn.y();
  out[5] = qn.z();
  out[6] = qn.w();
}

}  // namespace

// The configuration space depends on the family only (not on the axis), so
// these switch on JointFamily.

void neutral(JointType t, double* q) {
  switch (family(t)) {
    case JointFamily::None:
      return;
    case JointFamily::Revolute:
    case JointFamily::Prismatic:
    case JointFamily::Screw:
      q[0] = 0.0;
      return;
    case JointFamily::Free:
      std::fill(q, q + 6, 0.0);
      q[6] = 1.0;
      return;
    case JointFamily::Spherical:
      std::fill(q, q + 3, 0.0);
      q[3] = 1.0;
      return;
  }
}

void random(JointType t, double lower, double upper, std::mt19937_64& rng, double* q) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  switch (family(t)) {
    case JointFamily::None:
      return;
    case JointFamily::Revolute:
    case JointFamily::Prismatic:
    case JointFamily::Screw: {
      const double lo = std::max(lower, -defaultSpan(t));
      const double hi = std::min(upper, defaultSpan(t));
      q[0] = lo + (hi - lo) * u(rng);
      return;
    }
    case JointFamily::Free: {
      std::normal_distribution<double> n(0.0, 1.0);
      for (int k = 0; k < 3; ++k) q[k] = 2.0 * u(rng) - 1.0;
      Eigen::Quaterniond quat(n(rng), n(rng), n(rng), n(rng));  // uniform on SO(3) once normalized
      quat.normalize();
      q[3] = quat.x();
      q[4] = quat.y();
      q[5] = quat.z();
      q[6] = quat.w();
      return;
    }
    case JointFamily::Spherical: {  // no limits: a uniformly random orientation
      std::normal_distribution<double> n(0.0, 1.0);
      Eigen::Quaterniond quat(n(rng), n(rng), n(rng), n(rng));  // uniform on SO(3) once normalized
      quat.normalize();
      q[0] = quat.x();
      q[1] = quat.y();
      q[2] = quat.z();
      q[3] = quat.w();
      return;
    }
  }
}

void integrate(JointType t, const double* q, const double* v, double dt, double* out) {
  switch (family(t)) {
    case JointFamily::None:
      return;
    case JointFamily::Revolute:
    case JointFamily::Prismatic:
    case JointFamily::Screw:
      out[0] = q[0] + v[0] * dt;
      return;
    case JointFamily::Free: {
      const Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
      const Transform T(quat.toRotationMatrix(), Vector3(q[0], q[1], q[2]));
      const Motion step(Vector3(v[0], v[1], v[2]) * dt, Vector3(v[3], v[4], v[5]) * dt);
      setFreePose(T * expSE3(step), out);
      return;
    }
    case JointFamily::Spherical: {  // q (x) exp(w dt): the rotation in child axes
      const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
      const Eigen::Quaterniond next =
          (quat * quaternionExp(Vector3(v[0], v[1], v[2]) * dt)).normalized();
      out[0] = next.x();
      out[1] = next.y();
      out[2] = next.z();
      out[3] = next.w();
      return;
    }
  }
}

void difference(JointType t, const double* q0, const double* q1, double* v) {
  switch (family(t)) {
    case JointFamily::None:
      return;
    case JointFamily::Revolute:
    case JointFamily::Prismatic:
    case JointFamily::Screw:
      v[0] = q1[0] - q0[0];
      return;
    case JointFamily::Free: {
      const Vector6 d = logSE3(freePose(q0).inverseTimes(freePose(q1))).vector();
      for (int k = 0; k < 6; ++k) v[k] = d(k);
      return;
    }
    case JointFamily::Spherical: {  // log(R0^T R1), the same for either sign of a quaternion
      const Vector3 d = logSO3(sphericalRotation(q0).transpose() * sphericalRotation(q1));
      for (int k = 0; k < 3; ++k) v[k] = d(k);
      return;
    }
  }
}

}  // namespace modyn::joint
