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
#include <memory>
#include <string>
#include <vector>

#include "modyn/manipulator.hpp"
#include "modyn/modular/kinematic_graph.hpp"

namespace modyn::modular {

// One component of the generated description.
struct PlannedComponent {
  enum class Type { Base, Fixed, Link, Revolute, Prismatic };
  Type type = Type::Fixed;
  std::string name;
  Transform placement;                                   // fixed, link: frame_b in frame_a
  MassProperties mass;                                   // link
  std::vector<std::pair<std::string, Transform>> ports;  // link: name, frame_a_T_port
  Vector3 axis = Vector3::UnitZ();                       // joints, in frame_a
  JointLimits limits;
  Gear gear;
};

// A connection from a B connector ("frame_b" or a port name) to a frame_a.
struct PlannedConnection {
  std::string from, from_connector;
  std::string to;
};

struct ComponentPlan {
  std::string name;
  std::vector<PlannedComponent> components;    // the Base first
  std::vector<PlannedConnection> connections;  // in the model's depth-first order
};

// The components of a validated assembly. Throws ParseError when a generated
// name collides with an instance name.
ComponentPlan planComponents(const Catalogue& catalogue, const AssemblySpec& assembly,
                             const KinematicGraph& graph);

// Create, connect and init() the planned components in a Manipulator.
std::unique_ptr<Manipulator> buildManipulator(const ComponentPlan& plan);

// The plan as a modyn YAML model (docs/model-format.md); loadYamlString() of
// the text gives the same model (numbers are written to round-trip exactly).
std::string toYaml(const ComponentPlan& plan);

// Validate, plan and build in one step.
std::unique_ptr<Manipulator> assemble(const Catalogue& catalogue, const AssemblySpec& assembly);

}  // namespace modyn::modular
