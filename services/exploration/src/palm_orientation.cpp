#include "tactex/exploration/palm_orientation.hpp"

namespace tactex::exploration {

bool PalmTarget(const SourceField& field, const Eigen::Vector3d& p_tcp_W, const PalmParams& palm,
                Eigen::Vector3d* n_target_W) {
  if (!palm.enabled || field.attractive().size() == 0) return false;
  Eigen::Vector3d com;
  if (!field.AttractiveMeanWithin(p_tcp_W, palm.d_m, &com)) {
    if (!palm.fallback_to_mean) return false;
    com = field.AttractiveMean();
  }
  const Eigen::Vector3d n = com - p_tcp_W;
  if (n.norm() < 1e-6) return false;
  *n_target_W = n.normalized();
  return true;
}

}  // namespace tactex::exploration
