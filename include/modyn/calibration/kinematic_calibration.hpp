#pragma once
// Kinematic calibration: the model's component parameters (placements of the
// base, links, ports and fixed joints, joint axes, rod lengths; see
// ComponentParameterEditor) identified from measured poses or positions of one
// frame, by Gauss-Newton with Levenberg-Marquardt damping.
//
//   ComponentParameterEditor robot description  <-  nominal (+) x
//   residual per measurement: [p_meas - p(q); w log(R_meas R(q)^T)]   (w: length scale)
//   J = d residual / dx from frameComponentParameterJacobian (also through loops)
//
// Columns are scaled to unit norm before the SVD, so the rank and the
// condition number do not depend on units. Directions the data cannot see
// (singular values below rank_tolerance * the largest) get no step: they stay at
// nominal (the minimum-norm step in the identifiable subspace).
#include "modyn/calibration/component_edit.hpp"

namespace modyn {

// One measurement: the independent joint vector (Model::nq) and the frame's
// measured world pose (its rotation is ignored in position-only calibration).
// `frame` names the measured frame when it is not the one the calibration is
// given (a tree's several tools measured together).
struct PoseMeasurement {
  VectorX q;
  Transform pose;
  std::string frame;  // empty: the calibration's frame
};

struct CalibrationOptions {
  bool position_only = false;
  double length_scale = 0.1;  // m per rad: the orientation error's weight
  int max_iterations = 50;
  double step_tolerance = 1e-10;   // stop when the scaled step is below this times (1 + |x|)
  double rank_tolerance = 1e-8;    // relative singular value below which a direction is unseen
  double warn_condition = 1e4;     // condition number (scaled, identifiable part) for a warning
  std::vector<std::string> fixed;  // parameters held at nominal by name ("base.x")
};

// Errors of a model's predictions against measurements.
struct PoseErrorStatistics {
  int count = 0;
  double mean_position = 0, rms_position = 0, max_position = 0;  // m
  double mean_orientation = 0, rms_orientation = 0,
         max_orientation = 0;  // rad (0 if position only)
};

struct CalibrationResult {
  std::vector<std::string> names;  // Model::component_parameter_names
  VectorX values;                  // identified offsets from nominal (ComponentParameterEditor)
  VectorX standard_deviations;     // 0 for a parameter the data cannot see or a fixed one
  int parameters = 0;              // parameters estimated (not fixed)
  int rank = 0;                    // of the scaled identification Jacobian
  double condition_number = 0;     // its largest / smallest kept singular value
  // The combinations the data cannot see, one per null direction, each led by
  // one parameter ("tool.rz", or "l1.x + 0.5 l2.x - ...").
  std::vector<std::string> unidentifiable;
  // Their leading parameters, one per combination: fixing these
  // (CalibrationOptions::fixed) leaves a set the data identifies fully.
  std::vector<std::string> unidentifiable_leading;
  std::string warning;  // non-empty for a poorly conditioned identification
  int iterations = 0;
  bool converged = false;
  PoseErrorStatistics before, after;                        // on the identification set
  PoseErrorStatistics validation_before, validation_after;  // count 0 without a validation set
};

// Calibrates `robot` (its current description is the nominal model) from
// `measurements` of frame `frame_name` (or of their own `frame`); statistics
// also on `validation` if given.
// Leaves `robot` at nominal; applyCalibration corrects it. Throws ArgumentError
// for an unknown frame, a wrong q size, a non-finite value, an invalid rotation
// or fewer equations than parameters.
CalibrationResult calibrateKinematics(Manipulator& robot, const std::string& frame_name,
                                      const std::vector<PoseMeasurement>& measurements,
                                      const std::vector<PoseMeasurement>& validation = {},
                                      const CalibrationOptions& options = {});

// Sets `robot`'s description (the nominal one calibrated) to the identified
// values and re-initialises it.
void applyCalibration(Manipulator& robot, const CalibrationResult& result);

// Errors of `model`'s poses of `frame` (or of a measurement's own) against the
// measurements.
PoseErrorStatistics poseErrors(const Model& model, const std::string& frame,
                               const std::vector<PoseMeasurement>& measurements,
                               bool position_only = false);

}  // namespace modyn
