// Joint-torque regressor. The body wrench f = I a + v x* (I v) is linear in the
// body's parameters, f = A(v, a) pi; the joints above the body see it through
// the force transforms, so column block i of Y is S_j^T X_j<-i A_i for every
// ancestor j of body i (and zero elsewhere).
#include <Eigen/QR>
#include <limits>

#include "closure/tree_coordinates.hpp"
#include "compile/model_joints.hpp"
#include "joint/joint_configuration.hpp"
#include "modyn/algorithms/regressor.hpp"

namespace modyn {

namespace {

using Matrix6x10 = Eigen::Matrix<double, 6, 10>;

// L(x) with I x = L(x) [xx xy xz yy yz zz]^T for a symmetric I.
Eigen::Matrix<double, 3, 6> inertiaProductMatrix(const Vector3& x) {
  Eigen::Matrix<double, 3, 6> L;
  L << x(0), x(1), x(2), 0, 0, 0,  //
      0, x(0), 0, x(1), x(2), 0,   //
      0, 0, x(0), 0, x(1), x(2);
  return L;
}

// A(v, a) with f = A pi for the body twist v and spatial acceleration a (both
// body axes, a including the -gravity offset).
Matrix6x10 bodyRegressor(const Motion& v, const Motion& a) {
  Matrix6x10 A = Matrix6x10::Zero();
  const Vector3 acc = a.v + v.w.cross(v.v);  // classical acceleration of the origin
  const Matrix3 W = skew(v.w);
  A.block<3, 1>(0, 0) = acc;
  A.block<3, 3>(0, 1) = skew(a.w) + W * W;
  A.block<3, 3>(3, 1) = -skew(acc);
  A.block<3, 6>(3, 4) = inertiaProductMatrix(a.w) + W * inertiaProductMatrix(v.w);
  return A;
}

// RNEA forward pass only: fills data.liMi, data.v, data.a (with -gravity).
void forwardPass(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                 ConstVectorRef a) {
  checkConfiguration(model, q);
  checkVelocity(model, v);
  checkVelocity(model, a, "a");
  const detail::TreeRef qt = detail::treeConfiguration(model, data, q);
  const detail::TreeRef vt = detail::treeVelocity(model, data, v);
  const detail::TreeRef at = detail::treeAcceleration(model, data, a);
  data.v[0] = Motion::Zero();
  data.a[0] = Motion(-model.gravity, Vector3::Zero());
  for (int i = 1; i < model.nbodies; ++i) {
    const int iv = model.idx_v[i];
    detail::jointPlacement(model, i, qt.data() + model.idx_q[i], data.liMi[i]);
    const Motion vj = detail::jointMotion(model, i, vt.data() + iv);
    data.v[i] = actInv(data.liMi[i], data.v[model.parent[i]]) + vj;
    data.a[i] = actInv(data.liMi[i], data.a[model.parent[i]]) +
                detail::jointMotion(model, i, at.data() + iv) + data.v[i].cross(vj);
  }
}

// Writes S_j^T X_j<-i F into out (rows of the joints on the path of body i)
// for each column of F; columns of out are the 10 (or 1) parameter columns.
template <class ForceColumns, class Out>
void propagateUp(const Model& model, const Data& data, int body, ForceColumns F, Out&& out) {
  for (int j = body;; j = model.parent[j]) {
    for (int c = 0; c < F.cols(); ++c) {
      const Force f = Force::FromVector(F.col(c));
      double tau[6];
      detail::jointForce(model, j, f, tau);
      for (int k = 0; k < model.nv_joint[j]; ++k) out(model.idx_v[j] + k, c) = tau[k];
    }
    if (model.parent[j] <= 0) break;
    for (int c = 0; c < F.cols(); ++c)
      F.col(c) = act(data.liMi[j], Force::FromVector(F.col(c))).vector();
  }
}

// Adds S_j^T X_j<-body F to dtau for every joint j supporting `body`.
void addUp(const Model& model, const Data& data, int body, Force F, VectorX& dtau) {
  for (int j = body; j > 0; j = model.parent[j]) {
    double tau[6];
    detail::jointForce(model, j, F, tau);
    for (int k = 0; k < model.nv_joint[j]; ++k) dtau(model.idx_v[j] + k) += tau[k];
    F = act(data.liMi[j], F);
  }
}

// d tau / d (rod mass), from the forward pass: tau is linear in the rod's mass,
// which is 1/6 at each end (point masses on the end bodies) and 2/3 at its
// middle, whose d'Alembert force is shared by the ends (as in rnea).
const VectorX& rodMassDerivative(const Model& model, Data& data, const LoopClosure& l) {
  data.oMi[0] = Transform::Identity();
  for (int i = 1; i < model.nbodies; ++i) data.oMi[i] = data.oMi[model.parent[i]] * data.liMi[i];
  const auto acc = [&](int body, const Vector3& r) -> Vector3 {  // world axes, minus gravity
    const Motion& v = data.v[body];
    const Motion& a = data.a[body];
    return data.oMi[body].R * (a.v + a.w.cross(r) + v.w.cross(v.v + v.w.cross(r)));
  };
  const Vector3 half = (2.0 / 3.0) * 0.25 * (acc(l.body_a, l.point_a) + acc(l.body_b, l.point_b));
  const bool coupled = model.hasCouplings();
  VectorX& dtau = coupled ? data.tau_tree : data.dtau_dparam;
  dtau.setZero();
  for (int side = 0; side < 2; ++side) {
    const int body = side == 0 ? l.body_a : l.body_b;
    const Vector3& r = side == 0 ? l.point_a : l.point_b;
    InertialParameters end;  // a point mass of 1/6 at r
    const Matrix3 I = (r.squaredNorm() * Matrix3::Identity() - r * r.transpose()) / 6.0;
    end << 1.0 / 6.0, r / 6.0, I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
    const Vector3 f = data.oMi[body].R.transpose() * half;
    const Vector6 F = bodyRegressor(data.v[body], data.a[body]) * end;
    addUp(model, data, body, Force::FromVector(F) + Force(f, r.cross(f)), dtau);
  }
  if (coupled) detail::foldForces(model, data, data.tau_tree, data.dtau_dparam);
  return data.dtau_dparam;
}

}  // namespace

VectorX inertialParameters(const Model& model) {
  VectorX pi(10 * Eigen::Index{model.nbodies - 1});
  for (int i = 1; i < model.nbodies; ++i)
    pi.segment<10>(10 * Eigen::Index{i - 1}) = model.inertia[i].parameters();
  return pi;
}

void setInertialParameters(Model& model, const VectorX& pi) {
  if (pi.size() != 10 * Eigen::Index{model.nbodies - 1})
    throw ArgumentError("setInertialParameters: expected " +
                        std::to_string(10 * (model.nbodies - 1)) + " parameters, got " +
                        std::to_string(pi.size()));
  for (int i = 1; i < model.nbodies; ++i)
    model.inertia[i] = Inertia::FromParameters(pi.segment<10>(10 * Eigen::Index{i - 1}));
}

const MatrixX& jointTorqueRegressor(const Model& model, Data& data, ConstVectorRef q,
                                    ConstVectorRef v, ConstVectorRef a) {
  checkData(model, data);
  if (model.hasMassiveRods())
    throw ArgumentError(
        "jointTorqueRegressor: model '" + model.name +
        "' has connecting rods with mass; the middle third of a rod moves with no body, so it is "
        "not among the body parameters and tau = Y pi would not hold");
  forwardPass(model, data, q, v, a);
  data.reserveRegressor(model);
  const bool coupled = model.hasCouplings();
  MatrixX& Y = coupled ? data.Y_tree : data.Y;  // rows over the tree coordinates
  Y.setZero();
  for (int i = 1; i < model.nbodies; ++i) {
    Matrix6x10 F = bodyRegressor(data.v[i], data.a[i]);
    propagateUp(model, data, i, F, Y.middleCols<10>(10 * Eigen::Index{i - 1}));
  }
  if (coupled) detail::foldRows(model, data, data.Y_tree, data.Y);
  return data.Y;
}

const VectorX& jointTorqueParameterDerivative(const Model& model, Data& data, ConstVectorRef q,
                                              ConstVectorRef v, ConstVectorRef a, int body, int k) {
  checkData(model, data);
  if (body < 1 || body >= model.nbodies || k < 0 || k > 9)
    throw ArgumentError("jointTorqueParameterDerivative: body must be in 1.." +
                        std::to_string(model.nbodies - 1) + " and k in 0..9");
  forwardPass(model, data, q, v, a);
  const bool coupled = model.hasCouplings();
  VectorX& dtau = coupled ? data.tau_tree : data.dtau_dparam;  // over the tree coordinates
  dtau.setZero();
  Vector6 F = bodyRegressor(data.v[body], data.a[body]).col(k);
  propagateUp(model, data, body, F, [&](int row, int) -> double& { return dtau(row); });
  if (coupled) detail::foldForces(model, data, data.tau_tree, data.dtau_dparam);
  return data.dtau_dparam;
}

InertialParameters massComponentParameterDerivative(const MassComponent& c, MassParameter k) {
  // pi = [m; m p; R I_c R^T + m (|p|^2 1 - p p^T)], p = frame_a.act(com) the
  // centre of mass in the body frame.
  const Matrix3& R = c.frame_a.R;
  const Vector3 p = c.frame_a.act(c.com);
  const auto ki = static_cast<int>(k);
  Vector3 first = Vector3::Zero();
  Matrix3 I = Matrix3::Zero();  // d(inertia about the body origin)
  double dm = 0.0;
  if (k == MassParameter::Mass) {
    dm = 1.0;
    first = p;
    I = p.squaredNorm() * Matrix3::Identity() - p * p.transpose();
  } else if (ki <= static_cast<int>(MassParameter::ComZ)) {
    const Vector3 u = R.col(ki - 1);  // dp
    first = c.mass * u;
    I = c.mass * (2.0 * p.dot(u) * Matrix3::Identity() - u * p.transpose() - p * u.transpose());
  } else {
    constexpr int row[6] = {0, 0, 0, 1, 1, 2}, col[6] = {0, 1, 2, 1, 2, 2};
    const int e = ki - static_cast<int>(MassParameter::Ixx);
    Matrix3 E = Matrix3::Zero();
    E(row[e], col[e]) = 1.0;
    E(col[e], row[e]) = 1.0;
    I = R * E * R.transpose();
  }
  InertialParameters d;
  d << dm, first, I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
  return d;
}

const VectorX& jointTorqueComponentDerivative(const Model& model, Data& data, ConstVectorRef q,
                                              ConstVectorRef v, ConstVectorRef a, int component,
                                              MassParameter k) {
  checkData(model, data);
  if (component < 0 || component >= static_cast<int>(model.mass_components.size()))
    throw ArgumentError("jointTorqueComponentDerivative: component must be in 0.." +
                        std::to_string(static_cast<int>(model.mass_components.size()) - 1) +
                        " (model.massComponentId(name))");
  if (static_cast<int>(k) < 0 || static_cast<int>(k) > 9)
    throw ArgumentError("jointTorqueComponentDerivative: unknown MassParameter " +
                        std::to_string(static_cast<int>(k)));
  const MassComponent& c = model.mass_components[static_cast<size_t>(component)];
  if (c.loop >= 0 && k != MassParameter::Mass)
    throw ArgumentError("jointTorqueComponentDerivative: '" + c.component +
                        "' is a connecting rod; its mass is its only parameter");
  forwardPass(model, data, q, v, a);
  if (c.loop >= 0) return rodMassDerivative(model, data, model.loops[static_cast<size_t>(c.loop)]);
  if (c.body == 0) {  // fixed to the world: moves nothing
    data.dtau_dparam.setZero();
    return data.dtau_dparam;
  }
  const bool coupled = model.hasCouplings();
  VectorX& dtau = coupled ? data.tau_tree : data.dtau_dparam;  // over the tree coordinates
  dtau.setZero();
  Vector6 F =
      bodyRegressor(data.v[c.body], data.a[c.body]) * massComponentParameterDerivative(c, k);
  propagateUp(model, data, c.body, F, [&](int row, int) -> double& { return dtau(row); });
  if (coupled) detail::foldForces(model, data, data.tau_tree, data.dtau_dparam);
  return data.dtau_dparam;
}

BaseParameters computeBaseParameters(const Model& model, std::mt19937_64& rng, int samples,
                                     double tolerance) {
  const int np = 10 * (model.nbodies - 1);
  if (samples <= 0) samples = std::max(20, 2 * np / std::max(1, model.nv) + 10);
  Data data(model);
  MatrixX W(static_cast<Eigen::Index>(samples) * model.nv, np);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int s = 0; s < samples; ++s) {
    VectorX q(model.nq);
    // Random joint values over a full turn (1 m for displacements), not only
    // within limits: identifiability is a property of the structure.
    for (int i = 1; i < model.nbodies; ++i) {
      if (model.isCoupled(i)) continue;
      constexpr double unlimited = std::numeric_limits<double>::infinity();
      joint::random(model.joint_type[i], -unlimited, unlimited, rng, q.data() + model.idx_q[i]);
    }
    const VectorX v = VectorX::NullaryExpr(model.nv, [&] { return u(rng); });
    const VectorX a = VectorX::NullaryExpr(model.nv, [&] { return u(rng); });
    W.middleRows(static_cast<Eigen::Index>(s) * model.nv, model.nv) =
        jointTorqueRegressor(model, data, q, v, a);
  }
  Eigen::ColPivHouseholderQR<MatrixX> qr(W);
  qr.setThreshold(tolerance);
  const int r = static_cast<int>(qr.rank());
  BaseParameters bp;
  const auto& perm = qr.colsPermutation().indices();
  // W P = Q R, R = [R1 R2]: the first r pivoted columns are independent and
  // W_dep = W_indep * R1^-1 R2, so beta = pi_indep + R1^-1 R2 pi_dep.
  const MatrixX R = qr.matrixR().topRows(r).triangularView<Eigen::Upper>();
  const MatrixX R1 = R.leftCols(r);
  const MatrixX R2 = R.rightCols(np - r);
  const MatrixX G = R1.triangularView<Eigen::Upper>().solve(R2);
  std::vector<std::pair<int, int>> indep;  // (column, position among pivots)
  indep.reserve(static_cast<size_t>(r));
  for (int k = 0; k < r; ++k) indep.emplace_back(perm(k), k);
  std::sort(indep.begin(), indep.end());
  bp.K = MatrixX::Zero(r, np);
  for (int row = 0; row < r; ++row) {
    const int pos = indep[row].second;
    bp.independent.push_back(indep[row].first);
    bp.K(row, indep[row].first) = 1.0;
    for (int d = 0; d < np - r; ++d) {
      const double g = G(pos, d);
      if (std::abs(g) > 1e-12) bp.K(row, perm(r + d)) += g;
    }
  }
  return bp;
}

}  // namespace modyn
