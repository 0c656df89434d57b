// Articulated-body algorithm (Featherstone), body-axes formulation: forward
// dynamics in O(n). One-coordinate joints take a scalar path; joints of several
// coordinates a k x k one over their motion subspace S.
#include <Eigen/Cholesky>

#include "compile/model_joints.hpp"
#include "force_elements.hpp"
#include "mass_matrix_solve.hpp"
#include "modyn/algorithms/dynamics.hpp"

namespace modyn {

namespace {

using JointMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJointNv, kMaxJointNv>;
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJointNv, 1>;

// parent += X^T Ia X with X the motion transform parent -> child of liMi,
// written blockwise on Ia = [A B; B^T C] ([lin; ang] ordering).
void addArticulatedToParent(Matrix6& parent, const Matrix6& Ia, const Transform& liMi) {
  const Matrix3& R = liMi.R;
  const Matrix3 A = R * Ia.topLeftCorner<3, 3>() * R.transpose();
  const Matrix3 B = R * Ia.topRightCorner<3, 3>() * R.transpose();
  const Matrix3 C = R * Ia.bottomRightCorner<3, 3>() * R.transpose();
  const Matrix3 P = skew(liMi.p);
  const Matrix3 TR = B - A * P;  // top-right block
  parent.topLeftCorner<3, 3>() += A;
  parent.topRightCorner<3, 3>() += TR;
  parent.bottomLeftCorner<3, 3>() += TR.transpose();
  parent.bottomRightCorner<3, 3>() += C + P * B - B.transpose() * P - P * A * P;
}

// Coupled joints: the articulated-body recursion has no coupling between
// branches, so solve M ddq = tau - b with M = G^T M_tree G from crba and the
// bias b = G^T rnea(q, v, 0) (with the external forces) in tree coordinates.
// Pass 2 for a joint of several coordinates (k = nv_joint, D = S^T IA S is
// k x k): fills U, Dinv, u of the joint and, unless its parent is the world
// (returns false then), the articulated inertia Ia and bias pa it passes on.
// Out of line so that the one-coordinate loop stays small; fixed-capacity
// temporaries (k <= kMaxJointNv): nothing allocates.
[[gnu::noinline]] bool articulateJoint(const Model& model, Data& data, int i, ConstVectorRef tau,
                                       Matrix6& Ia, Vector6& pa) {
  const int iv = model.idx_v[i];
  const int k = model.nv_joint[i];
  const joint::SubspaceMatrix S = detail::jointSubspace(model, i);
  const joint::SubspaceMatrix Uk = data.IA[i] * S;
  const JointMatrix D = S.transpose() * Uk;
  const Eigen::LDLT<JointMatrix> ldlt(D);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0))
    throw ArgumentError("aba: joint '" + model.joint_names[i] + "' of model '" + model.name +
                        "' moves no mass in some direction (its articulated inertia is singular)");
  const JointMatrix Dinv = ldlt.solve(JointMatrix::Identity(k, k));
  const JointVector uk = tau.segment(iv, k) - S.transpose() * data.pA[i].vector();
  data.U.middleCols(iv, k) = Uk;
  data.Dinv[i].topLeftCorner(k, k) = Dinv;
  data.u.segment(iv, k) = uk;
  if (model.parent[i] == 0) return false;
  const joint::SubspaceMatrix UDinv = Uk * Dinv;
  Ia = data.IA[i] - UDinv * Uk.transpose();
  pa = data.pA[i].vector() + Ia * data.c[i].vector() + UDinv * uk;
  return true;
}

// Pass 3 for a joint of several coordinates: its ddq and its body's acceleration.
[[gnu::noinline]] void accelerateJoint(const Model& model, Data& data, int i, const Vector6& apv,
                                       const Motion& ap) {
  const int iv = model.idx_v[i];
  const int k = model.nv_joint[i];
  const joint::SubspaceMatrix Uk = data.U.middleCols(iv, k);
  const JointVector rhs = data.u.segment(iv, k) - Uk.transpose() * apv;
  const JointVector ddq = data.Dinv[i].topLeftCorner(k, k) * rhs;
  data.ddq.segment(iv, k) = ddq;
  data.a[i] = ap;
  for (int c = 0; c < k; ++c) data.a[i] = data.a[i] + detail::jointAxisMotion(model, i, c) * ddq(c);
}

const VectorX& abaCoupled(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                          ConstVectorRef tau, const BodyForces* fext) {
  data.ddq.setZero();
  data.nle = fext != nullptr ? rnea(model, data, q, v, data.ddq, *fext)
                             : rnea(model, data, q, v, data.ddq);
  return detail::solveWithMassMatrix(model, data, q, tau, "aba");
}

