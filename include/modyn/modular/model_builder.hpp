#pragma once
// Model generation from an AIM: the spanning tree becomes ordinary modyn
// components (Base, Link, FixedJoint, RevoluteJoint, PrismaticJoint) in a
// Manipulator, so every algorithm works on the result; the same components can
// be written as a modyn YAML model file. Naming (docs/modular.md#the-model):
//   link module L:   link "L" (frame: the module frame; an end effector's frame
//                    is its tool frame), ports "L.p1", "L.p2", ...;
//                    fixed "L_mount" from the mated port to the module frame
//                    (frame: the module frame; not for the base)
//   joint module j:  fixed "j_mount" (mated port to joint frame), link
//                    "j_housing", joint "j", link "j_output" (its frame: the
//                    output port)
//   the Base component is "world".
//   a chord j (a joint module that closes a cycle, docs/modular.md#closed-loops):
//                    its components as above on its parent link, a port "cut"
//                    on its last link (the mated port, where the child link's
//                    port is once the loop is closed), and the rigid cut
//                    joint "j_cut" from that port to the child link's port.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "modyn/manipulator.hpp"
#include "modyn/model/bodies.hpp"
#include "modyn/modular/kinematic_graph.hpp"

namespace modyn::modular {

// One component of the generated description.
struct PlannedComponent {
  enum class Type { Base, Fixed, Link, Revolute, Prismatic, Cut };
  Type type = Type::Fixed;
  std::string name;
  int line = 0;         // line of the module instance it comes from (for messages)
  Transform placement;  // fixed, link: frame_b in frame_a
  MassProperties mass;  // link
  std::vector<std::pair<std::string, Transform>> ports;  // link: name, frame_a_T_port
  Vector3 axis = Vector3::UnitZ();                       // joints, in frame_a
  JointLimits limits;
  Gear gear;
  JointMode mode = JointMode::Driven;  // joints
  std::optional<double> assembly;      // joints: the value where the loops are closed
  // Cut: rigid (its two frames coincide); the only kind the planner makes.
  CutJoint::Kind cut_kind = CutJoint::Kind::Rigid;
};

// A connection from a B connector ("frame_b" or a port name) to an A
// connector ("frame_a", or a cut's "frame_a1" or "frame_a2").
struct PlannedConnection {
  std::string from, from_connector;
  std::string to, to_connector = "frame_a";
};

struct ComponentPlan {
  std::string name;
  std::string source;                          // the assembly file (for messages)
  std::vector<PlannedComponent> components;    // the Base first
  std::vector<PlannedConnection> connections;  // in the model's depth-first order
};

// The components of a validated assembly. Throws ParseError when a generated
// name collides with an instance name.
ComponentPlan planComponents(const Catalogue& catalogue, const AssemblySpec& assembly,
                             const KinematicGraph& graph);

// Create, connect and init() the planned components in a Manipulator. For a
// plan with cuts, a ModelError of the loop analysis about a component (too
// many or too few dependent joints for a loop) is thrown as a ParseError at
// the line of the module instance it comes from.
std::unique_ptr<Manipulator> buildManipulator(const ComponentPlan& plan);

// The plan as a modyn YAML model (docs/model-format.md); loadYamlString() of
// the text gives the same model (numbers are written to round-trip exactly).
std::string toYaml(const ComponentPlan& plan);

// Validate, plan and build in one step.
std::unique_ptr<Manipulator> assemble(const Catalogue& catalogue, const AssemblySpec& assembly);

}  // namespace modyn::modular
