#pragma once
// Workspace of the algorithms, sized once from a Model. Each algorithm family
// uses its own fields; nothing here is resized by an algorithm.
#include <Eigen/Cholesky>
#include <vector>

#include "modyn/compile/model.hpp"
#include "modyn/math/rigid_inertia.hpp"

namespace modyn {

struct Data {
  explicit Data(const Model& model);

  // Kinematics
  std::vector<Transform> liMi;  // parent_T_body (nbodies)
  std::vector<Transform> oMi;   // world_T_body (nbodies)
  std::vector<Motion> v;        // body twist in body axes at the body origin (nbodies)
  std::vector<Motion> a;        // body spatial acceleration, body axes (nbodies)
  std::vector<Transform> oMf;   // world_T_frame (nframes)
  Matrix6X J;                   // frame Jacobian (6 x nv)

  // Inverse dynamics
  std::vector<Force> f;  // wrench transmitted by the joint into each body, body axes (nbodies)
  VectorX tau;           // joint forces (nv)
  VectorX g;             // generalized gravity (nv)
  VectorX nle;           // nonlinear effects C v + g (nv)
  std::vector<Force> fel;  // wrenches of springs and loads on each body, body axes (nbodies)

  // Inertia matrix
  std::vector<RigidInertia> Ic;  // composite inertia of each subtree, body axes (nbodies)
  MatrixX M;                     // joint-space inertia matrix (nv x nv)
  Eigen::LLT<MatrixX> llt;       // Cholesky factor of M (forwardDynamicsCholesky)

  // Articulated-body algorithm
  std::vector<Matrix6> IA;  // articulated inertia, body axes (nbodies)
  std::vector<Force> pA;    // articulated bias force, body axes (nbodies)
  std::vector<Motion> c;    // velocity-product acceleration v x (S qdot) (nbodies)
  Matrix6X U;               // IA * S per joint column (6 x nv)
  std::vector<Matrix6> Dinv;  // (S^T IA S)^-1, top-left nv_joint block used (nbodies)
  VectorX u;                // tau - S^T pA (nv)
  VectorX ddq;              // joint accelerations (nv)

  // Regressors
  MatrixX Y;              // joint-torque regressor (nv x 10*(nbodies-1))
  VectorX dtau_dparam;    // one column of Y (nv)
  Matrix6X Jparam;        // kinematic parameter Jacobian (6 x 9*(nbodies-1))

  // Coupled joints (Model::couplings; all empty when the model has none): the
  // inputs expanded to tree coordinates, and the algorithms' results over the
  // tree coordinates before they are folded onto the independent ones.
  VectorX q_tree;     // (nq_tree)
  VectorX v_tree;     // (nv_tree)
  VectorX a_tree;     // (nv_tree)
  VectorX tau_tree;   // (nv_tree)
  MatrixX M_tree;     // (nv_tree x nv_tree)
  Matrix6X J_tree;    // (6 x nv_tree)
  MatrixX Y_tree;     // (nv_tree x 10*(nbodies-1))
  // Closed loops (empty without): G_tree = d q_tree / d q at the configuration
  // last solved (nv_tree x nv; identity rows for q, the ratio for mimics, the
  // closure's rows for dependent joints); loop_gamma, each loop's dependent
  // acceleration at zero independent acceleration (nloops); MG_tree, M_tree G.
  MatrixX G_tree;
  VectorX loop_gamma;
  MatrixX MG_tree;
  Eigen::Matrix3Xd Jrod;  // velocity of a rod's middle per tree rate (3 x nv_tree; massive rods only)
};

}  // namespace modyn
