#pragma once
// Internal to the YAML model reader: the description of a model file, with
// line numbers, that yaml_model_parse.cpp reads from the document and
// yaml_model_build.cpp builds components from. Reference: docs/model-format.md.
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "modyn/manipulator.hpp"
#include "yaml_values.hpp"

namespace modyn::yamlmodel {

enum class Kind {
  Base,
  Revolute,
  Prismatic,
  Screw,
  Spherical,
  Universal,
  FreeFlyer,
  Fixed,
  Link,
  Body,
  Rod,
  Cut,
  ActuatedRod,
  Spring,
  Load,
  Instance
};

struct Template;

struct PortSpec {
  std::string name;
  Transform placement;
  int line = 0;
};

struct ComponentSpec {
  std::string name;
  std::string type;
  Kind kind = Kind::Fixed;
  int line = 0;
  Transform placement;
  Vector3 axis = Vector3::UnitZ();   // universal: axis1
  Vector3 axis2 = Vector3::UnitY();  // universal
  double pitch = 0.0;
  JointMode mode = JointMode::Driven;  // revolute, prismatic, screw, spherical, free_flyer
  JointLimits limits;                  // universal: axis 1's; actuated_rod: the length's
  JointLimits limits2;                 // universal: axis 2's
  std::optional<double> assembly2;     // universal: axis 2's
  MassProperties cylinder, piston;     // actuated_rod
  Gear gear;                           // joints
  JointSpring joint_spring;            // joints
  std::optional<double> assembly;      // joints: `assembly:` value
  double offset = 0.0;                 // joints, actuated rods: `offset:` (Joint::setOffset)
  std::string mimic_joint;             // joints: `mimic:` master in the same scope ("" none)
  double mimic_multiplier = 1.0, mimic_offset = 0.0;
  int mimic_line = 0;
  MassProperties mass;
  std::vector<PortSpec> ports;
  double rod_length = 0.0;
  double rod_mass = 0.0;
  CutJoint::Kind cut_kind = CutJoint::Kind::Spherical;        // cut_joint
  double stiffness = 0.0, rest_length = 0.0, damping = 0.0;   // spring
  Vector3 force = Vector3::Zero(), torque = Vector3::Zero();  // external_load
  ExternalLoad::Axes load_axes = ExternalLoad::Axes::World;
  Template* instance_of = nullptr;
};

// One end of a connection: component (index in its scope) and connector name.
struct End {
  size_t component = 0;
  std::string connector;
};

struct Connection {
  End from, to;
  int line = 0;
};

struct Exposure {
  std::string port;
  End inner;
  int line = 0;
};

struct Scope {
  std::string what;  // "the model" or "assembly 'arm'"
  std::vector<ComponentSpec> components;
  std::unordered_map<std::string, size_t> index;
  std::vector<Connection> connections;
};

struct Template {
  std::string name;
  int line = 0;
  Scope scope;
  std::vector<Exposure> exposures;
  std::vector<std::string> ports;  // exposed port names, in order
  // Reading state (yaml_model_parse.cpp only).
  YAML::Node node;
  yamlio::Fields fields, expose;
  int state = 0;    // 0 unvisited, 1 on the DFS stack, 2 done
  int depth = 0;    // nesting depth of assemblies inside it (1 = none)
  size_t size = 0;  // components it expands to
};

// What a model file says: every entry checked, with its line.
struct ModelSpec {
  std::string name = "robot";
  Vector3 gravity{0.0, 0.0, -9.81};
  Scope model;
  size_t base_index = 0;
  std::vector<std::unique_ptr<Template>> templates;  // in file order
};

// Steps 1 and 2: read and resolve the document `root` (yaml_model_parse.cpp).
ModelSpec readModelSpec(const YAML::Node& root, const yamlio::Reader& r);

}  // namespace modyn::yamlmodel
