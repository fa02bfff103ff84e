// The only file with PCL's io headers: contact clouds as PCD (PCL) and PLY.
#include "tactex/exploration/cloud_io.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/register_point_struct.h>

namespace tactex::exploration {
namespace {

// one contact as both files hold it (also the ROS 2 face's PointCloud2 layout)
struct CloudPoint {
  float x = 0.0F, y = 0.0F, z = 0.0F;
  float normal_x = std::numeric_limits<float>::quiet_NaN();  // NaN: no normal estimate
  float normal_y = std::numeric_limits<float>::quiet_NaN();
  float normal_z = std::numeric_limits<float>::quiet_NaN();
  std::int32_t pad = -1;  // HandDescription pad index, -1 = none
  std::int32_t step = 0;  // control period of the contact
};
static_assert(sizeof(CloudPoint) == 32, "eight 4-byte fields without padding, as in both files");

}  // namespace
}  // namespace tactex::exploration

POINT_CLOUD_REGISTER_POINT_STRUCT(tactex::exploration::CloudPoint,
                                  (float, x, x)(float, y, y)(float, z, z)
                                  (float, normal_x, normal_x)(float, normal_y, normal_y)(float, normal_z, normal_z)
                                  (std::int32_t, pad, pad)(std::int32_t, step, step))

namespace tactex::exploration {
namespace {

using Cloud = pcl::PointCloud<CloudPoint>;

Cloud ToPcl(const std::vector<ContactPoint>& cloud) {
  Cloud out;
  out.reserve(cloud.size());
  for (const ContactPoint& c : cloud) {
    CloudPoint p;
    p.x = static_cast<float>(c.p_W.x());
    p.y = static_cast<float>(c.p_W.y());
    p.z = static_cast<float>(c.p_W.z());
    if (c.has_normal) {
      p.normal_x = static_cast<float>(c.n_W.x());
      p.normal_y = static_cast<float>(c.n_W.y());
      p.normal_z = static_cast<float>(c.n_W.z());
    }
    p.pad = c.pad;
    p.step = c.step;
    out.push_back(p);
  }
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
  return out;
}

ContactPoint FromPcl(const CloudPoint& p) {
  ContactPoint c;
  c.p_W = Eigen::Vector3d(p.x, p.y, p.z);
  c.has_normal = std::isfinite(p.normal_x) && std::isfinite(p.normal_y) && std::isfinite(p.normal_z);
  if (c.has_normal) c.n_W = Eigen::Vector3d(p.normal_x, p.normal_y, p.normal_z);
  c.pad = p.pad;
  c.step = p.step;
  return c;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// a file of ours names every field of CloudPoint with its type (the PLY reader
// has renamed nx ny nz to normal_x normal_y normal_z)
bool HasOurFields(const pcl::PCLPointCloud2& blob) {
  for (const pcl::PCLPointField& want : pcl::getFields<CloudPoint>()) {
    bool found = false;
    for (const pcl::PCLPointField& f : blob.fields) {
      found = found || (f.name == want.name && f.datatype == want.datatype && f.count == 1);
    }
    if (!found) return false;
  }
  return true;
}

void PutLe32(std::uint32_t v, std::string* out) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
}

void PutLe32(float v, std::string* out) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  PutLe32(bits, out);
}

void PutLe32(std::int32_t v, std::string* out) { PutLe32(static_cast<std::uint32_t>(v), out); }

// the vertex element alone: PCL 1.13's PLY writer adds "element face 0" and a
// camera element (CloudCompare then drops the extra fields) or obj_info lines
std::string PlyFile(const Cloud& pc) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(pc.size()) +
      "\nproperty float x\nproperty float y\nproperty float z"
      "\nproperty float nx\nproperty float ny\nproperty float nz"
      "\nproperty int pad\nproperty int step\nend_header\n";
  s.reserve(s.size() + pc.size() * sizeof(CloudPoint));
  for (const CloudPoint& p : pc) {
    for (const float v : {p.x, p.y, p.z, p.normal_x, p.normal_y, p.normal_z}) PutLe32(v, &s);
    PutLe32(p.pad, &s);
    PutLe32(p.step, &s);
  }
  return s;
}

}  // namespace

bool WriteCloudPcd(const std::string& path, const std::vector<ContactPoint>& cloud) {
  const Cloud pc = ToPcl(cloud);
  try {
    if (pc.empty()) {
      // PCL writes an empty cloud but warns on stderr: its header, no body
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out << pcl::PCDWriter::generateHeader(pc, 0) << "DATA binary\n";
      out.close();
      if (out) return true;
    } else if (pcl::io::savePCDFileBinary(path, pc) == 0) {
      return true;
    }
  } catch (const std::exception&) {
    // PCL throws on an unopenable path
  }
  std::remove(path.c_str());
  return false;
}

bool WriteCloudPly(const std::string& path, const std::vector<ContactPoint>& cloud) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << PlyFile(ToPcl(cloud));
  out.close();
  if (out) return true;
  std::remove(path.c_str());
  return false;
}

bool ReadCloud(const std::string& path, std::vector<ContactPoint>* cloud) {
  pcl::PCLPointCloud2 blob;
  int rc = -1;
  try {
    if (EndsWith(path, ".pcd")) rc = pcl::io::loadPCDFile(path, blob);
    if (EndsWith(path, ".ply")) rc = pcl::io::loadPLYFile(path, blob);
  } catch (const std::exception&) {
    rc = -1;
  }
  if (rc < 0 || !HasOurFields(blob)) return false;
  Cloud pc;
  pcl::fromPCLPointCloud2(blob, pc);
  cloud->clear();
  cloud->reserve(pc.size());
  for (const CloudPoint& p : pc) cloud->push_back(FromPcl(p));
  return true;
}

}  // namespace tactex::exploration
