// The only translation unit that sees Assimp.
#include "tactex/hal/mesh_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace tactex::hal {
namespace {

std::string LowerExtension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

void Collect(const aiScene* s, const aiNode* node, const aiMatrix4x4& parent, double scale, const std::string& field,
             const std::string& path, MeshData* out) {
  const aiMatrix4x4 T = parent * node->mTransformation;
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    const aiMesh* m = s->mMeshes[node->mMeshes[k]];
    const int base = static_cast<int>(out->vertices.size());
    for (unsigned i = 0; i < m->mNumVertices; ++i) {
      const aiVector3D v = T * m->mVertices[i];
      const Eigen::Vector3d p(v.x, v.y, v.z);
      if (!p.allFinite()) throw std::invalid_argument(field + ": mesh '" + path + "' has a non-finite vertex");
      out->vertices.push_back(scale * p);
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines (triangulated: no polygons left)
      std::array<int, 3> t{};
      for (int j = 0; j < 3; ++j) {
        if (face.mIndices[j] >= m->mNumVertices)
          throw std::invalid_argument(field + ": mesh '" + path + "' has a vertex index out of range");
        t[j] = base + static_cast<int>(face.mIndices[j]);
      }
      out->triangles.push_back(t);
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) Collect(s, node->mChildren[c], T, scale, field, path, out);
}

}  // namespace

const std::vector<std::string>& MeshFileExtensions() {
  static const std::vector<std::string> e{".stl", ".obj", ".ply", ".gltf", ".glb", ".dae", ".off", ".3ds"};
  return e;
}

bool IsMeshFile(const std::string& path) {
  const auto& e = MeshFileExtensions();
  return std::find(e.begin(), e.end(), LowerExtension(path)) != e.end();
}

std::string MeshFileExtensionList() {
  std::string s;
  for (const auto& e : MeshFileExtensions()) s += (s.empty() ? "" : ", ") + e.substr(1);
  return s;
}

MeshData ReadMeshFile(const std::string& path, double scale, const std::string& field) {
  if (!(std::isfinite(scale) && scale > 0.0))
    throw std::invalid_argument(field + ": mesh scale must be finite and > 0");
  if (!IsMeshFile(path))
    throw std::invalid_argument(field + ": mesh file '" + path + "' must be one of " + MeshFileExtensionList());
  if (!std::ifstream(path).good()) throw std::invalid_argument(field + ": cannot open mesh file '" + path + "'");
  Assimp::Importer importer;
  // no vertex joining or reordering: the file's vertices as they are
  const aiScene* s = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_SortByPType);
  if (!s || !s->mRootNode || (s->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw std::invalid_argument(field + ": mesh file '" + path + "' cannot be read (" + importer.GetErrorString() + ")");
  MeshData out;
  Collect(s, s->mRootNode, aiMatrix4x4(), scale, field, path, &out);
  if (out.triangles.empty()) throw std::invalid_argument(field + ": mesh '" + path + "' has no triangles");
  return out;
}

}  // namespace tactex::hal
