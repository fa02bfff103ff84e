#pragma once

#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "tactex/hal/interfaces.hpp"
#include "tactex/hal/object_spec.hpp"

namespace tactex::hal {

/// A point drawn area-uniformly from the surface of an analytic object
/// (sphere, cylinder, box, capsule), in the object's own frame. Throws
/// std::invalid_argument for a mesh.
Eigen::Vector3d SampleAnalyticSurfacePoint(const ObjectSpec& o, std::mt19937& rng);

/// Evaluation-only ground truth of an analytic object: the exact distance
/// (AnalyticSignedDistance) and area-uniform surface samples. For backends
/// whose object is a primitive (the stub's virtual object); never given to
/// the controller.
class AnalyticGroundTruth final : public GroundTruthInterface {
 public:
  /// Throws std::invalid_argument naming the field for an invalid spec or a mesh.
  explicit AnalyticGroundTruth(const ObjectSpec& o);
  double DistanceToSurface(const Eigen::Vector3d& p_W) const override;
  std::vector<Eigen::Vector3d> SampleSurface(int n, unsigned seed) const override;

 private:
  ObjectSpec o_;
};

}  // namespace tactex::hal
