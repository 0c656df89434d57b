// modyn compute MODEL --frame NAME --states FILE.json
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "compute_state.hpp"
#include "modyn/errors.hpp"

namespace modyn::cli {

namespace {

using ojson = nlohmann::ordered_json;

std::string dump(const ojson& j, int indent) {
  return j.dump(indent, ' ', false, ojson::error_handler_t::replace);
}

// `text` with every line after the first indented by `by` spaces (a state
// object dumped on its own, placed inside the "states" array).
std::string indentLines(const std::string& text, int by) {
  std::string out;
  out.reserve(text.size() + 64);
  for (char c : text) {
    out += c;
    if (c == '\n') out.append(static_cast<size_t>(by), ' ');
  }
  return out;
}

}  // namespace

void runCompute(const ComputeOptions& options, std::ostream& out) {
  std::unique_ptr<Manipulator> robot = loadForCli(options.model);
  const Model& model = robot->model();
  const int frame = model.frameId(options.frame);  // ArgumentError listing the frames
  const StatesFile file =
      parseStates(readFile(options.states_path, "states file"), options.states_path, model);

  Data& data = robot->data();
  const ComputeContext ctx{model, file.order, frame};
  auto compute = [&](size_t i) {
    try {
      return computeState(ctx, data, file.states[i]);
    } catch (const NonFiniteResult& e) {
      throw InputError(options.states_path + ": state " + std::to_string(i) + ": " + e.what());
    } catch (const Error& e) {
      throw InputError(options.states_path + ": state " + std::to_string(i) + ": " + e.what());
    }
  };
  // Nothing is written when a state fails: a first pass only checks that every
  // state can be computed, so that the second can stream its results without
  // holding them (the output of 100,000 states is hundreds of MB as JSON).
  for (size_t i = 0; i < file.states.size(); ++i) compute(i);

  // {"joint_names": ..., "frame": ..., "states": [...]} written state by state,
  // formatted exactly as one dump of the whole object would be.
  ojson head = ojson::object();
  head["joint_names"] = file.order.names();
  head["frame"] = options.frame;
  head["states"] = ojson::array();
  std::string text = dump(head, options.indent);
  const bool pretty = options.indent >= 0;
  const std::string tail = pretty ? "]\n}" : "]}";
  text.resize(text.size() - tail.size());  // up to and including "["
  out << text;
  const std::string inner(pretty ? 2 * static_cast<size_t>(options.indent) : 0, ' ');
  for (size_t i = 0; i < file.states.size(); ++i) {
    if (i > 0) out << ',';
    if (pretty) out << '\n' << inner;
    out << (pretty ? indentLines(dump(compute(i), options.indent), 2 * options.indent)
                   : dump(compute(i), options.indent));
  }
  if (pretty && !file.states.empty())
    out << '\n' << std::string(static_cast<size_t>(options.indent), ' ');
  out << (pretty ? "]\n}" : "]}") << "\n";
}

}  // namespace modyn::cli
