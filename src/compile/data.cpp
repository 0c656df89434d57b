#include "modyn/compile/data.hpp"

#include <algorithm>
#include <initializer_list>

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
      Jparam(Matrix6X::Zero(6, 9 * Eigen::Index{model.nbodies - 1})),
      Jcomp(Matrix6X::Zero(6, static_cast<Eigen::Index>(model.component_parameter_names.size()))) {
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
  gamma_tree = VectorX::Zero(nt);
  group_mark.assign(model.closure_groups.size(), 0);
  const auto nl = static_cast<Eigen::Index>(model.closure_rows);
  rod_force = VectorX::Zero(static_cast<Eigen::Index>(model.loops.size()));
  constraint_force = VectorX::Zero(nl);
  K_loops = MatrixX::Zero(nl, nt);
  const auto nd = static_cast<Eigen::Index>(model.closure_dofs);
  K_dep = MatrixX::Identity(nd, nd);
  lu_loops = Eigen::PartialPivLU<MatrixX>(nd);
  lu_loops.compute(K_dep);  // sizes its workspace
  tau_dep = VectorX::Zero(nd);
  force_dep = VectorX::Zero(nd);
  Phi_param = MatrixX::Zero(nl, 9 * Eigen::Index{model.nbodies - 1});
  dq_param = MatrixX::Zero(nd, 9 * Eigen::Index{model.nbodies - 1});
  Phi_comp = MatrixX::Zero(nl, Jcomp.cols());
  dq_comp = MatrixX::Zero(nd, Jcomp.cols());
  if (model.hasMassiveRods()) Jrod = Eigen::Matrix3Xd::Zero(3, nt);
  int most = 0, most_rows = 0;
  for (const ClosureGroup& g : model.closure_groups)
    if (!g.analytic) {
      most = std::max(most, g.ndofs);
      most_rows = std::max(most_rows, g.rows);
    }
  if (most == 0) return;
  closure.q_ref = model.assembly_q_tree;
  closure.G_ref = model.assembly_G;
  closure.dq = VectorX::Zero(model.nv);
  closure.dq_way = VectorX::Zero(model.nv);
  closure.phi = VectorX::Zero(most_rows);
  closure.phi_kept = VectorX::Zero(most);
  closure.step = VectorX::Zero(most);
  closure.q_save = VectorX::Zero(model.nq_tree);
  closure.q_target = VectorX::Zero(model.nq_tree);
  closure.q_ref_kept = VectorX::Zero(model.nq_tree);
  closure.G_ref_kept = MatrixX::Zero(nt, model.nv);
  closure.K = MatrixX::Zero(most_rows, nt);
  closure.rhs = MatrixX::Zero(most, model.nv);
  closure.G_dep = MatrixX::Zero(most, model.nv);
  for (const ClosureGroup& g : model.closure_groups) {
    const int n = g.analytic ? 0 : g.ndofs;
    closure.Kd.emplace_back(MatrixX::Identity(n, n));
    closure.lu.emplace_back(n);
    if (n > 0) closure.lu.back().compute(closure.Kd.back());  // sizes its workspace
  }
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

void Data::reserveDerivatives(const Model& model) {
  reserveMassMatrix(model);
  const int n = model.nv;
  if (dtau_dq.rows() == n && dtau_dq.cols() == n) return;
  for (MatrixX* m : {&dtau_dq, &dtau_dv, &ddq_dq, &ddq_dv, &ddq_dtau}) *m = MatrixX::Zero(n, n);
  DerivativeWork& w = deriv;
  const int nb = model.nbodies, nt = model.nv_tree;
  for (Matrix6X* m : {&w.ov, &w.oa, &w.of, &w.oe}) *m = Matrix6X::Zero(6, nb);
  w.oIc.assign(static_cast<size_t>(nb), Matrix6::Zero());
  w.oBc.assign(static_cast<size_t>(nb), Matrix6::Zero());
  for (Matrix6X* m : {&w.S, &w.dS, &w.ddS, &w.vS, &w.IS, &w.BS}) *m = Matrix6X::Zero(6, nt);
  if (!model.hasCouplings()) return;
  for (MatrixX* m : {&w.dtau_dq_tree, &w.dtau_dv_tree}) *m = MatrixX::Zero(nt, nt);
}

}  // namespace modyn
