// The analytic objects' ground truth (the stub's virtual object): exact
// distances, samples on the surface and spread over it by area.
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tactex/hal/analytic_ground_truth.hpp"

namespace tactex::hal {
namespace {

ObjectSpec Cylinder() {
  ObjectSpec o;
  o.kind = ObjectSpec::Kind::kCylinder;
  o.radius = 0.03;
  o.length = 0.09;
  o.X_WO.translation() = Eigen::Vector3d(0.4, 0.1, 0.3);
  o.X_WO.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return o;
}

TEST(AnalyticGroundTruth, DistancesAreExact) {
  const AnalyticGroundTruth t(Cylinder());
  const Eigen::Vector3d c(0.4, 0.1, 0.3);  // its axis is world y
  EXPECT_NEAR(t.DistanceToSurface(c), 0.03, 1e-12);
  EXPECT_NEAR(t.DistanceToSurface(c + Eigen::Vector3d(0.05, 0.0, 0.0)), 0.02, 1e-12);
  EXPECT_NEAR(t.DistanceToSurface(c + Eigen::Vector3d(0.0, 0.065, 0.0)), 0.02, 1e-12);
}

TEST(AnalyticGroundTruth, SamplesLieOnTheSurfaceSpreadByArea) {
  const ObjectSpec o = Cylinder();
  const AnalyticGroundTruth t(o);
  const auto s = t.SampleSurface(20000, 7);
  ASSERT_EQ(s.size(), 20000u);
  int on_caps = 0;
  for (const auto& p : s) {
    EXPECT_LT(t.DistanceToSurface(p), 1e-12);
    on_caps += std::abs((o.X_WO.inverse() * p).z()) > 0.045 - 1e-9;
  }
  // caps / all = 2 pi r^2 / (2 pi r^2 + 2 pi r l) = r / (r + l) = 0.25
  EXPECT_NEAR(on_caps / 20000.0, 0.25, 0.01);
  EXPECT_EQ(t.SampleSurface(10, 7), t.SampleSurface(10, 7));  // seeded
}

TEST(AnalyticGroundTruth, AMeshHasNoAnalyticForm) {
  ObjectSpec o;
  o.kind = ObjectSpec::Kind::kMesh;
  o.mesh_path = "/some/receiver.obj";
  EXPECT_THROW(AnalyticGroundTruth{o}, std::invalid_argument);
}

}  // namespace
}  // namespace tactex::hal
