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

}  // namespace modyn
