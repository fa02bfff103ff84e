// The ground-truth evaluation and the object estimate.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tactex/exploration/evaluation.hpp"
#include "tactex/exploration/object_estimate.hpp"

namespace tactex::exploration {
namespace {

class SphereTruth : public hal::GroundTruthInterface {
 public:
  explicit SphereTruth(double r) : r_(r) {}
  double DistanceToSurface(const Eigen::Vector3d& p) const override { return std::abs(p.norm() - r_); }
  std::vector<Eigen::Vector3d> SampleSurface(int n, unsigned seed) const override {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g;
    std::vector<Eigen::Vector3d> s;
    for (int i = 0; i < n; ++i) s.push_back(r_ * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
    return s;
  }

 private:
  double r_;
};

TEST(Evaluation, DenseExactCloudIsFullyCoveredAndAccurate) {
  const SphereTruth truth(0.05);
  const auto cloud = truth.SampleSurface(30000, 99);
  const CloudQuality q = EvaluateCloud(cloud, truth);
  EXPECT_GT(q.coverage, 0.99);
  EXPECT_LT(q.mean_distance, 1e-9);
  EXPECT_LT(q.chamfer, 0.003);
}

TEST(Evaluation, HalfSphereCloudCoversHalfAndOffsetShowsInAccuracy) {
  const SphereTruth truth(0.05);
  std::vector<Eigen::Vector3d> half;
  for (const auto& p : truth.SampleSurface(30000, 5))
    if (p.z() > 0) half.push_back(1.002 * p);  // 0.1 mm outside
  const CloudQuality q = EvaluateCloud(half, truth);
  // the upper half plus the 5 mm band below the equator: 0.5 + 0.005 / (2 r)
  EXPECT_NEAR(q.coverage, 0.55, 0.02);
  EXPECT_NEAR(q.mean_distance, 0.0001, 1e-6);
  EXPECT_NEAR(q.max_distance, 0.0001, 1e-6);
}

TEST(ObjectEstimate, FromSceneWithAndWithoutNoise) {
  hal::ObjectSpec o;
  o.kind = hal::ObjectSpec::Kind::kCylinder;
  o.radius = 0.03;
  o.length = 0.09;
  o.X_WO.translation() = Eigen::Vector3d(0.4, 0.0, 0.3);
  const ObjectEstimate e = EstimateFromObject(o);
  EXPECT_LT((e.extents - Eigen::Vector3d(0.06, 0.06, 0.09)).norm(), 1e-9);
  EXPECT_LT((e.center_W - o.X_WO.translation()).norm(), 1e-12);
  EstimateNoise n;
  n.position = 0.005;
  n.size = 0.05;
  n.seed = 4;
  const ObjectEstimate en = EstimateFromObject(o, n);
  EXPECT_GT((en.center_W - e.center_W).norm(), 0.0);
  EXPECT_LT((en.center_W - e.center_W).norm(), 0.05);
  const ObjectEstimate en2 = EstimateFromObject(o, n);  // seeded: repeatable
  EXPECT_EQ(en.center_W, en2.center_W);
}

}  // namespace
}  // namespace tactex::exploration
