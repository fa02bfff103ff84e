// hal::ReadMeshFile: one 40 mm cube (tests/hal/meshes, make_meshes.py) in every
// format it reads, in millimetres, scaled to metres.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "tactex/hal/mesh_file.hpp"

namespace tactex::hal {
namespace {

const std::string kDir = TACTEX_TEST_MESH_DIR;

class MeshFormats : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshFormats, TheCubeReadsAsTwelveTrianglesFortyMillimetresWide) {
  const MeshData m = ReadMeshFile(kDir + "/cube_mm." + GetParam(), 0.001, "mesh");
  ASSERT_EQ(m.triangles.size(), 12u);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  EXPECT_TRUE(lo.isApprox(Eigen::Vector3d::Constant(-0.02), 1e-9)) << lo.transpose();
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3d::Constant(0.02), 1e-9)) << hi.transpose();
  // outward: the signed volume of the soup is the cube's
  double volume = 0.0;
  for (const auto& t : m.triangles)
    volume += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  EXPECT_NEAR(std::abs(volume), 0.04 * 0.04 * 0.04, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(EveryFormat, MeshFormats, ::testing::Values("stl", "obj", "ply", "off", "gltf", "dae"),
                         [](const auto& info) { return info.param; });

TEST(MeshFile, BadInputsNameTheFieldAndWhy) {
  auto message = [](const std::string& path, double scale) {
    try {
      ReadMeshFile(path, scale, "object.mesh");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(kDir + "/cube_mm.stl", 0.0).find("object.mesh: mesh scale"), std::string::npos);
  EXPECT_NE(message(kDir + "/cube_mm.txt", 1.0).find("must be one of stl, obj, ply"), std::string::npos);
  EXPECT_NE(message(kDir + "/missing.stl", 1.0).find("cannot open mesh file"), std::string::npos);
  EXPECT_NE(message(kDir + "/make_meshes.py", 1.0).find("must be one of"), std::string::npos);
  EXPECT_TRUE(IsMeshFile("A.STL"));
  EXPECT_FALSE(IsMeshFile("a.stl.txt"));
}

}  // namespace
}  // namespace tactex::hal
