#pragma once
// Simulated calibration experiments: a nominal robot perturbed by known random
// component parameter errors, measured in random configurations, with noise,
// to try kinematic calibration before using real data.
#include <cstdint>
#include <string>
#include <vector>

#include "modyn/calibration/kinematic_calibration.hpp"

namespace modyn {

struct SimulatedExperimentOptions {
  int identification = 40;        // configurations to identify from
  int validation = 20;            // held-out configurations
  double max_translation = 2e-3;  // m, |error| of a placement's position, rod lengths
  double max_rotation = 0.5 * 3.14159265358979323846 / 180;  // rad, of a placement or axis
  double position_noise = 0;                                 // m, standard deviation per coordinate
  double orientation_noise = 0;  // rad, standard deviation per rotation-vector coordinate
  // Joint values uniform within the limits (randomConfiguration), or uniform
  // in [q_low, q_high] for every joint when q_low < q_high (the caller keeps
  // that range within the limits; loops close near their assembly).
  double q_low = 0, q_high = 0;
  // Further frames measured in every configuration with the calibration's one
  // (a tree's tools measured together): each gives a measurement of its own,
  // PoseMeasurement::frame set.
  std::vector<std::string> other_frames;
  std::uint64_t seed = 1;
};

struct SimulatedExperiment {
  VectorX true_errors;  // the injected offsets (ComponentParameterEditor)
  std::vector<PoseMeasurement> identification, validation;
  std::vector<PoseMeasurement> validation_exact;  // the validation set without noise
};

// `robot` is the nominal model (left at nominal); measurements of `frame`.
SimulatedExperiment simulateCalibrationExperiment(Manipulator& robot, const std::string& frame,
                                                  const SimulatedExperimentOptions& options = {});

}  // namespace modyn
