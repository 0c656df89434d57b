#pragma once
// Fixed-step simulation of forward dynamics (ABA), with joint torques from a
// controller callback. One step allocates nothing.
#include <functional>
#include <iosfwd>

#include "modyn/algorithms/configuration.hpp"
#include "modyn/algorithms/dynamics.hpp"

namespace modyn {

enum class Integrator {
  SemiImplicitEuler,  // v += dt qdd(q, v); q = q (+) dt v   (symplectic, 1st order)
  RK4                 // classical 4th-order Runge-Kutta on (q, v), on the manifold
};

// tau = controller(t, q, v); write into tau (size nv, preset to zero).
using TorqueController =
    std::function<void(double t, const VectorX& q, const VectorX& v, VectorX& tau)>;

class Simulator {
 public:
  // Throws ArgumentError unless dt is finite and positive.
  Simulator(const Model& model, Integrator integrator, double dt);

  void setState(const VectorX& q, const VectorX& v, double t = 0.0);
  void setController(TorqueController controller) { controller_ = std::move(controller); }
  // Advance one step of dt.
  void step();
  // Advance one step that ends exactly at time t (> time()): a step of
  // t - time(), so that a run can land on its end time, and times k dt do not
  // accumulate rounding. Both throw ArgumentError when the state stops being
  // finite (the message gives the time).
  void stepTo(double t);

  double time() const { return t_; }
  const VectorX& q() const { return q_; }
  const VectorX& v() const { return v_; }
  // Acceleration and torque at the start of the last step.
  const VectorX& a() const { return a_; }
  const VectorX& tau() const { return tau_start_; }
  double dt() const { return dt_; }
  Data& data() { return data_; }

 private:
  // qdd at (t, q, v) with the controller's torque (into out; tau_ holds the torque).
  void acceleration(double t, const VectorX& q, const VectorX& v, VectorX& out);
  // One step of length h from t_ (t_ is not advanced here).
  void integrate(double h);

  const Model& model_;
  Data data_;
  Integrator integrator_;
  double dt_;
  double t_ = 0.0;
  TorqueController controller_;
  VectorX q_, v_, a_, tau_, tau_start_;
  VectorX qk_, vk_, ak_, dq_, dv_;  // RK4 stages
};

}  // namespace modyn

// The trajectory writer (TrajectoryCsv) lives with the other writers, in
// modyn/io/trajectory_csv.hpp.
