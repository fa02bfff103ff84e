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
#include "ownership.hpp"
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
  fdds::DataWriter *goal_w_ = nullptr, *command_w_ = nullptr;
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
  std::set<std::string> seen_services_;  // every service name announced on the domain
  const detail::Secret secret_ = detail::RandomSecret();  // this client's goals' cancel tokens derive from it
  struct Instance {
    ServiceDescription desc;
    fdds::InstanceHandle_t handle;
    bool disposed = false;     // its announcement went NOT_ALIVE (a clean shutdown)
    Clock::time_point heard{};  // its last announcement
    int sent_since = 0;        // our goals sent to it since that announcement (its load lags)
  };
  std::map<std::string, Instance> instances_;  // of our service, by instance id
  std::map<GoalId, std::string> goal_instance_;  // where each goal we sent went
  std::map<GoalId, std::map<std::string, GoalStatusInfo>> replies_;  // command replies, by instance
  std::map<GoalId, std::uint32_t> asked_;  // the request id of the pending command per goal
  bool AliveLocked(const Instance& i) const {
    return !i.disposed && Clock::now() - i.heard <= std::chrono::milliseconds(config_.service_lost_after_ms);
  }
  // the instance that serves `goal` is gone; with no goal: every instance seen
  bool LostLocked(const GoalId* goal) const {
    if (goal) {
      auto g = goal_instance_.find(*goal);
      if (g == goal_instance_.end()) return false;
      auto i = instances_.find(g->second);
      return i == instances_.end() || !AliveLocked(i->second);
    }
    if (instances_.empty()) return false;
    for (const auto& [id, i] : instances_)
      if (AliveLocked(i)) return false;
    return true;
  }
  std::string LostMessage(const GoalId& goal) const {
    auto g = goal_instance_.find(goal);
    const std::string inst = g == goal_instance_.end() ? "" : g->second;
    auto i = instances_.find(inst);
    const std::string who = "service '" + config_.service_name + "' (instance " + inst + ")";
    if (i != instances_.end() && i->second.disposed) return who + " shut down before the goal ended";
    return who + " not heard from for " + std::to_string(config_.service_lost_after_ms) + " ms";
  }
  std::string PickInstanceLocked();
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
void KeylessW(fdds::DataWriterQos& q) { detail::KeylessLimits(q.resource_limits(), q.history()); }
void KeylessR(fdds::DataReaderQos& q) { detail::KeylessLimits(q.resource_limits(), q.history()); }
}  // namespace

ExplorationClient::Impl::Impl(ClientConfig config, ClientCallbacks callbacks)
    : config_(std::move(config)), cb_(std::move(callbacks)) {
  using detail::TopicName;
  if (config_.service_lost_after_ms < 500 || config_.service_lost_after_ms > 600000)
    throw std::invalid_argument("client config 'service_lost_after_ms' = " +
                                std::to_string(config_.service_lost_after_ms) + " must be in [500, 600000] ms");
  if (!config_.security_dir.empty()) {  // the service accepts goals only under the certificate's CN
    const std::string cn = detail::CertificateCommonName(config_.security_dir + "/cert.pem");
    if (!config_.client_id.empty() && config_.client_id != cn)
      throw std::invalid_argument("client_id '" + config_.client_id + "' is not the CN '" + cn +
                                  "' of the certificate in '" + config_.security_dir + "'");
    config_.client_id = cn;
  }
  if (config_.client_id.empty()) config_.client_id = ToString(NewGoalId());
  if (config_.client_id.size() > 63 || config_.service_name.size() > 63)
    throw std::invalid_argument(std::string(config_.client_id.size() > 63 ? "client_id" : "service_name") +
                                " is longer than the 63 characters the protocol carries");
  if (config_.instance.size() > 31)
    throw std::invalid_argument("instance is longer than the 31 characters the protocol carries");
  if (config_.qos_profile_file.empty()) config_.qos_profile_file = DefaultQosProfileFile();
  const std::string& s = config_.service_name;
  part_ = std::make_unique<detail::Participant>(config_.domain_id, config_.qos_profile_file,
                                                "tactex-client-" + config_.client_id.substr(0, 8),
                                                std::function<void(const detail::ParticipantId&)>(),
                                                config_.security_dir, config_.transport);
  goal_w_ = part_->Writer<msg::GoalRequestPubSubType>(TopicName(s, "goal"), "goal_writer", ManyInstancesW);
  command_w_ = part_->Writer<msg::GoalCommandPubSubType>(TopicName(s, "command"), "command_writer", KeylessW);
  // the goal topics through a filter on our client id: the service's writers
  // send us our own goals' samples and the replies addressed to us only
  const std::string& me = config_.client_id;
  status_r_ = part_->FilteredReader<msg::GoalStatusPubSubType>(TopicName(s, "status"), "status_reader",
                                                               Listen<msg::GoalStatus>(&Impl::OnStatus), "client_id", me, KeylessR);
  progress_r_ = part_->FilteredReader<msg::ProgressPubSubType>(TopicName(s, "progress"), "progress_reader",
                                                               Listen<msg::Progress>(&Impl::OnProgress), "client_id", me, KeylessR);
  cloud_r_ = part_->FilteredReader<msg::CloudChunkPubSubType>(TopicName(s, "cloud"), "cloud_reader",
                                                              Listen<msg::CloudChunk>(&Impl::OnCloud), "client_id", me, KeylessR);
  event_r_ = part_->FilteredReader<msg::ReconfigurationEventPubSubType>(
      TopicName(s, "events"), "event_reader", Listen<msg::ReconfigurationEvent>(&Impl::OnEvent), "client_id", me, KeylessR);
  result_r_ = part_->FilteredReader<msg::ResultPubSubType>(TopicName(s, "result"), "result_reader",
                                                           Listen<msg::Result>(&Impl::OnResult), "client_id", me, KeylessR);
  service_r_ = part_->Reader<msg::ServiceInfoPubSubType>(detail::kServicesTopic, "service_reader",
                                                         Listen<msg::ServiceInfo>(&Impl::OnService), ManyInstancesR);
}

