// Temporary: replaced by the YAML model reader (io/yaml_model.cpp). Delete this file then.
#include "modyn/errors.hpp"
#include "modyn/io/yaml_model.hpp"
namespace modyn {
std::unique_ptr<Manipulator> loadYaml(const std::string& path, const YamlOptions&) { throw ParseError(path, 0, "YAML import not built yet"); }
std::unique_ptr<Manipulator> loadYamlString(const std::string&, const YamlOptions&, const std::string& n) { throw ParseError(n, 0, "YAML import not built yet"); }
}  // namespace modyn
