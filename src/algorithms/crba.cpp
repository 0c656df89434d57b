// Composite-rigid-body algorithm: M(q) column by column, upper triangle, mirrored.
#include "closure/tree_coordinates.hpp"
#include "compile/model_joints.hpp"
#include "mass_matrix_solve.hpp"
#include "modyn/algorithms/dynamics.hpp"

namespace modyn {

const MatrixX& crba(const Model& model, Data& data, ConstVectorRef q) {
  checkData(model, data);
  checkConfiguration(model, q);
  data.reserveMassMatrix(model);
  const bool coupled = model.hasCouplings();
  const detail::TreeRef qt = detail::treeConfiguration(model, data, q);
  for (int i = 1; i < model.nbodies; ++i) {
    detail::jointPlacement(model, i, qt.data() + model.idx_q[i], data.liMi[i]);
    data.Ic[i] = RigidInertia(model.inertia[i]);
  }
  MatrixX& M = coupled ? data.M_tree : data.M;  // over the tree coordinates
  M.setZero();
  for (int i = model.nbodies - 1; i > 0; --i) {
    const int iv = model.idx_v[i];
    for (int k = 0; k < model.nv_joint[i]; ++k) {
      // F: the force needed to accelerate subtree i with unit joint rate k.
      Force F = data.Ic[i] * detail::jointAxisMotion(model, i, k);
      detail::jointForce(model, i, F, M.col(iv + k).data() + iv);
      for (int j = i; model.parent[j] > 0; j = model.parent[j]) {
        F = act(data.liMi[j], F);
        const int p = model.parent[j];
        detail::jointForce(model, p, F, M.col(iv + k).data() + model.idx_v[p]);
      }
    }
    if (coupled) {
      // Coupled joints sit after their descendants in the tree coordinates, so
      // (ancestor row, joint column) is not always above the diagonal: mirror
      // each joint's blocks with its ancestors here.
      for (int p = model.parent[i]; p > 0; p = model.parent[p])
        M.block(iv, model.idx_v[p], model.nv_joint[i], model.nv_joint[p]) =
            M.block(model.idx_v[p], iv, model.nv_joint[p], model.nv_joint[i]).transpose();
    }
    if (model.parent[i] > 0) data.Ic[model.parent[i]] += data.Ic[i].transformed(data.liMi[i]);
  }
  // Columns hold rows <= column (ancestors come first): mirror into the lower triangle.
  if (!coupled)
    for (int c = 0; c < model.nv; ++c)
      for (int r = c + 1; r < model.nv; ++r) M(r, c) = M(c, r);
  if (model.hasMassiveRods()) detail::addRodMiddleInertia(model, data, M);
  for (int i = 1; i < model.nbodies; ++i)  // reflected rotor inertia of the drives
    if (isScalar(model.joint_type[i])) M(model.idx_v[i], model.idx_v[i]) += model.armature[i];
  if (coupled) detail::foldMatrix(model, data, data.M_tree, data.M);
  return data.M;
}

namespace detail {
const VectorX& solveWithMassMatrix(const Model& model, Data& data, ConstVectorRef q,
                                   ConstVectorRef tau, const char* who) {
  crba(model, data, q);
  data.llt.compute(data.M);
  if (data.llt.info() != Eigen::Success)
    throw ArgumentError(std::string(who) + ": the inertia matrix of model '" + model.name +
                        "' is not positive definite at this configuration (a massless subtree?)");
  data.ddq = tau - data.nle;
  data.llt.solveInPlace(data.ddq);
  return data.ddq;
}
}  // namespace detail

const VectorX& forwardDynamicsCholesky(const Model& model, Data& data, ConstVectorRef q,
                                       ConstVectorRef v, ConstVectorRef tau) {
  checkData(model, data);
  checkVelocity(model, tau, "tau");
  nonLinearEffects(model, data, q, v);
  return detail::solveWithMassMatrix(model, data, q, tau, "forwardDynamicsCholesky");
}

}  // namespace modyn
