#include "tactex/dds/exploration_client.hpp"

#include <algorithm>
#include <condition_variable>
#include <list>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>

#include "dds_participant.hpp"
#include "idl_conversion.hpp"
#include "tactex/dds/service_config.hpp"

namespace tactex::dds {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

class ExplorationClient::Impl {
 public:
  Impl(ClientConfig config, ClientCallbacks callbacks);
  ~Impl() { part_.reset(); }

  ClientConfig config_;
  ClientCallbacks cb_;
  std::unique_ptr<detail::Participant> part_;
  fdds::DataWriter *goal_w_ = nullptr, *cancel_w_ = nullptr;
  fdds::DataReader *status_r_ = nullptr, *progress_r_ = nullptr, *cloud_r_ = nullptr, *event_r_ = nullptr,
                   *result_r_ = nullptr, *service_r_ = nullptr;
  std::vector<std::unique_ptr<detail::NotifyListener>> listeners_;

  std::mutex mutex_;
  std::condition_variable cv_;
  std::set<GoalId> sent_;
  std::map<GoalId, GoalStatusInfo> status_;
  std::map<GoalId, GoalResult> results_;
  std::map<GoalId, std::string> result_client_;  // the client id each result was addressed to
  std::list<GoalId> foreign_results_;  // results of goals we did not send, oldest first
  bool service_seen_ = false;
  std::set<std::string> seen_services_;  // every service name announced on the domain
  bool service_disposed_ = false;      // its announcement instance went NOT_ALIVE
  Clock::time_point service_heard_{};  // its last announcement
  fdds::InstanceHandle_t service_handle_;
  bool LostLocked() const {
    if (!service_seen_) return false;
    return service_disposed_ ||
           Clock::now() - service_heard_ > std::chrono::milliseconds(config_.service_lost_after_ms);
  }
  std::vector<GoalId> answered_;  // goal requests to unregister
  std::mutex result_take_mutex_;  // OnResult may run on several transport threads
  msg::Result result_in_;

