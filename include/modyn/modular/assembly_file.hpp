#pragma once
// An assembly of catalogue modules, described by its assembly incidence matrix
// (AIM): rows are link-module instances (the base and end effectors among them),
// columns joint-module instances; entry (r, c) is the number of the port of
// link module r that joint module c is attached to, 0 where it is not attached;
// -p says that the joint module's output (not its input) is on port p, and an
// entry [p, deg] that the module is mounted turned by deg degrees about the
// port's axis (see mate()).
// Reading checks the file's form; buildKinematicGraph() checks the assembly.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "modyn/model/joints.hpp"

namespace modyn::modular {

struct ModuleInstance {
  std::string name;    // instance name, also the prefix of its frames
  std::string module;  // catalogue module name
  int line = 0;        // line in the assembly file (0: none)
  // Joint modules (columns) only, as in the model format: a joint module of a
  // closed loop that is not actuated is DEPENDENT (solved from its loop), and
  // `assembly` is its value where the loops are closed (for a dependent one,
  // the guess that picks the branch). docs/modular.md#closed-loops.
  JointMode mode = JointMode::Driven;
  std::optional<double> assembly;
  int mode_line = 0;  // line of the 'mode' value (0: none)
};

struct AssemblySpec {
  std::string name = "modular_robot";
  std::string source;   // file name (for messages)
  std::string catalog;  // the 'catalog' key, resolved relative to the file ("" if absent)
  std::string base;     // name of the row that is the base module
  int base_line = 0;
  std::vector<ModuleInstance> links;   // rows
  std::vector<ModuleInstance> joints;  // columns
  Eigen::MatrixXi aim;                 // links.size() x joints.size()
  Eigen::MatrixXi aim_line;            // line of each entry (0: none)
  Eigen::MatrixXd aim_turn;            // turn of each attachment about its port axis, rad
  int aim_line_first = 0;              // line of the 'aim' key's value

  int rows() const { return static_cast<int>(links.size()); }
  int cols() const { return static_cast<int>(joints.size()); }
  // Turn of entry (r, c); 0 when aim_turn is left empty (assemblies built in code).
  double turn(int r, int c) const { return aim_turn.size() == 0 ? 0.0 : aim_turn(r, c); }
  int linkIndex(const std::string& name) const;   // -1 if none
  int jointIndex(const std::string& name) const;  // -1 if none
};

// Parse an assembly file. Throws ParseError ("file:line: what") for malformed
// files: wrong keys, names, row or column counts, entries that are not
// non-negative integers, duplicate instance names.
AssemblySpec loadAssembly(const std::string& path);
AssemblySpec loadAssemblyString(const std::string& text,
                                const std::string& source_name = "<string>");

// Whether a YAML file is an assembly file (a mapping with an 'aim' key).
bool isAssemblyFile(const std::string& path);

}  // namespace modyn::modular
