#include "modyn/algorithms/simulation.hpp"

#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>

#include "closure/constraint_rows.hpp"
#include "closure/tree_coordinates.hpp"
#include "modyn/algorithms/configuration.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/errors.hpp"

namespace modyn {

namespace {
// Below this closure margin (Data::closure_margin) a simulation stops.
constexpr double kLoopSingularMargin = 1e-3;
// The automatic limit springs keep at least this many steps of dt in one
// period of a joint oscillating on its limit.
constexpr double kStepsPerContactPeriod = 20.0;

bool finiteNonNegative(double x) {
  return std::isfinite(x) && x >= 0.0;
}

std::string num(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}
}  // namespace

Simulator::Simulator(const Model& model, Integrator integrator, double dt,
                     const SimulatorOptions& options)
    : model_(model),
      data_(model),
      integrator_(integrator),
      dt_(dt),
      q_(neutralConfiguration(model)),
      v_(VectorX::Zero(model.nv)),
      a_(VectorX::Zero(model.nv)),
      tau_(VectorX::Zero(model.nv)),
      tau_start_(VectorX::Zero(model.nv)),
      qk_(q_),
      vk_(v_),
      ak_(v_),
      dq_(v_),
      dv_(v_),
      tau_total_(v_),
      limit_tree_(VectorX::Zero(model.nv_tree)),
      limit_(v_) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw ArgumentError("Simulator: time step must be positive and finite, got " +
                        std::to_string(dt));
  setUpLimitSprings(options.limits);
}

void Simulator::setUpLimitSprings(const JointLimitSprings& o) {
  const bool automatic = !(o.stiffness > 0.0);
  if (!finiteNonNegative(o.frequency) || !finiteNonNegative(o.damping_ratio) ||
      !finiteNonNegative(o.stiffness) || !finiteNonNegative(o.damping) ||
      (automatic && !(o.frequency > 0.0)))
    throw ArgumentError(
        "Simulator: the joint-limit springs need a positive, finite frequency (or stiffness) "
        "and non-negative, finite damping; got frequency " +
        num(o.frequency) + " Hz, damping ratio " + num(o.damping_ratio) + ", stiffness " +
        num(o.stiffness) + ", damping " + num(o.damping));
  if (o.mode == JointLimitMode::Off) return;
  for (int b = 1; b < model_.nbodies; ++b) {
    const JointLimits& l = model_.limits[b];
    if (isScalar(model_.joint_type[b]) && (std::isfinite(l.lower) || std::isfinite(l.upper)))
      limits_.push_back({b, l.lower, l.upper, o.stiffness, o.damping});
  }
  if (limits_.empty() || !automatic) return;
  // The inertia each limited coordinate meets, at the assembly configuration
  // (where the loops were closed; neutral without loops): a force f on tree
  // coordinate j accelerates it by (g^T M^-1 g) f, g = G^T e_j.
  const VectorX q0 = model_.assembly_q_tree.size() == model_.nq_tree
                         ? VectorX(model_.assembly_q_tree.head(model_.nq))
                         : neutralConfiguration(model_);
  const Eigen::LLT<MatrixX> llt(crba(model_, data_, q0));
  if (llt.info() != Eigen::Success)
    throw ArgumentError("Simulator: the inertia matrix of model '" + model_.name +
                        "' is not positive definite at the assembly configuration, so the "
                        "joint-limit springs cannot be scaled to it; give "
                        "SimulatorOptions::limits.stiffness");
  const double omega = 2.0 * M_PI * std::min(o.frequency, 1.0 / (kStepsPerContactPeriod * dt_));
  VectorX e = VectorX::Zero(model_.nv_tree), g(model_.nv);
  for (LimitSpring& s : limits_) {
    e.setZero();
    e(model_.idx_v[s.body]) = 1.0;
    if (model_.hasCouplings())
      detail::foldForces(model_, data_, e, g);
    else
      g = e;
    const double mobility = g.dot(llt.solve(g));
    // A coordinate the independent ones do not move there: the mean diagonal inertia.
    const double inertia =
        mobility > 0.0 && std::isfinite(mobility) ? 1.0 / mobility : data_.M.trace() / model_.nv;
    s.stiffness = inertia * omega * omega;
    s.damping = 2.0 * o.damping_ratio * omega * inertia;
  }
}

double Simulator::treeValue(ConstVectorRef q, int body) const {
  return detail::treeCoordinate(model_, data_, q, body);
}

bool Simulator::addLimitForces(ConstVectorRef q_tree, ConstVectorRef v_tree, VectorX& f) const {
  bool acting = false;
  for (const LimitSpring& s : limits_) {
    const double x = q_tree(model_.idx_q[s.body]), xd = v_tree(model_.idx_v[s.body]);
    // Past a limit by d: k d + c d' back towards it, never pulling outwards.
    if (x < s.lower) {
      f(model_.idx_v[s.body]) += std::max(0.0, s.stiffness * (s.lower - x) - s.damping * xd);
      acting = true;
    } else if (x > s.upper) {
      f(model_.idx_v[s.body]) += std::min(0.0, s.stiffness * (s.upper - x) - s.damping * xd);
      acting = true;
    }
  }
  return acting;
}

double Simulator::limitEnergy() {
  if (limits_.empty()) return 0.0;
  detail::treeConfiguration(model_, data_, q_);
  double V = 0.0;
  for (const LimitSpring& s : limits_) {
    const double x = treeValue(q_, s.body);
    const double d = x < s.lower ? s.lower - x : (x > s.upper ? x - s.upper : 0.0);
    V += 0.5 * s.stiffness * d * d;
  }
  return V;
}

