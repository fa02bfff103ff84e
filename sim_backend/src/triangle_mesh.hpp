#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace tactex::sim {

/// A triangle soup in the object frame [m].
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// Loads a mesh file: OBJ or PLY (by extension, case-insensitive) through
/// PCL's readers, any other format of hal::MeshFileExtensions() through
/// Assimp; fan-triangulates polygons, scales the vertices. Throws
/// std::invalid_argument naming `field` for an unreadable, empty, degenerate
/// or non-finite mesh.
TriangleMesh LoadTriangleMesh(const std::string& path, double scale, const std::string& field);

}  // namespace tactex::sim
