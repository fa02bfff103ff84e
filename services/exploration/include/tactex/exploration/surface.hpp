#pragma once
// A surface from the contact cloud: Poisson reconstruction (Kazhdan et al.,
// PCL's pcl::Poisson) over the contacts that carry an estimated normal.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tactex/exploration/types.hpp"

namespace tactex::exploration {

struct SurfaceParams {
  int depth = 6;            ///< octree depth, 4..10 (2^depth cells across the cloud's box)
  double point_weight = 4;  ///< interpolation weight of the points, >= 0
};

struct SurfaceMesh {
  std::vector<Eigen::Vector3d> vertices;  ///< world frame [m]
  std::vector<std::array<int, 3>> triangles;
  int points_used = 0;  ///< the contacts with a normal that went in
};

/// Throws std::invalid_argument for parameters out of range or fewer than 20
/// contacts with a normal.
SurfaceMesh ReconstructSurface(const std::vector<ContactPoint>& cloud, const SurfaceParams& p = {});

/// Writes the mesh as binary little-endian PLY (vertex x y z float, face
/// vertex_indices); false when the file cannot be written.
bool WriteMeshPly(const std::string& path, const SurfaceMesh& m);

}  // namespace tactex::exploration
