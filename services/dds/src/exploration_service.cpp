// The goal server's dispatcher side: start and stop, admission, queue,
// goal runners, retention, announcements (commands: exploration_service_commands.cpp).
#include "exploration_service_impl.hpp"

#include <array>

namespace tactex::dds {

ExplorationService::Impl::Impl(ServiceConfig config, LeveledLogFn log) : config_(std::move(config)), log_(std::move(log)),
    loader_(config_.plugin_paths),
    goals_(detail::DispatchLimits::From(config_)) {
  config_.Validate();
  if (config_.urdf_path.empty()) config_.urdf_path = DefaultUrdfFile();
  if (config_.qos_profile_file.empty()) config_.qos_profile_file = DefaultQosProfileFile();
  if (config_.mesh_dirs.empty()) config_.mesh_dirs = {DefaultModelDir()};
  hand_ = hal::HandDescription::FromUrdfFile(config_.urdf_path);
  limits_.config = &config_;
  for (const std::string& d : config_.mesh_dirs) {
    std::error_code ec;
    const auto c = std::filesystem::weakly_canonical(d, ec);
    if (!ec) limits_.mesh_dirs.push_back(c.string());
  }
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  host_ = host;
  const GoalId r = NewGoalId();
  char hex[9];
  std::snprintf(hex, sizeof hex, "%02x%02x%02x%02x", r[0], r[1], r[2], r[3]);
  instance_ = hex;
  if (config_.ros2_face && !detail::IsRos2NameToken(config_.service_name)) {
    // its names are /tactex/<service>/...: ROS 2 allows letters, digits and '_' in a name token
    config_.ros2_face = false;
    Warn("ROS 2 face off: the service name '" + config_.service_name +
        "' is not a ROS 2 name token (letters, digits and '_', not starting with a digit)");
  }
  if (config_.ros2_face && !config_.security_dir.empty()) {
    // ROS 2 nodes hold no certificate of the service's CA: the face would be
    // a door around DDS Security's ownership
    config_.ros2_face = false;
    Log("ROS 2 face off: the service runs with DDS Security (security_dir)");
  }
  if (config_.goal_isolation == "process") {
    worker_executable_ = config_.worker_executable.empty() ? DefaultWorkerExecutable() : config_.worker_executable;
    if (access(worker_executable_.c_str(), X_OK) != 0)
      throw std::invalid_argument("service config 'worker_executable': '" + worker_executable_ +
                                  "' is not an executable file (goal_isolation: process needs tactex-goal-worker)");
    worker_config_yaml_ = ToYaml(config_);
  }
}

// what the backend builds (its scene capability's kinds, none without one),
// and that it accepts its options: one configuration, no object
void ExplorationService::Impl::ProbeBackend() {
  hal::HardwareHandle hw(loader_.Load(config_.backend));
  limits_.supported_kinds = hw.scene() ? hw.scene()->SupportedKinds() : std::vector<hal::ObjectSpec::Kind>{};
  hal::BackendConfig cfg;
  cfg.hand = hand_;
  cfg.control_period_s = config_.control_period_s;
  cfg.options_yaml = config_.backend_options_yaml;
  const hal::Status st = hw.Configure(cfg);
  if (!st.ok())
    throw std::runtime_error("backend '" + config_.backend + "' rejects its configuration: " + st.ToString());
}

void ExplorationService::Impl::CreateEndpoints() {
  endpoints_ = std::make_unique<detail::ServiceEndpoints>(
      config_,
      [this](const detail::ParticipantId& p) {
        {
          std::lock_guard<std::mutex> lock(lost_mutex_);
          lost_participants_.push_back(p);
        }
        NotifyDispatcher();
      },
      [this] { NotifyDispatcher(); });
  publisher_ = std::make_unique<detail::GoalPublisher>(
      *endpoints_, instance_, config_.backend,
      static_cast<std::size_t>(std::max(0, config_.result_warm_reserve_mb)) << 20,
      [this](const std::string& what) { CountFailedWrite(what); });
  if (config_.ros2_face) {
    ros2_ = std::make_unique<detail::Ros2Face>(
        *endpoints_->part, config_, instance_, *hand_, [this] { NotifyDispatcher(); },
        [this](const std::string& line) { Warn(line); });
    publisher_->SetTap(ros2_.get());
  }
}

void ExplorationService::Impl::Start() {
  if (running_) return;
  if (!store_) {  // durable in state_dir, else in memory (this incarnation's retained results)
    store_ = std::make_unique<detail::GoalStore>(config_.state_dir, config_.service_name);
    if (store_->durable()) {
      const int n = store_->AbortUnfinished("the service restarted while the goal was queued or running");
      Log("goal state in " + store_->path() + (n ? ": " + std::to_string(n) + " goal(s) alive at the last stop "
                                                    "end ABORTED service_restart" : ""));
    }
  }
  ProbeBackend();
  std::string kinds;
  for (auto k : limits_.supported_kinds) kinds += std::string(kinds.empty() ? "" : ", ") + hal::ObjectKindName(k);
  CreateEndpoints();
  stop_dispatch_ = false;
  stop_publish_ = false;
  running_ = true;
  publish_thread_ = std::thread([this] { PublishLoop(); });
  dispatcher_ = std::thread([this] { DispatchLoop(); });
  Announce();
  Log("instance " + instance_ + " serving on domain " + std::to_string(config_.domain_id) + " with backend '" + config_.backend +
      "' (objects: " + kinds + "), up to " + std::to_string(config_.max_concurrent_goals) + " goals at once, " +
      std::to_string(config_.max_queued_goals) + " queued, each goal in " +
      (config_.goal_isolation == "process" ? "its own worker process (" + worker_executable_ + ")"
                                           : std::string("a thread of this process")));
}

void ExplorationService::Impl::Stop() {
  if (!running_.exchange(false)) return;
  stop_dispatch_ = true;
  NotifyDispatcher();
  if (dispatcher_.joinable()) dispatcher_.join();
  for (auto& rec : goals_.TakeQueue())
    EndWithoutRun(rec, GoalState::kAborted, ReasonCode::kShutdown, "service shut down before the goal started");
  for (auto& rec : goals_.Joinable(true)) {
    rec->worker->Abort(ReasonCode::kShutdown, "service shut down while the goal was running");
    rec->thread.join();
    rec->worker_joined = true;
  }
  stop_publish_ = true;
  publisher_->Notify();
  if (publish_thread_.joinable()) publish_thread_.join();
  // give reliable readers the final statuses and results, withdraw the announcement
  ServiceDescription last = Describe();
  last.serving = false;
  endpoints_->Close(detail::ToIdl(last));
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    stats_.malformed_samples = endpoints_->part->malformed();
  }
  publisher_.reset();
  ros2_.reset();
  endpoints_.reset();
  Log("stopped");
}

