#include "tactex/exploration/surface.hpp"

#include <cstdio>
#include <stdexcept>

#include <pcl/PolygonMesh.h>
#include <pcl/conversions.h>
#include <pcl/point_types.h>
#include <pcl/surface/poisson.h>

namespace tactex::exploration {

SurfaceMesh ReconstructSurface(const std::vector<ContactPoint>& cloud, const SurfaceParams& p) {
  if (p.depth < 4 || p.depth > 10) throw std::invalid_argument("surface depth " + std::to_string(p.depth) + " outside [4, 10]");
  if (!(p.point_weight >= 0.0)) throw std::invalid_argument("surface point_weight must be >= 0");
  pcl::PointCloud<pcl::PointNormal>::Ptr in(new pcl::PointCloud<pcl::PointNormal>);
  for (const ContactPoint& c : cloud) {
    if (!c.has_normal || !c.n_W.allFinite() || !c.p_W.allFinite()) continue;
    pcl::PointNormal q;
    q.x = static_cast<float>(c.p_W.x());
    q.y = static_cast<float>(c.p_W.y());
    q.z = static_cast<float>(c.p_W.z());
    const Eigen::Vector3d n = c.n_W.normalized();
    q.normal_x = static_cast<float>(n.x());
    q.normal_y = static_cast<float>(n.y());
    q.normal_z = static_cast<float>(n.z());
    in->push_back(q);
  }
  if (in->size() < 20)
    throw std::invalid_argument("a surface needs at least 20 contacts with a normal, the cloud has " +
                                std::to_string(in->size()));
  pcl::Poisson<pcl::PointNormal> poisson;
  poisson.setDepth(p.depth);
  poisson.setPointWeight(static_cast<float>(p.point_weight));
  poisson.setInputCloud(in);
  pcl::PolygonMesh mesh;
  poisson.reconstruct(mesh);
  pcl::PointCloud<pcl::PointXYZ> v;
  pcl::fromPCLPointCloud2(mesh.cloud, v);
  SurfaceMesh out;
  out.points_used = static_cast<int>(in->size());
  for (const auto& q : v.points) out.vertices.emplace_back(q.x, q.y, q.z);
  for (const auto& poly : mesh.polygons)
    for (std::size_t k = 1; k + 1 < poly.vertices.size(); ++k)
      out.triangles.push_back({static_cast<int>(poly.vertices[0]), static_cast<int>(poly.vertices[k]),
                               static_cast<int>(poly.vertices[k + 1])});
  return out;
}

bool WriteMeshPly(const std::string& path, const SurfaceMesh& m) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  std::fprintf(f,
               "ply\nformat binary_little_endian 1.0\ncomment tactex surface from the contact cloud (world frame, m)\n"
               "element vertex %zu\nproperty float x\nproperty float y\nproperty float z\n"
               "element face %zu\nproperty list uchar int vertex_indices\nend_header\n",
               m.vertices.size(), m.triangles.size());
  for (const auto& v : m.vertices) {
    const float xyz[3] = {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
    std::fwrite(xyz, sizeof xyz, 1, f);
  }
  for (const auto& t : m.triangles) {
    const unsigned char n = 3;
    std::fwrite(&n, 1, 1, f);
    std::fwrite(t.data(), sizeof(int), 3, f);
  }
  return std::fclose(f) == 0;
}

}  // namespace tactex::exploration