double Simulator::energy() {
  return kineticEnergy(model_, data_, q_, v_) + potentialEnergy(model_, data_, q_) + limitEnergy();
}

void Simulator::checkStart(const VectorX& q) {
  if (limits_.empty()) return;
  detail::treeConfiguration(model_, data_, q);  // dependent joints' values
  for (const LimitSpring& s : limits_) {
    const double x = treeValue(q, s.body);
    if (x >= s.lower && x <= s.upper) continue;
    const char* unit = isPrismatic(model_.joint_type[s.body]) ? " m" : " rad";
    throw ArgumentError("Simulator: the start configuration puts joint '" +
                        model_.joint_names[s.body] + "' at " + num(x) + unit +
                        ", outside its limits [" + num(s.lower) + ", " + num(s.upper) + "]" + unit +
                        " (limits act as springs in a simulation; start within them, or "
                        "set SimulatorOptions::limits.mode = JointLimitMode::Off)");
  }
}

void Simulator::setState(const VectorX& q, const VectorX& v, double t) {
  checkConfiguration(model_, q);
  checkVelocity(model_, v);
  checkStart(q);
  q_ = q;
  v_ = v;
  t_ = t;
  started_ = true;
}

void Simulator::acceleration(double t, const VectorX& q, const VectorX& v, VectorX& out) {
  tau_.setZero();
  if (controller_) controller_(t, q, v, tau_);
  try {
    if (limits_.empty()) {
      out = aba(model_, data_, q, v, tau_);
    } else if (!model_.hasCouplings()) {  // the tree coordinates are q and v
      tau_total_ = tau_;
      addLimitForces(q, v, tau_total_);
      out = aba(model_, data_, q, v, tau_total_);
    } else {
      // ABA of a coupled model leaves q_tree, v_tree, G and the Cholesky factor
      // of M at q: the limit forces (on any tree coordinate) fold with G^T and
      // add M^-1 G^T f to the acceleration.
      out = aba(model_, data_, q, v, tau_);
      limit_tree_.setZero();
      if (addLimitForces(data_.q_tree, data_.v_tree, limit_tree_)) {
        detail::foldForces(model_, data_, limit_tree_, limit_);
        data_.llt.solveInPlace(limit_);
        out += limit_;
      }
    }
  } catch (const ClosureError& e) {
    // The loops cannot close (or are singular) on the way: say when.
    throw ClosureError("Simulator: at t = " + std::to_string(t) + " s: " + e.what(), e.kind(),
                       e.component());
  }
  if (!out.allFinite())
    throw ArgumentError("Simulator: non-finite joint acceleration at t = " + std::to_string(t));
}

void Simulator::step() {
  integrate(dt_);
  t_ += dt_;
}

void Simulator::stepTo(double t) {
  if (!(t > t_) || !std::isfinite(t)) {
    std::ostringstream s;
    s.precision(17);
    s << "Simulator: stepTo(" << t << ") must end after the current time " << t_;
    throw ArgumentError(s.str());
  }
  integrate(t - t_);
  t_ = t;
}

void Simulator::integrate(double h) {
  if (!started_) {  // from the neutral state of the constructor: it too must be within the limits
    checkStart(q_);
    started_ = true;
  }
  switch (integrator_) {
    case Integrator::SemiImplicitEuler:
      acceleration(t_, q_, v_, a_);
      acceptClosure(model_, data_);  // loops solved numerically follow the step's start
      tau_start_ = tau_;
      v_ += h * a_;
      integrateInto(model_, q_, v_, h, q_);
      break;
    case Integrator::RK4: {
      // Stage k: (dq_k, dv_k) = (v_k, a(q_k, v_k)), q_k = q (+) c dt dq_{k-1}.
      acceleration(t_, q_, v_, a_);
      acceptClosure(model_, data_);
      tau_start_ = tau_;
      dq_ = v_;
      dv_ = a_;
      vk_ = v_ + 0.5 * h * a_;
      integrateInto(model_, q_, v_, 0.5 * h, qk_);
      acceleration(t_ + 0.5 * h, qk_, vk_, ak_);
      dq_ += 2.0 * vk_;
      dv_ += 2.0 * ak_;
      integrateInto(model_, q_, vk_, 0.5 * h, qk_);
      vk_ = v_ + 0.5 * h * ak_;
      acceleration(t_ + 0.5 * h, qk_, vk_, ak_);
      dq_ += 2.0 * vk_;
      dv_ += 2.0 * ak_;
      integrateInto(model_, q_, vk_, h, qk_);
      vk_ = v_ + h * ak_;
      acceleration(t_ + h, qk_, vk_, ak_);
      dq_ += vk_;
      dv_ += ak_;
      integrateInto(model_, q_, dq_, h / 6.0, q_);
      v_ += h / 6.0 * dv_;
      break;
    }
  }
  // A loop at (or within a step of) a singular configuration: its branches
  // meet there, and going on could change branch without a sign.
  if (!model_.loops.empty() && data_.closure_margin < kLoopSingularMargin) {
    const LoopClosure& l = model_.loops[data_.closure_margin_loop];
    throw ClosureError("Simulator: at t = " + std::to_string(t_) + " s: the loop closed by " +
                           detail::describeElement(l) + " is at a singular configuration (margin " +
                           std::to_string(data_.closure_margin) +
                           "), where two of its branches meet; the simulation stops rather than "
                           "continue on either",
                       detail::elementKind(l), l.rod);
  }
  // Velocities can overflow with finite accelerations (a step far too large).
  if (!q_.allFinite() || !v_.allFinite())
    throw ArgumentError(
        "Simulator: the state became non-finite in the step at t = " + std::to_string(t_) +
        " s (the integration diverged; try a smaller time step)");
}

}  // namespace modyn
