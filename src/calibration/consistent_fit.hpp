#pragma once
// Physically consistent identification (private to identifyDynamics): every
// moving body by its log-Cholesky parameters, every rod by log(mass), friction
// and rotor inertia as they are; Gauss-Newton with Levenberg-Marquardt damping
// on the weighted torque residual plus a regulariser towards the nominal.
#include "modyn/calibration/identification_regressor.hpp"

namespace modyn {

struct ConsistentFitOptions {
  double regularization = 1e-6;
  int max_iterations = 200;
};

struct ConsistentFit {
  VectorX x;
  int iterations = 0;
};

// Minimises |w .* (W x(theta) - y)|^2 + lambda |theta - theta0|^2.
ConsistentFit consistentFit(const IdentificationRegressor& reg, const MatrixX& W, const VectorX& y,
                            const VectorX& w, const ConsistentFitOptions& options);

}  // namespace modyn
