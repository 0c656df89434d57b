#pragma once
// Configuration-independent dynamics of tree-structured robots in closed form
// (docs/modular.md#configuration-independent-dynamics): Newton-Euler on se(3)
// written with the kinematic graph's accessibility matrix, the same formula for
// every assembly,
//
//   M(q) qdd + C(q, qd) qd + N(q) + friction(qd) = tau,
//   M = S^T G^T I G S + diag(armature),
//   C = S^T G^T (I Gdot + Cb(V) G) S,          Gdot = -G ad(S qd) P G,
//   N = S^T G^T I G B a0 + stiffness (q - rest),
//
// with link frames and twists of the local POE model: S = diag(s_i) (6n x n),
// I = diag(I_i) (link spatial inertias), P the 6n x 6n block matrix with
// P_{i,p(i)} = Ad(T_{p(i),i}^-1), G = (1 - P)^-1 whose block (i, j) is
// A_ij Ad(T_ij) for the accessibility matrix A (A_ij = 1 when joint j is on the
// path from the base to link i), V = G S qd the link twists, Cb(V) = diag(I_i
// ad(V_i) - ad(V_i)^T I_i) (skew: so Mdot - 2C is skew-symmetric), B a0 the
// base's gravity acceleration carried to the links next to it.
#include <Eigen/Core>

#include "modyn/modular/poe.hpp"

namespace modyn::modular {

struct ClosedFormDynamics {
  Eigen::MatrixXi A;  // n x n accessibility matrix
  MatrixX G;          // 6n x 6n
  MatrixX M;          // n x n mass matrix (with the drives' reflected rotor inertia)
  MatrixX C;          // n x n Coriolis and centrifugal matrix
  VectorX N;          // gravity and joint springs
  VectorX friction;   // damping qd + coulomb sign(qd)
};

// n x n accessibility matrix of a POE tree.
Eigen::MatrixXi accessibilityMatrix(const PoeModel& poe);

// M, C, N (and friction) at (q, qd). Dense matrices (allocates; for analysis,
// not for control loops, where rnea/crba/aba are the O(n) algorithms).
ClosedFormDynamics closedFormDynamics(const PoeModel& poe, ConstVectorRef q, ConstVectorRef qd);

}  // namespace modyn::modular
