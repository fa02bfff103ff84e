#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "object_model.hpp"
#include "sim_test_util.hpp"

namespace tactex::sim {
namespace {

using test::At;
using Kind = hal::ObjectSpec::Kind;

hal::ObjectSpec Receiver() {
  hal::ObjectSpec o;
  o.kind = Kind::kMesh;
  o.mesh_path = test::SourcePath("models/objects/telephone_receiver.obj");
  o.X_WO = At({0.4, 0.0, 0.3}, Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix());
  return o;
}

TEST(ObjectModel, PointTriangleDistanceRegions) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_NEAR(PointTriangleDistance({0.2, 0.2, 0.5}, a, b, c), 0.5, 1e-12);   // face
  EXPECT_NEAR(PointTriangleDistance({-1, 0, 0}, a, b, c), 1.0, 1e-12);        // vertex a
  EXPECT_NEAR(PointTriangleDistance({0.5, -2, 0}, a, b, c), 2.0, 1e-12);      // edge ab
  EXPECT_NEAR(PointTriangleDistance({1, 1, 0}, a, b, c), std::sqrt(0.5), 1e-12);  // edge bc
}

TEST(ObjectModel, SamplesLieOnTheSurfaceOfEveryKind) {
  std::vector<hal::ObjectSpec> specs(4);
  specs[0].kind = Kind::kSphere;
  specs[1].kind = Kind::kCylinder;
  specs[2].kind = Kind::kBox;
  specs[2].size = {0.05, 0.08, 0.03};
  specs[3].kind = Kind::kCapsule;
  for (auto& s : specs) s.X_WO = At({0.3, 0.1, 0.2}, Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix());
  specs.push_back(Receiver());
  for (const auto& s : specs) {
    ObjectModel m(s);
    auto pts = m.SampleSurface(200, 7);
    ASSERT_EQ(pts.size(), 200u);
    for (const auto& p : pts) EXPECT_LT(m.DistanceToSurface(p), 1e-9) << hal::ObjectKindName(s.kind);
    EXPECT_EQ(pts, m.SampleSurface(200, 7));   // seeded
    EXPECT_NE(pts, m.SampleSurface(200, 8));
  }
}

TEST(ObjectModel, SphereDistanceIsExact) {
  ObjectModel m(test::Sphere({0.4, 0, 0.3}, 0.05));
  EXPECT_NEAR(m.DistanceToSurface({0.4, 0, 0.4}), 0.05, 1e-12);
  EXPECT_NEAR(m.DistanceToSurface({0.4, 0, 0.3}), 0.05, 1e-12);  // unsigned inside
}

TEST(ObjectModel, ReceiverIsAHandsetOfAbout20cm) {
  ObjectModel m(Receiver());
  Eigen::Vector3d h = m.LocalHalfExtents();
  EXPECT_NEAR(2 * h.x(), 0.19, 0.02);
  EXPECT_GT(m.mesh().triangles.size(), 1000u);
  // the top of the handle is on the surface
  Eigen::Vector3d top_O(0, 0, 0.025);
  EXPECT_LT(m.DistanceToSurface(m.spec().X_WO * top_O), 1e-3);
}

std::string ErrorOf(const hal::ObjectSpec& s) {
  try {
    ObjectModel m(s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ObjectModel, RefusesBadMeshesNamingTheField) {
  hal::ObjectSpec s = Receiver();
  s.mesh_path = "/nonexistent/receiver.obj";
  EXPECT_NE(ErrorOf(s).find("object.mesh_path"), std::string::npos);
  s.mesh_path = test::SourcePath("models/tactex_hand.urdf");
  EXPECT_NE(ErrorOf(s).find("must be one of stl, obj, ply"), std::string::npos);
  const std::string empty = ::testing::TempDir() + "/tactex_empty_mesh.obj";
  std::ofstream(empty) << "# no faces\nv 0 0 0\n";
  s.mesh_path = empty;
  EXPECT_NE(ErrorOf(s).find("object.mesh_path"), std::string::npos);
  std::remove(empty.c_str());
}

}  // namespace
}  // namespace tactex::sim
