// Coupled (mimic) joints: from names to bodies, chains of couplings resolved to
// the independent joint at their end, and the checks that make the result a
// valid coordinate reduction q_tree = [q; ratio * q_master + offset].
#include <cmath>
#include <string>

#include "modyn/errors.hpp"
#include "phases.hpp"

namespace modyn::detail {

namespace {

int bodyOfJoint(const Model& model, const std::string& name, const MimicRecord& r) {
  for (int i = 1; i < static_cast<int>(model.joint_names.size()); ++i)
    if (model.joint_names[i] == name) return i;
  throw ModelError("mimic coupling '" + r.joint + " = " + std::to_string(r.multiplier) + " * " +
                       r.mimicked + " + " + std::to_string(r.offset) +
                       "': the model has no moving joint '" + name + "'",
                   ElementKind::Joint, r.joint);
}

std::string jointLabel(const Model& m, int b) {
  return "joint '" + m.joint_names[b] + "'";
}

}  // namespace

void addNamedCouplings(const Model& model, const std::vector<MimicRecord>& mimics,
                       std::vector<PendingCoupling>& couplings) {
  for (const MimicRecord& r : mimics) {
    if (!std::isfinite(r.multiplier) || !std::isfinite(r.offset))
      throw ModelError(
          "mimic coupling of joint '" + r.joint + "': multiplier and offset must be finite",
          ElementKind::Joint, r.joint);
    couplings.push_back({bodyOfJoint(model, r.joint, r), bodyOfJoint(model, r.mimicked, r),
                         r.multiplier, r.offset});
  }
}

// Fills follow/ratio/offset per body: q[b] = ratio[b] * q[follow[b]] + offset[b]
// with follow[b] an independent joint, or follow[b] = -1.
void resolveCouplings(const Model& model, const std::vector<PendingCoupling>& pending,
                      std::vector<int>& follow, std::vector<double>& ratio,
                      std::vector<double>& offset) {
  const int n = model.nbodies;
  std::vector<int> direct(n, -1);
  std::vector<double> r(n, 1.0), o(n, 0.0);
  for (const PendingCoupling& c : pending) {
    for (int b : {c.body, c.master})
      if (model.nv_joint[b] != 1 || model.nq_joint[b] != 1)
        throw ModelError(
            "coupling of " + jointLabel(model, c.body) + " to " + jointLabel(model, c.master) +
                ": " + jointLabel(model, b) + " is a " + toString(model.joint_type[b]) +
                " joint; only one-coordinate joints (revolute, prismatic, screw) can be coupled",
            ElementKind::Joint, model.joint_names[c.body]);
    if (c.body == c.master)
      throw ModelError(
          "coupling of " + jointLabel(model, c.body) + ": a joint cannot be coupled to itself",
          ElementKind::Joint, model.joint_names[c.body]);
    if (direct[c.body] >= 0)
      throw ModelError(jointLabel(model, c.body) + " is coupled twice: to '" +
                           model.joint_names[direct[c.body]] + "' and to '" +
                           model.joint_names[c.master] + "'",
                       ElementKind::Joint, model.joint_names[c.body]);
    direct[c.body] = c.master;
    r[c.body] = c.ratio;
    o[c.body] = c.offset;
  }
  follow.assign(n, -1);
  ratio.assign(n, 1.0);
  offset.assign(n, 0.0);
  for (int b = 1; b < n; ++b) {
    if (direct[b] < 0) continue;
    // q_b = R q_m + O along the chain b -> direct[b] -> ... until an independent joint.
    double R = 1.0, O = 0.0;
    std::string chain = model.joint_names[b];
    int m = b;
    for (int steps = 0; direct[m] >= 0; ++steps) {
      if (steps >= n)
        throw ModelError("mimic couplings form a cycle (" + chain +
                             " ...): every chain of couplings must end at an independent joint",
                         ElementKind::Joint, model.joint_names[b]);
      O = R * o[m] + O;
      R *= r[m];
      m = direct[m];
      chain += " -> " + model.joint_names[m];
    }
    follow[b] = m;
    ratio[b] = R;
    offset[b] = O;
  }
}

}  // namespace modyn::detail
