#pragma once

#include <vector>

#include <Eigen/Geometry>
#include <ode/ode.h>

#include "sim_world.hpp"

namespace tactex::sim {

/// Builds a SimWorld's ODE content (private to the world).
class WorldBuilder {
 public:
  static void Build(SimWorld& w);

 private:
  static void AssignBodies(SimWorld& w, const std::vector<Eigen::Isometry3d>& X_WL);
  static dMass BodyMass(const SimWorld& w, int primary, const std::vector<int>& members,
                        const std::vector<Eigen::Isometry3d>& X_WL, Eigen::Vector3d* com_P);
  static void BuildJoints(SimWorld& w, const std::vector<Eigen::Isometry3d>& X_WL);
  static dGeomID MakeShape(dSpaceID space, const hal::Shape& s);
  static void BuildGeoms(SimWorld& w);
  static void BuildObject(SimWorld& w);
  static void PlaceBodies(SimWorld& w, const std::vector<Eigen::Isometry3d>& X_WL);
  static void BuildSelfFilter(SimWorld& w);
  static void CheckStartPose(SimWorld& w);
};

}  // namespace tactex::sim
