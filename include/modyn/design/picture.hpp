#pragma once
// A picture of a designed robot at the task poses (docs/design.md#output):
// an SVG line drawing, side view (x-z) and top view (x-y), of the chain of
// module frames at each pose's solution, the task poses and the obstacles.
#include <string>
#include <vector>

#include "modyn/design/evaluate.hpp"
#include "modyn/design/search_space.hpp"

namespace modyn::design {

std::string designSvg(const SearchSpace& space, const Task& task, const Candidate& c,
                      const std::vector<PoseResult>& poses, const std::string& title);

}  // namespace modyn::design
