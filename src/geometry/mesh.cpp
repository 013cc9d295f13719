// Meshes through assimp. The importer owns its scene, so vertices and faces are
// copied out, with every node transform applied (DAE and glTF are not identity).
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <fstream>

#include "ctamp/geometry/shapes.hpp"

namespace ctamp::geometry {

namespace {
void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, const Eigen::Vector3d& scale,
             Mesh& out) {
  const aiMatrix4x4 t = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = t * mesh->mVertices[v];
      out.vertices.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines are no collision geometry
      out.triangles.push_back({base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                               base + static_cast<int>(face.mIndices[2])});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(scene, node->mChildren[c], t, scale, out);
}
}  // namespace

std::shared_ptr<const Mesh> load_mesh(const std::string& path, const Eigen::Vector3d& scale) {
  if (!std::ifstream(path)) throw GeometryError(path + ": mesh file not found or not readable");
  if (!(scale.array() > 0).all()) throw GeometryError(path + ": mesh scale must be positive");
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode) {
    throw GeometryError(path + ": cannot read mesh: " + importer.GetErrorString());
  }
  auto mesh = std::make_shared<Mesh>();
  mesh->source = path;
  collect(scene, scene->mRootNode, aiMatrix4x4(), scale, *mesh);
  if (mesh->triangles.empty()) throw GeometryError(path + ": mesh has no triangles");
  return mesh;
}

}  // namespace ctamp::geometry
