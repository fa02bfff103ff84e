#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tactex/exploration/types.hpp"
#include "tactex/hal/object_spec.hpp"

namespace tactex::dds {

/// 16-byte UUID (RFC 4122 version 4) naming one goal.
using GoalId = std::array<std::uint8_t, 16>;
GoalId NewGoalId();
std::string ToString(const GoalId& id);          ///< canonical 8-4-4-4-12 hex
bool ParseGoalId(const std::string& s, GoalId* out);  ///< false if malformed

/// Goal lifecycle, after ROS 2 actions (plus REJECTED as a state).
enum class GoalState : std::uint8_t {
  kAccepted = 0, kExecuting, kCanceling, kSucceeded, kCanceled, kAborted, kRejected,
};
const char* GoalStateName(GoalState s);
bool IsTerminal(GoalState s);

/// Why a goal was rejected or aborted.
enum class ReasonCode : std::uint8_t {
  kNone = 0,
  kInvalidField,    ///< a field failed validation; the message names it
  kUnsupported,     ///< this backend cannot do it (e.g. mesh on the stub)
  kQueueFull,
  kDuplicateGoalId,
  kShutdown,        ///< the service stopped while the goal was alive
  kBackendFault,    ///< the backend failed or the simulation became unstable
  kBackendCrash,    ///< the goal's worker process died (signal or exit); partial outputs kept
  kBackendTimeout,  ///< a backend call exceeded the service's deadline (the watchdog)
  kServiceLost,     ///< client side: the service stopped announcing itself while the goal ran
  kUnknownGoal,     ///< a cancel named a goal id the service does not know (REJECTED)
  kServiceRestart,  ///< the service restarted while the goal was queued or running (never run again)
  kNotOwner,        ///< a cancel not proven to come from the goal's sender (REJECTED reply)
  kQuota,           ///< the client's quota of running or queued goals is used up
  kNoContact,       ///< no contact within termination.no_contact_steps: out of reach or misplaced (ABORTED)
};

/// What a GoalCommand asks (wire values).
enum class CommandKind : std::uint8_t { kCancel = 0, kCancelAll = 1, kFetch = 2, kStatus = 3 };
const char* ReasonCodeName(ReasonCode c);

/// What a client asks for. Exactly the fields a client may set.
struct GoalSpec {
  GoalId id{};  ///< all zero: the client assigns a fresh UUID
  /// Rough object estimate; without it the service derives one from `object`.
  std::optional<exploration::ObjectEstimate> estimate;
  /// Simulated scene object (simulation and stub backends build it).
  std::optional<hal::ObjectSpec> object;
  std::string scene_name;  ///< label carried into status/result
  /// Overrides of ExplorationParams by dotted name, e.g. {"field.d_min", 0.02}.
  std::vector<std::pair<std::string, double>> params;
  int max_steps = 0;  ///< 0: the service's default
};

struct GoalStatusInfo {
  GoalId id{};
  std::string client_id;  ///< the addressee: the owner, or the client a reply answers
  std::string owner;      ///< the client that sent the goal (empty: not known to the answering instance)
  std::string instance;   ///< the service instance that wrote it
  bool reply = false;     ///< an answer to a command (cancel, fetch, status query), not a state change
  std::uint32_t request_id = 0;  ///< in a reply: the command's request id
  GoalState state = GoalState::kAccepted;
  ReasonCode code = ReasonCode::kNone;
  std::string message;
  std::uint32_t revision = 0;
  int queue_position = -1;
  std::string backend;
};

/// Everything the service reports at the end of a goal.
struct GoalResult {
  GoalId id{};
  GoalState state = GoalState::kAborted;
  ReasonCode code = ReasonCode::kNone;
  std::string message;
  exploration::TerminationReason termination = exploration::TerminationReason::kNone;
  std::string backend, scene_name;
  int steps = 0;
  double sim_time_s = 0.0, wall_time_s = 0.0;
  int contacts = 0;
  int attractive_initial = 0, attractive_remaining = 0;
  int attractive_refined = 0;  ///< sources the refinement added to the grid's (remaining can exceed the grid)
  int reconfigurations_small = 0, reconfigurations_large = 0;
  std::uint32_t cloud_chunks = 0;
  bool has_quality = false;  ///< ground truth existed (simulation)
  double coverage_5mm = 0.0, mean_error_mm = 0.0, max_error_mm = 0.0, chamfer_mm = 0.0;
  double loop_step_mean_us = 0.0, loop_step_max_us = 0.0;  ///< control-loop wall time per step
  std::uint32_t dropped_samples = 0;
  std::vector<exploration::ContactPoint> cloud;
  std::vector<exploration::ProgressSample> history;  ///< one per step
  std::vector<exploration::ReconfigurationEvent> events;
  std::vector<Eigen::Vector3d> attractive_points;  ///< P_a left at the end
  /// the joint trajectory: per control period its time [s] and every joint's
  /// position [rad] (joint_positions[k * joint_names.size() + j])
  std::vector<std::string> joint_names;
  std::vector<double> joint_times_s;
  std::vector<float> joint_positions;
};

/// A service seen on the domain.
/// One instance of a service seen on the domain. Several instances may serve
/// one name (a pool); each goal is addressed to, and runs on, one of them.
struct ServiceDescription {
  std::string name;
  std::string instance;  ///< random per incarnation (8 hex digits)
  std::string backend, host;
  int pid = 0;
  int max_concurrent_goals = 0, max_queued_goals = 0, running = 0, queued = 0;
  bool serving = true;  ///< false: the instance is stopping (its last announcement)
};

}  // namespace tactex::dds
