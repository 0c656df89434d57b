// Local POE forward kinematics and Jacobian (docs/modular.md#local-poe-kinematics).
#include "modyn/modular/poe.hpp"

#include "modyn/errors.hpp"
#include "modyn/math/lie.hpp"

namespace modyn::modular {

bool PoeModel::isSerial() const {
  for (int i = 0; i < size(); ++i)
    if (joints[static_cast<size_t>(i)].parent != i - 1) return false;
  return true;
}

void poeForwardKinematics(const PoeModel& poe, PoeData& data, ConstVectorRef q) {
  if (q.size() != poe.size())
    throw ArgumentError("poeForwardKinematics: q has " + std::to_string(q.size()) +
                        " entries, the chain " + std::to_string(poe.size()) + " joints");
  for (size_t i = 0; i < poe.joints.size(); ++i) {
    const PoeJoint& j = poe.joints[i];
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
  const Vector3 p =
      data.oMi[static_cast<size_t>(joint)].act(link_T_frame.p);  // frame origin, world
  data.J.setZero();
  for (int j = joint; j >= 0; j = poe.joints[static_cast<size_t>(j)].parent) {
    // Spatial twist Ad(T_0j) s_j, then its velocity at p instead of the world origin.
    const Motion S =
        act(data.oMi[static_cast<size_t>(j)], poe.joints[static_cast<size_t>(j)].twist);
    data.J.col(j).head<3>() = S.v + S.w.cross(p);
    data.J.col(j).tail<3>() = S.w;
  }
  return data.J;
}

}  // namespace modyn::modular
