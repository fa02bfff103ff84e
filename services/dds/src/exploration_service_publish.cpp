// The goal server's publisher side: statuses, cloud chunks, events and
// results on the wire, the end of each goal, and the goal state store.
#include "exploration_service_impl.hpp"

namespace tactex::dds {

void ExplorationService::Impl::CountFailedWrite(const std::string& what) {
  Warn("DataWriter refused the " + what);
  std::lock_guard<std::mutex> lock(stats_mutex_);
  ++stats_.failed_writes;
}

void ExplorationService::Impl::PublishReject(const GoalId& id, const std::string& client, ReasonCode code,
                                             const std::string& text) {
  auto rec = std::make_shared<GoalRecord>();
  rec->id = id;
  rec->client_id = client;
  publisher_->Status(rec, GoalState::kRejected, code, text);
  goals_.AddEnded(rec, false, Clock::now());
}

// a goal that never ran (canceled while queued or before it came, shutdown)
void ExplorationService::Impl::EndWithoutRun(const RecordPtr& rec, GoalState s, ReasonCode code, const std::string& text) {
  GoalResult r;
  r.id = rec->id;
  r.state = s;
  r.code = code;
  r.message = text;
  r.backend = config_.backend;
  r.scene_name = rec->scene_name;
  r.termination = exploration::TerminationReason::kCanceled;
  const std::string cdr = publisher_->Result(rec, r);
  StoreEnded(rec, r, cdr);
  // ended before its end state goes out: whoever saw the end and asks finds it ended
  rec->result_published = true;
  goals_.MarkEnded(rec, Clock::now());
  publisher_->Status(rec, s, code, text);
  std::lock_guard<std::mutex> lock(stats_mutex_);
  if (s == GoalState::kCanceled) ++stats_.goals_canceled;
  else ++stats_.goals_aborted;
}

void ExplorationService::Impl::StoreEnded(const RecordPtr& rec, const GoalResult& r, const std::string& result_cdr) {
  std::lock_guard<std::mutex> lock(store_mutex_);
  try {
    store_->Ended(rec->id, r.state, r.code, r.message, result_cdr);
    store_->Prune(config_.max_retained_goals, config_.result_retention_s);
  } catch (const std::exception& e) {
    Error(std::string("goal state store: ") + e.what());
  }
}

std::optional<detail::GoalStore::Row> ExplorationService::Impl::FindStored(const GoalId& id) {
  std::lock_guard<std::mutex> lock(store_mutex_);
  try {
    return store_->Find(id);
  } catch (const std::exception& e) {
    Error(std::string("goal state store: ") + e.what());
    return std::nullopt;
  }
}

// a stored goal's result (the final one, or the partial one of a goal that
// was running when the service died) and final status, addressed to `to`
void ExplorationService::Impl::ServeStored(const detail::GoalStore::Row& row, const std::string& to, bool reply,
                                           std::uint32_t request_id) {
  publisher_->StoredResult(row.result_cdr, row.status, to);
  GoalStatusInfo st = row.status;
  st.owner = row.status.client_id;
  st.backend = config_.backend;
  if (reply) {
    publisher_->Reply(st, to, request_id);
    return;
  }
  // the owner sent the goal again: the stored end is its answer. A goal
  // passes at most four states in one incarnation: the stored answer
  // supersedes whatever revision the previous one reached
  auto rec = std::make_shared<GoalRecord>();
  rec->id = row.status.id;
  rec->client_id = row.status.client_id;
  rec->status.revision = 1000;
  rec->status.state = GoalState::kAccepted;
  publisher_->Status(rec, row.status.state, row.status.code, row.status.message);
  rec->result_published = true;
  goals_.AddEnded(rec, true, Clock::now());
}

// a goal id the store knows: it ran (or was alive) before; never run it again
bool ExplorationService::Impl::AnswerFromStore(const msg::GoalRequest& m) {
  if (goals_.Find(m.goal_id())) return false;  // this incarnation's own: the usual rules
  std::optional<detail::GoalStore::Row> row = FindStored(m.goal_id());
  if (!row) return false;
  const std::string client = m.client_id().to_string();
  if (row->status.client_id != client) return false;  // another client's id: rejected as a duplicate below
  ServeStored(*row, client, false);
  Log("goal " + ToString(row->status.id) + " from " + client + " was accepted before: answered " +
      GoalStateName(row->status.state) + " (" + ReasonCodeName(row->status.code) +
      ") from the state store, not run again");
  return true;
}

void ExplorationService::Impl::Checkpoint(const RecordPtr& rec, bool force) {
  if (!store_->durable() || rec->contacts.size() == rec->checkpointed_contacts) return;
  const auto now = Clock::now();
  if (!force && now - rec->checkpointed_at < kCheckpointPeriod) return;
  GoalResult r;
  r.id = rec->id;
  r.state = GoalState::kAborted;
  r.code = ReasonCode::kServiceRestart;
  r.message = "the service stopped while the goal ran: the contacts so far";
  r.backend = config_.backend;
  r.scene_name = rec->scene_name;
  r.cloud = rec->contacts;
  r.contacts = static_cast<int>(r.cloud.size());
  r.events = rec->events;
  r.cloud_chunks = rec->cloud_seq;
  msg::Result m;
  detail::ToIdl(r, rec->client_id, &m);
  m.instance(instance_);
  const std::string cdr = detail::EncodeResult(m);
  std::lock_guard<std::mutex> lock(store_mutex_);
  try {
    store_->Checkpoint(rec->id, cdr);
  } catch (const std::exception& e) {
    Error(std::string("goal state store: ") + e.what());
  }
  rec->checkpointed_at = now;
  rec->checkpointed_contacts = rec->contacts.size();
}

void ExplorationService::Impl::PublishLoop() {
  publisher_->RefillReserve();
  while (true) {
    publisher_->Wait();
    const bool stop = stop_publish_.load();
    bool any_finished = false;
    for (auto& rec : goals_.Active()) any_finished |= Drain(rec);
    const bool none_left = goals_.DropPublished();
    if (any_finished) {
      NotifyDispatcher();
      // after the results and end states went out: ready for the next result
      publisher_->RefillReserve();
    }
    if (stop && none_left) break;
  }
}

// drains one goal's outbox into the writers; true when its result went out
bool ExplorationService::Impl::Drain(const RecordPtr& rec) {
  detail::GoalPublisher::Drained d = publisher_->Drain(rec);
  if (store_->durable() && !d.done) {  // what a kill -9 of the service leaves of this goal
    rec->contacts.insert(rec->contacts.end(), d.cloud.begin(), d.cloud.end());
    rec->events.insert(rec->events.end(), d.events.begin(), d.events.end());
    Checkpoint(rec, false);
  }
  if (!d.done) return false;
  GoalResult& result = d.result;
  rec->contacts = {};
  rec->events = {};
  // the slot is free before the end state goes out: a client that saw its
  // goal end and sends the next one finds room (the thread is joined later)
  goals_.FreeSlot();
  NotifyDispatcher();
  result.cloud_chunks = rec->cloud_seq;
  // the result goes out before the end state, so a client seeing the end finds it
  const std::string cdr = publisher_->Result(rec, result);
  StoreEnded(rec, result, cdr);
  // ended before its end state goes out: a fetch or cancel from a client that
  // saw the end finds the stored answer, never the running goal
  rec->result_published = true;
  goals_.MarkEnded(rec, Clock::now());
  publisher_->Status(rec, result.state, result.code, result.message);
  Log("goal " + ToString(rec->id) + " " + GoalStateName(result.state) + ": " + result.message + ", " +
      std::to_string(result.steps) + " steps, " + std::to_string(result.contacts) + " contacts, " +
      std::to_string(result.cloud_chunks) + " chunks, " + std::to_string(result.wall_time_s) + " s");
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    if (result.state == GoalState::kSucceeded) ++stats_.goals_succeeded;
    else if (result.state == GoalState::kCanceled) ++stats_.goals_canceled;
    else ++stats_.goals_aborted;
  }
  return true;
}


}  // namespace tactex::dds
