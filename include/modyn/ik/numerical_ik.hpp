#pragma once
// Numerical inverse kinematics of one frame of a compiled Model.
//
// Damped least squares / Levenberg-Marquardt Newton iteration on the pose error
//   e = [p_d - p(q); log(R_d R(q)^T)]      (world axes, at the frame origin)
// with the world-aligned frame Jacobian J (the two are consistent: de = -J dq
// to first order), dq = J^T (J J^T + lambda I)^-1 e. lambda follows the error
// (lambda = mu (E + w), E = e^T e / 2, mu adapted by step acceptance), so the
// iteration is Gauss-Newton near the solution and gradient-like far from it.
// Alternatively (IkOptions::error = ErrorModel::Se3Log) the error is the
// spatial twist log(T_d T(q)^-1) with the spatial (World) Jacobian.
// Joint limits: joints that a step would push through a limit are locked at
// it and the step is solved again for the other joints (one active-set pass),
// then the result is projected (clamped) into the limits; revolute joints
// without limits wrap to [-pi, pi]. When the error stops
// decreasing the solver restarts from a random configuration within the limits
// (seeded RNG), until it converges or the time budget (steady_clock) runs out.
//
// Closed loops: the unknowns are the independent joints that move the frame,
// those on its path and those on the loops that its path's dependent joints
// are solved from; every evaluation closes the loops (a configuration where
// they cannot close is a rejected step, or a restart), and each accepted step
// becomes the closure's reference (acceptClosure), so the iteration follows
// the loops' branch. Dependent joints' limits are not enforced.
//
// Construct once (everything is allocated there), then call solve() as often as
// needed: solve() allocates nothing when `result.q` already has model.nq entries
// and the model has no loops (tests/test_ik_numerical.cpp counts operator new
// around it; a loop that cannot close at a trial step throws internally).
#include <chrono>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "modyn/algorithms/dh.hpp"

namespace modyn {

enum class IkTarget {
  Pose,     // position and orientation of the frame
  Position  // position of the frame origin only
};

enum class ErrorModel {
  Decoupled,  // [p_d - p; log(R_d R^T)] with the world-aligned Jacobian (default)
  Se3Log      // log(T_d T^-1) as a spatial twist with the spatial Jacobian
};

// Kinematic formulation the iteration evaluates: the model's own joint
// placements (product of exponentials of its joints) or the standard
// Denavit-Hartenberg parameters extracted from it (dhFromModel).
enum class Formulation { Poe, DenavitHartenberg };

enum class IkStatus {
  Success,
  BudgetExhausted,  // no configuration within tolerance found within time/restarts: likely
                    // unreachable
  JointLimits,      // the best configuration found is pinned at joint limits, and without
                    // the limits the iteration from it converges: the limits block the target
  NotConverged      // only for single attempts without restarts: iteration limit reached
};
const char* toString(IkStatus s);

struct IkOptions {
  IkTarget target = IkTarget::Pose;
  ErrorModel error = ErrorModel::Decoupled;
  Formulation formulation = Formulation::Poe;
  double position_tolerance = 1e-6;     // m, |p_d - p|
  double orientation_tolerance = 1e-6;  // rad, angle of R_d R^T
  std::chrono::microseconds time_budget{5000};
  int max_iterations = 60;     // per attempt (initial guess or restart)
  int max_restarts = -1;       // -1: unlimited within the time budget
  std::uint64_t seed = 42;     // RNG of the restarts
  double damping_bias = 1e-4;  // w in lambda = mu (E + w)
};

struct IkResult {
  bool success = false;
  IkStatus status = IkStatus::BudgetExhausted;
  VectorX q;                    // model.nq entries; the best configuration found on failure
  double position_error = 0.0;  // m
  double orientation_error =
      0.0;             // rad (0 for position-only targets is not implied: it is measured)
  int iterations = 0;  // Newton steps over all attempts
  int restarts = 0;
  double time_us = 0.0;
  std::string message() const;  // one line: success, or why it failed
};

class NumericalIk {
 public:
  // Throws ArgumentError for an unknown frame, a frame that no joint moves, or
  // free-flyer or spherical joints on the path to the frame.
  NumericalIk(const Model& model, int frame, const IkOptions& options = {});
  NumericalIk(const Model& model, const std::string& frame, const IkOptions& options = {});

  const Model& model() const { return model_; }
  int frame() const { return frame_; }
  IkOptions& options() { return options_; }
  const IkOptions& options() const { return options_; }
  // Model indices (in q) of the joints that move the frame, root first.
  const std::vector<int>& chainCoordinates() const { return chain_q_; }
  // Lower/upper bounds used for each q entry (infinite limits: +-inf).
  const VectorX& lower() const { return lo_; }
  const VectorX& upper() const { return hi_; }
  // Present when options.formulation is DenavitHartenberg (built in the constructor).
  const DhChain* dhChain() const { return dh_.empty() ? nullptr : &dh_; }
  // Restart the RNG (solve() continues the sequence otherwise).
  void reseed(std::uint64_t seed) { rng_.seed(seed); }

  // Solve from the initial guess q0 (model.nq entries; joints that do not move
  // the frame keep their q0 values). Returns result.success.
  bool solve(const Transform& target, ConstVectorRef q0, IkResult& result);
  // Up to `count` solutions whose joint vectors differ by more than
  // `min_distance` (max-norm, rad or m) within the time budget (shared by all);
  // the first attempt starts at q0, the others at random configurations.
  int solveMany(const Transform& target, ConstVectorRef q0, int count,
                std::vector<IkResult>& solutions, double min_distance = 1e-3);

  // Position and orientation error of the frame at q (one forward kinematics).
  void poseError(const Transform& target, ConstVectorRef q, double& position_error,
                 double& orientation_error);
  // True when q is within the limits (with slack `eps`).
  bool withinLimits(ConstVectorRef q, double eps = 0.0) const;

 private:
  // One attempt from qc_ (chain coordinates); true when converged.
  bool attempt(const Transform& target, int& iterations,
               const std::chrono::steady_clock::time_point& deadline);
  // Pose of the frame at chain coordinates x, into T_; false when the model's
  // loops cannot close there.
  bool evalPose(const VectorX& x);
  // Jacobian (6 x n) at the coordinates last passed to evalPose, into J_.
  void evalJacobian();
  // Error vector e_ from T_ and the target; returns the cost E = e^T e / 2.
  double evalError(const Transform& target, Vector6& e, double& perr, double& oerr) const;
  void project(VectorX& x) const;
  void randomChain(VectorX& x);
  bool converged(double perr, double oerr) const;

  const Model& model_;
  int frame_;
  IkOptions options_;
  Data data_;
  DhChain dh_;
  std::vector<int> chain_q_;  // q index of each chain coordinate
  std::vector<int> chain_v_;  // v index (Jacobian column) of each chain coordinate
  std::vector<char> wraps_;   // revolute without limits
  int n_ = 0;
  VectorX lo_, hi_;    // model.nq entries
  VectorX clo_, chi_;  // chain bounds
  VectorX rlo_, rhi_;  // chain sampling bounds (finite)
  VectorX qfull_;      // full configuration used for forward kinematics
  VectorX qc_, qn_, dq_, best_, start_;
  Matrix6X J_;   // chain Jacobian (6 x n) at qc_
  Matrix6X Jw_;  // working copy of J_ with joints locked at limits
  Matrix6X Jd_;  // D-H formulation: Jacobian of the last evalPose
  double best_cost_ = 0.0;
  bool unconstrained_ = false;  // failure diagnosis: iterate without the limits
  Transform T_;
  std::mt19937_64 rng_;
};

}  // namespace modyn
