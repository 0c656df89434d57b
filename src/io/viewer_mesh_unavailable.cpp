// Built instead of viewer_mesh_assimp.cpp when Assimp is not found: STL
// meshes are still read (viewer_stl.cpp), other formats are a clear error.
#include "modyn/errors.hpp"
#include "modyn/io/viewer.hpp"

namespace modyn {

bool meshFormatsAvailable() {
  return false;
}

TriangleMesh readMeshFile(const std::string& path) {
  throw Error("mesh '" + path +
              "': only STL is read by this build of modyn (built without Assimp, "
              "libassimp-dev, which reads COLLADA, OBJ, PLY and glTF)");
}

}  // namespace modyn
