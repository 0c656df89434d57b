#pragma once
// A catalogue of modules for modular reconfigurable robots (docs/modular.md):
// joint modules (revolute and prismatic actuators with an input and an output
// port) and link modules (rigid connectors with numbered ports), among them the
// base and end-effector modules. Every port is a frame on its module whose z
// axis points out of the module; two mated ports face each other (see mate()).
#include <string>
#include <vector>

#include "modyn/model/bodies.hpp"
#include "modyn/model/joints.hpp"

namespace modyn::modular {

// The rotation that takes a port frame to the frame of the port mated to it:
// pi about x, so that the two z axes point into each other's module, after
// the mated module is turned by `turn` (rad) about the port's z axis. It is
// its own inverse (a half turn about an axis in the port plane), so the turn
// means the same seen from either port.
Transform mate(double turn = 0.0);

enum class LinkModuleKind { Base, Link, EndEffector };
const char* toString(LinkModuleKind k);

// A rigid module; its frame is the module frame, everything is given in it.
struct LinkModule {
  std::string name;
  LinkModuleKind kind = LinkModuleKind::Link;
  MassProperties mass;           // in the module frame
  std::vector<Transform> ports;  // port k (1-based in the AIM) is ports[k-1], module_T_port
  Transform tool;                // end effectors: module_T_tool (identity otherwise)
  int line = 0;                  // line of the definition in the catalogue
};

// An actuator module. Its frame is the joint frame at q = 0: the axis passes
// through its origin. The housing (and the input port) stays with the link on
// the input side, the output side (and the output port) moves with the joint.
struct JointModule {
  std::string name;
  JointKind kind = JointKind::Revolute;  // Revolute or Prismatic
  Vector3 axis = Vector3::UnitZ();       // unit axis in the module frame
  Transform input;                       // module_T_input_port
  Transform output;                      // module_T_output_port at q = 0
  MassProperties housing;                // in the module frame
  MassProperties rotor;                  // output side, in the module frame at q = 0
  Gear gear;
  JointLimits limits;
  int line = 0;
};

struct Catalogue {
  std::string name;
  std::string source;  // file name (for messages)
  std::vector<LinkModule> links;
  std::vector<JointModule> joints;

  const LinkModule* findLink(const std::string& name) const;
  const JointModule* findJoint(const std::string& name) const;
  std::vector<std::string> moduleNames() const;  // all modules, catalogue order
};

// Parse a catalogue file. Throws ParseError ("file:line: what").
Catalogue loadCatalogue(const std::string& path);
Catalogue loadCatalogueString(const std::string& text, const std::string& source_name = "<string>");

}  // namespace modyn::modular
