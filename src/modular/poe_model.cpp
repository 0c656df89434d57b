// The POE form of a compiled Model (for comparing formulations on any tree).
#include "modyn/errors.hpp"
#include "modyn/modular/poe.hpp"

namespace modyn::modular {

PoeModel poeFromModel(const Model& m) {
  PoeModel poe;
  poe.gravity = m.gravity;
  for (int i = 1; i < m.nbodies; ++i) {
    const JointType t = m.joint_type[i];
    if (m.nv_joint[i] != 1 || m.idx_v[i] != i - 1)
      throw ArgumentError("poeFromModel: joint '" + m.joint_names[i] + "' of model '" + m.name +
                          "' is of type " + toString(t) +
                          "; only one-coordinate joints have a POE twist here");
    PoeJoint j;
    j.name = m.joint_names[i];
    j.link_frame = m.body_names[i];
    j.parent = m.parent[i] - 1;  // body 0 (the world) is the base link
    j.T0 = m.placement[i];
    const Vector3& a = m.axis[i];
    j.prismatic = isPrismatic(t);
    j.twist = j.prismatic
                  ? Motion(a, Vector3::Zero())
                  : Motion(t == JointType::Screw ? Vector3(m.pitch[i] * a) : Vector3::Zero(), a);
    j.inertia = m.inertia[i];
    j.armature = m.armature[i];
    j.damping = m.damping[i];
    j.coulomb = m.coulomb[i];
    j.stiffness = m.stiffness[i];
    j.rest = m.rest[i];
    poe.joints.push_back(j);
  }
  return poe;
}

}  // namespace modyn::modular
