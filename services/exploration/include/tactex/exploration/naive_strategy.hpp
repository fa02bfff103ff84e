#pragma once

#include <random>
#include <vector>

#include <Eigen/Core>

#include "tactex/exploration/control_core.hpp"
#include "tactex/exploration/params.hpp"
#include "tactex/exploration/source_model.hpp"

namespace tactex::exploration {

/// The naive comparison baseline (Strategy::kNaive, see NaiveParams): every
/// finger moves straight toward a random not-yet-visited point of P_a, chosen
/// with a seeded RNG; a new one is drawn when the target was visited (deleted
/// at d_min by any finger) or after NaiveParams::retarget_steps. The TCP moves
/// toward the mean of the fingers' targets. No field, no reconfiguration, no
/// palm reorientation. Source bookkeeping stays with ControlCore::UpdateSources.
class NaiveStrategy {
 public:
  NaiveStrategy(const NaiveParams& naive, const VelocityParams& velocity);
  /// Fills out->v_rcp_W, finger_states (contact from the pads), v_tcp_W;
  /// has_palm_target = false. `field` is after this step's deletions.
  void Update(const ControlInput& in, const SourceField& field, ControlOutput* out);
  /// Current target of input finger i (valid after an Update with targets).
  const std::vector<Eigen::Vector3d>& targets() const { return targets_; }

 private:
  bool StillUnvisited(const Eigen::Vector3d& t, const SourceField& field) const;
  NaiveParams naive_;
  VelocityParams velocity_;
  std::mt19937 rng_;
  std::vector<Eigen::Vector3d> targets_;
  std::vector<bool> has_target_;
  std::vector<int> since_;  ///< steps spent on the current target
};

}  // namespace tactex::exploration
