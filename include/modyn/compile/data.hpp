#pragma once
// Workspace of the algorithms, sized once from a Model. Each algorithm family
// uses its own fields; nothing here is resized by an algorithm.
#include <vector>

#include "modyn/compile/model.hpp"

namespace modyn {

struct Data {
  explicit Data(const Model& model);

  // Kinematics
  std::vector<Transform> liMi;  // parent_T_body (nbodies)
  std::vector<Transform> oMi;   // world_T_body (nbodies)
  std::vector<Motion> v;        // body twist in body axes at the body origin (nbodies)
  std::vector<Motion> a;        // body spatial acceleration, body axes (nbodies)
  std::vector<Transform> oMf;   // world_T_frame (nframes)
  Matrix6X J;                   // frame Jacobian (6 x nv)
};

}  // namespace modyn
