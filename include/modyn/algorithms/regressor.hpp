#pragma once
// Joint-torque regressor: tau = Y(q, v, a) * pi, with pi the 10 standard inertial
// parameters of every moving body (m, m*c (3), I about the body origin
// (xx xy xz yy yz zz)), body i >= 1 at columns 10*(i-1) .. 10*(i-1)+9, in body
// axes. Merged bodies contribute their merged parameters.
#include <random>
#include <vector>

#include "modyn/algorithms/dynamics.hpp"

namespace modyn {

using InertialParameters = Eigen::Matrix<double, 10, 1>;

// The stacked parameter vector pi of the model (10 * (nbodies - 1)).
VectorX inertialParameters(const Model& model);
// Set every body's inertia from a stacked parameter vector.
void setInertialParameters(Model& model, const VectorX& pi);

// Y(q, v, a) (nv x 10*(nbodies-1)). Fills the RNEA kinematics and data.Y.
const MatrixX& jointTorqueRegressor(const Model& model, Data& data, ConstVectorRef q,
                                    ConstVectorRef v, ConstVectorRef a);

// d tau / d pi_k of body `body` (k in 0..9) without forming Y: one column of Y,
// e.g. the sensitivity of the joint torques to the payload's mass (k = 0).
// Fills the RNEA kinematics and data.dtau_dparam, which it returns.
const VectorX& jointTorqueParameterDerivative(const Model& model, Data& data, ConstVectorRef q,
                                              ConstVectorRef v, ConstVectorRef a, int body, int k);

// Base (identifiable) parameters: the columns of Y that are independent over
// random motions, found by QR with column pivoting, and the combination
// beta = K * pi such that Y(q, v, a) * pi = Y.cols(independent) * beta.
struct BaseParameters {
  std::vector<int> independent;  // columns of Y kept (size rank), ascending
  MatrixX K;                     // rank x 10*(nbodies-1)
  int rank() const { return static_cast<int>(independent.size()); }
  // beta for the model's own parameters.
  VectorX baseValues(const Model& model) const { return K * inertialParameters(model); }
};
BaseParameters computeBaseParameters(const Model& model, std::mt19937_64& rng, int samples = 0,
                                     double tolerance = 1e-8);

}  // namespace modyn
