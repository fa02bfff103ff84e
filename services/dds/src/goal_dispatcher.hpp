#pragma once
// Private: the service's book of goals, plain C++ (no DDS): admission against
// the slots, the queue and the per-client quotas; the queue's order; which
// goals a cancel reaches; cancels that came before their goal; retention of
// ended goals. Thread-safe: the dispatcher thread admits, starts and cancels,
// the publisher thread frees slots and ends goals.
#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "ownership.hpp"
#include "service_state.hpp"
#include "tactex/dds/service_config.hpp"

namespace tactex::dds::detail {

using RecordPtr = std::shared_ptr<GoalRecord>;

struct DispatchLimits {
  int max_concurrent_goals = 2;          ///< slots, >= 1
  int max_queued_goals = 8;              ///< queue places beyond the slots, >= 0
  int max_running_goals_per_client = 0;  ///< 0: no per-client limit
  int max_queued_goals_per_client = 0;   ///< 0: no per-client limit
  int max_retained_goals = 256;          ///< ended goals kept, >= 1
  double result_retention_s = 3600.0;    ///< how long an ended goal is kept [s]
  /// how long a cancel of a goal not (yet) known waits for it [s]
  double early_cancel_s = 30.0;
  static DispatchLimits From(const ServiceConfig& c);
};

class GoalDispatcher {
 public:
  using Clock = std::chrono::steady_clock;
  explicit GoalDispatcher(DispatchLimits limits) : limits_(limits) {}

  /// a goal id as this incarnation knows it, for a goal from `client`
  enum class Seen { kNew, kRedelivery, kOtherClient };
  Seen Lookup(const GoalId& id, const std::string& client) const;
  RecordPtr Find(const GoalId& id) const;

  struct Admission {
    enum class Kind {
      kStart,          ///< a slot is free: the caller starts it (Started)
      kQueue,          ///< it waits at queue_position (0 first)
      kCanceledEarly,  ///< its owner's cancel came before it: end it unrun
      kQuota,          ///< its client's queue quota is used up: rejected, not recorded
      kQueueFull,      ///< every slot and queue place taken: rejected, not recorded
    };
    Kind kind = Kind::kStart;
    int queue_position = -1;
    std::string why;  ///< kQuota, kQueueFull: the message for the client
  };
  /// A valid goal (rec has id, client_id, owner_digest): recorded unless
  /// rejected. A slot freed by a goal that just ended counts as room.
  Admission Admit(const RecordPtr& rec, Clock::time_point now);
  /// an ended goal that never ran here (rejected, answered from the store):
  /// kept for retention; `known` also makes its id known to Lookup/Find
  void AddEnded(const RecordPtr& rec, bool known, Clock::time_point now);
  /// the queued goal to start next, if a slot is free (the first whose
  /// client is under its running quota), taken off the queue; else nullptr
  RecordPtr NextToStart();
  /// rec's runner exists (rec->box set): it holds a slot and is published
  void Started(const RecordPtr& rec);
  /// rec's runner finished: its slot is free (before its end is published)
  void FreeSlot();
  /// rec's end went out (or it ended unrun): retained from `now`
  void MarkEnded(const RecordPtr& rec, Clock::time_point now);
  /// takes rec off the queue; false if it was not queued
  bool Unqueue(const RecordPtr& rec);
  /// every queued goal, the queue emptied (shutdown)
  std::vector<RecordPtr> TakeQueue();

  /// the started goals whose results are not yet published (publisher)
  std::vector<RecordPtr> Active() const;
  /// drops the goals whose results went out from Active(); true if none is left
  bool DropPublished();
  /// goals with a runner thread that may be joined now (result published),
  /// or every unjoined one with `all`
  std::vector<RecordPtr> Joinable(bool all) const;
  /// the known goals that have not ended and satisfy `pred` (under the lock)
  std::vector<RecordPtr> Unended(const std::function<bool(const GoalRecord&)>& pred) const;

  /// a cancel by `client` (with its secret) of a goal id not known: a goal
  /// arriving with that id within early_cancel_s ends CANCELED on arrival
  void RememberEarlyCancel(const GoalId& id, const std::string& client, const Secret& secret, Clock::time_point now);
  /// forgets ended goals past retention (not those whose runner is unjoined)
  /// and early cancels past their time
  void Sweep(Clock::time_point now);

  struct Load {
    int running = 0, queued = 0;
  };
  Load load() const;
  std::size_t known() const;  ///< goal ids this incarnation knows

 private:
  int RunningOf(const std::string& client) const;
  int QueuedOf(const std::string& client) const;
  bool Startable(const GoalRecord& rec) const;
  std::deque<RecordPtr>::iterator NextStartable();

  const DispatchLimits limits_;
  mutable std::mutex mutex_;
  std::map<GoalId, RecordPtr> records_;
  std::deque<RecordPtr> queue_;
  std::deque<RecordPtr> ended_;
  std::vector<RecordPtr> active_;  // started, result not yet published
  int running_ = 0;
  struct EarlyCancel {
    std::string client;
    Secret secret{};
    Clock::time_point at;
  };
  std::map<GoalId, EarlyCancel> early_cancels_;
};

}  // namespace tactex::dds::detail
