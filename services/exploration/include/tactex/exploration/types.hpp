#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include "tactex/hal/interfaces.hpp"

namespace tactex::exploration {

/// Rough initial estimate of the object (paper IV: from vision, or in
/// simulation from the scene): centre, orientation, full extents.
struct ObjectEstimate {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();            ///< [m]
  Eigen::Quaterniond orientation_W = Eigen::Quaterniond::Identity();
  Eigen::Vector3d extents = Eigen::Vector3d::Constant(0.1);      ///< full box sizes [m]
  void Validate() const;  ///< throws std::invalid_argument naming the field
};

/// Per-finger exploration state (paper IV.D).
enum class FingerState : std::uint8_t { kNonContact = 0, kContact = 1 };

/// Controller-wide state (paper IV.E).
enum class ControlState : std::uint8_t {
  kInitialising = 0,   ///< moving to the start configuration (IV.A)
  kExploring = 1,
  kReconfiguring = 2,  ///< small reconfiguration
  kLargeReconfiguring = 3,  ///< back to the initial configuration
  kFinished = 4,
};
const char* ControlStateName(ControlState s);

struct ContactPoint {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  int pad = -1;        ///< HandDescription pad index
  int step = 0;
  bool has_normal = false;
  Eigen::Vector3d n_W = Eigen::Vector3d::Zero();  ///< estimated outward normal
};

struct ProgressSample {
  int step = 0;
  double time_s = 0.0;
  int contacts = 0;              ///< raw contacts so far
  int attractive_remaining = 0;  ///< |P_a|
  int attractive_initial = 0;
  int repulsive_clusters = 0;
  double nu_tcp = 0.0;           ///< low-pass filtered TCP speed [m/s]
  double nu_rcp = 0.0;           ///< low-pass filtered mean RCP speed [m/s]
  ControlState state = ControlState::kExploring;
  std::vector<FingerState> fingers;  ///< thumb, index, middle, ring, little
};

struct ReconfigurationEvent {
  enum class Kind : std::uint8_t { kSmallStart = 0, kSmallEnd, kLargeStart, kLargeEnd };
  Kind kind = Kind::kSmallStart;
  int step = 0;
  double time_s = 0.0;
  double nu_tcp = 0.0;
  double nu_rcp = 0.0;
};
const char* EventKindName(ReconfigurationEvent::Kind k);

enum class TerminationReason : std::uint8_t {
  kNone = 0, kStepBudget, kContactTarget, kCoverageTarget, kAttractiveExhausted, kCanceled, kFault, kNoContact,
};
const char* TerminationReasonName(TerminationReason r);

struct ExplorationResult {
  TerminationReason reason = TerminationReason::kNone;
  std::string message;  ///< fault detail
  int steps = 0;
  double sim_time_s = 0.0;
  std::vector<ContactPoint> cloud;              ///< every raw contact
  std::vector<Eigen::Vector3d> attractive_remaining;
  int attractive_initial = 0;
  int attractive_refined = 0;  ///< sources the refinement added to the grid's
  int reconfigurations_small = 0;
  int reconfigurations_large = 0;
};

/// Callbacks from the exploration loop. They run on the loop's thread and
/// must not block (queue and return).
class ExplorationObserver {
 public:
  virtual ~ExplorationObserver() = default;
  virtual void OnProgress(const ProgressSample&) {}
  /// every control period: the joints as read at its start
  virtual void OnJointState(const hal::JointState&) {}
  virtual void OnContacts(const std::vector<ContactPoint>&) {}
  virtual void OnReconfiguration(const ReconfigurationEvent&) {}
  virtual void OnFinished(const ExplorationResult&) {}
};

}  // namespace tactex::exploration
