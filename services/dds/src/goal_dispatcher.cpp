#include "goal_dispatcher.hpp"

#include <algorithm>

namespace tactex::dds::detail {

DispatchLimits DispatchLimits::From(const ServiceConfig& c) {
  DispatchLimits l;
  l.max_concurrent_goals = c.max_concurrent_goals;
  l.max_queued_goals = c.max_queued_goals;
  l.max_running_goals_per_client = c.max_running_goals_per_client;
  l.max_queued_goals_per_client = c.max_queued_goals_per_client;
  l.max_retained_goals = c.max_retained_goals;
  l.result_retention_s = c.result_retention_s;
  return l;
}

GoalDispatcher::Seen GoalDispatcher::Lookup(const GoalId& id, const std::string& client) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = records_.find(id);
  if (it == records_.end()) return Seen::kNew;
  return it->second->client_id == client ? Seen::kRedelivery : Seen::kOtherClient;
}

RecordPtr GoalDispatcher::Find(const GoalId& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = records_.find(id);
  return it == records_.end() ? nullptr : it->second;
}

GoalDispatcher::Admission GoalDispatcher::Admit(const RecordPtr& rec, Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  Admission a;
  const int queued_of_client = QueuedOf(rec->client_id);
  const bool slot = running_ < limits_.max_concurrent_goals && NextStartable() == queue_.end() && Startable(*rec);
  if (!slot && limits_.max_queued_goals_per_client > 0 && queued_of_client >= limits_.max_queued_goals_per_client) {
    a.kind = Admission::Kind::kQuota;
    a.why = "quota: client '" + rec->client_id + "' has " + std::to_string(queued_of_client) +
            " goals queued, max_queued_goals_per_client is " + std::to_string(limits_.max_queued_goals_per_client) +
            (limits_.max_running_goals_per_client > 0
                 ? " (and " + std::to_string(RunningOf(rec->client_id)) + " running of max_running_goals_per_client " +
                       std::to_string(limits_.max_running_goals_per_client) + ")"
                 : std::string());
    return a;
  }
  if (!slot && running_ + static_cast<int>(queue_.size()) >= limits_.max_concurrent_goals + limits_.max_queued_goals) {
    a.kind = Admission::Kind::kQueueFull;
    a.why = "queue full: " + std::to_string(limits_.max_concurrent_goals) + " running, " +
            std::to_string(queue_.size()) + " queued";
    return a;
  }
  records_[rec->id] = rec;
  auto early = early_cancels_.find(rec->id);
  if (early != early_cancels_.end() && now - early->second.at <= std::chrono::duration<double>(limits_.early_cancel_s) &&
      early->second.client == rec->client_id && TokenDigest(early->second.secret) == rec->owner_digest) {
    early_cancels_.erase(early);
    a.kind = Admission::Kind::kCanceledEarly;
    return a;
  }
  if (slot) {
    a.kind = Admission::Kind::kStart;
    return a;
  }
  a.kind = Admission::Kind::kQueue;
  a.queue_position = static_cast<int>(queue_.size());
  queue_.push_back(rec);
  return a;
}

void GoalDispatcher::AddEnded(const RecordPtr& rec, bool known, Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (known) records_[rec->id] = rec;
  rec->ended = true;
  rec->ended_at = now;
  ended_.push_back(rec);
}

RecordPtr GoalDispatcher::NextToStart() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (running_ >= limits_.max_concurrent_goals) return nullptr;
  auto next = NextStartable();
  if (next == queue_.end()) return nullptr;
  RecordPtr rec = *next;
  queue_.erase(next);
  return rec;
}

void GoalDispatcher::Started(const RecordPtr& rec) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++running_;
  active_.push_back(rec);
}

void GoalDispatcher::FreeSlot() {
  std::lock_guard<std::mutex> lock(mutex_);
  --running_;
}

void GoalDispatcher::MarkEnded(const RecordPtr& rec, Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  rec->ended = true;
  rec->ended_at = now;
  ended_.push_back(rec);
}

bool GoalDispatcher::Unqueue(const RecordPtr& rec) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto q = std::find(queue_.begin(), queue_.end(), rec);
  if (q == queue_.end()) return false;
  queue_.erase(q);
  return true;
}

std::vector<RecordPtr> GoalDispatcher::TakeQueue() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<RecordPtr> q(queue_.begin(), queue_.end());
  queue_.clear();
  return q;
}

std::vector<RecordPtr> GoalDispatcher::Active() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return active_;
}

bool GoalDispatcher::DropPublished() {
  std::lock_guard<std::mutex> lock(mutex_);
  active_.erase(std::remove_if(active_.begin(), active_.end(), [](const RecordPtr& r) { return r->result_published.load(); }),
                active_.end());
  return active_.empty();
}

std::vector<RecordPtr> GoalDispatcher::Joinable(bool all) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<RecordPtr> out;
  for (const auto& [id, rec] : records_)
    if (rec->worker && !rec->worker_joined && (all || rec->result_published)) out.push_back(rec);
  return out;
}

std::vector<RecordPtr> GoalDispatcher::Unended(const std::function<bool(const GoalRecord&)>& pred) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<RecordPtr> out;
  for (const auto& [id, rec] : records_)
    if (!rec->ended && pred(*rec)) out.push_back(rec);
  return out;
}

void GoalDispatcher::RememberEarlyCancel(const GoalId& id, const std::string& client, const Secret& secret,
                                         Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  early_cancels_[id] = {client, secret, now};
}

void GoalDispatcher::Sweep(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto keep = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limits_.result_retention_s));
  while (!ended_.empty() &&
         (ended_.front()->ended_at + keep < now || static_cast<int>(ended_.size()) > limits_.max_retained_goals)) {
    RecordPtr rec = ended_.front();
    if (rec->worker && !rec->worker_joined) break;
    ended_.pop_front();
    auto it = records_.find(rec->id);
    if (it != records_.end() && it->second == rec) records_.erase(it);
  }
  const auto wait = std::chrono::duration<double>(limits_.early_cancel_s);
  for (auto it = early_cancels_.begin(); it != early_cancels_.end();)
    it = now - it->second.at > wait ? early_cancels_.erase(it) : std::next(it);
}

GoalDispatcher::Load GoalDispatcher::load() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {running_, static_cast<int>(queue_.size())};
}

std::size_t GoalDispatcher::known() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return records_.size();
}

int GoalDispatcher::RunningOf(const std::string& client) const {
  int n = 0;
  for (const auto& rec : active_) n += rec->client_id == client && !rec->result_published;
  return n;
}

int GoalDispatcher::QueuedOf(const std::string& client) const {
  int n = 0;
  for (const auto& rec : queue_) n += rec->client_id == client;
  return n;
}

bool GoalDispatcher::Startable(const GoalRecord& rec) const {
  return limits_.max_running_goals_per_client <= 0 || RunningOf(rec.client_id) < limits_.max_running_goals_per_client;
}

std::deque<RecordPtr>::iterator GoalDispatcher::NextStartable() {
  return std::find_if(queue_.begin(), queue_.end(), [this](const RecordPtr& r) { return Startable(*r); });
}

}  // namespace tactex::dds::detail
