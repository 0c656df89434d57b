#pragma once
// Rigid-body dynamics of tree models: M(q) qdd + h(q, qdot) = tau + J^T f_ext.
// Each function says which Data fields it fills; all allocate nothing.
#include <vector>

#include "modyn/algorithms/kinematics.hpp"

namespace modyn {

// External wrenches, one per body (nbodies), in body axes at the body origin,
// acting ON the body. Build one with ExternalForces, below.
using BodyForces = std::vector<Force>;

// Recursive Newton-Euler inverse dynamics tau(q, v, a) with model.gravity.
// Fills data.oMi, liMi, v, a (kinematics, gravity excluded from a), data.f
// (joint wrenches, body axes) and data.tau, which it returns.
const VectorX& rnea(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                    ConstVectorRef a);
const VectorX& rnea(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                    ConstVectorRef a, const BodyForces& fext);
// What each loop-closing element transmits in the motion (q, v, a) of the
// independent coordinates (after forward dynamics: a = the accelerations
// aba() returned), per constraint (Model::closure_rows entries, element l's
// from LoopClosure::row): a connecting rod's axial force, N, tension
// positive; a spherical cut joint's force on the body at its frame_a2 end,
// world axes, N (3 entries); a rigid cut joint's force and then moment on
// that body, about the cut's origin, world axes, N and N m (6 entries). Runs rnea: the dependent
// joints are passive, so their rows of tau_tree are the elements' forces through the constraints,
// K_dep^T F = tau_tree,dep, solved for F. For a rod with mass it is the force
// of its length constraint: the two ends' forces then differ by the rod's own
// inertia. Fills data.constraint_force.
const VectorX& constraintForces(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                                ConstVectorRef a);
const VectorX& constraintForces(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                                ConstVectorRef a, const BodyForces& fext);
// The same per element (Model::loops order): a rod's tension, a cut joint's
// force magnitude, N. Fills data.rod_force (and data.constraint_force).
const VectorX& rodForces(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                         ConstVectorRef a);
const VectorX& rodForces(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                         ConstVectorRef a, const BodyForces& fext);
// Generalized gravity g(q) = rnea(q, 0, 0). Fills data.g.
const VectorX& computeGeneralizedGravity(const Model& model, Data& data, ConstVectorRef q);
// Nonlinear effects h(q, v) = C(q, v) v + g(q) = rnea(q, v, 0). Fills data.nle.
const VectorX& nonLinearEffects(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v);

// Joint-space inertia matrix by the composite-rigid-body algorithm. Computes the
// upper triangle and mirrors it. Fills data.oMi, liMi, data.Ic, data.M.
const MatrixX& crba(const Model& model, Data& data, ConstVectorRef q);

// Forward dynamics qdd(q, v, tau) by the articulated-body algorithm, O(n).
// Fills the kinematics, data.IA, data.pA, data.U, data.Dinv, data.u, data.ddq.
const VectorX& aba(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                   ConstVectorRef tau);
const VectorX& aba(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                   ConstVectorRef tau, const BodyForces& fext);
// Forward dynamics through M: qdd = M^-1 (tau - h), Cholesky factorisation.
// Fills data.M, data.nle, data.llt, data.ddq.
const VectorX& forwardDynamicsCholesky(const Model& model, Data& data, ConstVectorRef q,
                                       ConstVectorRef v, ConstVectorRef tau);

// Kinetic and potential energy (potential relative to the world origin, with
// model.gravity). Both run forward kinematics.
double kineticEnergy(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v);
double potentialEnergy(const Model& model, Data& data, ConstVectorRef q);

// Helper to collect external wrenches given at frames in world-aligned axes.
class ExternalForces {
 public:
  explicit ExternalForces(const Model& model) : model_(&model), f_(model.nbodies) {}
  // Zero every wrench (keeps the storage).
  void clear();
  // Add the wrench [force; moment] acting on `frame`, applied at its origin,
  // expressed in world axes. Needs the poses in data.oMi (run kinematics first).
  void addAtFrame(const Data& data, int frame, const Force& world_aligned);
  // Add a wrench in the body's own axes at its origin.
  void addToBody(int body, const Force& local) { f_[body] += local; }
  const BodyForces& bodyForces() const { return f_; }

 private:
  const Model* model_;
  BodyForces f_;
};

}  // namespace modyn