  void OnStatus(fdds::DataReader* r);
  void OnProgress(fdds::DataReader* r);
  void OnCloud(fdds::DataReader* r);
  void OnEvent(fdds::DataReader* r);
  void OnResult(fdds::DataReader* r);
  void OnService(fdds::DataReader* r);
  template <class T>
  fdds::DataReaderListener* Listen(void (Impl::*fn)(fdds::DataReader*)) {
    listeners_.push_back(std::make_unique<detail::NotifyListener>([this, fn](fdds::DataReader* r) { (this->*fn)(r); }));
    return listeners_.back().get();
  }
};

namespace {
// Every goal is an instance of the keyed topics (goal, status, progress,
// cloud, events, result), alive while the service retains it. Fast DDS's
// default of 10 instances per endpoint made the 11th goal's write fail and
// its answers vanish; size for many goals, the histories allocate lazily.
constexpr int kClientInstances = 4096;
void ManyInstances(fdds::ResourceLimitsQosPolicy& rl, const fdds::HistoryQosPolicy& h) {
  const int depth = h.kind == fdds::KEEP_LAST_HISTORY_QOS ? std::max(1, h.depth) : 1;
  rl.max_instances = kClientInstances;
  rl.max_samples_per_instance = depth;
  rl.max_samples = kClientInstances * depth;
}
void ManyInstancesW(fdds::DataWriterQos& q) { ManyInstances(q.resource_limits(), q.history()); }
void ManyInstancesR(fdds::DataReaderQos& q) { ManyInstances(q.resource_limits(), q.history()); }
}  // namespace

ExplorationClient::Impl::Impl(ClientConfig config, ClientCallbacks callbacks)
    : config_(std::move(config)), cb_(std::move(callbacks)) {
  using detail::TopicName;
  if (config_.service_lost_after_ms < 500 || config_.service_lost_after_ms > 600000)
    throw std::invalid_argument("client config 'service_lost_after_ms' = " +
                                std::to_string(config_.service_lost_after_ms) + " must be in [500, 600000] ms");
  if (config_.client_id.empty()) config_.client_id = ToString(NewGoalId());
  if (config_.client_id.size() > 63 || config_.service_name.size() > 63)
    throw std::invalid_argument(std::string(config_.client_id.size() > 63 ? "client_id" : "service_name") +
                                " is longer than the 63 characters the protocol carries");
  if (config_.qos_profile_file.empty()) config_.qos_profile_file = DefaultQosProfileFile();
  const std::string& s = config_.service_name;
  part_ = std::make_unique<detail::Participant>(config_.domain_id, config_.qos_profile_file,
                                                "tactex-client-" + config_.client_id.substr(0, 8));
  goal_w_ = part_->Writer<msg::GoalRequestPubSubType>(TopicName(s, "goal"), "goal_writer", ManyInstancesW);
  cancel_w_ = part_->Writer<msg::CancelRequestPubSubType>(TopicName(s, "cancel"), "cancel_writer");
  status_r_ = part_->Reader<msg::GoalStatusPubSubType>(TopicName(s, "status"), "status_reader",
                                                       Listen<msg::GoalStatus>(&Impl::OnStatus), ManyInstancesR);
  progress_r_ = part_->Reader<msg::ProgressPubSubType>(TopicName(s, "progress"), "progress_reader",
                                                       Listen<msg::Progress>(&Impl::OnProgress), ManyInstancesR);
  cloud_r_ = part_->Reader<msg::CloudChunkPubSubType>(TopicName(s, "cloud"), "cloud_reader",
                                                      Listen<msg::CloudChunk>(&Impl::OnCloud), ManyInstancesR);
  event_r_ = part_->Reader<msg::ReconfigurationEventPubSubType>(TopicName(s, "events"), "event_reader",
                                                                Listen<msg::ReconfigurationEvent>(&Impl::OnEvent), ManyInstancesR);
  result_r_ = part_->Reader<msg::ResultPubSubType>(TopicName(s, "result"), "result_reader",
                                                   Listen<msg::Result>(&Impl::OnResult), ManyInstancesR);
  service_r_ = part_->Reader<msg::ServiceInfoPubSubType>(detail::kServicesTopic, "service_reader",
                                                         Listen<msg::ServiceInfo>(&Impl::OnService));
}

void ExplorationClient::Impl::OnStatus(fdds::DataReader* r) {
  msg::GoalStatus m;
  fdds::SampleInfo info;
  while (r->take_next_sample(&m, &info) != detail::ReturnCode_t::RETCODE_NO_DATA) {
    if (!info.valid_data) continue;
    GoalStatusInfo s = detail::FromIdl(m);
    if (static_cast<int>(s.state) > static_cast<int>(GoalState::kRejected)) continue;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // a duplicate-id rejection addressed to another client is not ours
      if (sent_.count(s.id) && s.client_id != config_.client_id) continue;
      // our own cancel overtook our goal (two topics, no order between them):
      // the goal is not ended by that
      if (sent_.count(s.id) && s.code == ReasonCode::kUnknownGoal) continue;
      auto it = status_.find(s.id);
      if (it != status_.end()) {
        if (IsTerminal(it->second.state) && it->second.client_id == s.client_id) continue;
        if (it->second.client_id == s.client_id && s.revision <= it->second.revision) continue;
      }
      status_[s.id] = s;
      // answered: SendGoal unregisters the request (never from a listener)
      if (IsTerminal(s.state) && sent_.count(s.id) && s.client_id == config_.client_id) answered_.push_back(s.id);
    }
    cv_.notify_all();
    if (cb_.on_status) cb_.on_status(s);
  }
}

void ExplorationClient::Impl::OnProgress(fdds::DataReader* r) {
  msg::Progress m;
  fdds::SampleInfo info;
  while (r->take_next_sample(&m, &info) != detail::ReturnCode_t::RETCODE_NO_DATA) {
    if (!info.valid_data) continue;
    if (cb_.on_progress) cb_.on_progress(m.goal_id(), detail::FromIdl(m), m.stamp_ns());
  }
}

void ExplorationClient::Impl::OnCloud(fdds::DataReader* r) {
  msg::CloudChunk m;
  fdds::SampleInfo info;
  while (r->take_next_sample(&m, &info) != detail::ReturnCode_t::RETCODE_NO_DATA) {
    if (!info.valid_data || !cb_.on_cloud) continue;
    std::vector<exploration::ContactPoint> pts;
    pts.reserve(m.points().size());
    for (const auto& p : m.points()) pts.push_back(detail::FromIdl(p));
    cb_.on_cloud(m.goal_id(), m.seq(), pts);
  }
}

void ExplorationClient::Impl::OnEvent(fdds::DataReader* r) {
  msg::ReconfigurationEvent m;
  fdds::SampleInfo info;
  while (r->take_next_sample(&m, &info) != detail::ReturnCode_t::RETCODE_NO_DATA) {
    if (!info.valid_data) continue;
    if (cb_.on_event) cb_.on_event(m.goal_id(), detail::FromIdl(m));
  }
}

