#pragma once
// Local product-of-exponentials (POE) kinematics of tree-structured robots, a
// formulation of its own (docs/modular.md#local-poe-kinematics): each joint i
// moves link frame i relative to the frame of its parent link,
//
//   T_{p(i),i}(q_i) = T_{p(i),i}(0) exp(s_i q_i),   T_0i = T_0p(i) T_{p(i),i}(q_i),
//
// with T_{p(i),i}(0) the initial dyad transform and s_i the unit joint twist
// [v; w] in frame i (revolute: w the axis, v = r x w for a point r on it;
// prismatic: v the direction, w = 0). For a serial chain this is
// T_0n = T_0 prod_i T_{i-1,i}(0) exp(s_i q_i). Jacobians come from adjoints:
// the spatial twist of joint j is Ad(T_0j) s_j.
#include <string>
#include <vector>

#include "modyn/algorithms/dh.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/math/inertia.hpp"
#include "modyn/modular/kinematic_graph.hpp"

namespace modyn::modular {

struct PoeJoint {
  std::string name;        // joint name
  std::string link_frame;  // name of the model frame that is link frame i ("" if none)
  int parent = -1;         // joint whose link carries this joint; -1: the base link
  Transform T0;            // T_{p(i),i}(0): link frame i in its parent link frame at q = 0
  Motion twist;            // s_i in link frame i, [v; w]
  bool prismatic = false;
  // For the dynamics (closed_form_dynamics.hpp): everything rigidly attached
  // to link i, in link frame i, and the joint's drive and spring.
  Inertia inertia;
  double armature = 0.0, damping = 0.0, coulomb = 0.0, stiffness = 0.0, rest = 0.0;
};

struct PoeModel {
  Transform base;                    // world_T_(base link frame)
  Vector3 gravity{0.0, 0.0, -9.81};  // in the world
  std::vector<PoeJoint> joints;      // in q order, every parent before its children
  int size() const { return static_cast<int>(joints.size()); }
  // Whether joint i's parent is i - 1 for every i (a serial chain).
  bool isSerial() const;
};

// The local POE parameters of an assembly, from the modules' port geometry:
// link frame i is the module frame of the link module that joint i carries
// (the model's frame "<link>_mount"), the base link frame is the world; joints
// in the model's q order. Throws ArgumentError for an assembly with cycles.
PoeModel poeFromAssembly(const Catalogue& catalogue, const AssemblySpec& assembly,
                         const KinematicGraph& graph);

// The POE form of a compiled Model whose joints all have one coordinate
// (revolute, prismatic, screw): link frame i is body i's frame, T(0) its joint
// placement, s_i its joint motion; inertias, drives, springs and gravity are
// copied. Throws ArgumentError for free-flyers.
PoeModel poeFromModel(const Model& model);

// Workspace of the POE algorithms, sized once.
struct PoeData {
  explicit PoeData(const PoeModel& poe) : oMi(poe.joints.size()), J(6, poe.size()) { J.setZero(); }
  std::vector<Transform> oMi;  // world pose of each link frame
  Matrix6X J;                  // 6 x n Jacobian, rows vx vy vz wx wy wz
};

// World poses of all link frames. Reads q (n entries); fills data.oMi.
// Allocates nothing.
void poeForwardKinematics(const PoeModel& poe, PoeData& data, ConstVectorRef q);
// Jacobian of the frame link_T_frame fixed to link `joint` (world-aligned at the
// frame's origin, as frameJacobian's default), from data.oMi (run
// poeForwardKinematics first). Fills and returns data.J. Allocates nothing.
const Matrix6X& poeJacobian(const PoeModel& poe, PoeData& data, int joint,
                            const Transform& link_T_frame = Transform::Identity());

// Standard D-H parameters of a serial POE chain whose tool is link_T_tool on
// the last link: the chain is turned into a Model and read by dhFromModel(), so
// the conventions (and the uniqueness rules) are those of modyn/algorithms/dh.hpp.
// A prismatic twist has no axis line; the line through the origin of the
// parent link frame is taken (where D-H frames put it). Throws ArgumentError
// for a chain that is empty, not serial, or has a twist that is not a unit
// rotation [r x w; w] or translation [v; 0].
DhChain dhFromPoe(const PoeModel& chain, const Transform& link_T_tool = Transform::Identity());
// The POE chain of D-H parameters: link frame i is D-H frame i (the base link
// frame is frame 0, at dh.base), so T_{i-1,i}(0) = A_i(0) and s_i = Ad(A_i(0)^-1) z,
// the joint's z axis seen from frame i. dh.tool is not part of the result: the
// tool is link_T_tool = dh.tool on the last link.
PoeModel poeFromDh(const DhChain& chain);

}  // namespace modyn::modular
