#pragma once
// Forward dynamics through the inertia matrix, shared by forwardDynamicsCholesky
// and the ABA of coupled and closed-loop models.
#include "modyn/algorithms/dynamics.hpp"

namespace modyn::detail {

// ddq = M(q)^-1 (tau - data.nle), with data.nle already set; runs crba(q) and
// the Cholesky factorization into data.llt; fills and returns data.ddq. Throws
// ArgumentError (naming `who`) when M is not positive definite.
const VectorX& solveWithMassMatrix(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef tau,
                                   const char* who);

}  // namespace modyn::detail
