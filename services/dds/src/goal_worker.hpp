#pragma once
// Private: runs one goal in its own backend instance on its own thread. The
// control loop only pushes into the outbox (short lock, bounded), never into
// DDS: the publisher thread drains it.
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
};

class GoalWorker {
 public:
  GoalWorker(ValidGoal goal, WorkerEnv env, std::shared_ptr<GoalOutbox> box, std::function<void()> notify);
  /// The thread body: never throws; always ends with box->done.
  void Run();
  /// Thread-safe: end CANCELED (client) / ABORTED with a reason (service).
  void Cancel() { cancel_.store(true); }
  void Abort(ReasonCode code, const std::string& why);

 private:
  class Observer;
  void Finish(GoalResult r);
  GoalResult Execute();

  ValidGoal goal_;
  WorkerEnv env_;
  std::shared_ptr<GoalOutbox> box_;
  std::function<void()> notify_;
  std::atomic<bool> cancel_{false};
  std::atomic<bool> abort_{false};
  std::mutex abort_mutex_;
  ReasonCode abort_code_ = ReasonCode::kNone;
  std::string abort_reason_;
};

}  // namespace tactex::dds::detail
