#pragma once
// modyn's own text model format (YAML): one entry per component with its
// parameters and a `connect:` list, the text twin of the C++ description.
// Reference: docs/model-format.md.
#include <memory>
#include <string>

#include "modyn/manipulator.hpp"

namespace modyn {

struct YamlOptions {
  bool strict_inertia = true;
};

// Parse and init() a model file. Throws ParseError ("file:line: what").
std::unique_ptr<Manipulator> loadYaml(const std::string& path, const YamlOptions& options = {});
std::unique_ptr<Manipulator> loadYamlString(const std::string& text,
                                            const YamlOptions& options = {},
                                            const std::string& source_name = "<string>");

// Write a Manipulator's component description (initialised) as a model file
// that loadYaml reads back to the same model: joint order and names, frames,
// kinematics and dynamics. Each assembly instance becomes an assembly of its
// own (its parts keep their names, it keeps its own parameters); unnamed
// components (URDF joint origins) get names "unnamed_<kind>_<k>", so frames
// of their own. Throws Error naming the component for what the format cannot
// express (a name outside A-Z a-z 0-9 _ -, a mimic across assemblies, NaN).
std::string toYaml(const Manipulator& robot);
void saveYaml(const Manipulator& robot, const std::string& path);

}  // namespace modyn
