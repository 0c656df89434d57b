#include "modyn/io/load.hpp"

#include <filesystem>

#include "modyn/errors.hpp"
#include "modyn/io/urdf.hpp"
#include "modyn/io/yaml_model.hpp"

namespace modyn {

namespace {
bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

std::unique_ptr<Manipulator> loadModel(const std::string& path, const LoadOptions& options) {
  // Before the extension: a directory named "x.yaml" is still a directory.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ParseError(path, 0, "is a directory; give the path of a model file inside it");
  if (endsWith(path, ".urdf") || endsWith(path, ".xml"))
    return loadUrdf(path, UrdfOptions{options.strict_inertia, options.floating_base});
  if (endsWith(path, ".yaml") || endsWith(path, ".yml"))
    return loadYaml(path, YamlOptions{options.strict_inertia});
  throw ParseError(path, 0, "unknown model file type; expected .urdf, .yaml or .yml");
}

}  // namespace modyn
