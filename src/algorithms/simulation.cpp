#include "modyn/algorithms/simulation.hpp"

#include <cmath>
#include <ostream>
#include <sstream>

#include "modyn/algorithms/configuration.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/errors.hpp"

namespace modyn {

namespace {
// Below this closure margin (Data::closure_margin) a simulation stops.
constexpr double kLoopSingularMargin = 1e-3;
}  // namespace

Simulator::Simulator(const Model& model, Integrator integrator, double dt)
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
      dv_(v_) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw ArgumentError("Simulator: time step must be positive and finite, got " +
                        std::to_string(dt));
}

void Simulator::setState(const VectorX& q, const VectorX& v, double t) {
  checkConfiguration(model_, q);
  checkVelocity(model_, v);
  q_ = q;
  v_ = v;
  t_ = t;
}

void Simulator::acceleration(double t, const VectorX& q, const VectorX& v, VectorX& out) {
  tau_.setZero();
  if (controller_) controller_(t, q, v, tau_);
  try {
    out = aba(model_, data_, q, v, tau_);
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
  if (!model_.loops.empty() && data_.closure_margin < kLoopSingularMargin)
    throw ClosureError(
        "Simulator: at t = " + std::to_string(t_) + " s: the loop closed by connecting rod '" +
            model_.loops[data_.closure_margin_loop].rod +
            "' is at a singular configuration (margin " + std::to_string(data_.closure_margin) +
            "), where two of its branches meet; the simulation stops rather than continue on "
            "either",
        ElementKind::Rod, model_.loops[data_.closure_margin_loop].rod);
  // Velocities can overflow with finite accelerations (a step far too large).
  if (!q_.allFinite() || !v_.allFinite())
    throw ArgumentError(
        "Simulator: the state became non-finite in the step at t = " + std::to_string(t_) +
        " s (the integration diverged; try a smaller time step)");
}

}  // namespace modyn