void ExplorationClient::Impl::OnStatus(fdds::DataReader* r) {
  msg::GoalStatus m;
  fdds::SampleInfo info;
  while (r->take_next_sample(&m, &info) != detail::ReturnCode_t::RETCODE_NO_DATA) {
    if (!info.valid_data) continue;
    GoalStatusInfo s = detail::FromIdl(m);
    if (static_cast<int>(s.state) > static_cast<int>(GoalState::kRejected)) continue;
    if (s.client_id != config_.client_id) continue;  // a filter that did not filter (another vendor's writer)
    if (s.reply) {  // an answer to one of our commands (an older one's, or another process's
                    // under the same client id, is not)
      {
        std::lock_guard<std::mutex> lock(mutex_);
        auto a = asked_.find(s.id);
        if (a == asked_.end() || a->second != s.request_id) continue;
        replies_[s.id][s.instance] = s;
      }
      cv_.notify_all();
      continue;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // the goal went to one instance: another's word on its id is not ours
      auto gi = goal_instance_.find(s.id);
      if (gi != goal_instance_.end() && !s.instance.empty() && s.instance != gi->second &&
          s.revision < 1000)
        continue;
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
    if (!info.valid_data || m.client_id().to_string() != config_.client_id) continue;
    if (cb_.on_progress) cb_.on_progress(m.goal_id(), detail::FromIdl(m), m.stamp_ns());
  }
}

void ExplorationClient::Impl::OnCloud(fdds::DataReader* r) {
  msg::CloudChunk m;
  fdds::SampleInfo info;
  while (r->take_next_sample(&m, &info) != detail::ReturnCode_t::RETCODE_NO_DATA) {
    if (!info.valid_data || !cb_.on_cloud || m.client_id().to_string() != config_.client_id) continue;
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
    if (!info.valid_data || m.client_id().to_string() != config_.client_id) continue;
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
    if (m.client_id().to_string() != config_.client_id) continue;
    GoalResult res = detail::FromIdl(m);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!sent_.count(res.id)) {  // fetched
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
      if (info.instance_state != fdds::ALIVE_INSTANCE_STATE)
        for (auto& [id, inst] : instances_)
          if (inst.handle == info.instance_handle) inst.disposed = true;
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
      Instance& inst = instances_[m.instance().to_string()];
      inst.desc = detail::FromIdl(m);
      inst.handle = info.instance_handle;
      inst.disposed = !m.serving();  // its last announcement: stopping cleanly
      inst.heard = Clock::now();
      inst.sent_since = 0;
    }
    cv_.notify_all();
  }
}

