#pragma once

#include <vector>

#include <Eigen/Core>

namespace tactex::exploration {

/// An RCP velocity split against the plane of its finger's configuration
/// space (paper IV.C, Fig. 2).
struct DecomposedVelocity {
  Eigen::Vector3d v_cs = Eigen::Vector3d::Zero();       ///< in the plane
  Eigen::Vector3d v_cs_perp = Eigen::Vector3d::Zero();  ///< along the plane normal
};

/// plane_normal_W: world axis of RcpInfo::plane_joint (need not be unit).
DecomposedVelocity Decompose(const Eigen::Vector3d& v_W, const Eigen::Vector3d& plane_normal_W);

/// v_tcp = [V_cs | V_cs_perp] k_c, each column weighted per finger and the sum
/// normalised by the total weight (so the TCP speed stays that of one RCP).
Eigen::Vector3d TcpVelocity(const std::vector<DecomposedVelocity>& parts,
                            const std::vector<double>& finger_weights, double k_cs,
                            double k_cs_perp);

}  // namespace tactex::exploration
