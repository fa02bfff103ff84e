#pragma once
// Private: the goal server's endpoints and threads (ExplorationService::Impl)
// around its book of goals (GoalDispatcher: admission, queue, cancel reach,
// retention, plain C++): dispatcher thread (takes and validates requests,
// starts goal runners; exploration_service.cpp; commands, cancels and lost
// clients: exploration_service_commands.cpp), publisher thread (drains the
// goal outboxes into the writers, ends goals, the state store;
// exploration_service_publish.cpp), one runner thread per running goal.
#include "tactex/dds/exploration_service.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <map>
#include <thread>

#include "dds_participant.hpp"
#include "goal_dispatcher.hpp"
#include "goal_process.hpp"
#include "goal_store.hpp"
#include "ownership.hpp"
#include "goal_validation.hpp"
#include "idl_conversion.hpp"
#include "service_state.hpp"
#include "tactex/hal/hardware_handle.hpp"
#include "warm_heap_reserve.hpp"
#include "worker_pipe.hpp"

namespace tactex::dds {

using detail::GoalRecord;
using detail::RecordPtr;
using Clock = std::chrono::steady_clock;
namespace fdds = eprosima::fastdds::dds;

class ExplorationService::Impl {
 public:
  Impl(ServiceConfig config, LogFn log);
  ~Impl() { Stop(); }
  void Start();
  void Stop();

  ServiceConfig config_;
  LogFn log_;
  std::atomic<bool> running_{false};
  mutable std::mutex stats_mutex_;
  ServiceStats stats_;

 private:
  void Log(const std::string& s) const {
    if (log_) log_("[" + config_.service_name + "] " + s);
  }
  void ProbeBackend();
  void CreateEndpoints();
  // dispatcher
  void DispatchLoop();
  void TakeGoals();
  void TakeCommands();
  void HandleCommand(const msg::GoalCommand& m, const detail::ParticipantId& from);
  void HandleGoal(const msg::GoalRequest& m, const detail::ParticipantId& from);
  void CancelGoalsOfLostClients();
  void CancelRecord(const RecordPtr& rec, bool during_shutdown);
  void StartWorker(const RecordPtr& rec);
  void ReapAndStart();
  void SweepRetention();
  void Announce();
  // publisher
  void PublishLoop();
  bool Drain(const RecordPtr& rec);
  void PublishStatus(const RecordPtr& rec, GoalState s, ReasonCode code, const std::string& msg, int queue_pos = -1);
  void PublishReject(const GoalId& id, const std::string& client, ReasonCode code, const std::string& msg);
  /// the answer to a command, addressed to its sender: `st` as this instance
  /// knows the goal (reply set, addressee replaced)
  void PublishReply(GoalStatusInfo st, const std::string& to, std::uint32_t request_id);
  void EndWithoutRun(const RecordPtr& rec, GoalState s, ReasonCode code, const std::string& msg);
  /// the result sample's CDR when a state store keeps it, else empty
  std::string WriteResult(const RecordPtr& rec, const GoalResult& r);
  void NotifyPublisher();
  void WaitForPublishWork();
  void NotifyDispatcher();
  void CountFailedWrite(const std::string& what);

  std::shared_ptr<const hal::HandDescription> hand_;
  hal::PluginLoader loader_;
  detail::GoalLimits limits_;
  std::unique_ptr<detail::Participant> part_;
  fdds::DataWriter *status_w_ = nullptr, *progress_w_ = nullptr, *cloud_w_ = nullptr, *event_w_ = nullptr,
                   *result_w_ = nullptr, *service_w_ = nullptr;
  fdds::DataReader *goal_r_ = nullptr, *command_r_ = nullptr;
  std::unique_ptr<detail::NotifyListener> listener_;

  detail::GoalDispatcher goals_;
  std::mutex dispatch_mutex_;  // dispatch_pending_
  std::condition_variable dispatch_cv_;
  bool dispatch_pending_ = false;
  std::atomic<bool> stop_dispatch_{false};
  std::thread dispatcher_;
  std::mutex lost_mutex_;  // participants that left, for the dispatcher
  std::vector<detail::ParticipantId> lost_participants_;

  // Publisher wake-up. The control loop sets publish_flag_ and pays for a
  // condition-variable notify only while the publisher sleeps. Progress does
  // not go through here (the loop writes it); contacts are batched into
  // chunks for up to kPublishPeriod; events, the start and the end notify.
  static constexpr std::chrono::milliseconds kPublishPeriod{10};
  std::mutex publish_mutex_;
  std::condition_variable publish_cv_;
  std::atomic<bool> publish_flag_{false};
  std::atomic<bool> publisher_sleeping_{false};
  std::atomic<bool> stop_publish_{false};
  std::thread publisher_;

  std::mutex status_mutex_;  // status writes are ordered per goal
  msg::Result result_sample_;  // reused: the full cloud is large
  std::mutex result_sample_mutex_;
  // resident heap for the next result's payload, refilled by the publisher
  // thread (where write() allocates it) after each result
  detail::WarmHeapReserve result_reserve_;
  std::atomic<std::size_t> last_result_bytes_{0};
  std::string host_;
  std::unique_ptr<detail::GoalStore> store_;  // state_dir; guarded by store_mutex_
  std::mutex store_mutex_;
  void StoreEnded(const RecordPtr& rec, const GoalResult& r, const std::string& result_cdr);
  /// a running goal's contacts so far, as its stored partial result (what
  /// a restart after kill -9 answers), at most every kCheckpointPeriod
  void Checkpoint(const RecordPtr& rec, bool force);
  static constexpr std::chrono::seconds kCheckpointPeriod{2};
  bool AnswerFromStore(const msg::GoalRequest& m);
  /// the stored goal's result (when kept) and final status, addressed to
  /// `to`; as a reply to a command when `reply`
  void ServeStored(const detail::GoalStore::Row& row, const std::string& to, bool reply,
                   std::uint32_t request_id = 0);
  std::optional<detail::GoalStore::Row> FindStored(const GoalId& id);
  Clock::time_point last_prune_{};  // dispatcher thread
  std::string instance_;  // random per incarnation: what goals address
  std::string worker_executable_;  // process isolation: the program and
  std::string worker_config_yaml_;  // the config each worker validates with
};

}  // namespace tactex::dds
