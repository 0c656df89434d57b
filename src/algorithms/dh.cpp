#include "modyn/algorithms/dh.hpp"

#include <cmath>

#include "modyn/errors.hpp"

namespace modyn {

std::vector<int> chainJoints(const Model& model, int frame) {
  if (frame < 0 || frame >= static_cast<int>(model.frames.size()))
    throw ArgumentError("frame index " + std::to_string(frame) + " out of range for model '" +
                        model.name + "'");
  const int body = model.frames[frame].body;
  std::vector<int> out;
  for (int i = body; i > 0; i = model.parent[i])
    if (model.nv_joint[i] > 0) out.push_back(i);
  return {out.rbegin(), out.rend()};  // root first
}

namespace {

constexpr double kEps = 1e-9;

// Rz(theta) Tz(d) Tx(a) Rx(alpha).
Transform dhTransform(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Transform A;
  A.R << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,     //
      0.0, sa, ca;
  A.p << a * ct, a * st, d;
  return A;
}

Transform jointTransform(const DhJoint& j, double x) {
  return j.prismatic ? dhTransform(j.theta, j.d + x, j.a, j.alpha)
                     : dhTransform(j.theta + x, j.d, j.a, j.alpha);
}

double signedAngle(const Vector3& from, const Vector3& to, const Vector3& about) {
  return std::atan2(from.cross(to).dot(about), from.dot(to));
}

Matrix3 frameAxes(const Vector3& x, const Vector3& z) {
  Matrix3 R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

}  // namespace

Transform DhChain::pose(const double* x) const {
  Transform T = base;
  for (size_t k = 0; k < joints.size(); ++k) T = T * jointTransform(joints[k], x[k]);
  return T * tool;
}

void DhChain::poseAndJacobian(const double* x, Transform& T, Matrix6X& J) const {
  T = base;
  const int n = size();
  for (int k = 0; k < n; ++k) {
    const Vector3 z = T.R.col(2);
    if (joints[k].prismatic) {
      J.col(k) << z, Vector3::Zero();
    } else {
      J.col(k) << -z.cross(T.p), z;  // completed with z x p_tool below
    }
    T = T * jointTransform(joints[k], x[k]);
  }
  T = T * tool;
  for (int k = 0; k < n; ++k) {
    if (!joints[k].prismatic) J.col(k).head<3>() += J.col(k).tail<3>().cross(T.p);
  }
}

DhChain dhFromModel(const Model& model, int frame) {
  const std::vector<int> bodies = chainJoints(model, frame);
  if (bodies.empty())
    throw ArgumentError("D-H parameters: no joint moves frame '" + model.frames[frame].name + "'");
  for (int b : bodies) {
    if (!isRevolute(model.joint_type[b]) && !isPrismatic(model.joint_type[b]))
      throw ArgumentError("D-H parameters: joint '" + model.joint_names[b] + "' is of type " +
                          toString(model.joint_type[b]) +
                          "; only revolute and prismatic joints have D-H parameters");
  }
  // Joint axes (lines) at q = 0.
  Data data(model);
  VectorX q0 = VectorX::Zero(model.nq);
  const Transform oMtool = framePlacement(model, data, q0, frame);
  const int n = static_cast<int>(bodies.size());
  std::vector<Vector3> P(n), Z(n);
  for (int k = 0; k < n; ++k) {
    const Transform& oMi = data.oMi[bodies[k]];
    P[k] = oMi.p;
    Z[k] = (oMi.R * model.axis[bodies[k]]).normalized();
  }

  DhChain chain;
  chain.joints.resize(n);
  // Frame 0: z on the first axis, x the part of world x (or y) normal to it.
  Vector3 z_prev = Z[0];
  Vector3 x_prev = Vector3::UnitX() - Vector3::UnitX().dot(z_prev) * z_prev;
  if (x_prev.norm() < 1e-6) x_prev = Vector3::UnitY() - Vector3::UnitY().dot(z_prev) * z_prev;
  x_prev.normalize();
  Vector3 o_prev = P[0];
  chain.base = Transform(frameAxes(x_prev, z_prev), o_prev);

  for (int k = 0; k < n; ++k) {
    DhJoint& j = chain.joints[k];
    j.prismatic = isPrismatic(model.joint_type[bodies[k]]);
    Vector3 x, z, o;
    double d = 0.0, a = 0.0;
    if (k + 1 < n) {
      // Common normal of axis k (through o_prev along z_prev) and axis k+1.
      const Vector3& p2 = P[k + 1];
      const Vector3& v = Z[k + 1];
      const Vector3 c = z_prev.cross(v);
      Vector3 F, G;
      if (c.norm() > kEps) {
        const Vector3 w0 = o_prev - p2;
        const double b = z_prev.dot(v), dd = z_prev.dot(w0), e = v.dot(w0);
        const double den = 1.0 - b * b;
        const double s = (b * e - dd) / den, t = (e - b * dd) / den;
        F = o_prev + s * z_prev;
        G = p2 + t * v;
      } else {
        F = o_prev;
        G = p2 + (F - p2).dot(v) * v;
      }
      const Vector3 FG = G - F;
      if (FG.norm() > kEps) {
        x = FG.normalized();
        a = FG.norm();
      } else if (c.norm() > kEps) {
        x = c.normalized();
      } else {
        x = x_prev;  // collinear axes
      }
      z = v;
      o = G;
      d = (F - o_prev).dot(z_prev);
    } else {
      x = x_prev;  // last joint: frame n is frame n-1 turned by the joint
      z = z_prev;
      o = o_prev;
    }
    const double theta = signedAngle(x_prev, x, z_prev);
    j.theta = theta;
    j.d = d;
    j.a = a;
    j.alpha = signedAngle(z_prev, z, x);
    x_prev = x;
    z_prev = z;
    o_prev = o;
  }
  chain.tool = Transform(frameAxes(x_prev, z_prev), o_prev).inverseTimes(oMtool);
  return chain;
}

}  // namespace modyn
