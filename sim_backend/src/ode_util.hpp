#pragma once

#include <Eigen/Geometry>
#include <ode/ode.h>

namespace tactex::sim {

inline Eigen::Vector3d ToEigen(const dReal* v) { return {v[0], v[1], v[2]}; }

/// ODE's dMatrix3 is 3x4 row-major.
inline Eigen::Matrix3d RotationToEigen(const dReal* R) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = R[4 * r + c];
  return m;
}

inline void RotationToOde(const Eigen::Matrix3d& m, dMatrix3 R) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R[4 * r + c] = m(r, c);
    R[4 * r + 3] = 0.0;
  }
}

inline Eigen::Isometry3d BodyPose(dBodyID b) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = RotationToEigen(dBodyGetRotation(b));
  X.translation() = ToEigen(dBodyGetPosition(b));
  return X;
}

inline void SetBodyPose(dBodyID b, const Eigen::Isometry3d& X) {
  dMatrix3 R;
  RotationToOde(X.linear(), R);
  dBodySetPosition(b, X.translation().x(), X.translation().y(), X.translation().z());
  dBodySetRotation(b, R);
}

}  // namespace tactex::sim
