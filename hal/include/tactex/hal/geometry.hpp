#pragma once

#include <Eigen/Geometry>

namespace tactex::hal {

/// A primitive collision or pad shape, in the frame of its link.
struct Shape {
  enum class Kind { kSphere, kBox, kCylinder, kCapsule };
  Kind kind = Kind::kSphere;
  double radius = 0.0;                      ///< sphere/cylinder/capsule [m]
  double length = 0.0;                      ///< cylinder/capsule along local z, without caps [m]
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box full extents [m]
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();  ///< shape frame in link frame
};

const char* ShapeKindName(Shape::Kind kind);

}  // namespace tactex::hal
