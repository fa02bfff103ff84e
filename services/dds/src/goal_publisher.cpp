#include "goal_publisher.hpp"

#include <algorithm>

#include "idl_conversion.hpp"
#include "worker_pipe.hpp"

namespace tactex::dds::detail {

GoalPublisher::GoalPublisher(ServiceEndpoints& endpoints, std::string instance, std::string backend,
                             std::size_t result_reserve_bytes, std::function<void(const std::string&)> failed_write)
    : ep_(endpoints),
      instance_(std::move(instance)),
      backend_(std::move(backend)),
      failed_write_(std::move(failed_write)),
      result_reserve_(result_reserve_bytes) {}

void GoalPublisher::Status(const RecordPtr& rec, GoalState s, ReasonCode code, const std::string& text, int queue_pos) {
  std::lock_guard<std::mutex> lock(status_mutex_);
  GoalStatusInfo& st = rec->status;
  // never after an end state, never backwards (ACCEPTED < EXECUTING < CANCELING)
  if (st.revision > 0 && IsTerminal(st.state)) return;
  if (st.revision > 0 && !IsTerminal(s) && static_cast<int>(s) <= static_cast<int>(st.state)) return;
  st.id = rec->id;
  st.client_id = rec->client_id;
  st.owner = rec->client_id;
  st.instance = instance_;
  st.reply = false;
  st.request_id = 0;
  st.state = s;
  st.code = code;
  st.message = text;
  st.queue_position = queue_pos;
  st.backend = backend_;
  ++st.revision;
  msg::GoalStatus m = ToIdl(st);
  if (!ep_.status->write(&m)) failed_write_("status of goal " + ToString(rec->id));
  if (tap_) tap_->OnStatus(st);
}

GoalStatusInfo GoalPublisher::LastStatus(const RecordPtr& rec) {
  std::lock_guard<std::mutex> lock(status_mutex_);
  return rec->status;
}

void GoalPublisher::Reply(GoalStatusInfo st, const std::string& to, std::uint32_t request_id) {
  st.request_id = request_id;
  if (st.owner.empty() && !st.reply) st.owner = st.client_id;
  st.client_id = to;
  st.instance = instance_;
  st.reply = true;
  if (st.backend.empty()) st.backend = backend_;
  std::lock_guard<std::mutex> lock(status_mutex_);
  msg::GoalStatus m = ToIdl(st);
  if (!ep_.status->write(&m)) failed_write_("reply about goal " + ToString(st.id));
}

std::string GoalPublisher::Result(const RecordPtr& rec, const GoalResult& r) {
  std::lock_guard<std::mutex> lock(result_sample_mutex_);  // dispatcher and publisher share result_sample_
  ToIdl(r, rec->client_id, &result_sample_);
  result_sample_.instance(instance_);
  if (!ep_.result->write(&result_sample_)) failed_write_("result of goal " + ToString(rec->id));
  last_result_bytes_ = msg::Result::getCdrSerializedSize(result_sample_);
  if (tap_) tap_->OnResult(rec->id, r);
  return EncodeResult(result_sample_);
}

void GoalPublisher::StoredResult(const std::string& result_cdr, const GoalStatusInfo& end, const std::string& to) {
  msg::Result stored;
  if (result_cdr.empty() || !Decode(result_cdr, &stored)) return;
  std::lock_guard<std::mutex> lock(result_sample_mutex_);
  result_sample_ = std::move(stored);
  result_sample_.client_id(to);
  result_sample_.instance(instance_);
  result_sample_.state(static_cast<std::uint8_t>(end.state));  // a checkpoint's: the stored end wins
  result_sample_.code(static_cast<std::uint8_t>(end.code));
  result_sample_.message(end.message.substr(0, 255));
  if (!ep_.result->write(&result_sample_)) failed_write_("stored result of goal " + ToString(end.id));
}

GoalPublisher::Drained GoalPublisher::Drain(const RecordPtr& rec) {
  GoalOutbox& box = *rec->box;
  Drained d;
  bool executing = false;
  {
    std::lock_guard<std::mutex> lock(box.mutex);
    executing = box.executing && !rec->executing_published;
    d.cloud.swap(box.cloud);
    d.events.swap(box.events);
    if (box.done) {
      d.done = true;
      d.result = std::move(box.result);
    }
  }
  if (executing) {
    rec->executing_published = true;
    Status(rec, GoalState::kExecuting, ReasonCode::kNone, "exploring");
  }
  constexpr std::size_t kChunk = 4096;
  for (std::size_t i = 0; i < d.cloud.size(); i += kChunk) {
    msg::CloudChunk c;
    c.goal_id(rec->id);
    c.client_id(rec->client_id);
    c.seq(rec->cloud_seq++);
    c.first_index(rec->cloud_index);
    const std::size_t n = std::min(kChunk, d.cloud.size() - i);
    c.points().reserve(n);
    for (std::size_t j = i; j < i + n; ++j) c.points().push_back(ToIdl(d.cloud[j]));
    rec->cloud_index += static_cast<std::uint32_t>(n);
    ep_.cloud->write(&c);
  }
  for (const auto& e : d.events) {
    msg::ReconfigurationEvent m = ToIdl(rec->id, rec->client_id, rec->event_seq++, e);
    ep_.events->write(&m);
    if (tap_) tap_->OnEvent(rec->id, e);
  }
  if (tap_ && !d.cloud.empty()) tap_->OnContacts(rec->id, d.cloud);
  return d;
}

void GoalPublisher::Notify() {
  flag_.store(true);  // seq_cst: pairs with sleeping_ below
  if (sleeping_.load()) {
    { std::lock_guard<std::mutex> lock(wake_mutex_); }
    wake_cv_.notify_one();
  }
}

void GoalPublisher::Wait() {
  if (flag_.exchange(false)) return;
  std::unique_lock<std::mutex> lock(wake_mutex_);
  sleeping_.store(true);
  wake_cv_.wait_for(lock, kPeriod, [this] { return flag_.load(); });
  sleeping_.store(false);
  flag_.store(false);
}

void GoalPublisher::RefillReserve() { result_reserve_.Refill(last_result_bytes_.load()); }

}  // namespace tactex::dds::detail
