#pragma once
// Private: what the goal server writes about its goals: statuses (in order per
// goal, never backwards, never after the end), replies to commands, the
// running goals' outboxes (EXECUTING once, cloud chunks, events) and results;
// and the wake-up of the thread that drains the outboxes.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "goal_dispatcher.hpp"
#include "service_endpoints.hpp"
#include "warm_heap_reserve.hpp"

namespace tactex::dds::detail {

/// Another face of the service that sees what the publisher writes (the ROS 2
/// face): called after each write, on the writing thread.
class GoalTap {
 public:
  virtual ~GoalTap() = default;
  virtual void OnStatus(const GoalStatusInfo& st) = 0;  ///< state changes, not replies
  virtual void OnContacts(const GoalId& id, const std::vector<exploration::ContactPoint>& points) = 0;
  virtual void OnEvent(const GoalId& id, const exploration::ReconfigurationEvent& e) = 0;
  virtual void OnResult(const GoalId& id, const GoalResult& r) = 0;
};

class GoalPublisher {
 public:
  /// failed_write: a writer refused a sample (what it was about)
  GoalPublisher(ServiceEndpoints& endpoints, std::string instance, std::string backend,
                std::size_t result_reserve_bytes, std::function<void(const std::string&)> failed_write);

  /// rec's status moves to `s` (a later or end state than its last; else nothing)
  void Status(const RecordPtr& rec, GoalState s, ReasonCode code, const std::string& text, int queue_pos = -1);
  /// rec's last status (as Status wrote it)
  GoalStatusInfo LastStatus(const RecordPtr& rec);
  /// the answer to a command, addressed to its sender: `st` as this instance
  /// knows the goal (reply set, addressee replaced)
  void Reply(GoalStatusInfo st, const std::string& to, std::uint32_t request_id);
  /// rec's result, addressed to its client; returns the sample's CDR
  std::string Result(const RecordPtr& rec, const GoalResult& r);
  /// a stored result sample, addressed to `to`, with the stored end's state
  void StoredResult(const std::string& result_cdr, const GoalStatusInfo& end, const std::string& to);

  /// what rec's runner left in its outbox since the last call
  struct Drained {
    std::vector<exploration::ContactPoint> cloud;
    std::deque<exploration::ReconfigurationEvent> events;
    bool done = false;
    GoalResult result;  ///< when done
  };
  /// publisher thread: takes rec's outbox and writes EXECUTING (once), the
  /// new contacts as cloud chunks and the events; the result is the caller's
  Drained Drain(const RecordPtr& rec);

  /// any thread (the control loops): never blocks beyond a short mutex hand-off
  void Notify();
  /// publisher thread: until Notify or kPeriod. Contacts wait at most this
  /// long to go out in chunks; events, the start and the end notify.
  void Wait();
  /// publisher thread, after results went out: heap ready for the next one
  void RefillReserve();
  static constexpr std::chrono::milliseconds kPeriod{10};
  /// before the service's threads start; nullptr: none
  void SetTap(GoalTap* tap) { tap_ = tap; }

 private:
  GoalTap* tap_ = nullptr;
  ServiceEndpoints& ep_;
  const std::string instance_, backend_;
  std::function<void(const std::string&)> failed_write_;
  std::mutex status_mutex_;  // status writes are ordered per goal
  msg::Result result_sample_;  // reused: the full cloud is large
  std::mutex result_sample_mutex_;
  // resident heap for the next result's payload, refilled by the publisher
  // thread (where write() allocates it) after each result
  WarmHeapReserve result_reserve_;
  std::atomic<std::size_t> last_result_bytes_{0};
  // the control loop sets flag_ and pays for a notify only while the
  // publisher sleeps; progress does not come through here (the loop writes it)
  std::mutex wake_mutex_;
  std::condition_variable wake_cv_;
  std::atomic<bool> flag_{false};
  std::atomic<bool> sleeping_{false};
};

}  // namespace tactex::dds::detail
