// Meshes other than STL for the viewer (include/modyn/io/viewer.hpp), read by
// Assimp: COLLADA above all (what most robot descriptions ship), and OBJ, PLY,
// glTF and the other formats Assimp knows. The node tree is flattened into one
// triangle list in the file's root axes. A COLLADA file's <unit> is applied
// (its lengths become metres) and its <up_axis> ignored, the convention of the
// ROS tools: a mesh is drawn in its link's axes, whatever axis its author
// called "up".
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <cmath>

#include "modyn/errors.hpp"
#include "modyn/io/viewer.hpp"

namespace modyn {

namespace {

void appendAssimpNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                      const std::string& path, TriangleMesh& out) {
  const aiMatrix4x4 world = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines: nothing to draw
      for (unsigned k = 0; k < 3; ++k) {
        const aiVector3D p = world * mesh.mVertices[face.mIndices[k]];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
          throw ParseError(
              path, 0,
              "mesh '" + std::string(mesh.mName.C_Str()) + "' has a vertex that is not finite");
        out.vertices.insert(out.vertices.end(), {p.x, p.y, p.z});
      }
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    appendAssimpNode(scene, *node.mChildren[c], world, path, out);
}

}  // namespace

bool meshFormatsAvailable() {
  return true;
}

TriangleMesh readMeshFile(const std::string& path) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_ValidateDataStructure);
  if (scene == nullptr || scene->mRootNode == nullptr ||
      (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    const std::string why = importer.GetErrorString();
    throw ParseError(path, 0, why.empty() ? "not a mesh Assimp can read" : why);
  }
  TriangleMesh mesh;
  appendAssimpNode(*scene, *scene->mRootNode, aiMatrix4x4(), path, mesh);
  if (mesh.vertices.empty()) throw ParseError(path, 0, "the file has no triangles");
  return mesh;
}

}  // namespace modyn
