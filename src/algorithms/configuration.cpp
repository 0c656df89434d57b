#include "modyn/algorithms/configuration.hpp"

#include <cmath>

#include "modyn/errors.hpp"
#include "modyn/math/lie.hpp"

namespace modyn {

VectorX neutralConfiguration(const Model& model) {
  VectorX q = VectorX::Zero(model.nq);
  for (int i = 1; i < model.nbodies; ++i)
    if (model.joint_type[i] == JointType::FreeFlyer) q(model.idx_q[i] + 6) = 1.0;
  return q;
}

VectorX randomConfiguration(const Model& model, std::mt19937_64& rng) {
  VectorX q(model.nq);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.isCoupled(i)) continue;  // follows its master; not in q
    const int iq = model.idx_q[i];
    if (model.joint_type[i] == JointType::FreeFlyer) {
      for (int k = 0; k < 3; ++k) q(iq + k) = 2.0 * u(rng) - 1.0;
      Eigen::Quaterniond quat(n(rng), n(rng), n(rng), n(rng));
      quat.normalize();
      q.segment<4>(iq + 3) = quat.coeffs();  // x y z w
      continue;
    }
    const double span = isPrismatic(model.joint_type[i]) ? 1.0 : M_PI;
    const double lo = std::max(model.limits[i].lower, -span);
    const double hi = std::min(model.limits[i].upper, span);
    q(iq) = lo + (hi - lo) * u(rng);
  }
  return q;
}

VectorX integrate(const Model& model, const VectorX& q, const VectorX& v, double dt) {
  if (q.size() != model.nq || v.size() != model.nv)
    throw ArgumentError("integrate: q needs " + std::to_string(model.nq) + " and v " +
                        std::to_string(model.nv) + " entries");
  VectorX out(model.nq);
  integrateInto(model, q, v, dt, out);
  return out;
}

void integrateInto(const Model& model, const VectorX& q, const VectorX& v, double dt, VectorX& out) {
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.isCoupled(i)) continue;
    const int iq = model.idx_q[i], iv = model.idx_v[i];
    if (model.joint_type[i] != JointType::FreeFlyer) {
      out(iq) = q(iq) + v(iv) * dt;
      continue;
    }
    // Body-frame twist: T(t+dt) = T(t) exp(v dt).
    const Eigen::Quaterniond quat(q(iq + 6), q(iq + 3), q(iq + 4), q(iq + 5));
    const Transform T(quat.toRotationMatrix(), q.segment<3>(iq));
    const Transform Tn = T * expSE3(Motion(v.segment<3>(iv) * dt, v.segment<3>(iv + 3) * dt));
    Eigen::Quaterniond qn(Tn.R);
    qn.normalize();
    out.segment<3>(iq) = Tn.p;
    out.segment<4>(iq + 3) = qn.coeffs();
  }
}

VectorX difference(const Model& model, const VectorX& q0, const VectorX& q1) {
  VectorX v(model.nv);
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.isCoupled(i)) continue;
    const int iq = model.idx_q[i], iv = model.idx_v[i];
    if (model.joint_type[i] != JointType::FreeFlyer) {
      v(iv) = q1(iq) - q0(iq);
      continue;
    }
    auto pose = [&](const VectorX& q) {
      const Eigen::Quaterniond quat(q(iq + 6), q(iq + 3), q(iq + 4), q(iq + 5));
      return Transform(quat.normalized().toRotationMatrix(), q.segment<3>(iq));
    };
    const Motion t = logSE3(pose(q0).inverseTimes(pose(q1)));
    v.segment<6>(iv) = t.vector();
  }
  return v;
}

}  // namespace modyn
