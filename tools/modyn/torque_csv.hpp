#pragma once
// The data file of `modyn identify`: CSV with a header naming, for each
// independent joint J (modyn info's joint_names), q_J, v_J, a_J and tau_J, or
// t, q_J and tau_J only (velocities and accelerations are then differentiated).
// Errors name FILE:LINE:COLUMN (column: the character, 1-based).
#include <string>
#include <vector>

#include "modyn/calibration/dynamic_identification.hpp"

namespace modyn::cli {

struct TorqueCsv {
  bool has_derivatives = false;       // q, v, a, tau columns (else t, q, tau)
  std::vector<double> t;              // when there is a t column
  std::vector<TorqueSample> samples;  // v and a empty without derivatives
  std::vector<int> lines;             // file line of each sample
  int last_line = 0;
};

// Throws InputError "path:line:column: what".
TorqueCsv readTorqueCsv(const std::string& path, const std::vector<std::string>& joints);
TorqueCsv parseTorqueCsv(const std::string& text, const std::string& path,
                         const std::vector<std::string>& joints);

}  // namespace modyn::cli
