// The only translation unit of the simulation that sees PCL: OBJ and PLY
// through PCL's readers (the shipped meshes' path, unchanged), every other
// format through hal::ReadMeshFile (Assimp).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <pcl/PolygonMesh.h>
#include <pcl/conversions.h>
#include <pcl/io/obj_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include "tactex/hal/mesh_file.hpp"
#include "triangle_mesh.hpp"

namespace tactex::sim {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

pcl::PolygonMesh ReadPcl(const std::string& path, const std::string& field) {
  if (!std::ifstream(path).good())
    throw std::invalid_argument(field + ": cannot open mesh file '" + path + "'");
  std::string ext = Lower(path.size() > 4 ? path.substr(path.size() - 4) : path);
  pcl::PolygonMesh mesh;
  int rc = -1;
  if (ext == ".obj") rc = pcl::io::loadOBJFile(path, mesh);
  else if (ext == ".ply") rc = pcl::io::loadPLYFile(path, mesh);
  else throw std::invalid_argument(field + ": mesh file '" + path + "' must end in .obj or .ply");
  if (rc < 0) throw std::invalid_argument(field + ": PCL could not read mesh file '" + path + "'");
  return mesh;
}

}  // namespace

TriangleMesh LoadTriangleMesh(const std::string& path, double scale, const std::string& field) {
  if (!(std::isfinite(scale) && scale > 0.0))
    throw std::invalid_argument(field + ": mesh scale must be finite and > 0");
  const std::string ext = Lower(path.size() > 4 ? path.substr(path.size() - 4) : path);
  if (ext != ".obj" && ext != ".ply") {
    hal::MeshData m = hal::ReadMeshFile(path, scale, field);
    return TriangleMesh{std::move(m.vertices), std::move(m.triangles)};
  }
  pcl::PolygonMesh pm = ReadPcl(path, field);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(pm.cloud, cloud);
  TriangleMesh out;
  out.vertices.reserve(cloud.size());
  for (const auto& p : cloud.points) {
    Eigen::Vector3d v(p.x, p.y, p.z);
    if (!v.allFinite()) throw std::invalid_argument(field + ": mesh '" + path + "' has a non-finite vertex");
    out.vertices.push_back(scale * v);
  }
  const int nv = static_cast<int>(out.vertices.size());
  for (const auto& poly : pm.polygons) {
    const auto& idx = poly.vertices;
    for (size_t k = 1; k + 1 < idx.size(); ++k) {  // fan triangulation
      std::array<int, 3> t{static_cast<int>(idx[0]), static_cast<int>(idx[k]), static_cast<int>(idx[k + 1])};
      for (int i : t)
        if (i < 0 || i >= nv) throw std::invalid_argument(field + ": mesh '" + path + "' has a vertex index out of range");
      out.triangles.push_back(t);
    }
  }
  if (out.triangles.empty()) throw std::invalid_argument(field + ": mesh '" + path + "' has no triangles");
  return out;
}

}  // namespace tactex::sim
