#pragma once
// Excitation trajectories for dynamic identification: a finite Fourier series
// per independent joint (Swevers et al.),
//   q_j(t) = q0_j + sum_l a_jl / (w l) sin(w l t) - b_jl / (w l) cos(w l t),  w = 2 pi f,
// periodic with period 1/f, with analytic v and a. Limits: the oscillating
// part of each joint is scaled down (never up) until position, velocity and
// acceleration stay within the limits at every sample of the grid, so every
// coefficient vector is feasible; the coefficients are optimised for the
// condition number of the column-scaled base regressor stacked over the grid
// (random restarts, then coordinate search with a halving step).
#include <cstdint>
#include <functional>
#include <vector>

#include "modyn/calibration/dynamic_identification.hpp"

namespace modyn {

struct FourierTrajectory {
  double base_frequency = 0.1;  // Hz
  VectorX q0;                   // nq (one-coordinate joints: nq == nv)
  MatrixX a, b;                 // nv x harmonics
  int harmonics() const { return static_cast<int>(a.cols()); }
  void evaluate(double t, VectorX& q, VectorX& v, VectorX& acc) const;
};

struct ExcitationOptions {
  double base_frequency = 0.1;  // Hz
  int harmonics = 5;
  int samples = 200;  // grid over one period (the samples the limits and the condition number use)
  // Per independent coordinate; empty: the model's limits (position, velocity)
  // or the defaults below where those are infinite or absent.
  VectorX lower, upper, velocity, acceleration;
  double default_range = 1.0;          // rad (m) either side of q0 without finite position limits
  double default_velocity = 2.0;       // rad/s (m/s)
  double default_acceleration = 10.0;  // rad/s^2 (m/s^2)
  int restarts = 5;                    // random starts; the best is refined
  int evaluations = 2000;              // condition-number evaluations in the refinement
  std::uint64_t seed = 1;
  IdentificationLayout layout;  // the parameters to excite (friction columns too)
  // Called after each evaluation with (done, at most restarts + evaluations),
  // e.g. for a progress bar; optional.
  std::function<void(int done, int total)> progress;
};

struct ExcitationResult {
  FourierTrajectory trajectory;
  std::vector<double> times;       // the grid
  double initial_condition = 0.0;  // of the first random start
  double condition = 0.0;          // of the result
  int evaluations = 0;
};

// The grid's torque samples of a trajectory: tau = rnea(model) (closed loops
// over the independent joints).
std::vector<TorqueSample> sampleTrajectory(const Model& model, const FourierTrajectory& trajectory,
                                           const std::vector<double>& times);
std::vector<double> uniformTimes(double duration, int samples);  // [0, duration)

// Condition number of the column-scaled base regressor over the samples.
double excitationCondition(const Model& model, const FourierTrajectory& trajectory,
                           const std::vector<double>& times, const IdentificationLayout& layout);

// Random coefficients scaled into the limits.
FourierTrajectory randomExcitation(const Model& model, const ExcitationOptions& options,
                                   std::mt19937_64& rng);
// The optimised trajectory.
ExcitationResult optimizeExcitation(const Model& model, const ExcitationOptions& options = {});

}  // namespace modyn
