#include "states_file.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "json_input.hpp"

namespace modyn::cli {

namespace {

using nlohmann::json;

const char* typeName(const json& j) {
  return j.type_name();
}

JointOrder readOrder(const json& root, const std::string& source, const Model& model) {
  auto it = root.find("joint_names");
  if (it == root.end() || it->is_null()) return JointOrder(model);
  if (!it->is_array())
    throw InputError(source + ": 'joint_names' must be an array of strings, not " + typeName(*it));
  std::vector<std::string> names;
  for (size_t i = 0; i < it->size(); ++i) {
    const json& n = (*it)[i];
    if (!n.is_string())
      throw InputError(source + ": joint_names[" + std::to_string(i) + "] must be a string, not " +
                       typeName(n));
    names.push_back(n.get<std::string>());
  }
  return JointOrder(model, names, source);
}

// The vector under `key` of state `index`, in file order; zeros when absent and
// not required.
VectorX readVector(const json& state, const char* key, int expected, bool required, size_t index,
                   const std::string& source, const std::string& order_note) {
  const std::string where = source + ": state " + std::to_string(index) + ": ";
  auto it = state.find(key);
  if (it == state.end() || it->is_null()) {
    if (required) throw InputError(where + "missing key '" + key + "'");
    return VectorX::Zero(expected);
  }
  if (!it->is_array())
    throw InputError(where + "'" + key + "' must be an array of numbers, not " + typeName(*it));
  if (static_cast<int>(it->size()) != expected)
    throw InputError(where + "'" + key + "' has " + std::to_string(it->size()) +
                     " entries, expected " + std::to_string(expected) + " (" +
                     (key[0] == 'q' ? "one per joint coordinate" : "one per degree of freedom") +
                     ", " + order_note + ")");
  VectorX x(expected);
  for (int i = 0; i < expected; ++i) {
    const json& e = (*it)[static_cast<size_t>(i)];
    if (!e.is_number())
      throw InputError(where + key + "[" + std::to_string(i) + "] must be a number, not " +
                       typeName(e));
    x(i) = e.get<double>();
    if (!std::isfinite(x(i)))
      throw InputError(where + key + "[" + std::to_string(i) + "] is not finite");
  }
  return x;
}

}  // namespace

StatesFile parseStates(const std::string& text, const std::string& source, const Model& model) {
  const json root = parseJson(text, source);
  if (!root.is_object())
    throw InputError(source + ": expected a JSON object with a 'states' array, found " +
                     typeName(root));
  StatesFile file{readOrder(root, source, model), {}};
  auto states = root.find("states");
  if (states == root.end()) throw InputError(source + ": missing key 'states'");
  if (!states->is_array())
    throw InputError(source + ": 'states' must be an array, not " + typeName(*states));

  const bool named = root.contains("joint_names") && !root["joint_names"].is_null();
  const std::string note = named ? "in joint_names order" : "in the model's joint order";
  file.states.reserve(states->size());
  for (size_t i = 0; i < states->size(); ++i) {
    const json& s = (*states)[i];
    if (!s.is_object())
      throw InputError(source + ": state " + std::to_string(i) + " must be an object, not " +
                       typeName(s));
    State st;
    st.q = file.order.qToModel(readVector(s, "q", file.order.nq(), true, i, source, note));
    st.v = file.order.vToModel(readVector(s, "v", file.order.nv(), false, i, source, note));
    st.a = file.order.vToModel(readVector(s, "a", file.order.nv(), false, i, source, note));
    file.states.push_back(std::move(st));
  }
  return file;
}

}  // namespace modyn::cli
