#pragma once

#include <string>

#include <Eigen/Geometry>

namespace tactex::hal {

/// A fixed object in the scene, as the simulation (or the stub's virtual
/// object) builds it. Sizes in metres; pose of the object frame in world.
/// Cylinders and capsules have their axis along the object frame's z.
struct ObjectSpec {
  enum class Kind { kSphere, kCylinder, kBox, kCapsule, kMesh };
  Kind kind = Kind::kSphere;
  double radius = 0.05;                               ///< sphere/cylinder/capsule [m]
  double length = 0.1;                                ///< cylinder/capsule (capsule: without caps) [m]
  Eigen::Vector3d size = Eigen::Vector3d::Constant(0.1);  ///< box full extents [m]
  std::string mesh_path;                              ///< OBJ or PLY, for kMesh
  double mesh_scale = 1.0;                            ///< applied to mesh vertices
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();

  /// Throws std::invalid_argument naming the field and allowed range.
  void Validate() const;
  /// Half extents of the axis-aligned box around the object in its own frame
  /// (meshes: not known until loaded; returns zero).
  Eigen::Vector3d LocalHalfExtents() const;
};

const char* ObjectKindName(ObjectSpec::Kind k);
/// Parses "sphere", "cylinder", "box", "capsule", "mesh"; throws otherwise.
ObjectSpec::Kind ParseObjectKind(const std::string& s);

/// Where an object goes when a goal names none: in front of the shipped
/// hand's home pose (the paper's close placement), world frame [m].
Eigen::Vector3d DefaultObjectPosition();

/// Pose from x, y, z [m] and roll, pitch, yaw [rad] (R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Isometry3d PoseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);
/// Roll, pitch, yaw [rad] of R for PoseFromXyzRpy (Eigen's Z-Y-X Euler angles).
Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R);

/// Exact geometry of an analytic object (not meshes): signed distance and
/// closest surface point. Used by the stub's virtual object and by tests.
double AnalyticSignedDistance(const ObjectSpec& o, const Eigen::Vector3d& p_W,
                              Eigen::Vector3d* closest_W = nullptr);

}  // namespace tactex::hal
