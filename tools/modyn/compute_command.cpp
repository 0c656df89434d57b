// modyn compute MODEL --frame NAME --states FILE.json
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "modyn/errors.hpp"
#include "compute_state.hpp"

namespace modyn::cli {

void runCompute(const ComputeOptions& options, std::ostream& out) {
  std::unique_ptr<Manipulator> robot = loadForCli(options.model);
  const Model& model = robot->model();
  const int frame = model.frameId(options.frame);  // ArgumentError listing the frames
  const StatesFile file =
      parseStates(readFile(options.states_path, "states file"), options.states_path, model);

  Data& data = robot->data();
  const ComputeContext ctx{model, file.order, frame};
  nlohmann::ordered_json states = nlohmann::ordered_json::array();
  for (size_t i = 0; i < file.states.size(); ++i) {
    try {
      states.push_back(computeState(ctx, data, file.states[i]));
    } catch (const Error& e) {
      throw InputError(options.states_path + ": state " + std::to_string(i) + ": " + e.what());
    }
  }

  nlohmann::ordered_json result = nlohmann::ordered_json::object();
  result["joint_names"] = file.order.names();
  result["frame"] = options.frame;
  result["states"] = std::move(states);
  out << result.dump(options.indent) << "\n";
}

}  // namespace modyn::cli
