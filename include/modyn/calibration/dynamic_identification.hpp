#pragma once
// Dynamic parameter identification from joint torques measured along
// trajectories (IdentificationRegressor for the parameters x).
//
//   1. W (stacked regressor rows of all samples) and y = tau - tau_known;
//   2. the base parameters beta = K x from a QR with column pivoting of W
//      itself (identifiableCombinations: what this data identifies);
//   3. two-pass weighted least squares on W.cols(independent): ordinary LS,
//      then rows weighted by 1 / sigma_j, sigma_j the residual standard
//      deviation of joint j in the first pass; standard deviations from the
//      second pass's covariance s^2 (A^T A)^-1 (A the weighted columns);
//   4. the full x reproducing beta: the minimum-norm change from the nominal,
//      x = x0 + K^+ (beta - K x0), or, with `consistent`, physically
//      consistent bodies (consistent_identification.hpp).
#include <string>
#include <vector>

#include "modyn/calibration/identification_regressor.hpp"

namespace modyn {

// One sample: independent joint positions, velocities, accelerations and the
// measured torques (all Model::nv; nq for q).
struct TorqueSample {
  VectorX q, v, a, tau;
};

struct DynamicIdentificationOptions {
  IdentificationLayout layout;
  bool weighted = true;          // second, weighted pass
  double rank_tolerance = 1e-8;  // relative, of the column-scaled QR
  double warn_condition = 1e4;   // of the column-scaled base regressor
  // Physically consistent bodies and rods (log-Cholesky, Gauss-Newton with
  // Levenberg-Marquardt damping) instead of the minimum-norm change.
  bool consistent = false;
  // The consistent fit's regulariser towards the nominal model:
  // regularization * (mean diagonal of J^T J at the nominal) * |theta - theta0|^2.
  double regularization = 1e-6;
  int max_iterations = 200;
};

struct DynamicIdentificationResult {
  std::vector<std::string> names;  // IdentificationRegressor::names
  VectorX nominal;                 // x of the nominal model
  VectorX parameters;              // identified x (reproduces the base parameters)
  IdentifiableCombinations base;   // names and K of the base parameters
  VectorX base_values;             // beta (weighted LS)
  VectorX base_standard_deviations;
  VectorX joint_noise;          // sigma_j estimated from the first pass, per coordinate
  double condition_number = 0;  // column-scaled base regressor
  std::string warning;          // non-empty for a poorly conditioned identification
  int equations = 0;
  // Base parameters of the structure (rich motion around the data's poses);
  // base.rank() below it means the data does not excite everything.
  int structural_rank = 0;
  double rms_tau_before = 0;         // nominal model on the data, N m (N), all joints
  double rms_tau_after = 0;          // identified x (LS, or the consistent fit)
  double rms_tau_least_squares = 0;  // of the LS beta (the lowest reachable)
  bool consistent = false;
  int iterations = 0;  // of the consistent fit
  // Bodies (body_names) whose identified inertia is not physical (mass <= 0,
  // inertia not positive definite or the triangle inequality broken), "" if all are.
  std::string non_physical;
};

// Identifies the parameters of `model` from the samples. Throws ArgumentError for
// a sample of the wrong size, non-finite values, or no more equations than the
// structure's base parameters (structural_rank).
DynamicIdentificationResult identifyDynamics(const Model& model,
                                             const std::vector<TorqueSample>& samples,
                                             const DynamicIdentificationOptions& options = {});

// The identified model: `model` with result.parameters (IdentificationRegressor::apply).
Model identifiedModel(const Model& model, const DynamicIdentificationResult& result,
                      const IdentificationLayout& layout);

// RMS over samples and joints of rnea(model) - tau: a model's torque prediction error.
double torqueRms(const Model& model, const std::vector<TorqueSample>& samples);

// "" if every body's parameters (and every rod mass) are physical, else the
// names of the ones that are not: mass > 0 and the pseudo-inertia positive
// definite (which is the triangle inequality with a positive definite inertia).
std::string nonPhysicalBodies(const IdentificationRegressor& regressor, const VectorX& x);

}  // namespace modyn
