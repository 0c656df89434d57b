// Which reader a mesh file goes to (include/modyn/io/viewer.hpp): STL has its
// own (no dependency, fuzzed); every other format goes to Assimp.
#include <cctype>
#include <filesystem>

#include "modyn/io/viewer.hpp"

namespace modyn {

TriangleMesh readMesh(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".stl" ? readStl(path) : readMeshFile(path);
}

}  // namespace modyn
