#pragma once
// Private: the goal server (ExplorationService::Impl): its DDS endpoints
// (ServiceEndpoints), its book of goals (GoalDispatcher: admission, queue,
// cancel reach, retention, plain C++) and what it writes (GoalPublisher), run
// by a dispatcher thread (takes and validates requests, starts goal runners;
// exploration_service.cpp; commands, cancels and lost clients:
// exploration_service_commands.cpp), a publisher thread (drains the goal
// outboxes, ends goals, the state store; exploration_service_publish.cpp) and
// one runner thread per running goal.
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
#include "service_endpoints.hpp"
#include "goal_dispatcher.hpp"
#include "goal_publisher.hpp"
#include "goal_process.hpp"
#include "goal_store.hpp"
#include "ownership.hpp"
#include "ros2_face.hpp"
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
  Impl(ServiceConfig config, LeveledLogFn log);
  ~Impl() { Stop(); }
  void Start();
  void Stop();

  ServiceConfig config_;
  LeveledLogFn log_;
  std::atomic<bool> running_{false};
  mutable std::mutex stats_mutex_;
  ServiceStats stats_;

 private:
  void Log(const std::string& s, LogLevel level = LogLevel::kInfo) const {
    if (log_) log_(level, "[" + config_.service_name + "] " + s);
  }
  void Warn(const std::string& s) const { Log(s, LogLevel::kWarn); }
  void Error(const std::string& s) const { Log(s, LogLevel::kError); }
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
  ServiceDescription Describe();  // this instance now
  // publisher thread
  void PublishLoop();
  /// rec's outbox out; true when its result went out and the goal ended
  bool Drain(const RecordPtr& rec);
  void PublishReject(const GoalId& id, const std::string& client, ReasonCode code, const std::string& msg);
  void EndWithoutRun(const RecordPtr& rec, GoalState s, ReasonCode code, const std::string& msg);
  void NotifyDispatcher();
  void CountFailedWrite(const std::string& what);

  std::shared_ptr<const hal::HandDescription> hand_;
  hal::PluginLoader loader_;
  detail::GoalLimits limits_;
  std::unique_ptr<detail::ServiceEndpoints> endpoints_;
  std::unique_ptr<detail::GoalPublisher> publisher_;  // over endpoints_
  std::unique_ptr<detail::Ros2Face> ros2_;  // over endpoints_' participant; null when off
  void TakeRos2();
  void LogDroppedSamples();  // dispatcher thread
  std::uint64_t logged_xcdr2_ = 0, logged_malformed_ = 0;

  detail::GoalDispatcher goals_;
  std::mutex dispatch_mutex_;  // dispatch_pending_
  std::condition_variable dispatch_cv_;
  bool dispatch_pending_ = false;
  std::atomic<bool> stop_dispatch_{false};
  std::thread dispatcher_;
  std::mutex lost_mutex_;  // participants that left, for the dispatcher
  std::vector<detail::ParticipantId> lost_participants_;

  std::atomic<bool> stop_publish_{false};
  std::thread publish_thread_;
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
