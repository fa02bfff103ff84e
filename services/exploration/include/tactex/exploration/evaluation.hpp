#pragma once

#include <vector>

#include <Eigen/Core>

#include "tactex/hal/interfaces.hpp"
#include "tactex/exploration/types.hpp"

namespace tactex::exploration {

struct EvaluationParams {
  int surface_samples = 20000;
  unsigned seed = 7;
  double coverage_radius = 0.005;  ///< a sample is covered within this of a contact [m]
  void Validate() const;
};

struct CloudQuality {
  int points = 0;
  double coverage = 0.0;        ///< fraction of surface samples covered
  double mean_distance = 0.0;   ///< mean contact-to-surface distance [m]
  double max_distance = 0.0;    ///< [m]
  double chamfer = 0.0;         ///< mean(cloud->samples) + mean(samples->cloud) [m]
};

/// Quality against the simulation's ground truth (evaluation only; the
/// controller never sees it). k-d trees from PCL.
CloudQuality EvaluateCloud(const std::vector<Eigen::Vector3d>& cloud_W,
                           const hal::GroundTruthInterface& truth, const EvaluationParams& p = {});
CloudQuality EvaluateCloud(const std::vector<ContactPoint>& cloud,
                           const hal::GroundTruthInterface& truth, const EvaluationParams& p = {});

}  // namespace tactex::exploration
