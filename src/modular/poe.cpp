// Local POE forward kinematics and Jacobian (docs/modular.md#local-poe-kinematics).
#include "modyn/modular/poe.hpp"

#include "modyn/errors.hpp"
#include "modyn/math/lie.hpp"

namespace modyn::modular {

namespace {

// A workspace of another model, or a joint listed before its parent, would
// read outside data.oMi or loop forever; both are cheap to rule out.
void checkData(const PoeModel& poe, const PoeData& data, const char* who) {
  if (data.oMi.size() != poe.joints.size() || data.J.cols() != poe.size())
    throw ArgumentError(std::string(who) + ": the PoeData was made for a model of " +
                        std::to_string(data.oMi.size()) + " joints, this one has " +
                        std::to_string(poe.size()));
}
[[noreturn]] void badParent(const PoeJoint& j, const char* who) {
  throw ArgumentError(std::string(who) + ": joint '" + j.name + "' has parent " +
                      std::to_string(j.parent) +
                      ", not an earlier joint; list every parent before its children");
}

}  // namespace

bool PoeModel::isSerial() const {
  for (int i = 0; i < size(); ++i)
    if (joints[static_cast<size_t>(i)].parent != i - 1) return false;
  return true;
}

void poeForwardKinematics(const PoeModel& poe, PoeData& data, ConstVectorRef q) {
  if (q.size() != poe.size())
    throw ArgumentError("poeForwardKinematics: q has " + std::to_string(q.size()) +
                        " entries, the chain " + std::to_string(poe.size()) + " joints");
  checkData(poe, data, "poeForwardKinematics");
  for (size_t i = 0; i < poe.joints.size(); ++i) {
    const PoeJoint& j = poe.joints[i];
    if (j.parent >= static_cast<int>(i)) badParent(j, "poeForwardKinematics");
    const Transform& parent = j.parent < 0 ? poe.base : data.oMi[static_cast<size_t>(j.parent)];
    const double qi = q[static_cast<Eigen::Index>(i)];
    data.oMi[i] = parent * j.T0 * expSE3(Motion(j.twist.v * qi, j.twist.w * qi));
  }
}

const Matrix6X& poeJacobian(const PoeModel& poe, PoeData& data, int joint,
                            const Transform& link_T_frame) {
  if (joint < 0 || joint >= poe.size())
    throw ArgumentError("poeJacobian: joint index " + std::to_string(joint) +
                        " out of range (0 to " + std::to_string(poe.size() - 1) + ")");
  checkData(poe, data, "poeJacobian");
  const Vector3 p =
      data.oMi[static_cast<size_t>(joint)].act(link_T_frame.p);  // frame origin, world
  data.J.setZero();
  for (int j = joint; j >= 0; j = poe.joints[static_cast<size_t>(j)].parent) {
    if (poe.joints[static_cast<size_t>(j)].parent >= j)
      badParent(poe.joints[static_cast<size_t>(j)], "poeJacobian");
    // Spatial twist Ad(T_0j) s_j, then its velocity at p instead of the world origin.
    const Motion S =
        act(data.oMi[static_cast<size_t>(j)], poe.joints[static_cast<size_t>(j)].twist);
    data.J.col(j).head<3>() = S.v + S.w.cross(p);
    data.J.col(j).tail<3>() = S.w;
  }
  return data.J;
}

}  // namespace modyn::modular
