#pragma once
// Workspace of the algorithms, sized from a Model. Each algorithm family uses
// its own fields. The O(n) fields are sized by the constructor; the large ones
// (the mass matrix, O(nv^2), and the regressor, O(nv * nbodies)) by the first
// call of an algorithm that needs them, so that a Data of a 10,000-joint chain
// costs megabytes until one asks for its mass matrix. After that first call
// nothing here is resized.
#include <Eigen/Cholesky>
#include <Eigen/LU>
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
  // The derivatives of the dynamics and their workspace (computeRneaDerivatives,
  // computeAbaDerivatives); also reserves the mass matrix.
  void reserveDerivatives(const Model& model);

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

  // Derivatives of the dynamics (modyn/algorithms/derivatives.hpp; sized by
  // reserveDerivatives at their first call). Configuration derivatives are
  // along the tangent of q (q (+) dq, integrate), so all are nv x nv.
  MatrixX dtau_dq;   // d tau / d q of inverse dynamics (nv x nv)
  MatrixX dtau_dv;   // d tau / d v (nv x nv); d tau / d a is the mass matrix M
  MatrixX ddq_dq;    // d qdd / d q of forward dynamics (nv x nv)
  MatrixX ddq_dv;    // d qdd / d v (nv x nv)
  MatrixX ddq_dtau;  // d qdd / d tau = M^-1 (nv x nv)
  // Their workspace, world axes about the world origin: per body (nbodies
  // columns or entries) and per tree rate (nv_tree columns).
  struct DerivativeWork {
    Matrix6X ov;               // body twist (6 x nbodies)
    Matrix6X oa;               // body spatial acceleration, gravity included (6 x nbodies)
    Matrix6X of;               // joint wrench: the subtree's net force (6 x nbodies)
    Matrix6X oe;               // wrenches of springs and loads, summed over the subtree
    std::vector<Matrix6> oIc;  // composite inertia of the subtree (nbodies)
    std::vector<Matrix6> oBc;  // its velocity-product matrix, summed likewise (nbodies)
    Matrix6X S;                // motion subspace columns (6 x nv_tree)
    Matrix6X dS;               // v_parent x S: d S/dt of the joint's frame (6 x nv_tree)
    Matrix6X ddS;              // a_parent x S + v_parent x dS (6 x nv_tree)
    Matrix6X vS;               // (v_parent + v_body) x S: d a / d v of the subtree (6 x nv_tree)
    Matrix6X IS;               // oIc S (6 x nv_tree)
    Matrix6X BS;               // oBc^T S (6 x nv_tree)
    MatrixX dtau_dq_tree;      // over the tree coordinates (nv_tree^2; couplings only)
    MatrixX dtau_dv_tree;      // (nv_tree^2; couplings only)
  } deriv;

  // Regressors
  MatrixX Y;            // joint-torque regressor (nv x 10*(nbodies-1); reserveRegressor)
  VectorX dtau_dparam;  // one column of Y (nv)
  Matrix6X Jparam;      // kinematic parameter Jacobian (6 x 9*(nbodies-1))
  Matrix6X Jcomp;       // per component (6 x Model::component_parameter_names)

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
  // closure's rows for dependent joints); gamma_tree, the dependent joints'
  // accelerations at zero independent accelerations (nv_tree, zero off the
  // dependent entries); MG_tree, M_tree G (reserveMassMatrix).
  MatrixX G_tree;
  VectorX gamma_tree;
  MatrixX MG_tree;
  // Constraint forces (constraintForces, rodForces; sized when the model has
  // loops): per constraint (nc = Model::closure_rows), what it transmits (a
  // rod's tension, a spherical cut's force on its end b in world axes; 0 for
  // a redundant constraint, see ClosureGroup::keep); per element, a rod's
  // tension or a cut's force magnitude; the constraint rows over the tree
  // rates at the last call, the kept rows' columns of the dependent
  // coordinates (nd = Model::closure_dofs) and its factors.
  VectorX constraint_force;  // (nc) N
  VectorX rod_force;         // (nloops) N
  MatrixX K_loops;           // (nc x nv_tree)
  MatrixX K_dep;             // (nd x nd)
  Eigen::PartialPivLU<MatrixX> lu_loops;
  VectorX tau_dep;    // (nd) tau_tree over the dependent coordinates
  VectorX force_dep;  // (nd) the kept constraints' forces
  // Kinematic parameter Jacobian through the loops (sized with the loops):
  // the constraints' residuals per parameter (the kept ones first after the
  // re-solve), and the dependent coordinates' change.
  MatrixX Phi_param;  // (nc x 9*(nbodies-1))
  MatrixX dq_param;   // (nd x 9*(nbodies-1))
  MatrixX Phi_comp;   // the same per component (nc x component parameters)
  MatrixX dq_comp;    // (nd x component parameters)
  // Partial evaluations: the groups a body's pose needs (one mark per group),
  // and how many groups the last closure solved.
  std::vector<char> group_mark;
  int groups_solved = 0;
  // How far the last closure was from a singular configuration, where two
  // branches meet (1 far, 0 at one): the least over the loops solved of
  // sin(half the angle between the two roots) for a closed-form revolute loop,
  // half the roots' distance over the rod for a prismatic one, and the pivot
  // ratio of the block's Jacobian for a numeric one.
  double closure_margin = 1.0;
  int closure_margin_loop = -1;  // the loop (Model::loops) of that least margin
  Eigen::Matrix3Xd
      Jrod;  // velocity of a rod's middle per tree rate (3 x nv_tree; massive rods only)

  // Workspace of the numeric loop closure (sized when the model has a numeric
  // ClosureGroup). Newton starts each block from the reference configuration
  // q_ref, moved to first order by G_ref (q - q_ref): the result is a function
  // of q and the reference alone, whatever this Data evaluated before.
  // When Newton's method from there fails or lands on another branch (the
  // sign of the block's Jacobian determinant differs from the assembly's), the
  // closure is followed along the straight path from q_ref to q in 4, 16 and
  // then 64 steps. acceptClosure() makes the last solution the reference (a
  // simulation follows its branch that way); follow = true does that after
  // every solve.
  struct ClosureWork {
    VectorX q_ref;            // (nq_tree) reference configuration, Model::assembly_q_tree at first
    MatrixX G_ref;            // (nv_tree x nv) G_tree at q_ref
    VectorX dq;               // (nv) q - q_ref of the independent joints
    VectorX dq_way;           // (nv) q - q_ref during a continuation
    VectorX phi;              // (max block rows) constraint residuals of a block, m or rad
    VectorX phi_kept;         // (max block size) the kept constraints' residuals
    VectorX step;             // (max block size) Newton step
    VectorX q_save;           // (nq_tree) configuration before a step
    VectorX q_target;         // (nq_tree) the configuration asked for
    VectorX q_ref_kept;       // (nq_tree) q_ref during a continuation
    MatrixX G_ref_kept;       // (nv_tree x nv) G_ref during a continuation
    MatrixX K;                // (max block rows x nv_tree) constraint rows
    MatrixX rhs;              // (max block size x nv) right-hand sides of G
    MatrixX G_dep;            // (max block size x nv) the block's rows of G
    std::vector<MatrixX> Kd;  // per group: the block's own columns
    std::vector<Eigen::PartialPivLU<MatrixX>> lu;  // per group: factors of Kd
    int iterations = 0;                            // Newton iterations of the last solve
    bool follow = false;
    // false: no continuation; Newton's method from the reference alone, and
    // its failure is the closure's (workspace sampling, which starts each
    // step from a nearby solution, and fails fast where loops cannot close).
    bool continuation = true;
  } closure;
};

}  // namespace modyn
