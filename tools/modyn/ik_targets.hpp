#pragma once
// Input of `modyn ik`: {"targets": [{"pose": [16 numbers, 4x4 row-major
// world_T_frame], "q0": [...] (optional, model joint order)}, ...]}; a target
// may give "position": [x, y, z] instead of "pose" (the frame origin only).
#include <string>
#include <vector>

#include "modyn/compile/model.hpp"

namespace modyn::cli {

// Largest accepted distance of a target from the world origin, m. No robot
// reaches farther; a larger number is a unit or typing error, and its square
// would overflow the solvers' error measure.
constexpr double kMaxTargetDistance = 1e6;

struct IkTargetEntry {
  Transform pose;              // the rotation is the identity for a position target
  bool position_only = false;  // "position" instead of "pose"
  bool has_q0 = false;
  VectorX q0;  // model.nq entries when has_q0
};

// Parse `text` (read from `source`, used in messages). Throws InputError naming
// the source, the target index and what is wrong.
std::vector<IkTargetEntry> parseIkTargets(const std::string& text, const std::string& source,
                                          const Model& model);

}  // namespace modyn::cli
