// Closed-form M, C, N from the accessibility matrix (closed_form_dynamics.hpp).
#include "modyn/modular/closed_form_dynamics.hpp"

#include "modyn/errors.hpp"
#include "modyn/math/lie.hpp"

namespace modyn::modular {

Eigen::MatrixXi accessibilityMatrix(const PoeModel& poe) {
  const int n = poe.size();
  Eigen::MatrixXi A = Eigen::MatrixXi::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i; j >= 0; j = poe.joints[static_cast<size_t>(j)].parent) A(i, j) = 1;
  return A;
}

ClosedFormDynamics closedFormDynamics(const PoeModel& poe, ConstVectorRef q, ConstVectorRef qd) {
  const int n = poe.size();
  if (q.size() != n || qd.size() != n)
    throw ArgumentError("closedFormDynamics: q and qd need " + std::to_string(n) +
                        " entries, got " + std::to_string(q.size()) + " and " +
                        std::to_string(qd.size()));
  for (int i = 0; i < n; ++i)
    if (poe.joints[static_cast<size_t>(i)].parent >= i)
      throw ArgumentError("closedFormDynamics: joint '" + poe.joints[static_cast<size_t>(i)].name +
                          "' comes before its parent; order the joints parents first");
  const Eigen::Index n6 = Eigen::Index{6} * n;
  const auto at = [](int i) { return Eigen::Index{6} * i; };  // first row of link i's block
  ClosedFormDynamics out;
  out.A = accessibilityMatrix(poe);
  // Link poses: T_{p(i),i}(q) and the world poses.
  std::vector<Transform> local(static_cast<size_t>(n)), world(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const PoeJoint& j = poe.joints[static_cast<size_t>(i)];
    local[static_cast<size_t>(i)] = j.T0 * expSE3(j.twist * q[i]);
    world[static_cast<size_t>(i)] =
        (j.parent < 0 ? poe.base : world[static_cast<size_t>(j.parent)]) *
        local[static_cast<size_t>(i)];
  }
  const auto blk = [&at](MatrixX& X, int i, int j) { return X.block<6, 6>(at(i), at(j)); };
  MatrixX S = MatrixX::Zero(n6, n), I = MatrixX::Zero(n6, n6), P = MatrixX::Zero(n6, n6);
  MatrixX adSqd = MatrixX::Zero(n6, n6);
  out.G = MatrixX::Zero(n6, n6);
  VectorX Ba0 = VectorX::Zero(n6);
  const Motion a0(-poe.base.R.transpose() * poe.gravity,
                  Vector3::Zero());  // base frame: gravity as acceleration
  for (int i = 0; i < n; ++i) {
    const PoeJoint& j = poe.joints[static_cast<size_t>(i)];
    S.block<6, 1>(at(i), i) = j.twist.vector();
    blk(I, i, i) = j.inertia.matrix();
    blk(adSqd, i, i) = crossMatrix(j.twist * qd[i]);
    const Matrix6 X =
        adjoint(local[static_cast<size_t>(i)].inverse());  // parent motion seen from link i
    if (j.parent >= 0)
      blk(P, i, j.parent) = X;
    else
      Ba0.segment<6>(at(i)) = X * a0.vector();
    for (int k = 0; k < n; ++k)  // G from the accessibility matrix
      if (out.A(i, k) != 0)
        blk(out.G, i, k) =
            adjoint(world[static_cast<size_t>(i)].inverse() * world[static_cast<size_t>(k)]);
  }
  const MatrixX GS = out.G * S;
  const VectorX V = GS * qd;  // link twists, link frames
  MatrixX Cb = MatrixX::Zero(n6, n6);
  for (int i = 0; i < n; ++i) {
    const Matrix6 ad = crossMatrix(Motion::FromVector(V.segment<6>(at(i))));
    const Matrix6 Ii = blk(I, i, i);
    blk(Cb, i, i) = Ii * ad - ad.transpose() * Ii;
  }
  const MatrixX Gdot = -out.G * adSqd * P * out.G;
  out.M = GS.transpose() * I * GS;
  out.C = GS.transpose() * (I * Gdot + Cb * out.G) * S;
  out.N = GS.transpose() * I * (out.G * Ba0);
  out.friction.resize(n);
  for (int i = 0; i < n; ++i) {
    const PoeJoint& j = poe.joints[static_cast<size_t>(i)];
    out.M(i, i) += j.armature;
    out.N[i] += j.stiffness * (q[i] - j.rest);
    out.friction[i] = j.damping * qd[i] + j.coulomb * ((qd[i] > 0) - (qd[i] < 0));
  }
  return out;
}

}  // namespace modyn::modular
