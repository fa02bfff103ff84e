#include "tactex/hal/analytic_ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tactex::hal {
namespace {

using Kind = ObjectSpec::Kind;

Eigen::Vector3d UnitVector(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Vector3d v;
  do v = Eigen::Vector3d(g(rng), g(rng), g(rng));
  while (v.norm() < 1e-9);
  return v.normalized();
}

// uniform point on a disc of radius r in the xy plane at height z
Eigen::Vector3d DiscPoint(std::mt19937& rng, double r, double z) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double rho = r * std::sqrt(u(rng)), phi = 2.0 * M_PI * u(rng);
  return {rho * std::cos(phi), rho * std::sin(phi), z};
}

// uniform point on the side of a cylinder along z, centred at the origin
Eigen::Vector3d SidePoint(std::mt19937& rng, double r, double len) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double phi = 2.0 * M_PI * u(rng);
  return {r * std::cos(phi), r * std::sin(phi), (u(rng) - 0.5) * len};
}

Eigen::Vector3d BoxPoint(std::mt19937& rng, const Eigen::Vector3d& s) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double a[3] = {s.y() * s.z(), s.x() * s.z(), s.x() * s.y()};
  double pick = u(rng) * (a[0] + a[1] + a[2]);
  int axis = pick < a[0] ? 0 : (pick < a[0] + a[1] ? 1 : 2);
  Eigen::Vector3d p((u(rng) - 0.5) * s.x(), (u(rng) - 0.5) * s.y(), (u(rng) - 0.5) * s.z());
  p[axis] = (u(rng) < 0.5 ? -0.5 : 0.5) * s[axis];
  return p;
}

Eigen::Vector3d CylinderPoint(std::mt19937& rng, double r, double len) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double side = 2.0 * M_PI * r * len, caps = 2.0 * M_PI * r * r;
  if (u(rng) * (side + caps) < side) return SidePoint(rng, r, len);
  return DiscPoint(rng, r, (u(rng) < 0.5 ? -0.5 : 0.5) * len);
}

Eigen::Vector3d CapsulePoint(std::mt19937& rng, double r, double len) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double side = 2.0 * M_PI * r * len, caps = 4.0 * M_PI * r * r;
  if (u(rng) * (side + caps) < side) return SidePoint(rng, r, len);
  Eigen::Vector3d d = UnitVector(rng);
  return r * d + Eigen::Vector3d(0, 0, (d.z() >= 0 ? 0.5 : -0.5) * len);
}

}  // namespace

Eigen::Vector3d SampleAnalyticSurfacePoint(const ObjectSpec& o, std::mt19937& rng) {
  switch (o.kind) {
    case Kind::kSphere: return o.radius * UnitVector(rng);
    case Kind::kBox: return BoxPoint(rng, o.size);
    case Kind::kCylinder: return CylinderPoint(rng, o.radius, o.length);
    case Kind::kCapsule: return CapsulePoint(rng, o.radius, o.length);
    case Kind::kMesh: break;
  }
  throw std::invalid_argument("SampleAnalyticSurfacePoint: mesh objects have no analytic form");
}

AnalyticGroundTruth::AnalyticGroundTruth(const ObjectSpec& o) : o_(o) {
  o_.Validate();
  if (o_.kind == Kind::kMesh)
    throw std::invalid_argument(
        "AnalyticGroundTruth: object kind 'mesh' has no analytic form (sphere, box, cylinder, capsule)");
}

double AnalyticGroundTruth::DistanceToSurface(const Eigen::Vector3d& p_W) const {
  return std::abs(AnalyticSignedDistance(o_, p_W));
}

std::vector<Eigen::Vector3d> AnalyticGroundTruth::SampleSurface(int n, unsigned seed) const {
  std::mt19937 rng(seed);
  std::vector<Eigen::Vector3d> out;
  out.reserve(std::max(n, 0));
  for (int i = 0; i < n; ++i) out.push_back(o_.X_WO * SampleAnalyticSurfacePoint(o_, rng));
  return out;
}

}  // namespace tactex::hal
