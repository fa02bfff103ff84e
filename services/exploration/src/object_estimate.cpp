#include "tactex/hal/mesh_file.hpp"
#include "tactex/exploration/object_estimate.hpp"

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tactex::exploration {

void EstimateNoise::Validate() const {
  if (!(position >= 0.0) || !(orientation >= 0.0) || !(size >= 0.0) || size >= 0.5)
    throw std::invalid_argument(
        "EstimateNoise: position, orientation must be >= 0 and size in [0, 0.5)");
}

ObjectEstimate EstimateFromObject(const hal::ObjectSpec& object, const EstimateNoise& noise) {
  object.Validate();
  noise.Validate();
  if (object.kind == hal::ObjectSpec::Kind::kMesh)
    throw std::invalid_argument("EstimateFromObject: mesh extents are unknown; give the estimate");
  ObjectEstimate e;
  e.center_W = object.X_WO.translation();
  e.orientation_W = Eigen::Quaterniond(object.X_WO.rotation()).normalized();
  e.extents = 2.0 * object.LocalHalfExtents();
  std::mt19937 rng(noise.seed);
  std::normal_distribution<double> g(0.0, 1.0);
  // a camera's error: offset, small rotation about a random axis, scale
  if (noise.position > 0.0)
    e.center_W += noise.position * Eigen::Vector3d(g(rng), g(rng), g(rng));
  if (noise.orientation > 0.0) {
    const Eigen::Vector3d axis = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    e.orientation_W = (Eigen::AngleAxisd(noise.orientation * g(rng), axis) * e.orientation_W).normalized();
  }
  if (noise.size > 0.0)
    for (int i = 0; i < 3; ++i) e.extents[i] *= std::max(0.5, 1.0 + noise.size * g(rng));
  e.Validate();
  return e;
}

ObjectEstimate EstimateFromMeshFile(const hal::ObjectSpec& o) {
  const std::string ext = o.mesh_path.size() > 4 ? o.mesh_path.substr(o.mesh_path.size() - 4) : "";
  if (ext != ".obj" && ext != ".OBJ") {
    // any other format: the box of the vertices Assimp reads
    const hal::MeshData m = hal::ReadMeshFile(o.mesh_path, o.mesh_scale, "mesh");
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (const auto& v : m.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    ObjectEstimate e;
    e.center_W = o.X_WO * (0.5 * (lo + hi));
    e.orientation_W = Eigen::Quaterniond(o.X_WO.rotation());
    e.extents = hi - lo;
    return e;
  }
  std::ifstream in(o.mesh_path);
  if (!in) throw std::invalid_argument("mesh '" + o.mesh_path + "': cannot be read");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    if (line.size() < 2 || line[0] != 'v' || line[1] != ' ') continue;
    std::istringstream ss(line.substr(2));
    Eigen::Vector3d v;
    if (ss >> v.x() >> v.y() >> v.z()) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
      ++n;
    }
  }
  if (n == 0) throw std::invalid_argument("mesh '" + o.mesh_path + "': no vertex line (an OBJ file is expected)");
  ObjectEstimate e;
  e.center_W = o.X_WO * (0.5 * o.mesh_scale * (lo + hi));
  e.orientation_W = Eigen::Quaterniond(o.X_WO.rotation());
  e.extents = o.mesh_scale * (hi - lo);
  return e;
}

}  // namespace tactex::exploration
