#pragma once
// What `modyn compute` reports for one state. This is the one place to extend
// when new outputs are added (e.g. "tau", "mass_matrix", "qdd").
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "modyn/compile/data.hpp"
#include "states_file.hpp"

namespace modyn::cli {

struct ComputeContext {
  const Model& model;
  const JointOrder& order;  // output order of joint-indexed results
  int frame;                // frame index in model.frames
};

// An output of a state is NaN or infinite (JSON cannot carry it); the message
// names the output. The caller adds the file and the state index.
class NonFiniteResult : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Outputs for `state` (model order) as a JSON object whose joint-indexed
// entries follow ctx.order. Matrices are row-major flat arrays. Throws
// NonFiniteResult, or modyn::Error from the algorithms.
nlohmann::ordered_json computeState(const ComputeContext& ctx, Data& data, const State& state);

// Row-major flat JSON array of a matrix (also used for 4x4 poses).
nlohmann::ordered_json rowMajor(const MatrixX& m);

}  // namespace modyn::cli