void ExplorationClient::Impl::OnResult(fdds::DataReader* r) {
  // one reused sample: its cloud keeps its capacity, so a large result is not
  // deserialized into freshly faulted-in memory every time
  std::lock_guard<std::mutex> take_lock(result_take_mutex_);
  msg::Result& m = result_in_;
  fdds::SampleInfo info;
  while (r->take_next_sample(&m, &info) != detail::ReturnCode_t::RETCODE_NO_DATA) {
    if (!info.valid_data) continue;
    if (!detail::ConsistentCloud(m.cloud())) {  // arrays of different lengths: dropped, counted
      part_->CountMalformed();
      continue;
    }
    GoalResult res = detail::FromIdl(m);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (sent_.count(res.id) && m.client_id().to_string() != config_.client_id) continue;
      if (!sent_.count(res.id)) {
        foreign_results_.push_back(res.id);
        if (foreign_results_.size() > 32) {
          results_.erase(foreign_results_.front());
          result_client_.erase(foreign_results_.front());
          foreign_results_.pop_front();
        }
      }
      result_client_[res.id] = m.client_id().to_string();
      results_[res.id] = std::move(res);
    }
    cv_.notify_all();
  }
}

void ExplorationClient::Impl::OnService(fdds::DataReader* r) {
  msg::ServiceInfo m;
  fdds::SampleInfo info;
  while (r->take_next_sample(&m, &info) != detail::ReturnCode_t::RETCODE_NO_DATA) {
    if (!info.valid_data) {  // disposed (a clean shutdown) or its writer gone
      std::lock_guard<std::mutex> lock(mutex_);
      if (service_seen_ && info.instance_handle == service_handle_ &&
          info.instance_state != fdds::ALIVE_INSTANCE_STATE)
        service_disposed_ = true;
      cv_.notify_all();
      continue;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      seen_services_.insert(m.name().to_string());
    }
    if (m.name().to_string() != config_.service_name) continue;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      service_seen_ = true;
      service_disposed_ = false;
      service_heard_ = Clock::now();
      service_handle_ = info.instance_handle;
    }
    cv_.notify_all();
  }
}

ExplorationClient::ExplorationClient(ClientConfig config, ClientCallbacks callbacks)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(callbacks))) {}
ExplorationClient::~ExplorationClient() = default;

const std::string& ExplorationClient::client_id() const { return impl_->config_.client_id; }

bool ExplorationClient::WaitForService(Duration timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    bool seen;
    {
      std::lock_guard<std::mutex> lock(impl_->mutex_);
      seen = impl_->service_seen_;
    }
    if (seen && detail::MatchedReaders(impl_->goal_w_) > 0 && detail::MatchedReaders(impl_->cancel_w_) > 0 &&
        detail::MatchedWriters(impl_->status_r_) > 0 && detail::MatchedWriters(impl_->result_r_) > 0)
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

namespace {
// the wire's bounded strings would cut longer ones silently: refuse them here
void Bounded(const std::string& v, std::size_t max, const std::string& field) {
  if (v.size() > max)
    throw std::invalid_argument(field + " is " + std::to_string(v.size()) + " characters long; at most " +
                                std::to_string(max) + " are allowed");
}
}  // namespace

GoalId ExplorationClient::SendGoal(GoalSpec goal) {
  Bounded(goal.scene_name, 63, "scene_name");
  if (goal.object) Bounded(goal.object->mesh_path, 255, "scene.mesh_path");
  if (goal.params.size() > 64) throw std::invalid_argument("params: at most 64 overrides, got " + std::to_string(goal.params.size()));
  for (const auto& [name, value] : goal.params) Bounded(name, 63, "params name '" + name + "'");
  bool zero = true;
  for (auto b : goal.id) zero &= (b == 0);
  if (zero) goal.id = NewGoalId();
  {
    std::lock_guard<std::mutex> lock(impl_->mutex_);
    impl_->sent_.insert(goal.id);
    // what we saw of another client's goal with this id is not our answer
    auto it = impl_->status_.find(goal.id);
    if (it != impl_->status_.end() && it->second.client_id != impl_->config_.client_id) impl_->status_.erase(it);
    // a kept result of this id addressed to another client is not our answer
    // (one addressed to our client id is: this goal ran before, e.g. before a restart)
    auto rc = impl_->result_client_.find(goal.id);
    if (rc != impl_->result_client_.end() && rc->second != impl_->config_.client_id) {
      impl_->results_.erase(goal.id);
      impl_->result_client_.erase(rc);
    }
  }
  std::vector<GoalId> answered;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex_);
    answered.swap(impl_->answered_);
  }
  for (const GoalId& done : answered) {  // frees the writer's instance: no limit on goals per client
    msg::GoalRequest key;
    key.goal_id(done);
    impl_->goal_w_->unregister_instance(&key, fdds::HANDLE_NIL);
  }
  msg::GoalRequest m = detail::ToIdl(goal, impl_->config_.service_name, impl_->config_.client_id);
  if (impl_->goal_w_->write(&m) != true) throw std::runtime_error("goal write failed");
  return goal.id;
}

