#pragma once
// modyn ik --plot DIR: statistics of a run of targets as SVG and PNG figures.
#include <string>
#include <vector>

namespace modyn::cli {

struct IkOutcome {
  bool success = false;
  bool position_only = false;
  double time_us = 0.0;
  double position_error = 0.0;     // m
  double orientation_error = 0.0;  // rad (unused for position targets)
};

// Writes DIR/ik_solved_within (the fraction of targets solved within a time,
// the solver's usual benchmark curve), DIR/ik_time (solve time per target) and
// DIR/ik_errors (log10 of the position and orientation errors per target);
// returns the paths written.
std::vector<std::string> writeIkPlots(const std::string& dir, const std::string& title,
                                      const std::vector<IkOutcome>& outcomes);

}  // namespace modyn::cli
