#pragma once

#include <vector>

#include <Eigen/Core>

#include "tactex/exploration/normal_estimator.hpp"
#include "tactex/exploration/params.hpp"
#include "tactex/exploration/source_model.hpp"
#include "tactex/exploration/types.hpp"

namespace tactex::exploration {

/// What the control update needs of one finger RCP this step.
struct FingerInput {
  int finger = 0;  ///< 0 thumb .. 4 little (selects the TCP weight)
  int pad = -1;    ///< pad assigned to the RCP
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();             ///< RCP position
  Eigen::Vector3d plane_normal_W = Eigen::Vector3d::UnitZ();  ///< axis of RcpInfo::plane_joint
};

/// A pad reporting a contact this step (first contact only, paper IV.D).
struct PadContact {
  int pad = -1;
  bool is_palm = false;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

struct ControlInput {
  int step = 0;
  bool reconfiguring = false;  ///< small reconfiguration (IV.E)
  Eigen::Vector3d p_tcp_W = Eigen::Vector3d::Zero();
  /// unit palm normal (out of the inner palm face, paper IV.F); zero if unknown
  Eigen::Vector3d palm_n_W = Eigen::Vector3d::Zero();
  std::vector<FingerInput> fingers;
  std::vector<PadContact> contacts;
};

struct ControlOutput {
  std::vector<Eigen::Vector3d> v_rcp_W;  ///< per input finger [m/s]
  std::vector<FingerState> finger_states;
  std::vector<NormalEstimate> normals;
  Eigen::Vector3d v_tcp_W = Eigen::Vector3d::Zero();
  bool has_palm_target = false;
  Eigen::Vector3d palm_target_W = Eigen::Vector3d::UnitZ();  ///< unit palm normal target
  std::vector<ContactPoint> new_contacts;  ///< contacts added this step
  int deleted_attractive = 0;
};

/// The backend-free heart of one control step (paper IV.B-IV.F): source
/// bookkeeping, clustering, gradients for all RCPs, contact-state projection
/// with hull normals, TCP velocity and palm target. Owns the field state and
/// the raw contact cloud; parameters are fixed at construction.
class ControlCore {
 public:
  ControlCore(const ExplorationParams& params, const ObjectEstimate& estimate);
  void Update(const ControlInput& in, ControlOutput* out);
  /// Only the bookkeeping of Update (contacts into P_r and the cloud,
  /// deletion of P_a near the fingertips); no velocities. For other strategies.
  void UpdateSources(const ControlInput& in, ControlOutput* out);

  const SourceField& field() const { return field_; }
  const std::vector<ContactPoint>& cloud() const { return cloud_; }
  const ExplorationParams& params() const { return params_; }
  /// Gradient of the given groups at p with the configured method.
  Eigen::Vector3d Gradient(const Eigen::Vector3d& p_W, const std::vector<SourceGroup>& g) const;

 private:
  void AddContacts(const ControlInput& in, ControlOutput* out);
  void MaybeRefine(const ControlInput& in, int deleted_attractive);
  void FingerVelocities(const ControlInput& in, const std::vector<SourceGroup>& groups,
                        ControlOutput* out);
  NormalEstimate ContactNormal(int pad, int step, const Eigen::Vector3d& p_c,
                               const Eigen::Vector3d& hint);
  double SpeedLimit(double v_max) const;  ///< v_max, or infinity with velocity.clamp_speed off
  void TcpAndPalm(const ControlInput& in, const std::vector<SourceGroup>& groups,
                  ControlOutput* out) const;

  ExplorationParams params_;
  SourceField field_;
  std::vector<ContactPoint> cloud_;
  int last_deletion_step_ = -1;  ///< step an attractive source was last consumed
  struct CachedNormal {
    int pad = -1;
    int step = 0;
    Eigen::Vector3d p_c = Eigen::Vector3d::Zero();
    NormalEstimate est;
  };
  std::vector<CachedNormal> normal_cache_;  ///< one per finger pad seen
};

}  // namespace tactex::exploration
