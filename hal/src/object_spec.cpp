#include "tactex/hal/object_spec.hpp"
#include "tactex/hal/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tactex::hal {
namespace {

void RequireRange(const char* field, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    throw std::invalid_argument(std::string("object.") + field + " = " + std::to_string(v) +
                                " is outside the allowed range [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  }
}

}  // namespace

const char* ObjectKindName(ObjectSpec::Kind k) {
  switch (k) {
    case ObjectSpec::Kind::kSphere: return "sphere";
    case ObjectSpec::Kind::kCylinder: return "cylinder";
    case ObjectSpec::Kind::kBox: return "box";
    case ObjectSpec::Kind::kCapsule: return "capsule";
    case ObjectSpec::Kind::kMesh: return "mesh";
  }
  return "unknown";
}

const char* ShapeKindName(Shape::Kind kind) {
  switch (kind) {
    case Shape::Kind::kSphere: return "sphere";
    case Shape::Kind::kBox: return "box";
    case Shape::Kind::kCylinder: return "cylinder";
    case Shape::Kind::kCapsule: return "capsule";
  }
  return "unknown";
}

ObjectSpec::Kind ParseObjectKind(const std::string& s) {
  for (auto k : {ObjectSpec::Kind::kSphere, ObjectSpec::Kind::kCylinder, ObjectSpec::Kind::kBox,
                 ObjectSpec::Kind::kCapsule, ObjectSpec::Kind::kMesh}) {
    if (s == ObjectKindName(k)) return k;
  }
  throw std::invalid_argument("object.kind '" + s +
                              "' is not one of sphere, cylinder, box, capsule, mesh");
}

void ObjectSpec::Validate() const {
  constexpr double kMin = 0.002, kMax = 2.0;  // 2 mm .. 2 m
  switch (kind) {
    case Kind::kSphere: RequireRange("radius", radius, kMin, kMax); break;
    case Kind::kCylinder:
    case Kind::kCapsule:
      RequireRange("radius", radius, kMin, kMax);
      RequireRange("length", length, kind == Kind::kCapsule ? 0.0 : kMin, kMax);
      break;
    case Kind::kBox:
      RequireRange("size.x", size.x(), kMin, kMax);
      RequireRange("size.y", size.y(), kMin, kMax);
      RequireRange("size.z", size.z(), kMin, kMax);
      break;
    case Kind::kMesh:
      if (mesh_path.empty()) throw std::invalid_argument("object.mesh_path is empty for a mesh object");
      RequireRange("mesh_scale", mesh_scale, 1e-4, 1e4);
      break;
  }
  const auto& m = X_WO.matrix();
  for (int i = 0; i < 3; ++i) {
    RequireRange("pose.position", X_WO.translation()[i], -10.0, 10.0);
  }
  if (!m.allFinite()) throw std::invalid_argument("object.pose contains NaN or infinity");
  const Eigen::Matrix3d R = X_WO.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6) {
    throw std::invalid_argument("object.pose rotation is not orthonormal");
  }
}

Eigen::Vector3d ObjectSpec::LocalHalfExtents() const {
  switch (kind) {
    case Kind::kSphere: return Eigen::Vector3d::Constant(radius);
    case Kind::kCylinder: return {radius, radius, 0.5 * length};
    case Kind::kCapsule: return {radius, radius, 0.5 * length + radius};
    case Kind::kBox: return 0.5 * size;
    case Kind::kMesh: return Eigen::Vector3d::Zero();
  }
  return Eigen::Vector3d::Zero();
}

Eigen::Vector3d DefaultObjectPosition() { return {0.38, 0.0, 0.27}; }

Eigen::Isometry3d PoseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d ypr = R.eulerAngles(2, 1, 0);
  return {ypr[2], ypr[1], ypr[0]};
}

namespace {

// signed distance of p (object frame) to a z-axis cylinder of radius r, half length h
double CylinderSdf(const Eigen::Vector3d& p, double r, double h, Eigen::Vector3d* c) {
  const double rho = std::hypot(p.x(), p.y());
  const double dr = rho - r, dz = std::abs(p.z()) - h;
  Eigen::Vector2d radial = rho > 1e-12 ? Eigen::Vector2d(p.x(), p.y()) / rho : Eigen::Vector2d(1, 0);
  double sd;
  if (dr > 0 || dz > 0) {
    sd = std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
  } else {
    sd = std::max(dr, dz);
  }
  // closest point: clamp to the solid, then push to the nearest face when inside
  double cr = std::min(rho, r), cz = std::clamp(p.z(), -h, h);
  if (dr <= 0 && dz <= 0) {
    if (dr > dz) cr = r; else cz = p.z() >= 0 ? h : -h;
  }
  *c = Eigen::Vector3d(radial.x() * cr, radial.y() * cr, cz);
  return sd;
}

double BoxSdf(const Eigen::Vector3d& p, const Eigen::Vector3d& half, Eigen::Vector3d* c) {
  const Eigen::Vector3d q = p.cwiseAbs() - half;
  Eigen::Vector3d cp = p.cwiseMax(-half).cwiseMin(half);
  double sd;
  if ((q.array() > 0).any()) {
    sd = q.cwiseMax(0.0).norm();
  } else {
    int axis;
    sd = q.maxCoeff(&axis);
    cp[axis] = p[axis] >= 0 ? half[axis] : -half[axis];
  }
  *c = cp;
  return sd;
}

}  // namespace

double AnalyticSignedDistance(const ObjectSpec& o, const Eigen::Vector3d& p_W,
                              Eigen::Vector3d* closest_W) {
  const Eigen::Vector3d p = o.X_WO.inverse() * p_W;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double sd = 0.0;
  switch (o.kind) {
    case ObjectSpec::Kind::kSphere: {
      const double n = p.norm();
      sd = n - o.radius;
      c = (n > 1e-12 ? Eigen::Vector3d(p / n) : Eigen::Vector3d::UnitX()) * o.radius;
      break;
    }
    case ObjectSpec::Kind::kCylinder: sd = CylinderSdf(p, o.radius, 0.5 * o.length, &c); break;
    case ObjectSpec::Kind::kBox: sd = BoxSdf(p, 0.5 * o.size, &c); break;
    case ObjectSpec::Kind::kCapsule: {
      const double h = 0.5 * o.length;
      const Eigen::Vector3d axis_pt(0, 0, std::clamp(p.z(), -h, h));
      const Eigen::Vector3d d = p - axis_pt;
      const double n = d.norm();
      sd = n - o.radius;
      c = axis_pt + (n > 1e-12 ? Eigen::Vector3d(d / n) : Eigen::Vector3d::UnitX()) * o.radius;
      break;
    }
    case ObjectSpec::Kind::kMesh:
      throw std::invalid_argument("AnalyticSignedDistance: mesh objects have no analytic form");
  }
  if (closest_W) *closest_W = o.X_WO * c;
  return sd;
}

}  // namespace tactex::hal