void ExplorationClient::Cancel(const GoalId& id) {
  msg::CancelRequest m;
  m.goal_id(id);
  m.service(impl_->config_.service_name);
  m.client_id(impl_->config_.client_id);
  m.all_of_client(false);
  impl_->cancel_w_->write(&m);
}

void ExplorationClient::CancelAll() {
  msg::CancelRequest m;
  m.service(impl_->config_.service_name);
  m.client_id(impl_->config_.client_id);
  m.all_of_client(true);
  impl_->cancel_w_->write(&m);
}

std::optional<GoalStatusInfo> ExplorationClient::GetStatus(const GoalId& id, Duration timeout) {
  std::unique_lock<std::mutex> lock(impl_->mutex_);
  impl_->cv_.wait_for(lock, timeout, [&] { return impl_->status_.count(id) > 0; });
  auto it = impl_->status_.find(id);
  if (it == impl_->status_.end()) return std::nullopt;
  return it->second;
}

std::optional<GoalStatusInfo> ExplorationClient::WaitForEnd(const GoalId& id, Duration timeout) {
  std::unique_lock<std::mutex> lock(impl_->mutex_);
  auto ended = [&] {
    auto it = impl_->status_.find(id);
    return it != impl_->status_.end() && IsTerminal(it->second.state);
  };
  const auto deadline = Clock::now() + timeout;
  // in slices: silence is noticed by the clock, not by a notification
  while (!ended()) {
    if (impl_->sent_.count(id) && impl_->LostLocked()) {
      GoalStatusInfo s;
      auto it = impl_->status_.find(id);
      if (it != impl_->status_.end()) s = it->second;
      s.id = id;
      s.client_id = impl_->config_.client_id;
      s.state = GoalState::kAborted;
      s.code = ReasonCode::kServiceLost;
      s.message = impl_->service_disposed_
                      ? "service '" + impl_->config_.service_name + "' shut down before the goal ended"
                      : "service '" + impl_->config_.service_name + "' not heard from for " +
                            std::to_string(impl_->config_.service_lost_after_ms) + " ms";
      impl_->status_[id] = s;
      break;
    }
    const auto now = Clock::now();
    if (now >= deadline) break;
    impl_->cv_.wait_for(lock, std::min<Clock::duration>(deadline - now, std::chrono::milliseconds(100)));
  }
  auto it = impl_->status_.find(id);
  if (it == impl_->status_.end()) return std::nullopt;
  return it->second;
}

std::vector<std::string> ExplorationClient::SeenServices() const {
  std::lock_guard<std::mutex> lock(impl_->mutex_);
  return {impl_->seen_services_.begin(), impl_->seen_services_.end()};
}

bool ExplorationClient::ServiceLost() const {
  std::lock_guard<std::mutex> lock(impl_->mutex_);
  return impl_->LostLocked();
}

std::optional<GoalResult> ExplorationClient::WaitForResult(const GoalId& id, Duration timeout) {
  std::unique_lock<std::mutex> lock(impl_->mutex_);
  impl_->cv_.wait_for(lock, timeout, [&] { return impl_->results_.count(id) > 0; });
  auto it = impl_->results_.find(id);
  if (it == impl_->results_.end()) return std::nullopt;
  return it->second;
}

std::uint64_t ExplorationClient::malformed_samples() const { return impl_->part_->malformed(); }

std::vector<ServiceDescription> ExplorationClient::ListServices(int domain_id, Duration listen,
                                                                const std::string& qos_profile_file) {
  detail::Participant part(domain_id, qos_profile_file.empty() ? DefaultQosProfileFile() : qos_profile_file,
                           "tactex-list");
  fdds::DataReader* r = part.Reader<msg::ServiceInfoPubSubType>(detail::kServicesTopic, "service_reader", nullptr);
  std::this_thread::sleep_for(listen);
  std::map<std::string, ServiceDescription> found;
  msg::ServiceInfo m;
  fdds::SampleInfo info;
  while (r->take_next_sample(&m, &info) != detail::ReturnCode_t::RETCODE_NO_DATA) {
    if (info.valid_data && info.instance_state == fdds::ALIVE_INSTANCE_STATE) found[m.name().to_string()] = detail::FromIdl(m);
    else if (!info.valid_data) {
      // a disposal: the service stopped
      for (auto it = found.begin(); it != found.end(); ++it)
        if (it->second.name == m.name().to_string()) { found.erase(it); break; }
    }
  }
  std::vector<ServiceDescription> out;
  for (auto& [name, d] : found) out.push_back(d);
  return out;
}

}  // namespace tactex::dds