void ExplorationService::Impl::NotifyDispatcher() {
  {
    std::lock_guard<std::mutex> lock(dispatch_mutex_);
    dispatch_pending_ = true;
  }
  dispatch_cv_.notify_one();
}

void ExplorationService::Impl::DispatchLoop() {
  // the announcement doubles as the service's heartbeat: clients take a
  // silence of ClientConfig::service_lost_after_ms (3 s) as the service lost
  constexpr auto kHeartbeat = std::chrono::milliseconds(1000);
  auto last_beat = Clock::now();
  while (!stop_dispatch_) {
    {
      std::unique_lock<std::mutex> lock(dispatch_mutex_);
      dispatch_cv_.wait_for(lock, std::chrono::milliseconds(200), [this] { return dispatch_pending_; });
      dispatch_pending_ = false;
    }
    if (stop_dispatch_) break;
    // each part's time: a round long enough to silence the heartbeat is
    // named in the log with the part that held it
    std::array<double, 8> ms{};
    auto t = Clock::now();
    auto lap = [&](std::size_t k) {
      const auto now = Clock::now();
      ms[k] = std::chrono::duration<double, std::milli>(now - t).count();
      t = now;
    };
    TakeGoals();
    lap(0);
    TakeCommands();
    lap(1);
    TakeRos2();
    lap(2);
    CancelGoalsOfLostClients();
    lap(3);
    ReapAndStart();
    lap(4);
    SweepRetention();
    lap(5);
    if (Clock::now() - last_beat >= kHeartbeat) {
      const double gap = std::chrono::duration<double, std::milli>(Clock::now() - last_beat).count();
      if (gap > 2000.0)  // the wait and the scheduler count too: what the clients see
        Warn("announcement " + std::to_string(static_cast<int>(gap)) +
             " ms after the last one: clients count the service lost after 3 s without it");
      Announce();
      last_beat = Clock::now();
    }
    lap(6);
    LogDroppedSamples();
    lap(7);
    double total = 0.0;
    for (double v : ms) total += v;
    if (total > 1000.0) {
      static const char* kParts[] = {"goals", "commands", "ros2", "lost clients", "reap/start", "retention",
                                     "announce", "dropped samples"};
      std::string parts;
      for (std::size_t k = 0; k < ms.size(); ++k)
        if (ms[k] >= 1.0) parts += std::string(parts.empty() ? "" : ", ") + kParts[k] + " " +
                                   std::to_string(static_cast<int>(ms[k])) + " ms";
      Warn("dispatcher round took " + std::to_string(static_cast<int>(total)) + " ms (" + parts +
           "): clients count the service lost after 3 s without its announcement");
    }
  }
}

