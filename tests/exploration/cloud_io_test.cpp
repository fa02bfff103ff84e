// Contact cloud files: cloud.pcd and cloud.ply hold x y z, the normal (NaN
// where none), the pad index and the step, and ReadCloud gives them back.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "tactex/exploration/cloud_io.hpp"

namespace tactex::exploration {
namespace {

std::string TempPath(const std::string& ext) {
  return testing::TempDir() + "tactex_cloud_" + std::to_string(::getpid()) + ext;
}

// 50 contacts: every pad and none, steps past float's exact integers, half
// of them without a normal
std::vector<ContactPoint> SomeCloud() {
  std::vector<ContactPoint> c;
  for (int i = 0; i < 50; ++i) {
    ContactPoint p;
    p.p_W = Eigen::Vector3d(0.01 * i + 1e-9, -0.002 * i, 0.3 + 1.0 / 3.0);
    p.pad = i % 8 - 1;
    p.step = 16777217 + 10 * i;
    p.has_normal = i % 2 == 0;
    if (p.has_normal) p.n_W = Eigen::Vector3d(0.1 * i, -0.6, 0.8).normalized();
    c.push_back(p);
  }
  return c;
}

std::vector<ContactPoint> NoNormalsNoPads() {
  std::vector<ContactPoint> c;
  for (int i = 0; i < 5; ++i) {
    ContactPoint p;
    p.p_W = Eigen::Vector3d(0.4, 0.001 * i, -0.7);
    p.step = i;
    c.push_back(p);
  }
  return c;
}

std::uint32_t Bits(double v) {
  const auto f = static_cast<float>(v);
  std::uint32_t b = 0;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// the text up to and including the line that ends the header
std::string Header(const std::string& file, const std::string& last_line) {
  const std::size_t end = file.find(last_line);
  return end == std::string::npos ? std::string() : file.substr(0, end + last_line.size());
}

bool Write(const std::string& path, const std::vector<ContactPoint>& cloud) {
  return path.substr(path.size() - 4) == ".pcd" ? WriteCloudPcd(path, cloud) : WriteCloudPly(path, cloud);
}

TEST(CloudIo, PcdAndPlyReadBackWhatWasWritten) {
  for (const auto& cloud : {SomeCloud(), NoNormalsNoPads(), std::vector<ContactPoint>{}}) {
    for (const std::string ext : {".pcd", ".ply"}) {
      const std::string path = TempPath(ext);
      ASSERT_TRUE(Write(path, cloud)) << path;
      std::vector<ContactPoint> back{ContactPoint{}};
      ASSERT_TRUE(ReadCloud(path, &back)) << path;
      ASSERT_EQ(back.size(), cloud.size()) << ext;
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
          EXPECT_EQ(Bits(back[i].p_W[k]), Bits(cloud[i].p_W[k])) << ext << " point " << i;
          EXPECT_EQ(back[i].p_W[k], static_cast<float>(cloud[i].p_W[k])) << ext << " point " << i;
          const double n = cloud[i].has_normal ? static_cast<float>(cloud[i].n_W[k]) : 0.0;
          EXPECT_EQ(back[i].n_W[k], n) << ext << " point " << i;
        }
        EXPECT_EQ(back[i].pad, cloud[i].pad) << ext << " point " << i;
        EXPECT_EQ(back[i].step, cloud[i].step) << ext << " point " << i;
        EXPECT_EQ(back[i].has_normal, cloud[i].has_normal) << ext << " point " << i;
      }
      std::remove(path.c_str());
    }
  }
}

TEST(CloudIo, PlyIsTheVertexElementAloneWithNaNWhereNoNormal) {
  const auto cloud = SomeCloud();
  const std::string path = TempPath(".ply");
  ASSERT_TRUE(WriteCloudPly(path, cloud));
  const std::string file = Slurp(path);
  const std::string header = Header(file, "end_header\n");
  EXPECT_EQ(header,
            "ply\nformat binary_little_endian 1.0\nelement vertex 50\n"
            "property float x\nproperty float y\nproperty float z\n"
            "property float nx\nproperty float ny\nproperty float nz\n"
            "property int pad\nproperty int step\nend_header\n");
  ASSERT_EQ(file.size(), header.size() + 32 * cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    float nx = 0.0F;
    std::int32_t pad = 0;
    std::memcpy(&nx, file.data() + header.size() + 32 * i + 12, 4);
    std::memcpy(&pad, file.data() + header.size() + 32 * i + 24, 4);
    EXPECT_EQ(std::isnan(nx), !cloud[i].has_normal) << "point " << i;
    EXPECT_EQ(pad, cloud[i].pad) << "point " << i;
  }
  std::remove(path.c_str());
}

TEST(CloudIo, PcdNamesPadAndStepAsInt32) {
  for (const auto& cloud : {SomeCloud(), std::vector<ContactPoint>{}}) {
    const std::string path = TempPath(".pcd");
    ASSERT_TRUE(WriteCloudPcd(path, cloud));
    const std::string file = Slurp(path);
    const std::string header = Header(file, "DATA binary\n");
    const std::string n = std::to_string(cloud.size());
    EXPECT_NE(header.find("\nVERSION 0.7\nFIELDS x y z normal_x normal_y normal_z pad step\n"
                          "SIZE 4 4 4 4 4 4 4 4\nTYPE F F F F F F I I\nCOUNT 1 1 1 1 1 1 1 1\n"
                          "WIDTH " + n + "\nHEIGHT 1\n"),
              std::string::npos)
        << header;
    EXPECT_NE(header.find("\nPOINTS " + n + "\n"), std::string::npos) << header;
    EXPECT_EQ(file.size(), header.size() + 32 * cloud.size());
    std::remove(path.c_str());
  }
}

TEST(CloudIo, RefusesAFileWithoutPadAndStep) {
  const std::string path = TempPath(".pcd");
  std::ofstream(path) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                         "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n0.1 0.2 0.3\n";
  std::vector<ContactPoint> back;
  EXPECT_FALSE(ReadCloud(path, &back));
  std::remove(path.c_str());
}

TEST(CloudIo, FailsCleanlyOnABadPath) {
  EXPECT_FALSE(WriteCloudPcd("/nonexistent/dir/x.pcd", SomeCloud()));
  EXPECT_FALSE(WriteCloudPly("/nonexistent/dir/x.ply", SomeCloud()));
  std::vector<ContactPoint> back;
  EXPECT_FALSE(ReadCloud("/nonexistent/x.pcd", &back));
  EXPECT_FALSE(ReadCloud("/nonexistent/x.ply", &back));
}

}  // namespace
}  // namespace tactex::exploration
