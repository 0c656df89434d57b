// Recursive Newton-Euler inverse dynamics, body-axes formulation. Gravity enters
// as an upward acceleration of the world, so data.a holds a - g after rnea().
#include "closure/tree_coordinates.hpp"
#include "compile/model_joints.hpp"
#include "force_elements.hpp"
#include "modyn/algorithms/dynamics.hpp"

namespace modyn {

namespace {
const VectorX& rneaImpl(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                        ConstVectorRef a, const BodyForces* fext) {
  checkData(model, data);
  checkConfiguration(model, q);
  checkVelocity(model, v);
  checkVelocity(model, a, "a");
  if (fext != nullptr && static_cast<int>(fext->size()) != model.nbodies)
    throw ArgumentError("rnea: external forces need one wrench per body (" +
                        std::to_string(model.nbodies) + "), got " + std::to_string(fext->size()));
  const bool elements = model.hasBodyForceElements();
  const bool rods = model.hasMassiveRods();
  const bool coupled = model.hasCouplings();
  const detail::TreeRef qt = detail::treeConfiguration(model, data, q);
  const detail::TreeRef vt = detail::treeVelocity(model, data, v);
  const detail::TreeRef at = detail::treeAcceleration(model, data, a);
  VectorX& tau = coupled ? data.tau_tree : data.tau;
  data.oMi[0] = Transform::Identity();
  data.v[0] = Motion::Zero();
  data.a[0] = Motion(-model.gravity, Vector3::Zero());
  for (int i = 1; i < model.nbodies; ++i) {
    const int iv = model.idx_v[i];
    detail::jointPlacement(model, i, qt.data() + model.idx_q[i], data.liMi[i]);
    const Transform& X = data.liMi[i];
    if (elements || rods) data.oMi[i] = data.oMi[model.parent[i]] * X;
    const Motion vj = detail::jointMotion(model, i, vt.data() + iv);
    data.v[i] = actInv(X, data.v[model.parent[i]]) + vj;
    data.a[i] = actInv(X, data.a[model.parent[i]]) + detail::jointMotion(model, i, at.data() + iv) +
                data.v[i].cross(vj);
    const Inertia& I = model.inertia[i];
    data.f[i] = I * data.a[i] + crossForce(data.v[i], I * data.v[i]);
    if (fext != nullptr) data.f[i] -= (*fext)[i];
  }
  if (elements) {
    for (Force& f : data.fel) f = Force::Zero();
    detail::addBodyElementForces(model, data, data.fel);
    for (int i = 1; i < model.nbodies; ++i) data.f[i] -= data.fel[i];
  }
  if (rods) detail::addRodMiddleForces(model, data);
  for (int i = model.nbodies - 1; i > 0; --i) {
    const int iv = model.idx_v[i];
    detail::jointForce(model, i, data.f[i], tau.data() + iv);
    if (isScalar(model.joint_type[i]))
      tau(iv) += model.armature[i] * at(iv) -
                 detail::jointElementForce(model, i, qt(model.idx_q[i]), vt(iv));
    if (model.parent[i] > 0) data.f[model.parent[i]] += act(data.liMi[i], data.f[i]);
  }
  if (coupled) detail::foldForces(model, data, data.tau_tree, data.tau);
  return data.tau;
}
}  // namespace

const VectorX& rnea(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                    ConstVectorRef a) {
  return rneaImpl(model, data, q, v, a, nullptr);
}

const VectorX& rnea(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                    ConstVectorRef a, const BodyForces& fext) {
  return rneaImpl(model, data, q, v, a, &fext);
}

const VectorX& computeGeneralizedGravity(const Model& model, Data& data, ConstVectorRef q) {
  checkData(model, data);
  data.ddq.setZero();  // a zero vector of size nv without allocating
  rneaImpl(model, data, q, data.ddq, data.ddq, nullptr);
  data.g = data.tau;
  return data.g;
}

const VectorX& nonLinearEffects(const Model& model, Data& data, ConstVectorRef q,
                                ConstVectorRef v) {
  checkData(model, data);
  data.ddq.setZero();
  rneaImpl(model, data, q, v, data.ddq, nullptr);
  data.nle = data.tau;
  return data.nle;
}

void ExternalForces::clear() {
  for (Force& f : f_) f = Force::Zero();
}

void ExternalForces::addAtFrame(const Data& data, int frame, const Force& w) {
  const Frame& fr = model_->frames.at(static_cast<size_t>(frame));
  const Vector3 p = (data.oMi[fr.body] * fr.placement).p;
  // About the world origin in world axes, then into the body's axes.
  f_[fr.body] += actInv(data.oMi[fr.body], Force(w.f, w.n + p.cross(w.f)));
}

double kineticEnergy(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v) {
  checkData(model, data);
  forwardKinematics(model, data, q, v);
  const detail::TreeRef vt = detail::treeVelocity(model, data, v);
  double T = 0.0;
  for (int i = 1; i < model.nbodies; ++i) {
    T += 0.5 * dot(data.v[i], model.inertia[i] * data.v[i]);
    if (isScalar(model.joint_type[i]))
      T += 0.5 * model.armature[i] * vt(model.idx_v[i]) * vt(model.idx_v[i]);
  }
  if (model.hasMassiveRods()) T += detail::rodMiddleKineticEnergy(model, data);
  return T;
}

double potentialEnergy(const Model& model, Data& data, ConstVectorRef q) {
  checkData(model, data);
  forwardKinematics(model, data, q);
  double V = 0.0;
  for (int i = 1; i < model.nbodies; ++i) {
    V -= model.inertia[i].mass * model.gravity.dot(data.oMi[i].act(model.inertia[i].com));
    if (isScalar(model.joint_type[i])) {
      const double dq = detail::treeCoordinate(model, data, q, i) - model.rest[i];
      V += 0.5 * model.stiffness[i] * dq * dq;
    }
  }
  data.oMi[0] = Transform::Identity();
  if (model.hasMassiveRods()) V += detail::rodMiddlePotentialEnergy(model, data);
  for (const SpringElement& s : model.springs) {
    const double L = (data.oMi[s.body_b].act(s.point_b) - data.oMi[s.body_a].act(s.point_a)).norm();
    V += 0.5 * s.stiffness * (L - s.rest_length) * (L - s.rest_length);
  }
  // Loads fixed in world axes are conservative: V = -F . p. (Loads in local axes
  // and torques turning with the body are not, and have no potential.)
  for (const LoadElement& l : model.loads)
    if (l.world_axes) V -= l.force.dot((data.oMi[l.body] * l.placement).p);
  return V;
}

}  // namespace modyn
