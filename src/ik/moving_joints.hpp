#pragma once
// The joints that move a frame, for the IK solvers (numerical and closed form).
#include <vector>

#include "modyn/compile/model.hpp"

namespace modyn::detail {

// The independent joints with velocity coordinates that move the frame, in
// body order (parents first): those on its path and, through loops, those on
// the loops that solve its path's dependent joints (and, transitively, the
// loops those need). On a serial model: chainJoints(model, frame).
std::vector<int> ikMovingJoints(const Model& model, int frame);

}  // namespace modyn::detail