// a peer whose samples the service cannot read learns why from the log
void ExplorationService::Impl::LogDroppedSamples() {
  const std::uint64_t all = endpoints_->part->malformed(), xcdr2 = endpoints_->part->xcdr2();
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    stats_.malformed_samples = all;
  }
  if (xcdr2 > logged_xcdr2_)
    Warn("dropped " + std::to_string(xcdr2 - logged_xcdr2_) +
        " sample(s) written in XCDR2: tactex reads XCDR1 (plain CDR) only; set the peer writer's data "
        "representation to XCDR1 (docs/PROTOCOL.md, data representation)");
  if (all - xcdr2 > logged_malformed_)
    Warn("dropped " + std::to_string(all - xcdr2 - logged_malformed_) + " malformed sample(s) (not the CDR of their type)");
  logged_xcdr2_ = xcdr2;
  logged_malformed_ = all - xcdr2;
}

// the ROS 2 face's requests, as native goals and commands
void ExplorationService::Impl::TakeRos2() {
  if (!ros2_) return;
  std::vector<detail::Ros2Face::GoalIn> goals;
  std::vector<detail::Ros2Face::CommandIn> commands;
  ros2_->Take(&goals, &commands);
  for (const auto& g : goals) HandleGoal(g.request, g.from);
  for (const auto& c : commands) HandleCommand(c.command, c.from);
}

void ExplorationService::Impl::TakeGoals() {
  msg::GoalRequest m;
  fdds::SampleInfo info;
  while (true) {
    const auto rc = endpoints_->goal->take_next_sample(&m, &info);
    if (rc == detail::ReturnCode_t::RETCODE_NO_DATA) break;
    if (rc != detail::ReturnCode_t::RETCODE_OK) continue;  // dropped by the wrapped deserializer
    if (!info.valid_data) continue;
    HandleGoal(m, detail::WriterParticipant(info));
  }
}

