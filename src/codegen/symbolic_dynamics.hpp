#pragma once
// modyn's tree algorithms written once more, on the symbolic scalar, for the
// code generator: the same recursions as src/algorithms/ (body axes, gravity
// as an upward acceleration of the world), unrolled over this model's bodies
// with its numbers as constants. They work in the tree coordinates; the
// results are folded onto the independent ones with G = d q_tree / d q
// (couplingMap for mimic couplings; with loops, the derivatives of
// closedTreeCoordinates).
#include <vector>

#include "codegen/symbolic_spatial.hpp"
#include "modyn/compile/model.hpp"

namespace modyn::codegen {

// The model's tree coordinates from the independent ones: coupled joints
// follow their masters (q: ratio q + offset; rates: ratio v).
std::vector<Sym> treeCoordinates(const Model& model, const std::vector<Sym>& q);
std::vector<Sym> treeRates(const Model& model, const std::vector<Sym>& v);
// The same with each analytic loop's dependent joint in closed form, group by
// group (as src/closure/loop_closure.cpp; the branch chosen at the assembly).
std::vector<Sym> closedTreeCoordinates(const Model& model, const std::vector<Sym>& q);

// G of the mimic couplings (nv_tree x nv, row-major, constant).
std::vector<Sym> couplingMap(const Model& model);
// G^T tree (n), tree (rows x nv_tree, row-major) G, G^T tree G (n x n, symmetric).
std::vector<Sym> foldVector(const std::vector<Sym>& G, const std::vector<Sym>& tree, int n);
std::vector<Sym> foldColumns(const std::vector<Sym>& G, const std::vector<Sym>& tree, int rows,
                             int n);
std::vector<Sym> foldMatrix(const std::vector<Sym>& G, const std::vector<Sym>& tree, int n);

// parent_T_body of every body (index 0: the world, identity) at q_tree.
std::vector<STransform> jointPlacements(const Model& model, const std::vector<Sym>& q_tree);

// world_T_frame of every Model::frames entry.
std::vector<STransform> framePoses(const Model& model, const std::vector<STransform>& X);

// The world-aligned Jacobian of `frame` over the tree coordinates (6 x nv_tree, row-major; rows [v;
// w] of the frame's origin in world axes), as the library's frameJacobian.
std::vector<Sym> frameJacobian(const Model& model, const std::vector<STransform>& X, int frame);

// tau_tree (nv_tree) = RNEA(q, v, a) with the model's gravity, drives and joint springs.
std::vector<Sym> rneaTau(const Model& model, const std::vector<STransform>& X,
                         const std::vector<Sym>& q_tree, const std::vector<Sym>& v_tree,
                         const std::vector<Sym>& a_tree);

// M_tree (nv_tree x nv_tree, row-major) by the composite-rigid-body algorithm,
// the drives' reflected inertias on its diagonal.
std::vector<Sym> crbaMatrix(const Model& model, const std::vector<STransform>& X);

// x = M^-1 b by a Cholesky factorisation unrolled (M symmetric positive definite).
std::vector<Sym> choleskySolve(const std::vector<Sym>& M, const std::vector<Sym>& b, int n);

}  // namespace modyn::codegen
