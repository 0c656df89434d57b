#pragma once
// Input of `modyn compute`: {"joint_names": [...] (optional), "states": [{"q": [...],
// "v": [...], "a": [...]}, ...]}. Other keys are ignored. Vectors are converted
// to the model's joint order when read.
#include <string>
#include <vector>

#include "joint_order.hpp"

namespace modyn::cli {

struct State {
  VectorX q;  // configuration (nq), model order
  VectorX v;  // velocity (nv), model order; zero when the file has no "v"
  VectorX a;  // acceleration (nv), model order; zero when the file has no "a"
};

struct StatesFile {
  JointOrder order;  // the file's joint order (the model's when it has no joint_names)
  std::vector<State> states;
};

// Parse `text` (read from `source`, used in messages). Throws InputError naming
// the source, and for vectors the state index and key.
StatesFile parseStates(const std::string& text, const std::string& source, const Model& model);

}  // namespace modyn::cli
