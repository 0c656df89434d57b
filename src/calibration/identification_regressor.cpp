// The identification regressor: jointTorqueRegressor's body columns (on a copy
// of the model whose rods are massless, as it requires), one column per rod
// with mass, and friction and rotor-inertia columns per joint.
#include "modyn/calibration/identification_regressor.hpp"

#include <Eigen/QR>
#include <cmath>
#include <cstdio>

#include "modyn/errors.hpp"
#include "modyn/joint/joint_type.hpp"

namespace modyn {
namespace {

// The 10 parameters of a point mass m at r (body axes).
InertialParameters pointMass(double m, const Vector3& r) {
  const Matrix3 I = m * (r.squaredNorm() * Matrix3::Identity() - r * r.transpose());
  InertialParameters p;
  p << m, m * r, I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
  return p;
}

// Adds the end masses (mass/6 each) of rod l of mass m to the body blocks of x.
void addRodEnds(const LoopClosure& l, double m, VectorX& x) {
  if (l.body_a > 0) x.segment<10>(10 * Eigen::Index{l.body_a - 1}) += pointMass(m / 6.0, l.point_a);
  if (l.body_b > 0) x.segment<10>(10 * Eigen::Index{l.body_b - 1}) += pointMass(m / 6.0, l.point_b);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

IdentificationRegressor::IdentificationRegressor(const Model& model,
                                                 const IdentificationLayout& layout)
    : model_(model), bodies_(model), data_(model), layout_(layout) {
  if (!(layout.coulomb_smoothing >= 0.0) || !std::isfinite(layout.coulomb_smoothing))
    throw ArgumentError("IdentificationRegressor: coulomb_smoothing must be finite and >= 0, got " +
                        number(layout.coulomb_smoothing));
  static constexpr const char* kParam[10] = {"m",   "mx",  "my",  "mz",  "Ixx",
                                             "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};
  for (int i = 1; i < model.nbodies; ++i)
    for (const char* p : kParam) names_.push_back(model.body_names[i] + "." + p);
  for (size_t l = 0; l < model.loops.size(); ++l) {
    if (model.loops[l].mass <= 0.0) continue;
    bodies_.loops[l].mass = 0.0;
    rods_.push_back(static_cast<int>(l));
    int component = -1;
    for (size_t c = 0; c < model.mass_components.size(); ++c)
      if (model.mass_components[c].loop == static_cast<int>(l)) component = static_cast<int>(c);
    if (component < 0)
      throw ModelError("IdentificationRegressor: rod '" + model.loops[l].rod +
                       "' has mass but no mass component");
    rod_components_.push_back(component);
    names_.push_back(model.loops[l].rod + ".m");
  }
  for (int i = 1; i < model.nbodies; ++i)
    if (!model.isCoupled(i) && isScalar(model.joint_type[i])) joints_.push_back(i);
  std::sort(joints_.begin(), joints_.end(),
            [&](int a, int b) { return model.idx_v[a] < model.idx_v[b]; });
  if (layout.friction)
    for (int b : joints_) {
      names_.push_back(model.joint_names[b] + ".fv");
      names_.push_back(model.joint_names[b] + ".fc");
    }
  if (layout.rotor_inertia)
    for (int b : joints_) names_.push_back(model.joint_names[b] + ".ia");

  nominal_ = VectorX::Zero(size());
  VectorX pi = inertialParameters(model);
  for (int l : rods_)
    addRodEnds(model.loops[static_cast<size_t>(l)], -model.loops[static_cast<size_t>(l)].mass, pi);
  nominal_.head(bodyParameters()) = pi;
  for (size_t k = 0; k < rods_.size(); ++k)
    nominal_(rodColumn() + static_cast<Eigen::Index>(k)) =
        model.loops[static_cast<size_t>(rods_[k])].mass;
  Eigen::Index c = frictionColumn();
  if (layout.friction)
    for (int b : joints_) {
      nominal_(c++) = model.damping[static_cast<size_t>(b)];
      nominal_(c++) = model.coulomb[static_cast<size_t>(b)];
    }
  if (layout.rotor_inertia)
    for (int b : joints_) nominal_(c++) = model.armature[static_cast<size_t>(b)];
}

void IdentificationRegressor::compute(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a,
                                      MatrixX& out) {
  out.setZero(model_.nv, size());
  out.leftCols(bodyParameters()) = jointTorqueRegressor(bodies_, data_, q, v, a);
  for (size_t k = 0; k < rods_.size(); ++k)
    out.col(rodColumn() + static_cast<Eigen::Index>(k)) = jointTorqueComponentDerivative(
        model_, data_, q, v, a, rod_components_[k], MassParameter::Mass);
  Eigen::Index c = frictionColumn();
  const double s = layout_.coulomb_smoothing;
  if (layout_.friction)
    for (int b : joints_) {
      const int iv = model_.idx_v[static_cast<size_t>(b)];
      const double vi = v(iv);
      out(iv, c++) = vi;
      out(iv, c++) = s > 0.0 ? std::tanh(vi / s) : (vi > 0.0 ? 1.0 : (vi < 0.0 ? -1.0 : 0.0));
    }
  if (layout_.rotor_inertia)
    for (int b : joints_) {
      const int iv = model_.idx_v[static_cast<size_t>(b)];
      out(iv, c++) = a(iv);
    }
}

VectorX IdentificationRegressor::knownTorque(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a) {
  compute(q, v, a, scratch_);
  return rnea(model_, data_, q, v, a) - scratch_ * nominal_;
}

Model IdentificationRegressor::apply(const VectorX& x) const {
  if (x.size() != size())
    throw ArgumentError("IdentificationRegressor::apply: expected " + std::to_string(size()) +
                        " parameters, got " + std::to_string(x.size()));
  Model m = model_;
  VectorX pi = x.head(bodyParameters());
  for (size_t k = 0; k < rods_.size(); ++k) {
    const auto l = static_cast<size_t>(rods_[k]);
    const double mass = x(rodColumn() + static_cast<Eigen::Index>(k));
    m.loops[l].mass = mass;
    m.mass_components[static_cast<size_t>(rod_components_[k])].mass = mass;
    addRodEnds(m.loops[l], mass, pi);
  }
  setInertialParameters(m, pi);
  Eigen::Index c = frictionColumn();
  if (layout_.friction)
    for (int b : joints_) {
      m.damping[static_cast<size_t>(b)] = x(c++);
      m.coulomb[static_cast<size_t>(b)] = x(c++);
    }
  if (layout_.rotor_inertia)
    for (int b : joints_) m.armature[static_cast<size_t>(b)] = x(c++);
  return m;
}

IdentifiableCombinations identifiableCombinations(const MatrixX& W,
                                                  const std::vector<std::string>& names,
                                                  double tolerance) {
  const Eigen::Index n = W.cols();
  if (static_cast<Eigen::Index>(names.size()) != n)
    throw ArgumentError("identifiableCombinations: " + std::to_string(names.size()) +
                        " names for " + std::to_string(n) + " columns");
  // Columns scaled to unit norm; a column that is zero (a parameter that moves
  // nothing in this data) is left out.
  VectorX scale = VectorX::Zero(n);
  const double largest = W.colwise().norm().maxCoeff();
  for (Eigen::Index j = 0; j < n; ++j) {
    const double nj = W.col(j).norm();
    if (nj > 1e-12 * largest) scale(j) = 1.0 / nj;
  }
  const MatrixX Ws = W * scale.asDiagonal();
  Eigen::ColPivHouseholderQR<MatrixX> qr(Ws);
  qr.setThreshold(tolerance);
  const auto r = static_cast<Eigen::Index>(qr.rank());
  const auto& perm = qr.colsPermutation().indices();
  // Ws P = Q [R1 R2]: Ws_dep = Ws_ind G, G = R1^-1 R2, so in the unscaled
  // columns W_dep = W_ind D_ind G D_dep^-1 and beta = x_ind + D_ind G D_dep^-1 x_dep.
  const MatrixX R = qr.matrixR().topRows(r).triangularView<Eigen::Upper>();
  const MatrixX G = R.leftCols(r).triangularView<Eigen::Upper>().solve(R.rightCols(n - r));
  std::vector<std::pair<int, Eigen::Index>> kept;  // (column, pivot position)
  for (Eigen::Index k = 0; k < r; ++k) kept.emplace_back(perm(k), k);
  std::sort(kept.begin(), kept.end());
  IdentifiableCombinations out;
  out.K = MatrixX::Zero(r, n);
  for (Eigen::Index row = 0; row < r; ++row) {
    const int col = kept[static_cast<size_t>(row)].first;
    const Eigen::Index pos = kept[static_cast<size_t>(row)].second;
    out.independent.push_back(col);
    out.K(row, col) = 1.0;
    std::string name = names[static_cast<size_t>(col)];
    for (Eigen::Index d = 0; d < n - r; ++d) {
      const int dep = perm(r + d);
      if (scale(dep) == 0.0) continue;
      const double g = G(pos, d) * scale(col) / scale(dep);
      if (std::abs(G(pos, d)) < 1e-10) continue;
      out.K(row, dep) = g;
      const double mag = std::abs(g);
      name += (g < 0 ? " - " : " + ");
      if (std::abs(mag - 1.0) > 1e-9) name += number(mag) + " ";
      name += names[static_cast<size_t>(dep)];
    }
    out.names.push_back(std::move(name));
  }
  return out;
}

}  // namespace modyn
