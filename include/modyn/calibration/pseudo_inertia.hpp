#pragma once
// The pseudo-inertia of a body and its log-Cholesky parametrisation
// (Rucker and Wensing 2022):
//   J = [Sigma h; h^T m], Sigma = tr(I)/2 1 - I  (I about the body origin, h = m c),
// J positive definite <=> m > 0, I positive definite and meeting the
// triangle inequality (density realisable). J = U U^T with U upper triangular,
// exp(theta) on its diagonal: every theta in R^10 is a physical body.
// theta = U's entries (0,0) (0,1) (0,2) (0,3) (1,1) (1,2) (1,3) (2,2) (2,3) (3,3),
// the diagonal ones as logarithms.
#include "modyn/algorithms/regressor.hpp"

namespace modyn {

using Matrix4 = Eigen::Matrix4d;
using LogCholesky = Eigen::Matrix<double, 10, 1>;

Matrix4 pseudoInertia(const InertialParameters& pi);
InertialParameters fromPseudoInertia(const Matrix4& J);  // linear, any symmetric J

// pi(theta) and d pi / d theta.
InertialParameters logCholeskyParameters(const LogCholesky& theta);
Eigen::Matrix<double, 10, 10> logCholeskyJacobian(const LogCholesky& theta);
// theta of a body whose pseudo-inertia is positive definite; throws
// ArgumentError otherwise.
LogCholesky logCholeskyFromParameters(const InertialParameters& pi);
// Smallest eigenvalue of the pseudo-inertia (> 0: physical).
double pseudoInertiaMinEigenvalue(const InertialParameters& pi);

}  // namespace modyn
