#pragma once
// Coupled (mimic) joints inside the algorithms. Every joint kernel indexes the
// tree coordinates (Model::idx_q, idx_v), whose first nq (nv) entries are the
// independent coordinates and whose rest are the coupled joints'. Inputs are
// expanded, q_tree = [q; ratio q_master + offset], v_tree = G v with
// G = d q_tree / d q; results over the tree coordinates are folded back with G^T
// (virtual work: tau = G^T tau_tree, M = G^T M_tree G, J = J_tree G).
// Closed loops add dependent joints solved from the loop closures: their rows
// of G depend on q (data.G_tree), and their accelerations add a velocity term
// (data.gamma_tree).
// Without couplings the tree coordinates are the inputs themselves: no copy.
#include "closure/loop_closure.hpp"
#include "modyn/compile/data.hpp"

namespace modyn::detail {

using TreeRef = Eigen::Ref<const VectorX>;

inline TreeRef treeConfiguration(const Model& m, Data& d, ConstVectorRef q) {
  if (!m.hasCouplings()) return q;
  d.q_tree.head(m.nq) = q;
  for (const JointCoupling& c : m.couplings) d.q_tree(c.q) = c.ratio * q(c.q_master) + c.offset;
  if (!m.loops.empty()) solveLoopPositions(m, d);
  return d.q_tree;
}

// The configuration as far as the pose of `body` needs it: the loops its
// support depends on only (the other dependent entries are left stale, so
// only the support's bodies may be read afterwards).
inline TreeRef treeConfigurationFor(const Model& m, Data& d, ConstVectorRef q, int body) {
  if (!m.hasCouplings()) return q;
  d.q_tree.head(m.nq) = q;
  for (const JointCoupling& c : m.couplings) d.q_tree(c.q) = c.ratio * q(c.q_master) + c.offset;
  if (!m.loops.empty()) solveLoopPositionsFor(m, d, body);
  return d.q_tree;
}

// Velocities: into data.v_tree (nv_tree). Needs the configuration expanded first.
inline TreeRef treeVelocity(const Model& m, Data& d, ConstVectorRef v) {
  if (!m.hasCouplings()) return v;
  d.v_tree.head(m.nv) = v;
  for (const JointCoupling& c : m.couplings) d.v_tree(c.v) = c.ratio * v(c.v_master);
  if (!m.loops.empty()) solveLoopRates(m, d, v, d.v_tree);
  return d.v_tree;
}

// Accelerations: into data.a_tree (nv_tree). Needs the velocities expanded first.
inline TreeRef treeAcceleration(const Model& m, Data& d, ConstVectorRef a) {
  if (!m.hasCouplings()) return a;
  d.a_tree.head(m.nv) = a;
  for (const JointCoupling& c : m.couplings) d.a_tree(c.v) = c.ratio * a(c.v_master);
  if (!m.loops.empty()) solveLoopAccelerations(m, d, a, d.a_tree);
  return d.a_tree;
}

// The coordinate of one joint (its first entry) from the independent q; for
// a loop's dependent joint, the value last solved into data.q_tree.
inline double treeCoordinate(const Model& m, const Data& d, ConstVectorRef q, int body) {
  if (!m.isCoupled(body)) return q(m.idx_q[body]);
  if (m.isDependent(body)) return d.q_tree(m.idx_q[body]);
  for (const JointCoupling& c : m.couplings)
    if (c.body == body) return c.ratio * q(c.q_master) + c.offset;
  return 0.0;  // not reached: every coupled body has its coupling
}

// The folds below apply G^T (or G) to results over the tree coordinates. With
// mimic couplings only, G is sparse (one ratio per coupled joint) and applied
// entry by entry; with loops its dependent rows are dense and G is data.G_tree.

// out (nv) = G^T tree (nv_tree): generalized forces.
inline void foldForces(const Model& m, const Data& d, const VectorX& tree, VectorX& out) {
  if (!m.loops.empty()) {
    out.noalias() = d.G_tree.transpose().lazyProduct(tree);
    return;
  }
  out = tree.head(m.nv);
  for (const JointCoupling& c : m.couplings) out(c.v_master) += c.ratio * tree(c.v);
}

// out (6 x nv) = tree (6 x nv_tree) G: Jacobians.
inline void foldColumns(const Model& m, const Data& d, const Matrix6X& tree, Matrix6X& out) {
  if (!m.loops.empty()) {
    out.noalias() = tree.lazyProduct(d.G_tree);
    return;
  }
  out = tree.leftCols(m.nv);
  for (const JointCoupling& c : m.couplings) out.col(c.v_master) += c.ratio * tree.col(c.v);
}

// out (nv x k) = G^T tree (nv_tree x k): regressors.
inline void foldRows(const Model& m, const Data& d, const MatrixX& tree, MatrixX& out) {
  if (!m.loops.empty()) {
    out.noalias() = d.G_tree.transpose().lazyProduct(tree);
    return;
  }
  out = tree.topRows(m.nv);
  for (const JointCoupling& c : m.couplings) out.row(c.v_master) += c.ratio * tree.row(c.v);
}

// out (nv x nv) = G^T tree G: the inertia matrix.
inline void foldMatrix(const Model& m, Data& d, const MatrixX& tree, MatrixX& out) {
  if (!m.loops.empty()) {
    d.MG_tree.noalias() = tree.lazyProduct(d.G_tree);
    out.noalias() = d.G_tree.transpose().lazyProduct(d.MG_tree);
    return;
  }
  const int n = m.nv;
  out = tree.topLeftCorner(n, n);
  for (const JointCoupling& c : m.couplings) {
    out.col(c.v_master) += c.ratio * tree.col(c.v).head(n);
    out.row(c.v_master) += c.ratio * tree.row(c.v).head(n);
  }
  for (const JointCoupling& a : m.couplings)
    for (const JointCoupling& b : m.couplings)
      out(a.v_master, b.v_master) += a.ratio * b.ratio * tree(a.v, b.v);
}

}  // namespace modyn::detail
