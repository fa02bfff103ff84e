#pragma once
// Private: one running goal in its own tactex-goal-worker process
// (ServiceConfig::goal_isolation "process"). The service thread that runs
// GoalProcess::Run starts the worker, hands it the goal, relays its frames
// into the goal's outbox, enforces the watchdog's deadlines, and turns a
// worker that dies or stops answering into an ABORTED result carrying the
// partial cloud, rows and events received so far.
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "goal_worker.hpp"
#include "tactex_msgs.h"

namespace tactex::dds::detail {

struct ProcessEnv {
  std::string worker_executable;
  std::string config_yaml;  ///< the service's config (ToYaml): the worker validates with it
  std::string backend;
  double step_timeout_s = 5.0;    ///< between two backend Advance calls
  double start_timeout_s = 60.0;  ///< worker start to first Advance; loop end to result
  /// as WorkerEnv::write_progress (on the supervising thread)
  std::function<bool(const exploration::ProgressSample&, std::uint64_t)> write_progress;
  std::uint64_t progress_min_interval_ns = 0;
  /// as WorkerEnv::write_joints (on the supervising thread)
  std::function<void(const hal::JointState&)> write_joints;
};

class GoalProcess final : public GoalRunner {
 public:
  GoalProcess(msg::GoalRequest request, std::string scene_name, ProcessEnv env, std::shared_ptr<GoalOutbox> box,
              std::function<void()> notify);
  void Run() override;
  void Cancel() override { cancel_.store(true); }
  void Abort(ReasonCode code, const std::string& why) override { abort_.Set(code, why); }

 private:
  struct Session;
  GoalResult Supervise();

  msg::GoalRequest request_;
  GoalId id_{};
  std::string scene_name_;
  ProcessEnv env_;
  std::shared_ptr<GoalOutbox> box_;
  std::function<void()> notify_;
  std::atomic<bool> cancel_{false};
  AbortRequest abort_;
};

}  // namespace tactex::dds::detail
