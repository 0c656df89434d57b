#pragma once
// Private to src/modular: file reading and yaml-cpp error handling shared by
// the catalogue and assembly readers (typed node access is io/yaml_reader.hpp).
#include <fstream>
#include <sstream>

#include "../io/yaml_reader.hpp"

namespace modyn::modular {

inline constexpr size_t kMaxInputBytes = size_t{8} << 20;  // as the model reader

inline std::string readTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ParseError(path, 0, "error while reading the file");
  return text.str();
}

// Parse `text` and run read(root); yaml-cpp's own errors (syntax, or found
// while walking the nodes) become ParseErrors at their line.
template <class Read>
auto readYaml(const std::string& text, const std::string& source, Read read) {
  if (text.size() > kMaxInputBytes)
    throw ParseError(source, 0,
                     "the file has " + std::to_string(text.size()) + " bytes; at most " +
                         std::to_string(kMaxInputBytes) + " are read");
  try {
    return read(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    throw ParseError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML error: " + e.msg);
  }
}

}  // namespace modyn::modular
