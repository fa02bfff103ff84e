#include "object_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "tactex/hal/analytic_ground_truth.hpp"

namespace tactex::sim {
namespace {

using Kind = hal::ObjectSpec::Kind;

}  // namespace

double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

ObjectModel::ObjectModel(const hal::ObjectSpec& spec) : spec_(spec) {
  spec_.Validate();
  if (spec_.kind != Kind::kMesh) return;
  mesh_ = LoadTriangleMesh(spec_.mesh_path, spec_.mesh_scale, "object.mesh_path");
  double total = 0.0;
  for (const auto& t : mesh_.triangles) {
    const auto& v = mesh_.vertices;
    total += 0.5 * (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).norm();
    area_cdf_.push_back(total);
  }
  if (!(total > 1e-12)) throw std::invalid_argument("object.mesh_path: mesh '" + spec_.mesh_path + "' has zero area");
}

Eigen::Vector3d ObjectModel::LocalHalfExtents() const {
  if (spec_.kind != Kind::kMesh) return spec_.LocalHalfExtents();
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  for (const auto& v : mesh_.vertices) h = h.cwiseMax(v.cwiseAbs());
  return h;
}

double ObjectModel::MeshDistance(const Eigen::Vector3d& p_O) const {
  double best = std::numeric_limits<double>::infinity();
  const auto& v = mesh_.vertices;
  for (const auto& t : mesh_.triangles) best = std::min(best, PointTriangleDistance(p_O, v[t[0]], v[t[1]], v[t[2]]));
  return best;
}

double ObjectModel::DistanceToSurface(const Eigen::Vector3d& p_W) const {
  if (spec_.kind != Kind::kMesh) return std::abs(hal::AnalyticSignedDistance(spec_, p_W));
  return MeshDistance(spec_.X_WO.inverse() * p_W);
}

std::vector<Eigen::Vector3d> ObjectModel::SampleSurface(int n, unsigned seed) const {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  out.reserve(std::max(n, 0));
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p_O = Eigen::Vector3d::Zero();
    switch (spec_.kind) {
      case Kind::kSphere:
      case Kind::kBox:
      case Kind::kCylinder:
      case Kind::kCapsule: p_O = hal::SampleAnalyticSurfacePoint(spec_, rng); break;
      case Kind::kMesh: {
        // triangle by area, then uniform barycentric
        double pick = u(rng) * area_cdf_.back();
        size_t k = std::lower_bound(area_cdf_.begin(), area_cdf_.end(), pick) - area_cdf_.begin();
        k = std::min(k, mesh_.triangles.size() - 1);
        const auto& t = mesh_.triangles[k];
        double r1 = std::sqrt(u(rng)), r2 = u(rng);
        p_O = (1 - r1) * mesh_.vertices[t[0]] + r1 * (1 - r2) * mesh_.vertices[t[1]] + r1 * r2 * mesh_.vertices[t[2]];
        break;
      }
    }
    out.push_back(spec_.X_WO * p_O);
  }
  return out;
}

}  // namespace tactex::sim
