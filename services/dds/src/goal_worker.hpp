#pragma once
// Private: runs one goal in its own backend instance. GoalWorker is the
// control loop itself (on a service thread in "thread" isolation, on the main
// thread of tactex-goal-worker in "process" isolation); GoalProcess
// (goal_process.hpp) supervises a worker process. Both only push into the
// outbox (short lock, bounded), never into DDS: the publisher thread drains it.
#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "goal_validation.hpp"
#include "tactex/dds/protocol.hpp"
#include "tactex/hal/hand_description.hpp"
#include "tactex/hal/plugin_loader.hpp"

namespace tactex::dds::detail {

/// Hand-over from one goal's control loop to the publisher (progress is not
/// here: the loop writes it itself, see WorkerEnv::write_progress).
struct GoalOutbox {
  static constexpr std::size_t kMaxPendingPoints = 2000000;
  static constexpr std::size_t kMaxPendingEvents = 10000;
  std::mutex mutex;
  bool executing = false;          ///< the loop started (EXECUTING to publish)
  std::vector<exploration::ContactPoint> cloud;  ///< not yet chunked
  std::deque<exploration::ReconfigurationEvent> events;
  bool done = false;               ///< result below is final
  GoalResult result;
  std::uint32_t dropped = 0;       ///< overflow of the bounds above
};

struct WorkerEnv {
  std::shared_ptr<const hal::HandDescription> hand;
  const hal::PluginLoader* loader = nullptr;
  std::string backend;
  std::string backend_options_yaml;
  double control_period_s = 0.04;
  bool evaluate_quality = true;
  /// Writes one progress sample (stamp: CLOCK_MONOTONIC ns) on the control
  /// loop's thread; false when it was dropped. Must never wait for a reader:
  /// a BEST_EFFORT KEEP_LAST(1) writer with a short max_blocking_time.
  std::function<bool(const exploration::ProgressSample&, std::uint64_t)> write_progress;
  /// at most one progress write per this interval [ns]; the first and the
  /// last step are always written (ServiceConfig::progress_min_interval_ms)
  std::uint64_t progress_min_interval_ns = 0;
  /// After every backend Advance (the count since activation), on the loop's
  /// thread: the worker process's heartbeat. Empty: none.
  std::function<void(long)> on_advance;
  /// When the control loop has ended, before the quality evaluation.
  std::function<void()> on_loop_end;
  /// Every control period's joint state, on the loop's thread (the ROS 2
  /// face's /joint_states). Empty: none. Must not wait for a reader.
  std::function<void(const hal::JointState&)> write_joints;
};

/// Decides which progress samples go on the wire: the first, then at most
/// one per interval, and the last one held back (Flush).
class ProgressThrottle {
 public:
  explicit ProgressThrottle(std::uint64_t min_interval_ns) : interval_(min_interval_ns) {}
  /// True when the sample stamped now_ns is to be written now.
  bool Admit(std::uint64_t now_ns) {
    if (written_ && now_ns - last_ns_ < interval_) {
      unsent_ = true;
      return false;
    }
    written_ = true;
    unsent_ = false;
    last_ns_ = now_ns;
    return true;
  }
  /// True when the last sample offered was held back (write it at the end).
  bool TakeUnsent() {
    const bool u = unsent_;
    unsent_ = false;
    return u;
  }

 private:
  std::uint64_t interval_;
  bool written_ = false, unsent_ = false;
  std::uint64_t last_ns_ = 0;
};

/// CLOCK_MONOTONIC [ns] (the progress stamps).
std::uint64_t MonotonicNs();

/// "End ABORTED with this reason", set by the service's threads and read by
/// the goal's own. Thread-safe.
class AbortRequest {
 public:
  void Set(ReasonCode code, const std::string& why) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      code_ = code;
      why_ = why;
    }
    set_.store(true);
  }
  bool is_set() const { return set_.load(); }
  ReasonCode code() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return code_;
  }
  std::string why() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return why_;
  }

 private:
  std::atomic<bool> set_{false};
  mutable std::mutex mutex_;
  ReasonCode code_ = ReasonCode::kNone;
  std::string why_;
};

/// One running goal, whatever runs it. Run() is the body of the goal's
/// service thread; Cancel and Abort are called from other threads.
class GoalRunner {
 public:
  virtual ~GoalRunner() = default;
  /// Never throws; always ends with the outbox's done set.
  virtual void Run() = 0;
  /// Thread-safe: end CANCELED (client).
  virtual void Cancel() = 0;
  /// Thread-safe: end ABORTED with this reason (the service).
  virtual void Abort(ReasonCode code, const std::string& why) = 0;
};

class GoalWorker final : public GoalRunner {
 public:
  GoalWorker(ValidGoal goal, WorkerEnv env, std::shared_ptr<GoalOutbox> box, std::function<void()> notify);
  void Run() override;
  void Cancel() override { cancel_.store(true); }
  void Abort(ReasonCode code, const std::string& why) override { abort_.Set(code, why); }
  const std::string& client_id() const { return goal_.client_id; }

 private:
  class Observer;
  void Finish(GoalResult r);
  GoalResult Execute();

  ValidGoal goal_;
  WorkerEnv env_;
  std::shared_ptr<GoalOutbox> box_;
  std::function<void()> notify_;
  std::atomic<bool> cancel_{false};
  AbortRequest abort_;
};

}  // namespace tactex::dds::detail
