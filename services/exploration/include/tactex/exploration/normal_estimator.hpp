#pragma once

#include <vector>

#include <Eigen/Core>

namespace tactex::exploration {

struct NormalEstimate {
  bool valid = false;    ///< false: use the primary velocity (paper IV.D)
  bool on_hull = false;  ///< the contact was a vertex of the hull
  int num_points = 0;    ///< |P_r^s| used (contact included)
  Eigen::Vector3d n_W = Eigen::Vector3d::Zero();  ///< unit, outward (toward hint)
};

/// Contact normal of paper IV.D, Fig. 4: with the sources P_r^s near the
/// contact p_c (more than 4 of them), the convex hull of P_r^s u {p_c} (only
/// its triangles around p_c, found directly: a few us for the 17 points of
/// contact.max_hull_points, where a qhull call cost tens); if p_c is a hull
/// vertex, the mean normal of the hull triangles that
/// contain it, each oriented toward `outward_hint_W` (the side the finger is
/// on), normalised. A (nearly) flat neighbourhood gives its plane normal.
NormalEstimate EstimateContactNormal(const Eigen::Vector3d& p_c_W,
                                     const std::vector<Eigen::Vector3d>& neighbours_W,
                                     const Eigen::Vector3d& outward_hint_W);

/// Projection of v onto the tangent plane with unit normal n (paper IV.D, Fig. 3).
Eigen::Vector3d ProjectOntoTangentPlane(const Eigen::Vector3d& v, const Eigen::Vector3d& n);

/// The contact state's RCP velocity (paper IV.D) from the primary velocity v
/// and the outward contact normal n: v projected onto the tangent plane, its
/// length restored to |v| when keep_speed (the projection alone slows a finger
/// whose primary velocity points mostly into the surface), plus press_speed
/// along -n so the sliding finger keeps its contact.
Eigen::Vector3d ContactStateVelocity(const Eigen::Vector3d& v, const Eigen::Vector3d& n,
                                     double press_speed, bool keep_speed);

}  // namespace tactex::exploration
