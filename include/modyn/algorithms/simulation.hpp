#pragma once
// Fixed-step simulation of forward dynamics (ABA), with joint torques from a
// controller callback and joint limits acting as stiff spring-dampers. One
// step allocates nothing.
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <vector>

#include "modyn/algorithms/configuration.hpp"
#include "modyn/algorithms/dynamics.hpp"

namespace modyn {

enum class Integrator {
  SemiImplicitEuler,  // v += dt qdd(q, v); q = q (+) dt v   (symplectic, 1st order)
  RK4                 // classical 4th-order Runge-Kutta on (q, v), on the manifold
};

// How a simulation treats the joints' position limits (JointLimits::lower,
// upper) of its one-coordinate joints (revolute, prismatic, screw), independent,
// mimic-coupled or solved by a loop alike.
enum class JointLimitMode : std::uint8_t {
  Springs,  // a joint past a limit meets a stiff spring-damper that pushes it back
  Off       // limits are ignored (and a start outside them is allowed)
};

// A joint past its limit by d > 0 meets the generalized force k d + c d' back
// towards the limit, never pulling it further out (clamped at zero, so the
// damper cannot hold a joint that leaves the limit), and stores 0.5 k d^2. On
// a coupled joint or one solved by a loop the force acts through G^T.
struct JointLimitSprings {
  JointLimitMode mode = JointLimitMode::Springs;
  // Automatic k and c (stiffness 0): per joint, a contact of natural
  // frequency f = min(frequency, 1 / (20 dt)) and damping ratio zeta against
  // the inertia L the joint's coordinate meets at the assembly configuration
  // (Model::assembly_q_tree; the neutral one without loops) (L = 1 / (g^T M^-1 g),
  // g its row of G): k = L (2 pi f)^2, c = 2 zeta (2 pi f) L.
  // At 50 Hz a joint goes about 3 mrad past its limit per rad/s of impact
  // speed; the cap keeps 20 steps in one period, so that the integrator
  // resolves every contact; 0.2 returns about half the impact speed
  // (restitution exp(-pi zeta / sqrt(1 - zeta^2))).
  double frequency = 50.0;  // Hz
  double damping_ratio = 0.2;
  // Given stiffness (> 0): these k and c for every limited joint, whatever its
  // inertia (N m/rad and N m s/rad; on prismatic joints N/m and N s/m).
  double stiffness = 0.0;
  double damping = 0.0;
};

struct SimulatorOptions {
  JointLimitSprings limits;
};

// The spring-damper acting at one limited joint (Simulator::limitSprings()).
struct LimitSpring {
  int body = 0;  // the body whose joint it is (Model::joint_names[body])
  double lower = 0.0, upper = 0.0;
  double stiffness = 0.0, damping = 0.0;
};

// tau = controller(t, q, v); write into tau (size nv, preset to zero).
using TorqueController =
    std::function<void(double t, const VectorX& q, const VectorX& v, VectorX& tau)>;

class Simulator {
 public:
  // Throws ArgumentError unless dt is finite and positive, or when an option
  // is negative or not finite.
  Simulator(const Model& model, Integrator integrator, double dt,
            const SimulatorOptions& options = {});

  // Throws ArgumentError, naming the joint, its value and its limits, when
  // limits act (JointLimitMode::Springs) and q puts a joint outside them.
  // Without it a simulation starts at rest in the neutral configuration (the
  // first step checks that against the limits the same way).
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
  // Acceleration and torque at the start of the last step (the controller's
  // torque: the limit springs' force is not in it).
  const VectorX& a() const { return a_; }
  const VectorX& tau() const { return tau_start_; }
  double dt() const { return dt_; }
  Data& data() { return data_; }
  // The limit springs in force (empty with JointLimitMode::Off or no finite limits).
  const std::vector<LimitSpring>& limitSprings() const { return limits_; }
  // Potential energy stored in the limit springs at the current state.
  double limitEnergy();
  // Total energy at the current state: kinetic + potential (gravity, springs,
  // loads: potentialEnergy) + limitEnergy(). Constant in a passive simulation
  // without damping, friction or limit damping, up to the integration error.
  double energy();

 private:
  // qdd at (t, q, v) with the controller's torque (into out; tau_ holds the torque).
  void acceleration(double t, const VectorX& q, const VectorX& v, VectorX& out);
  // One step of length h from t_ (t_ is not advanced here).
  void integrate(double h);
  // Adds the limit springs' forces over the tree coordinates at (q_tree, v_tree)
  // into f (indexed by Model::idx_v); returns whether any acts.
  bool addLimitForces(ConstVectorRef q_tree, ConstVectorRef v_tree, VectorX& f) const;
  // Tree coordinate of the joint of `body` at q (after q's closure was solved).
  double treeValue(ConstVectorRef q, int body) const;
  void setUpLimitSprings(const JointLimitSprings& options);
  // Throws ArgumentError when q puts a limited joint outside its limits.
  void checkStart(const VectorX& q);

  const Model& model_;
  Data data_;
  Integrator integrator_;
  double dt_;
  double t_ = 0.0;
  bool started_ = false;  // the start state was checked against the limits
  TorqueController controller_;
  VectorX q_, v_, a_, tau_, tau_start_;
  VectorX qk_, vk_, ak_, dq_, dv_;  // RK4 stages
  std::vector<LimitSpring> limits_;
  VectorX tau_total_;           // controller + limit torque (models without couplings)
  VectorX limit_tree_, limit_;  // limit forces over the tree coordinates, folded (nv)
};

}  // namespace modyn

// The trajectory writer (TrajectoryCsv) lives with the other writers, in
// modyn/io/trajectory_csv.hpp.
