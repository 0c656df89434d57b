#pragma once
// Closed loops through connecting rods, solved group by group in
// Model::closure_groups order: in closed form one dependent joint at a time
// (loop_closure.cpp) or numerically (numeric_closure.cpp). Used by the
// tree-coordinate expansion (tree_coordinates.hpp) and by compile (branches, lengths).
#include "modyn/compile/data.hpp"

namespace modyn::detail {

using RowVectorX = Eigen::Matrix<double, 1, Eigen::Dynamic>;

// Both take the joint placements from data.liMi (every joint of the loop's
// support paths; for solveLoopJoint, the dependent joint's may be stale) and
// overwrite data.oMi on the two ends' support paths.
// Distance of the rod's ends.
double loopEndDistance(const Model& m, Data& d, const LoopClosure& l);
// The dependent joint's value closing loop `l` given every other joint; the
// root `branch` (+1/-1), the other in *other_root. Throws ClosureError when
// the rod cannot close the loop.
double solveLoopJoint(const Model& m, Data& d, const LoopClosure& l, int branch,
                      double* other_root);
// The loop's dependent joint set to q: its entry of data.q_tree and its placement.
void setLoopJoint(const Model& m, Data& d, const LoopClosure& l, double q);

// All loops in order: the dependent entries of data.q_tree (its independent and
// mimic entries already set) and their rows of data.G_tree. Leaves every
// joint's placement in data.liMi.
void solveLoopPositions(const Model& m, Data& d);
// Only the groups that the pose of `body` needs (those solving dependent
// joints on its support, and the groups those need): the other dependent
// entries of data.q_tree and rows of data.G_tree are left as they were.
void solveLoopPositionsFor(const Model& m, Data& d, int body);
// Every element's constraint rows over the tree rates (constraint_rows.hpp),
// at the poses in data.oMi (all bodies), into data.K_loops (Model::closure_rows
// rows, LoopClosure::row first); the kept rows' columns of the dependent
// coordinates, group by group (see forEachKeptRow, forEachDependentColumn),
// into data.K_dep.
void loopConstraintRows(const Model& m, Data& d);
// The constraint of each row of data.K_dep, in order: calls f(row of K_dep,
// row of K_loops) for the kept constraints (ClosureGroup::keep), group by group.
template <class F>
void forEachKeptRow(const Model& m, F&& f) {
  for (const ClosureGroup& g : m.closure_groups)
    for (size_t r = 0; r < g.keep.size(); ++r)
      f(Eigen::Index{g.dep_row} + static_cast<Eigen::Index>(r), Eigen::Index{g.row + g.keep[r]});
}
// The tree velocity index of each column of data.K_dep, in order: calls
// f(column, tree index).
template <class F>
void forEachDependentColumn(const Model& m, F&& f) {
  Eigen::Index j = 0;
  for (const ClosureGroup& g : m.closure_groups)
    for (int b : g.bodies)
      for (int c = 0; c < m.nv_joint[b]; ++c, ++j) f(j, m.idx_v[b] + c);
}
// The last solution becomes the numeric closure's reference (data.closure).
void acceptClosureReference(Data& d);
// Dependent entries of v_tree = G_tree v.
void solveLoopRates(const Model& m, const Data& d, ConstVectorRef v, VectorX& v_tree);
// Dependent entries of a_tree = G_tree a + gamma, given v_tree (all entries)
// in d.v_tree and the placements of solveLoopPositions in d.liMi (callers
// expand the configuration, velocities and accelerations in that order, with
// nothing in between that sets d.liMi from another configuration); fills
// d.gamma_tree.
void solveLoopAccelerations(const Model& m, Data& d, ConstVectorRef a, VectorX& a_tree);

// The middle third of massive rods (2 m / 3 at the mean of the ends; the end
// thirds are in the end bodies' inertias):
// RNEA: its d'Alembert force, half at each end, added to data.f (body axes),
// from the body twists and accelerations (with -gravity) in data.v, data.a.
void addRodMiddleForces(const Model& m, Data& d);
// CRBA: (2 m / 3) Jc^T Jc added to M_tree, from data.liMi (fills data.oMi).
void addRodMiddleInertia(const Model& m, Data& d, MatrixX& M_tree);
// Energies from data.oMi and data.v (after forwardKinematics).
double rodMiddleKineticEnergy(const Model& m, const Data& d);
double rodMiddlePotentialEnergy(const Model& m, const Data& d);

}  // namespace modyn::detail
