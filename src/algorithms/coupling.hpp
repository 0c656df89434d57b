#pragma once
// Coupled (mimic) joints inside the algorithms. Every joint kernel indexes the
// tree coordinates (Model::idx_q, idx_v), whose first nq (nv) entries are the
// independent coordinates and whose rest are the coupled joints'. Inputs are
// expanded, q_tree = [q; ratio q_master + offset], v_tree = G v with
// G = d q_tree / d q; results over the tree coordinates are folded back with G^T
// (virtual work: tau = G^T tau_tree, M = G^T M_tree G, J = J_tree G).
// Without couplings the tree coordinates are the inputs themselves: no copy.
#include "modyn/algorithms/kinematics.hpp"

namespace modyn::detail {

using TreeRef = Eigen::Ref<const VectorX>;

inline TreeRef treeConfiguration(const Model& m, Data& d, ConstVectorRef q) {
  if (!m.hasCouplings()) return q;
  d.q_tree.head(m.nq) = q;
  for (const JointCoupling& c : m.couplings) d.q_tree(c.q) = c.ratio * q(c.q_master) + c.offset;
  return d.q_tree;
}

// Velocities and accelerations alike (G is constant): into `buffer` (nv_tree).
inline TreeRef treeMotion(const Model& m, VectorX& buffer, ConstVectorRef v) {
  if (!m.hasCouplings()) return v;
  buffer.head(m.nv) = v;
  for (const JointCoupling& c : m.couplings) buffer(c.v) = c.ratio * v(c.v_master);
  return buffer;
}

// The coordinate of one joint (its first entry) from the independent q.
inline double treeCoordinate(const Model& m, ConstVectorRef q, int body) {
  if (!m.isCoupled(body)) return q(m.idx_q[body]);
  for (const JointCoupling& c : m.couplings)
    if (c.body == body) return c.ratio * q(c.q_master) + c.offset;
  return 0.0;  // not reached: every coupled body has its coupling
}

// out (nv) = G^T tree (nv_tree): generalized forces.
inline void foldForces(const Model& m, const VectorX& tree, VectorX& out) {
  out = tree.head(m.nv);
  for (const JointCoupling& c : m.couplings) out(c.v_master) += c.ratio * tree(c.v);
}

// out (6 x nv) = tree (6 x nv_tree) G: Jacobians.
inline void foldColumns(const Model& m, const Matrix6X& tree, Matrix6X& out) {
  out = tree.leftCols(m.nv);
  for (const JointCoupling& c : m.couplings) out.col(c.v_master) += c.ratio * tree.col(c.v);
}

// out (nv x k) = G^T tree (nv_tree x k): regressors.
inline void foldRows(const Model& m, const MatrixX& tree, MatrixX& out) {
  out = tree.topRows(m.nv);
  for (const JointCoupling& c : m.couplings) out.row(c.v_master) += c.ratio * tree.row(c.v);
}

// out (nv x nv) = G^T tree G: the inertia matrix.
inline void foldMatrix(const Model& m, const MatrixX& tree, MatrixX& out) {
  const int n = m.nv;
  out = tree.topLeftCorner(n, n);
  for (const JointCoupling& c : m.couplings) {
    out.col(c.v_master) += c.ratio * tree.col(c.v).head(n);
    out.row(c.v_master) += c.ratio * tree.row(c.v).head(n);
  }
  for (const JointCoupling& a : m.couplings)
    for (const JointCoupling& b : m.couplings) out(a.v_master, b.v_master) += a.ratio * b.ratio * tree(a.v, b.v);
}

}  // namespace modyn::detail
