#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "tactex/hal/interfaces.hpp"
#include "tactex/hal/object_spec.hpp"
#include "triangle_mesh.hpp"

namespace tactex::sim {

/// Exact geometry of the scene object for evaluation (ground truth):
/// analytic for primitives, point-to-triangle for meshes. Immutable.
class ObjectModel final : public hal::GroundTruthInterface {
 public:
  /// Loads the mesh for kMesh objects. Throws std::invalid_argument naming the
  /// field for an invalid spec or an unreadable / empty / degenerate mesh.
  explicit ObjectModel(const hal::ObjectSpec& spec);

  double DistanceToSurface(const Eigen::Vector3d& p_W) const override;
  std::vector<Eigen::Vector3d> SampleSurface(int n, unsigned seed) const override;

  const hal::ObjectSpec& spec() const { return spec_; }
  /// The mesh in the object frame (scaled); empty for primitives.
  const TriangleMesh& mesh() const { return mesh_; }
  /// Half extents of the object's box in its own frame [m].
  Eigen::Vector3d LocalHalfExtents() const;

 private:
  double MeshDistance(const Eigen::Vector3d& p_O) const;

  hal::ObjectSpec spec_;
  TriangleMesh mesh_;
  std::vector<double> area_cdf_;  // cumulative triangle areas (meshes)
};

/// Distance from p to the triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace tactex::sim