// the configured instance, else the live one with the lowest load (its
// announced running and queued goals plus ours sent since, per slot); ties
// go to the first in an order random per client, so clients that start at
// once with the same view of an idle pool spread over it
std::string ExplorationClient::Impl::PickInstanceLocked() {
  if (!config_.instance.empty()) {
    auto it = instances_.find(config_.instance);
    if (it == instances_.end() || !AliveLocked(it->second)) {
      std::string seen;
      for (const auto& [id, i] : instances_)
        if (AliveLocked(i)) seen += (seen.empty() ? "" : ", ") + id;
      throw std::runtime_error("instance '" + config_.instance + "' of service '" + config_.service_name +
                               "' not seen (live instances: " + (seen.empty() ? "none" : seen) + ")");
    }
    return config_.instance;
  }
  std::string best;
  double best_load = 0.0;
  std::uint64_t best_rank = 0;
  for (const auto& [id, i] : instances_) {
    if (!AliveLocked(i)) continue;
    const double load = (i.desc.running + i.desc.queued + i.sent_since) /
                        static_cast<double>(std::max(1, i.desc.max_concurrent_goals));
    const std::uint64_t rank = std::hash<std::string>()(id + config_.client_id);
    if (best.empty() || load < best_load || (load == best_load && rank < best_rank)) {
      best = id;
      best_load = load;
      best_rank = rank;
    }
  }
  if (best.empty()) throw std::runtime_error("no live instance of service '" + config_.service_name + "' seen");
  return best;
}

ExplorationClient::ExplorationClient(ClientConfig config, ClientCallbacks callbacks)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(callbacks))) {}
ExplorationClient::~ExplorationClient() = default;

const std::string& ExplorationClient::client_id() const { return impl_->config_.client_id; }

