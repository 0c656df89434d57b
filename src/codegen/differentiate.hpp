#pragma once
// Forward-mode differentiation on the expression graph: the derivatives of
// some outputs with respect to one input, as new nodes of the same graph
// (so they fold and share subexpressions like everything else). For the
// generated derivatives of the dynamics.
#include <vector>

#include "codegen/expression.hpp"

namespace modyn::codegen {

// d outputs / d x, with x an Input node. The nodes in `held` are held
// constant: their derivative is zero whatever they are computed from (a
// partial derivative at a fixed intermediate, e.g. d tau / d q at fixed a
// when a is itself a function of q).
std::vector<Sym> derivative(ExpressionGraph& graph, const std::vector<Sym>& outputs, const Sym& x,
                            const std::vector<Sym>& held = {});

// The derivative of the outputs along a direction: sum_k value_k d / d input_k
// (e.g. the time derivative, inputs q with values v).
struct Seed {
  Sym input;  // an Input node
  Sym value;
};
std::vector<Sym> directionalDerivative(ExpressionGraph& graph, const std::vector<Sym>& outputs,
                                       const std::vector<Seed>& seeds,
                                       const std::vector<Sym>& held = {});

}  // namespace modyn::codegen
