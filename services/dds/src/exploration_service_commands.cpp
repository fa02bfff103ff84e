// The goal server's commands about goals it knows: cancel, cancel-all,
// fetch and status queries with their replies, cancels that arrive before
// their goal, and the goals of clients that left the domain.
#include "exploration_service_impl.hpp"

namespace tactex::dds {

void ExplorationService::Impl::TakeCommands() {
  msg::GoalCommand m;
  fdds::SampleInfo info;
  while (true) {
    const auto rc = command_r_->take_next_sample(&m, &info);
    if (rc == detail::ReturnCode_t::RETCODE_NO_DATA) break;
    if (rc != detail::ReturnCode_t::RETCODE_OK || !info.valid_data) continue;
    const std::string inst = m.instance().to_string();
    if (m.service().to_string() != config_.service_name || !detail::ValidCommand(m) ||
        (!inst.empty() && inst != instance_)) {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++stats_.ignored_samples;
      continue;
    }
    HandleCommand(m, detail::WriterParticipant(info));
  }
  const auto now = Clock::now();
  for (auto it = early_cancels_.begin(); it != early_cancels_.end();)
    it = now - it->second.at > std::chrono::seconds(30) ? early_cancels_.erase(it) : std::next(it);
}

void ExplorationService::Impl::HandleCommand(const msg::GoalCommand& m, const detail::ParticipantId& writer) {
  const auto kind = static_cast<CommandKind>(m.kind());
  const std::string from = m.client_id().to_string();
  detail::Secret secret{};
  std::copy(m.secret().begin(), m.secret().end(), secret.begin());
  if (kind == CommandKind::kCancelAll) {  // the caller's own goals: those whose tokens its secret makes
    std::vector<RecordPtr> targets;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& [id, rec] : records_)
        if (rec->client_id == from && !rec->ended &&
            detail::TokenDigest(detail::CancelToken(secret, id)) == rec->owner_digest)
          targets.push_back(rec);
    }
    for (auto& rec : targets) CancelRecord(rec, false);
    return;
  }
  const GoalId& id = m.goal_id();
  RecordPtr rec;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = records_.find(id);
    if (it != records_.end()) rec = it->second;
  }
  std::optional<detail::GoalStore::Row> row;
  if (!rec || (rec->ended && kind == CommandKind::kFetch)) row = FindStored(id);
  if (!rec && !row) {
    if (kind == CommandKind::kCancel) early_cancels_[id] = {from, secret, Clock::now()};
    if (m.instance().to_string() != instance_) return;  // broadcast: answered by the instance that knows it
    GoalStatusInfo st;
    st.id = id;
    st.state = GoalState::kRejected;
    st.code = ReasonCode::kUnknownGoal;
    st.message = "goal_id " + ToString(id) + " is not a goal of instance " + instance_ + " of service '" +
                 config_.service_name + "'";
    PublishReply(st, from, m.request_id());
    Log("command " + std::to_string(m.kind()) + " on unknown goal " + ToString(id) + " REJECTED (unknown_goal)");
    return;
  }
  if (kind == CommandKind::kCancel && rec && !rec->ended) {
    if (detail::TokenDigest(secret) != rec->owner_digest) {
      GoalStatusInfo st;
      st.id = id;
      st.owner = rec->client_id;
      st.state = GoalState::kRejected;
      st.code = ReasonCode::kNotOwner;
      st.message = "cancel: only the client that sent goal " + ToString(id) + " can cancel it (its cancel token)";
      PublishReply(st, from, m.request_id());
      Log("cancel of goal " + ToString(id) + " by " + from + " REJECTED (not_owner)");
      return;
    }
    CancelRecord(rec, false);
  }
  if (kind == CommandKind::kFetch && row) {
    // with security, a result goes to its owner's certificate only (states stay open to status queries)
    if (part_->secure() && part_->CommonNameOf(writer) != row->status.client_id) {
      GoalStatusInfo st;
      st.id = id;
      st.owner = row->status.client_id;
      st.state = GoalState::kRejected;
      st.code = ReasonCode::kNotOwner;
      st.message = "fetch: with DDS Security on, only the client that sent goal " + ToString(id) + " can fetch it";
      PublishReply(st, from, m.request_id());
      return;
    }
    ServeStored(*row, from, true, m.request_id());
    return;
  }
  GoalStatusInfo st;
  if (rec) {
    std::lock_guard<std::mutex> lock(status_mutex_);
    st = rec->status;
  } else {
    st = row->status;
  }
  st.id = id;
  PublishReply(st, from, m.request_id());
}

// a client's participant left the domain: its unfinished goals end (policy cancel)
void ExplorationService::Impl::CancelGoalsOfLostClients() {
  std::vector<detail::ParticipantId> lost;
  {
    std::lock_guard<std::mutex> lock(lost_mutex_);
    lost.swap(lost_participants_);
  }
  if (lost.empty() || config_.client_lost_policy == "keep") return;
  std::vector<RecordPtr> targets;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [id, rec] : records_)
      if (!rec->ended && std::find(lost.begin(), lost.end(), rec->client_participant) != lost.end())
        targets.push_back(rec);
  }
  for (auto& rec : targets) {
    Log("goal " + ToString(rec->id) + ": client " + rec->client_id + " left the domain; canceling (client_lost_policy)");
    CancelRecord(rec, false);
  }
}

void ExplorationService::Impl::CancelRecord(const RecordPtr& rec, bool) {
  std::unique_lock<std::mutex> lock(mutex_);
  auto q = std::find(queue_.begin(), queue_.end(), rec);
  if (q != queue_.end()) {
    queue_.erase(q);
    EndWithoutRun(rec, GoalState::kCanceled, ReasonCode::kNone, "canceled by the client before it started");
    Log("goal " + ToString(rec->id) + " CANCELED while queued");
    return;
  }
  if (!rec->worker || rec->ended) return;
  lock.unlock();
  PublishStatus(rec, GoalState::kCanceling, ReasonCode::kNone, "cancel requested");
  rec->worker->Cancel();
  Log("goal " + ToString(rec->id) + " CANCELING");
}

}  // namespace tactex::dds
