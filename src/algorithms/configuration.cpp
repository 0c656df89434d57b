#include "modyn/algorithms/configuration.hpp"

#include "joint/joint_configuration.hpp"
#include "modyn/errors.hpp"

namespace modyn {

// Each operation walks the independent joints (coupled and loop-dependent
// ones have no entry in q) and hands the joint's own entries to the joint layer.

VectorX neutralConfiguration(const Model& model) {
  VectorX q = VectorX::Zero(model.nq);
  for (int i = 1; i < model.nbodies; ++i)
    if (!model.isCoupled(i)) joint::neutral(model.joint_type[i], q.data() + model.idx_q[i]);
  return q;
}

VectorX randomConfiguration(const Model& model, std::mt19937_64& rng) {
  VectorX q(model.nq);
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.isCoupled(i)) continue;
    joint::random(model.joint_type[i], model.limits[i].lower, model.limits[i].upper, rng,
                  q.data() + model.idx_q[i]);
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

void integrateInto(const Model& model, const VectorX& q, const VectorX& v, double dt,
                   VectorX& out) {
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.isCoupled(i)) continue;
    joint::integrate(model.joint_type[i], q.data() + model.idx_q[i], v.data() + model.idx_v[i], dt,
                     out.data() + model.idx_q[i]);
  }
}

VectorX difference(const Model& model, const VectorX& q0, const VectorX& q1) {
  if (q0.size() != model.nq || q1.size() != model.nq)
    throw ArgumentError("difference: both configurations need " + std::to_string(model.nq) +
                        " entries");
  VectorX v(model.nv);
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.isCoupled(i)) continue;
    joint::difference(model.joint_type[i], q0.data() + model.idx_q[i], q1.data() + model.idx_q[i],
                      v.data() + model.idx_v[i]);
  }
  return v;
}

}  // namespace modyn
