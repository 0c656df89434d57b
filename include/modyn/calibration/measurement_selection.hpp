#pragma once
// Choosing measurement configurations for kinematic calibration: k of a set
// of candidate joint vectors that make the identification well conditioned,
// by the observability index O1 of Borm and Menq (1991),
//   O1 = (sigma_1 sigma_2 ... sigma_r)^(1/r) / sqrt(n),
// the geometric mean of the singular values of the scaled identification
// Jacobian (columns of unit norm, as calibrateKinematics scales them) over
// its r identifiable directions, n the number of configurations.
//
// The choice is greedy, then improved by exchange passes: configurations are
// added one at a time, each the candidate that most increases
// log det(J^T J + eps I) (eps small, so that the first few, which cannot see
// every direction yet, are still ranked), until k are chosen; then each chosen
// configuration is swapped for the candidate that most increases det(J^T J),
// pass after pass, until a pass changes nothing (or max_exchange_passes). For
// a fixed n that maximises O1. The Jacobian is the one at the nominal model,
// scaled and projected on the directions all candidates identify.
#include "modyn/calibration/kinematic_calibration.hpp"

namespace modyn {

struct MeasurementSelectionOptions {
  bool position_only = false;    // measured positions only (3 rows per configuration)
  double length_scale = 0.1;     // m per rad, as CalibrationOptions::length_scale
  double rank_tolerance = 1e-8;  // relative singular value below which a direction is unseen
  int max_exchange_passes = 20;
};

struct ObservabilityIndex {
  double o1 = 0;                // (sigma_1 ... sigma_r)^(1/r) / sqrt(n)
  double condition_number = 0;  // sigma_1 / sigma_r
  int rank = 0;                 // r
};

struct MeasurementSelection {
  std::vector<int> chosen;   // indices into the candidates, ascending
  ObservabilityIndex index;  // of the chosen set (observabilityIndex)
  int exchanges = 0;         // swaps made by the exchange passes
  int passes = 0;
};

// O1, condition number and rank of the scaled identification Jacobian of
// `robot` (nominal) measured at `configurations` (its own column scaling).
ObservabilityIndex observabilityIndex(Manipulator& robot, const std::string& frame,
                                      const std::vector<VectorX>& configurations,
                                      const MeasurementSelectionOptions& options = {});

// k of `candidates` (see above). Throws ArgumentError for k outside
// [1, candidates], a wrong q size, a non-finite value, or k configurations too
// few for the directions the candidates identify.
MeasurementSelection selectMeasurementConfigurations(
    Manipulator& robot, const std::string& frame, const std::vector<VectorX>& candidates, int k,
    const MeasurementSelectionOptions& options = {});

}  // namespace modyn
