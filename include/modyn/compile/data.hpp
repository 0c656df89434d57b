#pragma once
// Workspace of the algorithms, sized from a Model. Each algorithm family uses
// its own fields. The O(n) fields are sized by the constructor; the large ones
// (the mass matrix, O(nv^2), and the regressor, O(nv * nbodies)) by the first
// call of an algorithm that needs them, so that a Data of a 10,000-joint chain
// costs megabytes until one asks for its mass matrix. After that first call
// nothing here is resized.
#include <Eigen/Cholesky>
#include <cstdint>
#include <vector>

#include "modyn/compile/model.hpp"
#include "modyn/math/rigid_inertia.hpp"

namespace modyn {

struct Data {
  explicit Data(const Model& model);

  // Model::id of the model this Data was made for: every algorithm checks it
  // (checkData), so a Data of another model, or of the model before it was
  // re-initialised, is an ArgumentError instead of a read past a buffer.
  std::uint64_t model_id = 0;

  // Size the large workspaces (no-ops once sized): M, llt, M_tree, MG_tree
  // (crba and the solvers that use it) and Y, Y_tree (the regressor).
  void reserveMassMatrix(const Model& model);
  void reserveRegressor(const Model& model);

  // Scratch of the partial evaluations: a support path, root first (nbodies).
  std::vector<int> path;

  // Kinematics
  std::vector<Transform> liMi;  // parent_T_body (nbodies)
  std::vector<Transform> oMi;   // world_T_body (nbodies)
  std::vector<Motion> v;        // body twist in body axes at the body origin (nbodies)
  std::vector<Motion> a;        // body spatial acceleration, body axes (nbodies)
  std::vector<Transform> oMf;   // world_T_frame (nframes)
  Matrix6X J;                   // frame Jacobian (6 x nv)

  // Inverse dynamics
  std::vector<Force> f;    // wrench transmitted by the joint into each body, body axes (nbodies)
  VectorX tau;             // joint forces (nv)
  VectorX g;               // generalized gravity (nv)
  VectorX nle;             // nonlinear effects C v + g (nv)
  std::vector<Force> fel;  // wrenches of springs and loads on each body, body axes (nbodies)

  // Inertia matrix
  std::vector<RigidInertia> Ic;  // composite inertia of each subtree, body axes (nbodies)
  MatrixX M;                     // joint-space inertia matrix (nv x nv; reserveMassMatrix)
  Eigen::LLT<MatrixX> llt;  // Cholesky factor of M (forwardDynamicsCholesky; reserveMassMatrix)

  // Articulated-body algorithm
  std::vector<Matrix6> IA;    // articulated inertia, body axes (nbodies)
  std::vector<Force> pA;      // articulated bias force, body axes (nbodies)
  std::vector<Motion> c;      // velocity-product acceleration v x (S qdot) (nbodies)
  Matrix6X U;                 // IA * S per joint column (6 x nv)
  std::vector<Matrix6> Dinv;  // (S^T IA S)^-1, top-left nv_joint block used (nbodies)
  VectorX u;                  // tau - S^T pA (nv)
  VectorX ddq;                // joint accelerations (nv)

  // Regressors
  MatrixX Y;            // joint-torque regressor (nv x 10*(nbodies-1); reserveRegressor)
  VectorX dtau_dparam;  // one column of Y (nv)
  Matrix6X Jparam;      // kinematic parameter Jacobian (6 x 9*(nbodies-1))

  // Coupled joints (Model::couplings; all empty when the model has none): the
  // inputs expanded to tree coordinates, and the algorithms' results over the
  // tree coordinates before they are folded onto the independent ones.
  VectorX q_tree;    // (nq_tree)
  VectorX v_tree;    // (nv_tree)
  VectorX a_tree;    // (nv_tree)
  VectorX tau_tree;  // (nv_tree)
  MatrixX M_tree;    // (nv_tree x nv_tree; reserveMassMatrix)
  Matrix6X J_tree;   // (6 x nv_tree)
  MatrixX Y_tree;    // (nv_tree x 10*(nbodies-1); reserveRegressor)
  // Closed loops (empty without): G_tree = d q_tree / d q at the configuration
  // last solved (nv_tree x nv; identity rows for q, the ratio for mimics, the
  // closure's rows for dependent joints); loop_gamma, each loop's dependent
  // acceleration at zero independent acceleration (nloops); MG_tree, M_tree G
  // (reserveMassMatrix).
  MatrixX G_tree;
  VectorX loop_gamma;
  MatrixX MG_tree;
  Eigen::Matrix3Xd
      Jrod;  // velocity of a rod's middle per tree rate (3 x nv_tree; massive rods only)
};

}  // namespace modyn
