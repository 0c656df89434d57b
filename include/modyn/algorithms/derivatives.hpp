#pragma once
// Analytic derivatives of the dynamics of tree models, for optimal and
// model-predictive control: d tau / d(q, v) of inverse dynamics and
// d qdd / d(q, v, tau) of forward dynamics, by the recursive derivative
// algorithm of Carpentier and Mansard (RSS 2018), written in world axes
// (docs/user_guide.md, "Derivatives of the dynamics").
//
// Configuration derivatives are along the tangent of q: column k is the
// derivative along integrate(q, eps e_k), so free-flyer and spherical joints
// give nv columns, not nq. Included: every joint kind, mimic couplings,
// external wrenches, joint drives (armature, viscous damping, joint springs),
// linear springs and loads. Coulomb friction's -c sign(v) is constant away
// from v = 0 and contributes nothing (at v = 0 it has no derivative). Models
// with closed loops are not supported yet: an ArgumentError says so.
// Allocates nothing after the first call (which sizes Data::reserveDerivatives).
#include "modyn/algorithms/dynamics.hpp"

namespace modyn {

// d tau / d q and d tau / d v of rnea(q, v, a) (and of rnea(q, v, a, fext),
// fext in body axes, carried with the bodies). d tau / d a is the mass matrix,
// which it computes as well. Fills data.dtau_dq, data.dtau_dv, data.M, data.oMi,
// data.liMi and data.deriv; returns data.dtau_dq.
const MatrixX& computeRneaDerivatives(const Model& model, Data& data, ConstVectorRef q,
                                      ConstVectorRef v, ConstVectorRef a);
const MatrixX& computeRneaDerivatives(const Model& model, Data& data, ConstVectorRef q,
                                      ConstVectorRef v, ConstVectorRef a, const BodyForces& fext);

// d qdd / d q, d qdd / d v and d qdd / d tau of aba(q, v, tau): with
// qdd = aba(q, v, tau), d qdd / d x = -M^-1 d tau / d x at (q, v, qdd), and
// d qdd / d tau = M^-1. Fills data.ddq (qdd), data.ddq_dq, data.ddq_dv,
// data.ddq_dtau, data.llt (Cholesky factor of M) and what
// computeRneaDerivatives fills; returns data.ddq_dq.
const MatrixX& computeAbaDerivatives(const Model& model, Data& data, ConstVectorRef q,
                                     ConstVectorRef v, ConstVectorRef tau);
const MatrixX& computeAbaDerivatives(const Model& model, Data& data, ConstVectorRef q,
                                     ConstVectorRef v, ConstVectorRef tau, const BodyForces& fext);

}  // namespace modyn
