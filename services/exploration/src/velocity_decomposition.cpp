#include "tactex/exploration/velocity_decomposition.hpp"

#include <cassert>

namespace tactex::exploration {

DecomposedVelocity Decompose(const Eigen::Vector3d& v, const Eigen::Vector3d& plane_normal) {
  DecomposedVelocity d;
  const double nn = plane_normal.squaredNorm();
  if (nn < 1e-18) {
    d.v_cs = v;  // no plane known: all of it counts as in-plane
    return d;
  }
  // Fig. 2: v = v_cs + v_cs_perp, v_cs in the finger's plane
  d.v_cs_perp = (v.dot(plane_normal) / nn) * plane_normal;
  d.v_cs = v - d.v_cs_perp;
  return d;
}

Eigen::Vector3d TcpVelocity(const std::vector<DecomposedVelocity>& parts,
                            const std::vector<double>& weights, double k_cs, double k_cs_perp) {
  assert(parts.size() == weights.size());
  // v_tcp = [V_cs | V_cs_perp] k_c, with per-finger column weights
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    v += weights[i] * (k_cs * parts[i].v_cs + k_cs_perp * parts[i].v_cs_perp);
    total += weights[i];
  }
  return total > 0.0 ? Eigen::Vector3d(v / total) : Eigen::Vector3d::Zero();
}

}  // namespace tactex::exploration
