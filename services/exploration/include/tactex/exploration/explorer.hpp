#pragma once

#include <atomic>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "tactex/hal/hardware_handle.hpp"
#include "tactex/exploration/control_core.hpp"
#include "tactex/exploration/deadlock_detector.hpp"
#include "tactex/exploration/naive_strategy.hpp"
#include "tactex/exploration/params.hpp"
#include "tactex/exploration/types.hpp"

namespace tactex::exploration {

struct StepOutcome {
  hal::Status status;             ///< not ok: the run ended with a fault
  bool finished = false;
  int step = 0;                   ///< exploration steps done
  ControlState state = ControlState::kExploring;
};

/// One exploration of one object (paper IV) over an active HardwareHandle.
/// Step-wise so a service can drive, pause and cancel it; talks only to the
/// HAL interfaces. Not thread-safe except RequestCancel().
class Explorer {
 public:
  /// Throws std::invalid_argument for invalid params or estimate, or a hand
  /// without five finger RCPs and a TCP.
  Explorer(hal::HardwareHandle& hw, ExplorationParams params, ObjectEstimate estimate);
  ~Explorer();
  Explorer(const Explorer&) = delete;
  Explorer& operator=(const Explorer&) = delete;

  /// Moves to the start configuration by IK + position control (IV.A). The
  /// handle must be active. Idempotent once it succeeded.
  hal::Status Initialise();
  /// One control period (read -> update -> write -> advance). Initialises
  /// first if needed. After the end it returns finished without acting.
  StepOutcome Step();
  /// Steps until finished; returns the final status.
  hal::Status Run();
  /// Thread-safe: the next Step() ends the run cleanly (kCanceled).
  void RequestCancel() { cancel_.store(true); }
  bool finished() const { return finished_; }
  ControlState state() const { return state_; }
  const ExplorationResult& result() const { return result_; }
  const ControlCore& core() const { return *core_; }
  /// The baseline's state; nullptr unless params.strategy is kNaive.
  const NaiveStrategy* naive() const { return naive_.get(); }
  const Eigen::VectorXd& start_configuration() const { return q_start_; }
  /// Observers are not owned and must outlive the Explorer.
  void AddObserver(ExplorationObserver* observer);

 private:
  struct Io;
  hal::Status ReadAndBuildInput(ControlInput* in, std::vector<Eigen::Vector3d>* rcp_p);
  hal::Status WriteExploration(const ControlOutput& out);
  hal::Status WriteLargeReconfiguration(const std::vector<Eigen::Vector3d>& rcp_p);
  hal::Status WriteJointTarget(const Eigen::VectorXd& q);
  void HandleTransition(DeadlockDetector::Transition t);
  void Publish(const ControlOutput& out, double nu_tcp, double nu_rcp);
  void Finish(TerminationReason reason, const std::string& message);
  TerminationReason CheckTermination() const;
  double Period();

  hal::HardwareHandle& hw_;
  const ExplorationParams params_;
  const ObjectEstimate estimate_;
  std::unique_ptr<ControlCore> core_;
  std::unique_ptr<NaiveStrategy> naive_;  ///< set for Strategy::kNaive
  DeadlockDetector detector_;
  StallCounter stall_;  ///< steps without progress (deadlock.stall_steps)
  std::unique_ptr<Io> io_;
  std::vector<ExplorationObserver*> observers_;
  std::atomic<bool> cancel_{false};
  bool initialised_ = false;
  bool finished_ = false;
  ControlState state_ = ControlState::kInitialising;
  int step_ = 0;
  double last_time_ = 0.0;
  Eigen::VectorXd q_start_;
  std::vector<Eigen::Vector3d> start_rcp_W_;  ///< fingertip RCPs at q_start_ (thumb..little)
  Eigen::VectorXd q_now_;
  ExplorationResult result_;
  std::vector<FingerState> finger_states_;
};

}  // namespace tactex::exploration