const VectorX& abaImpl(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                       ConstVectorRef tau, const BodyForces* fext) {
  checkData(model, data);
  checkConfiguration(model, q);
  checkVelocity(model, v);
  checkVelocity(model, tau, "tau");
  if (fext != nullptr && static_cast<int>(fext->size()) != model.nbodies)
    throw ArgumentError("aba: external forces need one wrench per body (" +
                        std::to_string(model.nbodies) + "), got " + std::to_string(fext->size()));
  if (model.hasCouplings()) return abaCoupled(model, data, q, v, tau, fext);
  // Pass 1: velocities, bias accelerations and forces.
  const bool elements = model.hasBodyForceElements();
  data.v[0] = Motion::Zero();
  data.oMi[0] = Transform::Identity();
  for (int i = 1; i < model.nbodies; ++i) {
    detail::jointPlacement(model, i, q.data() + model.idx_q[i], data.liMi[i]);
    if (elements) data.oMi[i] = data.oMi[model.parent[i]] * data.liMi[i];
    const Motion vj = detail::jointMotion(model, i, v.data() + model.idx_v[i]);
    data.v[i] = actInv(data.liMi[i], data.v[model.parent[i]]) + vj;
    data.c[i] = data.v[i].cross(vj);
    const Inertia& I = model.inertia[i];
    data.IA[i] = I.matrix();
    data.pA[i] = crossForce(data.v[i], I * data.v[i]);
    if (fext != nullptr) data.pA[i] -= (*fext)[i];
  }
  if (elements) {
    for (Force& f : data.fel) f = Force::Zero();
    detail::addBodyElementForces(model, data, data.fel);
    for (int i = 1; i < model.nbodies; ++i) data.pA[i] -= data.fel[i];
  }
  // Pass 2: articulated inertias from the leaves to the root.
  for (int i = model.nbodies - 1; i > 0; --i) {
    const int iv = model.idx_v[i];
    const int parent = model.parent[i];
    Matrix6 Ia;
    Vector6 pa;
    if (model.nv_joint[i] == 1) {
      const Vector6 S = detail::jointAxisVector(model, i);
      const Vector6 U = data.IA[i] * S;
      const double D = S.dot(U) + model.armature[i];
      if (!(D > 0.0))
        throw ArgumentError("aba: joint '" + model.joint_names[i] + "' of model '" + model.name +
                            "' moves no mass (articulated inertia " + std::to_string(D) + ")");
      data.U.col(iv) = U;
      data.Dinv[i](0, 0) = 1.0 / D;
      data.u(iv) = tau(iv) - S.dot(data.pA[i].vector()) +
                   detail::jointElementForce(model, i, q(model.idx_q[i]), v(iv));
      if (parent == 0) continue;
      Ia = data.IA[i] - U * U.transpose() / D;
      pa = data.pA[i].vector() + Ia * data.c[i].vector() + U * (data.u(iv) / D);
    } else {  // several coordinates: D = S^T IA S, k x k with k = nv_joint
      if (!articulateJoint(model, data, i, tau, Ia, pa)) continue;
    }
    addArticulatedToParent(data.IA[parent], Ia, data.liMi[i]);
    data.pA[parent] += act(data.liMi[i], Force::FromVector(pa));
  }
  // Pass 3: accelerations from the root to the leaves.
  data.a[0] = Motion(-model.gravity, Vector3::Zero());
  for (int i = 1; i < model.nbodies; ++i) {
    const int iv = model.idx_v[i];
    const Motion ap = actInv(data.liMi[i], data.a[model.parent[i]]) + data.c[i];
    const Vector6 apv = ap.vector();
    if (model.nv_joint[i] == 1) {
      data.ddq(iv) = data.Dinv[i](0, 0) * (data.u(iv) - data.U.col(iv).dot(apv));
      data.a[i] = ap + detail::jointAxisMotion(model, i, 0) * data.ddq(iv);
    } else {
      accelerateJoint(model, data, i, apv, ap);
    }
  }
  return data.ddq;
}

}  // namespace

const VectorX& aba(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                   ConstVectorRef tau) {
  return abaImpl(model, data, q, v, tau, nullptr);
}

const VectorX& aba(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                   ConstVectorRef tau, const BodyForces& fext) {
  return abaImpl(model, data, q, v, tau, &fext);
}

}  // namespace modyn
