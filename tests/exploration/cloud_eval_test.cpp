// Contact cloud files (PCD/PLY) and the ground-truth evaluation.
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "tactex/exploration/cloud_io.hpp"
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

std::string TempPath(const std::string& ext) {
  return testing::TempDir() + "tactex_cloud_" + std::to_string(::getpid()) + ext;
}

std::vector<ContactPoint> SomeCloud() {
  std::vector<ContactPoint> c;
  for (int i = 0; i < 50; ++i) {
    ContactPoint p;
    p.p_W = Eigen::Vector3d(0.01 * i, -0.002 * i, 0.3);
    p.pad = i % 7;
    p.step = 10 * i;
    p.has_normal = i % 2 == 0;
    if (p.has_normal) p.n_W = Eigen::Vector3d(0, 0, 1);
    c.push_back(p);
  }
  return c;
}

TEST(CloudIo, PcdAndPlyRoundTrip) {
  const auto cloud = SomeCloud();
  for (const std::string ext : {".pcd", ".ply"}) {
    const std::string path = TempPath(ext);
    ASSERT_TRUE(ext == ".pcd" ? WriteCloudPcd(path, cloud) : WriteCloudPly(path, cloud));
    std::vector<ContactPoint> back;
    ASSERT_TRUE(ReadCloud(path, &back)) << path;
    ASSERT_EQ(back.size(), cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      EXPECT_LT((back[i].p_W - cloud[i].p_W).norm(), 1e-6);
      EXPECT_EQ(back[i].pad, cloud[i].pad);
      EXPECT_EQ(back[i].step, cloud[i].step);
      EXPECT_EQ(back[i].has_normal, cloud[i].has_normal);
    }
    std::remove(path.c_str());
  }
}

TEST(CloudIo, FailsCleanlyOnABadPath) {
  EXPECT_FALSE(WriteCloudPcd("/nonexistent/dir/x.pcd", SomeCloud()));
  std::vector<ContactPoint> back;
  EXPECT_FALSE(ReadCloud("/nonexistent/x.pcd", &back));
}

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
