// Pseudo-inertia and its log-Cholesky parametrisation.
#include "modyn/calibration/pseudo_inertia.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "modyn/errors.hpp"

namespace modyn {
namespace {

constexpr int kRow[10] = {0, 0, 0, 0, 1, 1, 1, 2, 2, 3};
constexpr int kCol[10] = {0, 1, 2, 3, 1, 2, 3, 2, 3, 3};

Matrix4 factor(const LogCholesky& theta) {
  Matrix4 U = Matrix4::Zero();
  for (int k = 0; k < 10; ++k)
    U(kRow[k], kCol[k]) = kRow[k] == kCol[k] ? std::exp(theta(k)) : theta(k);
  return U;
}

}  // namespace

Matrix4 pseudoInertia(const InertialParameters& pi) {
  const Matrix3 I = Inertia::Tensor(pi(4), pi(5), pi(6), pi(7), pi(8), pi(9));
  Matrix4 J;
  J.topLeftCorner<3, 3>() = 0.5 * I.trace() * Matrix3::Identity() - I;
  J.topRightCorner<3, 1>() = pi.segment<3>(1);
  J.bottomLeftCorner<1, 3>() = pi.segment<3>(1).transpose();
  J(3, 3) = pi(0);
  return J;
}

InertialParameters fromPseudoInertia(const Matrix4& J) {
  const Matrix3 S = 0.5 * (J.topLeftCorner<3, 3>() + J.topLeftCorner<3, 3>().transpose());
  const Matrix3 I = S.trace() * Matrix3::Identity() - S;
  InertialParameters pi;
  pi << J(3, 3), 0.5 * (J.topRightCorner<3, 1>() + J.bottomLeftCorner<1, 3>().transpose()), I(0, 0),
      I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
  return pi;
}

InertialParameters logCholeskyParameters(const LogCholesky& theta) {
  const Matrix4 U = factor(theta);
  return fromPseudoInertia(U * U.transpose());
}

Eigen::Matrix<double, 10, 10> logCholeskyJacobian(const LogCholesky& theta) {
  const Matrix4 U = factor(theta);
  Eigen::Matrix<double, 10, 10> D;
  for (int k = 0; k < 10; ++k) {
    Matrix4 dU = Matrix4::Zero();
    dU(kRow[k], kCol[k]) = kRow[k] == kCol[k] ? U(kRow[k], kCol[k]) : 1.0;
    D.col(k) = fromPseudoInertia(dU * U.transpose() + U * dU.transpose());
  }
  return D;
}

LogCholesky logCholeskyFromParameters(const InertialParameters& pi) {
  // J = U U^T, U upper: with the reversal P, P J P = (P U P)(P U P)^T is an
  // ordinary lower Cholesky factorisation.
  const Matrix4 J = pseudoInertia(pi);
  const Matrix4 P = Matrix4::Identity().rowwise().reverse();
  const Eigen::LLT<Matrix4> llt(P * J * P);
  if (llt.info() != Eigen::Success || !(pseudoInertiaMinEigenvalue(pi) > 0.0))
    throw ArgumentError("logCholeskyFromParameters: the pseudo-inertia is not positive definite");
  const Matrix4 U = P * Matrix4(llt.matrixL()) * P;
  LogCholesky theta;
  for (int k = 0; k < 10; ++k)
    theta(k) = kRow[k] == kCol[k] ? std::log(U(kRow[k], kCol[k])) : U(kRow[k], kCol[k]);
  return theta;
}

double pseudoInertiaMinEigenvalue(const InertialParameters& pi) {
  const Eigen::SelfAdjointEigenSolver<Matrix4> es(pseudoInertia(pi), Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0);
}

}  // namespace modyn