bool ExplorationClient::WaitForService(Duration timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    bool seen = false;
    {
      std::lock_guard<std::mutex> lock(impl_->mutex_);
      for (const auto& [id, i] : impl_->instances_)
        seen |= impl_->AliveLocked(i) && (impl_->config_.instance.empty() || id == impl_->config_.instance);
    }
    if (seen && detail::MatchedReaders(impl_->goal_w_) > 0 && detail::MatchedReaders(impl_->command_w_) > 0 &&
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
  {
    std::lock_guard<std::mutex> lock(impl_->mutex_);
    const std::string inst = impl_->PickInstanceLocked();
    m.instance(inst);
    const detail::Digest d = detail::TokenDigest(detail::CancelToken(impl_->secret_, goal.id));
    std::copy(d.begin(), d.end(), m.owner_digest().begin());
    impl_->goal_instance_[goal.id] = inst;
    ++impl_->instances_[inst].sent_since;
  }
  if (impl_->goal_w_->write(&m) != true) throw std::runtime_error("goal write failed");
  return goal.id;
}

namespace {
msg::GoalCommand MakeCommand(const GoalId& id, const ClientConfig& c, CommandKind kind, const std::string& instance,
                             const detail::Secret& secret = {}, std::uint32_t request_id = 0) {
  msg::GoalCommand m;
  m.request_id(request_id);
  std::copy(secret.begin(), secret.end(), m.secret().begin());
  m.goal_id(id);
  m.service(c.service_name);
  m.instance(instance);
  m.client_id(c.client_id);
  m.kind(static_cast<std::uint8_t>(kind));
  return m;
}
}  // namespace

void ExplorationClient::Cancel(const GoalId& id) {
  const std::string inst = InstanceOf(id);  // empty: every instance acts on it if it knows it
  msg::GoalCommand m =
      MakeCommand(id, impl_->config_, CommandKind::kCancel, inst, detail::CancelToken(impl_->secret_, id));
  impl_->command_w_->write(&m);
}

void ExplorationClient::CancelAll() {
  msg::GoalCommand m = MakeCommand(GoalId{}, impl_->config_, CommandKind::kCancelAll, "", impl_->secret_);
  impl_->command_w_->write(&m);
}

std::string ExplorationClient::CancelToken(const GoalId& id) const {
  return detail::ToHex(detail::CancelToken(impl_->secret_, id));
}

std::optional<GoalStatusInfo> ExplorationClient::Command(const GoalId& id, CommandKind kind, Duration timeout,
                                                        const std::string& cancel_token) {
  detail::Secret token{};
  if (kind == CommandKind::kCancel) {
    if (cancel_token.empty()) token = detail::CancelToken(impl_->secret_, id);
    else if (!detail::ParseToken(cancel_token, &token))
      throw std::invalid_argument("cancel token '" + cancel_token + "' is not 32 hex digits");
  }
  std::vector<std::string> asked;
  const detail::Secret nonce = detail::RandomSecret();
  const std::uint32_t request_id =
      1u + (static_cast<std::uint32_t>(nonce[0]) | nonce[1] << 8 | nonce[2] << 16 | std::uint32_t(nonce[3] & 0x7f) << 24);
  {
    std::lock_guard<std::mutex> lock(impl_->mutex_);
    impl_->replies_.erase(id);
    impl_->asked_[id] = request_id;
    for (const auto& [inst, i] : impl_->instances_)
      if (impl_->AliveLocked(i)) asked.push_back(inst);
  }
  for (const std::string& inst : asked) {  // each instance answers the command addressed to it
    msg::GoalCommand m = MakeCommand(id, impl_->config_, kind, inst, token, request_id);
    impl_->command_w_->write(&m);
  }
  std::unique_lock<std::mutex> lock(impl_->mutex_);
  auto known = [&]() -> const GoalStatusInfo* {
    auto it = impl_->replies_.find(id);
    if (it == impl_->replies_.end()) return nullptr;
    for (const auto& [inst, st] : it->second)
      if (st.code != ReasonCode::kUnknownGoal) return &st;
    return nullptr;
  };
  auto all_answered = [&] {
    auto it = impl_->replies_.find(id);
    return it != impl_->replies_.end() && it->second.size() >= asked.size();
  };
  impl_->cv_.wait_for(lock, timeout, [&] { return known() || all_answered(); });
  if (const GoalStatusInfo* st = known()) return *st;
  auto it = impl_->replies_.find(id);
  if (it == impl_->replies_.end() || it->second.empty()) return std::nullopt;
  return it->second.begin()->second;  // REJECTED unknown_goal
}

std::optional<GoalResult> ExplorationClient::Fetch(const GoalId& id, Duration timeout) {
  const auto deadline = Clock::now() + timeout;
  auto st = Command(id, CommandKind::kFetch, timeout);
  if (!st || !IsTerminal(st->state) || st->state == GoalState::kRejected) return std::nullopt;
  return WaitForResult(id, std::chrono::duration_cast<Duration>(std::max(Clock::duration::zero(), deadline - Clock::now())));
}

std::vector<ServiceDescription> ExplorationClient::Instances() const {
  std::lock_guard<std::mutex> lock(impl_->mutex_);
  std::vector<ServiceDescription> out;
  for (const auto& [id, i] : impl_->instances_)
    if (impl_->AliveLocked(i)) out.push_back(i.desc);
  return out;
}

std::string ExplorationClient::InstanceOf(const GoalId& id) const {
  std::lock_guard<std::mutex> lock(impl_->mutex_);
  auto it = impl_->goal_instance_.find(id);
  return it == impl_->goal_instance_.end() ? std::string() : it->second;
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
    if (impl_->sent_.count(id) && impl_->LostLocked(&id)) {
      GoalStatusInfo s;
      auto it = impl_->status_.find(id);
      if (it != impl_->status_.end()) s = it->second;
      s.id = id;
      s.client_id = impl_->config_.client_id;
      s.state = GoalState::kAborted;
      s.code = ReasonCode::kServiceLost;
      s.message = impl_->LostMessage(id);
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
  for (const auto& [goal, inst] : impl_->goal_instance_)
    if (impl_->LostLocked(&goal)) return true;
  return impl_->LostLocked(nullptr);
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
                                                                const std::string& qos_profile_file,
                                                                const std::string& security_dir,
                                                const TransportConfig& transport) {
  detail::Participant part(domain_id, qos_profile_file.empty() ? DefaultQosProfileFile() : qos_profile_file,
                           "tactex-list", std::function<void(const detail::ParticipantId&)>(), security_dir,
                           transport);
  fdds::DataReader* r =
      part.Reader<msg::ServiceInfoPubSubType>(detail::kServicesTopic, "service_reader", nullptr, ManyInstancesR);
  std::this_thread::sleep_for(listen);
  std::map<std::pair<std::string, std::string>, ServiceDescription> found;  // (name, instance)
  std::map<fdds::InstanceHandle_t, std::pair<std::string, std::string>> handles;
  msg::ServiceInfo m;
  fdds::SampleInfo info;
  while (r->take_next_sample(&m, &info) != detail::ReturnCode_t::RETCODE_NO_DATA) {
    if (info.valid_data && info.instance_state == fdds::ALIVE_INSTANCE_STATE) {
      const auto key = std::make_pair(m.name().to_string(), m.instance().to_string());
      if (m.serving()) found[key] = detail::FromIdl(m);
      else found.erase(key);  // stopping
      handles[info.instance_handle] = key;
    } else if (!info.valid_data) {  // a disposal: the instance stopped
      auto h = handles.find(info.instance_handle);
      if (h != handles.end()) found.erase(h->second);
    }
  }
  std::vector<ServiceDescription> out;
  for (auto& [key, d] : found) out.push_back(d);
  return out;
}

}  // namespace tactex::dds
