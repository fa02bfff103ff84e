#pragma once
// Triangle meshes from the usual file formats, through Assimp (Debian
// libassimp-dev): STL, OBJ, PLY, glTF / GLB, COLLADA (DAE), OFF, 3DS and
// what else Assimp reads; for objects of the user's own (hal::ObjectSpec kMesh).
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace tactex::hal {

/// A triangle soup in the file's frame, scaled [m].
struct MeshData {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// The file extensions (lower case, with the dot) ReadMeshFile accepts.
const std::vector<std::string>& MeshFileExtensions();
/// True when `path`'s extension (any case) is one of MeshFileExtensions().
bool IsMeshFile(const std::string& path);
/// "stl, obj, ply, ..." for messages.
std::string MeshFileExtensionList();

/// Reads every mesh of the file (all its nodes' transforms applied), polygons
/// triangulated, vertices times `scale` (e.g. 0.001 for a file in mm). Throws
/// std::invalid_argument naming `field` for an unreadable, empty, non-finite or
/// unsupported file, or a scale that is not finite and > 0.
MeshData ReadMeshFile(const std::string& path, double scale, const std::string& field);

}  // namespace tactex::hal
