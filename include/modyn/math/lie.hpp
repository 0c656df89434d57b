#pragma once
// Exponential and logarithm maps of SO(3) and SE(3), robust near 0 and near pi.
#include "modyn/math/spatial.hpp"

namespace modyn {

// Rotation exp([w]x), Rodrigues' formula with series near zero.
Matrix3 expSO3(const Vector3& w);
// Rotation vector w with exp([w]x) = R, |w| in [0, pi]. Robust near 0 and pi.
Vector3 logSO3(const Matrix3& R);
// Transform exp of the twist [v; w] (unit time).
Transform expSE3(const Motion& twist);
// Twist [v; w] whose exponential is T.
Motion logSE3(const Transform& T);
// Left Jacobian of SO(3): d/dt exp([w]x) relates to w-dot through it.
Matrix3 leftJacobianSO3(const Vector3& w);

}  // namespace modyn
