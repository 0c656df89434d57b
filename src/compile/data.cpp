#include "modyn/compile/data.hpp"

namespace modyn {

Data::Data(const Model& model)
    : model_id(model.id),
      path(model.nbodies),
      liMi(model.nbodies),
      oMi(model.nbodies),
      v(model.nbodies),
      a(model.nbodies),
      oMf(model.frames.size()),
      J(Matrix6X::Zero(6, model.nv)),
      f(model.nbodies),
      tau(VectorX::Zero(model.nv)),
      g(VectorX::Zero(model.nv)),
      nle(VectorX::Zero(model.nv)),
      fel(model.nbodies),
      Ic(model.nbodies),
      IA(model.nbodies, Matrix6::Zero()),
      pA(model.nbodies),
      c(model.nbodies),
      U(Matrix6X::Zero(6, model.nv)),
      Dinv(model.nbodies, Matrix6::Zero()),
      u(VectorX::Zero(model.nv)),
      ddq(VectorX::Zero(model.nv)),
      dtau_dparam(VectorX::Zero(model.nv)),
      Jparam(Matrix6X::Zero(6, 9 * Eigen::Index{model.nbodies - 1})) {
  if (!model.hasCouplings()) return;
  const int nt = model.nv_tree;
  q_tree = VectorX::Zero(model.nq_tree);
  v_tree = VectorX::Zero(nt);
  a_tree = VectorX::Zero(nt);
  tau_tree = VectorX::Zero(nt);
  J_tree = Matrix6X::Zero(6, nt);
  if (model.loops.empty()) return;
  G_tree = MatrixX::Zero(nt, model.nv);
  G_tree.topRows(model.nv).setIdentity();
  for (const JointCoupling& c : model.couplings) G_tree(c.v, c.v_master) = c.ratio;
  loop_gamma = VectorX::Zero(static_cast<Eigen::Index>(model.loops.size()));
  if (model.hasMassiveRods()) Jrod = Eigen::Matrix3Xd::Zero(3, nt);
}

void Data::reserveMassMatrix(const Model& model) {
  if (M.rows() == model.nv && M.cols() == model.nv) return;
  // A factorisation of the identity sizes the Cholesky workspace (assigning
  // LLT(nv) would copy its uninitialised status, undefined behaviour).
  M = MatrixX::Identity(model.nv, model.nv);
  llt.compute(M);
  M.setZero();
  if (!model.hasCouplings()) return;
  M_tree = MatrixX::Zero(model.nv_tree, model.nv_tree);
  if (!model.loops.empty()) MG_tree = MatrixX::Zero(model.nv_tree, model.nv);
}

void Data::reserveRegressor(const Model& model) {
  const Eigen::Index cols = 10 * Eigen::Index(model.nbodies - 1);
  if (Y.rows() == model.nv && Y.cols() == cols) return;
  Y = MatrixX::Zero(model.nv, cols);
  if (model.hasCouplings()) Y_tree = MatrixX::Zero(model.nv_tree, cols);
}

}  // namespace modyn
