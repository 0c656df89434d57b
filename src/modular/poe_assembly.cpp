// Local POE parameters of an assembly from its modules' port geometry
// (docs/modular.md#local-poe-kinematics).
#include "modyn/modular/poe.hpp"

#include "modyn/errors.hpp"

namespace modyn::modular {

namespace {
Inertia toInertia(const MassProperties& m) {
  return Inertia(m.mass, m.com, m.inertia);
}
}  // namespace

PoeModel poeFromAssembly(const Catalogue& catalogue, const AssemblySpec& assembly,
                         const KinematicGraph& graph) {
  if (!graph.isTree())
    throw ArgumentError("poeFromAssembly: assembly '" + assembly.name + "' has " +
                        std::to_string(graph.cycles.size()) +
                        " cycle(s); the local POE parameters are for tree-structured assemblies");
  PoeModel poe;
  poe.base = Transform::Identity();  // the base module frame is the world
  std::vector<int> index(static_cast<size_t>(assembly.cols()), -1);  // POE index of each column
  for (size_t k = 0; k < graph.joint_order.size(); ++k)
    index[static_cast<size_t>(graph.joint_order[k])] = static_cast<int>(k);
  for (const int c : graph.joint_order) {
    const size_t cc = static_cast<size_t>(c);
    const int parent_link = graph.parent_link[cc], child_link = graph.child_link[cc];
    const LinkModule& P =
        *catalogue.findLink(assembly.links[static_cast<size_t>(parent_link)].module);
    const LinkModule& C =
        *catalogue.findLink(assembly.links[static_cast<size_t>(child_link)].module);
    const JointModule& J = *catalogue.findJoint(assembly.joints[cc].module);
    // parent frame -> parent's port -> (mated) joint input port -> joint frame
    // -> output port -> (mated) child's port -> child frame; input and output
    // swapped, and the motion reversed, for a joint mounted the other way round.
    const bool reversed = graph.reversed[cc];
    const Transform parent_T_joint = P.ports[static_cast<size_t>(graph.parent_port[cc] - 1)] *
                                     mate(graph.parent_turn[cc]) *
                                     (reversed ? J.output : J.input).inverse();
    const Transform joint_T_child =
        (reversed ? J.input : J.output) * mate(graph.child_turn[cc]) *
        C.ports[static_cast<size_t>(graph.child_port[cc] - 1)].inverse();
    const MassProperties& parent_side = reversed ? J.rotor : J.housing;
    const MassProperties& child_side = reversed ? J.housing : J.rotor;
    const Vector3 axis = reversed ? Vector3(-J.axis) : J.axis;
    PoeJoint j;
    j.name = assembly.joints[cc].name;
    j.link_frame = assembly.links[static_cast<size_t>(child_link)].name + "_mount";
    const int pj = graph.parent_joint[static_cast<size_t>(parent_link)];
    j.parent = pj < 0 ? -1 : index[static_cast<size_t>(pj)];
    j.prismatic = J.kind == JointKind::Prismatic;
    j.T0 = parent_T_joint * joint_T_child;
    const Motion s_joint =
        j.prismatic ? Motion(axis, Vector3::Zero()) : Motion(Vector3::Zero(), axis);
    j.twist = actInv(joint_T_child, s_joint);  // the joint's twist seen from the child frame
    // Link i carries its module, the moving side of joint i, and the fixed sides
    // of the joints on its ports (added below, when they are reached).
    j.inertia = toInertia(C.mass) + toInertia(child_side).transformed(joint_T_child.inverse());
    j.armature = J.gear.ratio * J.gear.ratio * J.gear.rotor_inertia;
    j.damping = J.gear.viscous;
    j.coulomb = J.gear.coulomb;
    if (j.parent >= 0) {
      PoeJoint& p = poe.joints[static_cast<size_t>(j.parent)];
      p.inertia = p.inertia + toInertia(parent_side).transformed(parent_T_joint);
    }
    poe.joints.push_back(j);
  }
  return poe;
}

}  // namespace modyn::modular
