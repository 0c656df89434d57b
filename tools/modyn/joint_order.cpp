#include "joint_order.hpp"

#include <map>

#include "cli_common.hpp"

namespace modyn::cli {

namespace {
// Joints with entries in q: coupled (mimic) joints follow their master instead.
bool hasCoordinates(const Model& model, int body) {
  return (model.nq_joint[body] > 0 || model.nv_joint[body] > 0) && !model.isCoupled(body);
}
std::string quoted(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "'" : ", '") + n + "'";
  return s;
}
}  // namespace

JointOrder::JointOrder(const Model& model) {
  for (int b = 1; b < model.nbodies; ++b)
    if (hasCoordinates(model, b)) addJoint(model, b);
}

JointOrder::JointOrder(const Model& model, const std::vector<std::string>& names,
                       const std::string& source) {
  std::map<std::string, int> body_of;
  for (int b = 1; b < model.nbodies; ++b) body_of.emplace(model.joint_names[b], b);
  std::map<std::string, bool> seen;
  for (const std::string& n : names) {
    auto it = body_of.find(n);
    if (it == body_of.end())
      throw InputError(source + ": joint_names: model '" + model.name + "' has no joint '" + n +
                       "' (its joints: " + quoted(model.jointNamesInOrder()) + ")");
    if (!seen.emplace(n, true).second)
      throw InputError(source + ": joint_names: joint '" + n + "' is listed twice");
    if (model.isCoupled(it->second))
      throw InputError(source + ": joint_names: joint '" + n + "' of model '" + model.name +
                       "' is coupled (mimic) to another joint and has no coordinate of its own");
    addJoint(model, it->second);
  }
  std::vector<std::string> missing;
  for (int b = 1; b < model.nbodies; ++b)
    if (hasCoordinates(model, b) && !seen.contains(model.joint_names[b]))
      missing.push_back(model.joint_names[b]);
  if (!missing.empty())
    throw InputError(source + ": joint_names: missing joint(s) " + quoted(missing) + " of model '" +
                     model.name + "'");
}

void JointOrder::addJoint(const Model& model, int body) {
  names_.push_back(model.joint_names[body]);
  for (int k = 0; k < model.nq_joint[body]; ++k) q_model_.push_back(model.idx_q[body] + k);
  for (int k = 0; k < model.nv_joint[body]; ++k) v_model_.push_back(model.idx_v[body] + k);
}

VectorX JointOrder::qToModel(const VectorX& q) const {
  VectorX out(nq());
  for (int i = 0; i < nq(); ++i) out(q_model_[i]) = q(i);
  return out;
}

VectorX JointOrder::vToModel(const VectorX& v) const {
  VectorX out(nv());
  for (int i = 0; i < nv(); ++i) out(v_model_[i]) = v(i);
  return out;
}

VectorX JointOrder::vFromModel(const VectorX& v) const {
  VectorX out(nv());
  for (int i = 0; i < nv(); ++i) out(i) = v(v_model_[i]);
  return out;
}

MatrixX JointOrder::columnsFromModel(const MatrixX& m) const {
  MatrixX out(m.rows(), nv());
  for (int i = 0; i < nv(); ++i) out.col(i) = m.col(v_model_[i]);
  return out;
}

MatrixX JointOrder::rowsAndColumnsFromModel(const MatrixX& m) const {
  MatrixX out(nv(), nv());
  for (int i = 0; i < nv(); ++i)
    for (int j = 0; j < nv(); ++j) out(i, j) = m(v_model_[i], v_model_[j]);
  return out;
}

}  // namespace modyn::cli
