// The only file with PCL's io headers: contact clouds as PCD and PLY.
#include "tactex/exploration/cloud_io.hpp"

#include <cstdio>
#include <exception>
#include <limits>

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace tactex::exploration {
namespace {

// x y z, normal (zero when unknown), label = pad index (+1, 0 = none),
// curvature = step (exact in float up to 2^24)
using Point = pcl::PointXYZLNormal;

pcl::PointCloud<Point> ToPcl(const std::vector<ContactPoint>& cloud) {
  pcl::PointCloud<Point> out;
  out.reserve(cloud.size());
  for (const ContactPoint& c : cloud) {
    Point p;
    p.x = static_cast<float>(c.p_W.x());
    p.y = static_cast<float>(c.p_W.y());
    p.z = static_cast<float>(c.p_W.z());
    const Eigen::Vector3d n = c.has_normal ? c.n_W : Eigen::Vector3d::Zero();
    p.normal_x = static_cast<float>(n.x());
    p.normal_y = static_cast<float>(n.y());
    p.normal_z = static_cast<float>(n.z());
    p.label = static_cast<std::uint32_t>(c.pad + 1);
    p.curvature = static_cast<float>(c.step);
    out.push_back(p);
  }
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
  out.is_dense = true;
  return out;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

bool WriteCloudPcd(const std::string& path, const std::vector<ContactPoint>& cloud) {
  const auto pc = ToPcl(cloud);
  if (pc.empty()) {
    // PCL refuses empty clouds; write a valid empty PCD by hand
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) return false;
    std::fputs(
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z label normal_x normal_y normal_z curvature\n"
        "SIZE 4 4 4 4 4 4 4 4\nTYPE F F F U F F F F\nCOUNT 1 1 1 1 1 1 1 1\nWIDTH 0\nHEIGHT 1\n"
        "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n",
        f);
    return std::fclose(f) == 0;
  }
  try {
    if (pcl::io::savePCDFileBinary(path, pc) == 0) return true;
  } catch (const std::exception&) {
    // PCL throws on an unopenable path
  }
  std::remove(path.c_str());
  return false;
}

bool WriteCloudPly(const std::string& path, const std::vector<ContactPoint>& cloud) {
  if (cloud.empty()) return false;
  try {
    if (pcl::io::savePLYFileBinary(path, ToPcl(cloud)) == 0) return true;
  } catch (const std::exception&) {
  }
  std::remove(path.c_str());
  return false;
}

bool ReadCloud(const std::string& path, std::vector<ContactPoint>* cloud) {
  pcl::PointCloud<Point> pc;
  int rc = -1;
  try {
    if (EndsWith(path, ".pcd")) rc = pcl::io::loadPCDFile(path, pc);
    if (EndsWith(path, ".ply")) rc = pcl::io::loadPLYFile(path, pc);
  } catch (const std::exception&) {
    rc = -1;
  }
  if (rc < 0) return false;
  cloud->clear();
  for (const Point& p : pc) {
    ContactPoint c;
    c.p_W = Eigen::Vector3d(p.x, p.y, p.z);
    c.n_W = Eigen::Vector3d(p.normal_x, p.normal_y, p.normal_z);
    c.has_normal = c.n_W.norm() > 0.5;
    if (!c.has_normal) c.n_W.setZero();
    c.pad = static_cast<int>(p.label) - 1;
    c.step = static_cast<int>(p.curvature);
    cloud->push_back(c);
  }
  return true;
}

}  // namespace tactex::exploration
