#include "tactex/exploration/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace tactex::exploration {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr ToPcl(const std::vector<Eigen::Vector3d>& pts) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr c(new pcl::PointCloud<pcl::PointXYZ>);
  c->reserve(pts.size());
  for (const auto& p : pts) c->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return c;
}

// mean nearest-neighbour distance from every query to the tree's cloud;
// counts the queries within `radius` when `covered` is given
double MeanNearest(const pcl::KdTreeFLANN<pcl::PointXYZ>& tree,
                   const std::vector<Eigen::Vector3d>& queries, double radius, int* covered) {
  std::vector<int> idx(1);
  std::vector<float> d2(1);
  double sum = 0.0;
  for (const auto& q : queries) {
    if (tree.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), 1, idx, d2) < 1) continue;
    const double d = std::sqrt(static_cast<double>(d2[0]));
    sum += d;
    if (covered != nullptr && d <= radius) ++*covered;
  }
  return queries.empty() ? 0.0 : sum / static_cast<double>(queries.size());
}

}  // namespace

void EvaluationParams::Validate() const {
  if (surface_samples < 100 || surface_samples > 10000000)
    throw std::invalid_argument("EvaluationParams.surface_samples must be in [100, 1e7]");
  if (!(coverage_radius > 0.0))
    throw std::invalid_argument("EvaluationParams.coverage_radius must be > 0");
}

CloudQuality EvaluateCloud(const std::vector<Eigen::Vector3d>& cloud,
                           const hal::GroundTruthInterface& truth, const EvaluationParams& p) {
  p.Validate();
  CloudQuality q;
  q.points = static_cast<int>(cloud.size());
  if (cloud.empty()) return q;
  // accuracy: distance of every contact to the true surface
  double sum = 0.0;
  for (const auto& c : cloud) {
    const double d = truth.DistanceToSurface(c);
    sum += d;
    q.max_distance = std::max(q.max_distance, d);
  }
  q.mean_distance = sum / static_cast<double>(cloud.size());
  // coverage and Chamfer via k-d trees over cloud and surface samples
  const std::vector<Eigen::Vector3d> samples = truth.SampleSurface(p.surface_samples, p.seed);
  if (samples.empty()) return q;
  pcl::KdTreeFLANN<pcl::PointXYZ> cloud_tree, sample_tree;
  cloud_tree.setInputCloud(ToPcl(cloud));
  sample_tree.setInputCloud(ToPcl(samples));
  int covered = 0;
  const double samples_to_cloud = MeanNearest(cloud_tree, samples, p.coverage_radius, &covered);
  const double cloud_to_samples = MeanNearest(sample_tree, cloud, 0.0, nullptr);
  q.coverage = static_cast<double>(covered) / static_cast<double>(samples.size());
  q.chamfer = samples_to_cloud + cloud_to_samples;
  return q;
}

CloudQuality EvaluateCloud(const std::vector<ContactPoint>& cloud,
                           const hal::GroundTruthInterface& truth, const EvaluationParams& p) {
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(cloud.size());
  for (const auto& c : cloud) pts.push_back(c.p_W);
  return EvaluateCloud(pts, truth, p);
}

}  // namespace tactex::exploration