void ExplorationService::Impl::HandleGoal(const msg::GoalRequest& m, const detail::ParticipantId& from) {
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.goals_received;
  }
  if (m.service().to_string() != config_.service_name) {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.ignored_samples;
    return;
  }
  // answers carry the client id as sent, valid or not: it is their addressee
  // (the clients' content filter), and the sender looks for its own
  const std::string client = m.client_id().to_string();
  const std::string client_shown = detail::PrintableId(client, false) ? client : std::string("(invalid client id)");
  auto reject = [&](ReasonCode code, const std::string& why) {
    PublishReject(m.goal_id(), client, code, why);
    Log("goal " + ToString(m.goal_id()) + " from " + client_shown + " REJECTED (" + ReasonCodeName(code) + "): " + why);
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.goals_rejected;
  };
  if (AnswerFromStore(m)) return;
  // a pool: another instance's goal (or a previous incarnation's, which this
  // one's store does not know) is not this instance's business
  if (m.instance().to_string() != instance_) {
    if (m.instance().to_string().empty()) {
      reject(ReasonCode::kInvalidField, "instance: empty; a goal names the service instance that runs it "
                                        "(ServiceInfo.instance on " + std::string(detail::kServicesTopic) + ")");
      return;
    }
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.ignored_samples;
    return;
  }
  if (endpoints_->part->secure()) {  // the client id is the sender's certificate CN, not a claim
    const std::string cn = endpoints_->part->CommonNameOf(from);
    if (cn != client) {
      reject(ReasonCode::kInvalidField, "client_id '" + client_shown + "' is not the CN " +
                                            (cn.empty() ? std::string("(unknown)") : "'" + cn + "'") +
                                            " of the certificate its sender authenticated with");
      return;
    }
  }
  switch (goals_.Lookup(m.goal_id(), client)) {
    case detail::GoalDispatcher::Seen::kRedelivery: {  // the original answer stands
      std::lock_guard<std::mutex> slock(stats_mutex_);
      ++stats_.ignored_samples;
      return;
    }
    case detail::GoalDispatcher::Seen::kOtherClient:
      reject(ReasonCode::kDuplicateGoalId, "goal_id: already used by another client");
      return;
    case detail::GoalDispatcher::Seen::kNew: break;
  }
  detail::ValidGoal goal;
  if (auto why = detail::ValidateGoal(m, limits_, &goal)) {
    auto rec = std::make_shared<GoalRecord>();
    rec->id = m.goal_id();
    rec->client_id = client;
    publisher_->Status(rec, GoalState::kRejected, why->code, why->message);
    goals_.AddEnded(rec, true, Clock::now());
    Log("goal " + ToString(m.goal_id()) + " from " + client_shown + " REJECTED (" + ReasonCodeName(why->code) +
        "): " + why->message);
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.goals_rejected;
    return;
  }
  auto rec = std::make_shared<GoalRecord>();
  rec->id = goal.spec.id;
  rec->client_id = goal.client_id;
  rec->client_participant = from;
  rec->scene_name = goal.spec.scene_name;
  std::copy(m.owner_digest().begin(), m.owner_digest().end(), rec->owner_digest.begin());
  const int budget = goal.params.termination.max_steps;
  rec->goal = std::move(goal);
  if (config_.goal_isolation == "process") rec->request = m;
  using Kind = detail::GoalDispatcher::Admission::Kind;
  const detail::GoalDispatcher::Admission a = goals_.Admit(rec, Clock::now());
  if (a.kind == Kind::kQuota || a.kind == Kind::kQueueFull) {
    reject(a.kind == Kind::kQuota ? ReasonCode::kQuota : ReasonCode::kQueueFull, a.why);
    return;
  }
  {
    std::lock_guard<std::mutex> slock(stats_mutex_);
    ++stats_.goals_accepted;
  }
  {  // durable before anyone hears ACCEPTED: never run twice
    std::lock_guard<std::mutex> slock(store_mutex_);
    store_->Accepted(rec->id, rec->client_id);
  }
  if (a.kind == Kind::kCanceledEarly) {
    EndWithoutRun(rec, GoalState::kCanceled, ReasonCode::kNone, "canceled by the client before it arrived");
    Log("goal " + ToString(rec->id) + " from " + rec->client_id + " CANCELED on arrival (its cancel came first)");
    return;
  }
  const bool start = a.kind == Kind::kStart;
  // ACCEPTED is written before the worker exists: nothing can overtake it
  publisher_->Status(rec, GoalState::kAccepted, ReasonCode::kNone, start ? "starting" : "queued", a.queue_position);
  Log("goal " + ToString(rec->id) + " from " + rec->client_id + " ACCEPTED" +
      (rec->scene_name.empty() ? "" : " (scene " + rec->scene_name + ")") + ", budget " + std::to_string(budget) +
      " steps" + (start ? "" : ", queued"));
  if (start) StartWorker(rec);
  Announce();
}

