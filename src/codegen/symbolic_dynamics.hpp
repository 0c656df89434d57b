#pragma once
// modyn's tree algorithms written once more, on the symbolic scalar, for the
// code generator: the same recursions as src/algorithms/ (body axes, gravity
// as an upward acceleration of the world), unrolled over this model's bodies
// with its numbers as constants. Trees and mimic couplings; the generator
// refuses loops and body force elements (codegen.cpp says why).
#include <vector>

#include "codegen/symbolic_spatial.hpp"
#include "modyn/compile/model.hpp"

namespace modyn::codegen {

// The model's tree coordinates from the independent ones: coupled joints
// follow their masters (q: ratio q + offset; rates: ratio v).
std::vector<Sym> treeCoordinates(const Model& model, const std::vector<Sym>& q);
std::vector<Sym> treeRates(const Model& model, const std::vector<Sym>& v);

// parent_T_body of every body (index 0: the world, identity) at q_tree.
std::vector<STransform> jointPlacements(const Model& model, const std::vector<Sym>& q_tree);

// world_T_frame of every Model::frames entry.
std::vector<STransform> framePoses(const Model& model, const std::vector<STransform>& X);

// The world-aligned Jacobian of `frame` (6 x nv, row-major; rows [v; w] of
// the frame's origin in world axes), as the library's frameJacobian.
std::vector<Sym> frameJacobian(const Model& model, const std::vector<STransform>& X, int frame);

// tau (nv) = RNEA(q, v, a) with the model's gravity, drives and joint springs.
std::vector<Sym> rneaTau(const Model& model, const std::vector<STransform>& X,
                         const std::vector<Sym>& q_tree, const std::vector<Sym>& v_tree,
                         const std::vector<Sym>& a_tree);

// M (nv x nv, row-major) by the composite-rigid-body algorithm, the drives'
// reflected inertias on its diagonal.
std::vector<Sym> crbaMatrix(const Model& model, const std::vector<STransform>& X);

// x = M^-1 b by a Cholesky factorisation unrolled (M symmetric positive definite).
std::vector<Sym> choleskySolve(const std::vector<Sym>& M, const std::vector<Sym>& b, int n);

}  // namespace modyn::codegen
