// Articulated-body algorithm (Featherstone), body-axes formulation: forward
// dynamics in O(n). One-coordinate joints take a scalar path; the free-flyer a
// 6x6 one.
#include <Eigen/LU>

#include "force_elements.hpp"
#include "joint_kernels.hpp"
#include "mass_matrix_solve.hpp"
#include "modyn/algorithms/dynamics.hpp"

namespace modyn {

namespace {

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
const VectorX& abaCoupled(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                          ConstVectorRef tau, const BodyForces* fext) {
  data.ddq.setZero();
  data.nle = fext != nullptr ? rnea(model, data, q, v, data.ddq, *fext) : rnea(model, data, q, v, data.ddq);
  return detail::solveWithMassMatrix(model, data, q, tau, "aba");
}

const VectorX& abaImpl(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                       ConstVectorRef tau, const BodyForces* fext) {
  checkConfiguration(model, q);
  checkVelocity(model, v);
  checkVelocity(model, tau, "tau");
  if (fext != nullptr && static_cast<int>(fext->size()) != model.nbodies)
    throw ArgumentError("aba: external forces need one wrench per body (" + std::to_string(model.nbodies) +
                        "), got " + std::to_string(fext->size()));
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
    } else {  // free-flyer: S = identity
      const Matrix6& IA = data.IA[i];
      data.U.middleCols<6>(iv) = IA;
      data.Dinv[i] = IA.inverse();
      data.u.segment<6>(iv) = tau.segment<6>(iv) - data.pA[i].vector();
      if (parent == 0) continue;
      // S spans all motions: IA - U D^-1 U^T vanishes and the joint passes on
      // exactly its own wrench, pA + U D^-1 u = tau.
      Ia.setZero();
      pa = tau.segment<6>(iv);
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
      data.ddq.segment<6>(iv) =
          data.Dinv[i] * (data.u.segment<6>(iv) - data.U.middleCols<6>(iv).transpose() * apv);
      data.a[i] = ap + Motion::FromVector(data.ddq.segment<6>(iv));
    }
  }
  return data.ddq;
}

}  // namespace

const VectorX& aba(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v, ConstVectorRef tau) {
  return abaImpl(model, data, q, v, tau, nullptr);
}

const VectorX& aba(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v, ConstVectorRef tau,
                   const BodyForces& fext) {
  return abaImpl(model, data, q, v, tau, &fext);
}

}  // namespace modyn