// dispatcher thread
void ExplorationService::Impl::StartWorker(const RecordPtr& rec) {
  auto write_progress = [this, id = rec->id, client = rec->client_id](const exploration::ProgressSample& p,
                                                                     std::uint64_t stamp) {
    msg::Progress m = detail::ToIdl(id, client, p, stamp);
    if (ros2_) ros2_->OnProgress(id, p);
    return endpoints_->progress->write(&m);
  };
  std::function<void(const hal::JointState&)> write_joints;
  if (ros2_) write_joints = [face = ros2_.get(), id = rec->id](const hal::JointState& js) { face->OnJoints(id, js); };
  rec->box = std::make_shared<detail::GoalOutbox>();
  if (rec->request) {
    detail::ProcessEnv env;
    env.worker_executable = worker_executable_;
    env.config_yaml = worker_config_yaml_;
    env.backend = config_.backend;
    env.step_timeout_s = config_.backend_step_timeout_s;
    env.start_timeout_s = config_.backend_start_timeout_s;
    env.write_progress = write_progress;
    env.write_joints = write_joints;
    env.progress_min_interval_ns = static_cast<std::uint64_t>(config_.progress_min_interval_ms * 1e6);
    rec->worker = std::make_unique<detail::GoalProcess>(std::move(*rec->request), rec->scene_name, std::move(env),
                                                        rec->box, [this] { publisher_->Notify(); });
    rec->request.reset();
    rec->goal.reset();
    goals_.Started(rec);
    rec->thread = std::thread([w = rec->worker.get()] { w->Run(); });
    return;
  }
  detail::WorkerEnv env;
  env.hand = hand_;
  env.loader = &loader_;
  env.backend = config_.backend;
  env.backend_options_yaml = config_.backend_options_yaml;
  env.control_period_s = config_.control_period_s;
  env.evaluate_quality = config_.evaluate_quality;
  env.progress_min_interval_ns = static_cast<std::uint64_t>(config_.progress_min_interval_ms * 1e6);
  env.write_progress = write_progress;
  env.write_joints = write_joints;
  rec->worker = std::make_unique<detail::GoalWorker>(std::move(*rec->goal), env, rec->box,
                                                      [this] { publisher_->Notify(); });
  rec->goal.reset();
  goals_.Started(rec);
  rec->thread = std::thread([w = rec->worker.get()] { w->Run(); });
}

void ExplorationService::Impl::ReapAndStart() {
  bool changed = false;
  for (auto& rec : goals_.Joinable(false)) {
    rec->thread.join();
    rec->worker_joined = true;
    changed = true;
  }
  while (RecordPtr rec = goals_.NextToStart()) {
    StartWorker(rec);
    changed = true;
  }
  if (changed) Announce();
}

// ended records leave memory after the retention time (or when too many); the
// store keeps their answers as long (GoalStore::Prune)
void ExplorationService::Impl::SweepRetention() {
  const auto now = Clock::now();
  if (now - last_prune_ >= std::chrono::seconds(1)) {  // the store's answers expire like the records
    last_prune_ = now;
    std::lock_guard<std::mutex> lock(store_mutex_);
    try {
      store_->Prune(config_.max_retained_goals, config_.result_retention_s);
    } catch (const std::exception& e) {
      Error(std::string("goal state store: ") + e.what());
    }
  }
  goals_.Sweep(now);
}

void ExplorationService::Impl::Announce() {
  msg::ServiceInfo info = detail::ToIdl(Describe());
  endpoints_->service->write(&info);
}

ServiceDescription ExplorationService::Impl::Describe() {
  ServiceDescription d;
  d.name = config_.service_name;
  d.instance = instance_;
  d.backend = config_.backend;
  d.host = host_;
  d.pid = static_cast<int>(getpid());
  d.max_concurrent_goals = config_.max_concurrent_goals;
  d.max_queued_goals = config_.max_queued_goals;
  const detail::GoalDispatcher::Load load = goals_.load();
  d.running = load.running;
  d.queued = load.queued;
  return d;
}


const char* LogLevelName(LogLevel l) {
  switch (l) {
    case LogLevel::kDebug: return "debug";
    case LogLevel::kInfo: return "info";
    case LogLevel::kWarn: return "warn";
    case LogLevel::kError: return "error";
  }
  return "info";
}

ExplorationService::ExplorationService(ServiceConfig config, LogFn log)
    : impl_(std::make_unique<Impl>(std::move(config),
                                   log ? LeveledLogFn([log](LogLevel, const std::string& s) { log(s); })
                                       : LeveledLogFn())) {}
ExplorationService::ExplorationService(ServiceConfig config, LeveledLogFn log)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(log))) {}
ExplorationService::~ExplorationService() = default;
void ExplorationService::Start() { impl_->Start(); }
void ExplorationService::Stop() { impl_->Stop(); }
bool ExplorationService::running() const { return impl_->running_; }
const ServiceConfig& ExplorationService::config() const { return impl_->config_; }
ServiceStats ExplorationService::stats() const {
  std::lock_guard<std::mutex> lock(impl_->stats_mutex_);
  return impl_->stats_;
}

}  // namespace tactex::dds
