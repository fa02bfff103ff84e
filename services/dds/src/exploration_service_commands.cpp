// The goal server's commands about goals it knows: cancel, cancel-all,
// fetch and status queries with their replies, cancels that arrive before
// their goal, and the goals of clients that left the domain.
#include "exploration_service_impl.hpp"

namespace tactex::dds {

void ExplorationService::Impl::TakeCommands() {
  msg::GoalCommand m;
  fdds::SampleInfo info;
  while (true) {
    const auto rc = endpoints_->command->take_next_sample(&m, &info);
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
}

void ExplorationService::Impl::HandleCommand(const msg::GoalCommand& m, const detail::ParticipantId& writer) {
  const auto kind = static_cast<CommandKind>(m.kind());
  const std::string from = m.client_id().to_string();
  detail::Secret secret{};
  std::copy(m.secret().begin(), m.secret().end(), secret.begin());
  if (kind == CommandKind::kCancelAll) {  // the caller's own goals: those whose tokens its secret makes
    const auto own = [&](const GoalRecord& r) {
      return r.client_id == from && detail::TokenDigest(detail::CancelToken(secret, r.id)) == r.owner_digest;
    };
    for (auto& rec : goals_.Unended(own)) CancelRecord(rec, false);
    return;
  }
  const GoalId& id = m.goal_id();
  const RecordPtr rec = goals_.Find(id);
  std::optional<detail::GoalStore::Row> row;
  if (!rec || (rec->ended && kind == CommandKind::kFetch)) row = FindStored(id);
  if (!rec && !row) {
    if (kind == CommandKind::kCancel) goals_.RememberEarlyCancel(id, from, secret, Clock::now());
    if (m.instance().to_string() != instance_) return;  // broadcast: answered by the instance that knows it
    GoalStatusInfo st;
    st.id = id;
    st.state = GoalState::kRejected;
    st.code = ReasonCode::kUnknownGoal;
    st.message = "goal_id " + ToString(id) + " is not a goal of instance " + instance_ + " of service '" +
                 config_.service_name + "'";
    publisher_->Reply(st, from, m.request_id());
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
      publisher_->Reply(st, from, m.request_id());
      Warn("cancel of goal " + ToString(id) + " by " + from + " REJECTED (not_owner)");
      return;
    }
    CancelRecord(rec, false);
  }
  // with security, a result goes to its owner's certificate only, whether the
  // goal has ended or not (states stay open to status queries)
  const std::string owner = rec ? rec->client_id : row->status.client_id;
  if (kind == CommandKind::kFetch && endpoints_->part->secure() && endpoints_->part->CommonNameOf(writer) != owner) {
    GoalStatusInfo st;
    st.id = id;
    st.owner = owner;
    st.state = GoalState::kRejected;
    st.code = ReasonCode::kNotOwner;
    st.message = "fetch: with DDS Security on, only the client that sent goal " + ToString(id) + " can fetch it";
    publisher_->Reply(st, from, m.request_id());
    return;
  }
  if (kind == CommandKind::kFetch && row) {
    ServeStored(*row, from, true, m.request_id());
    return;
  }
  GoalStatusInfo st;
  if (rec) {
    st = publisher_->LastStatus(rec);
  } else {
    st = row->status;
  }
  st.id = id;
  publisher_->Reply(st, from, m.request_id());
}

// a client's participant left the domain: its unfinished goals end (policy cancel)
void ExplorationService::Impl::CancelGoalsOfLostClients() {
  std::vector<detail::ParticipantId> lost;
  {
    std::lock_guard<std::mutex> lock(lost_mutex_);
    lost.swap(lost_participants_);
  }
  if (lost.empty() || config_.client_lost_policy == "keep") return;
  const auto of_lost = [&](const GoalRecord& r) {
    return std::find(lost.begin(), lost.end(), r.client_participant) != lost.end();
  };
  for (auto& rec : goals_.Unended(of_lost)) {
    Log("goal " + ToString(rec->id) + ": client " + rec->client_id + " left the domain; canceling (client_lost_policy)");
    CancelRecord(rec, false);
  }
}

void ExplorationService::Impl::CancelRecord(const RecordPtr& rec, bool) {
  if (goals_.Unqueue(rec)) {
    EndWithoutRun(rec, GoalState::kCanceled, ReasonCode::kNone, "canceled by the client before it started");
    Log("goal " + ToString(rec->id) + " CANCELED while queued");
    return;
  }
  if (!rec->worker || rec->ended) return;
  publisher_->Status(rec, GoalState::kCanceling, ReasonCode::kNone, "cancel requested");
  rec->worker->Cancel();
  Log("goal " + ToString(rec->id) + " CANCELING");
}

}  // namespace tactex::dds
