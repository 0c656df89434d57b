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

// d tau / d pi_k of body `body` (k in 0..9) without forming Y: one column of Y.
// This is per merged body: k = 0 changes the body's mass with its first
// moment m*c held, i.e. moves its centre of mass; for the derivative with
// respect to one payload's own mass use jointTorqueComponentDerivative.
// Fills the RNEA kinematics and data.dtau_dparam, which it returns.
const VectorX& jointTorqueParameterDerivative(const Model& model, Data& data, ConstVectorRef q,
                                              ConstVectorRef v, ConstVectorRef a, int body, int k);

// The mass properties of a named Link or Body as written (MassComponent): its
// mass, its centre of mass (in its frame_a) and its inertia about the centre
// of mass (frame_a axes; Ixy moves both off-diagonal entries).
enum class MassParameter { Mass, ComX, ComY, ComZ, Ixx, Ixy, Ixz, Iyy, Iyz, Izz };

// d pi / d (parameter k of component c), pi the 10 parameters of the body c is
// merged into: the merged inertia is the sum of its components' inertias
// transported to the body frame, so this is the derivative of c's own term.
InertialParameters massComponentParameterDerivative(const MassComponent& c, MassParameter k);

// d tau / d (parameter k of model.mass_components[component]), everything
// else held: the sensitivity of the joint torques to a payload's own mass
// at its own centre of mass (model.massComponentId("payload"), MassParameter::Mass),
// whatever else is merged into its link; for a connecting rod, to its mass
// (its only parameter). Fills the RNEA kinematics and data.dtau_dparam, which
// it returns (zero for a component fixed to the world).
const VectorX& jointTorqueComponentDerivative(const Model& model, Data& data, ConstVectorRef q,
                                              ConstVectorRef v, ConstVectorRef a, int component,
                                              MassParameter k);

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
