// Goal -> progress -> cloud -> result over real DDS, for both backends; the
// backend swap; cancel; late joiners; concurrent goals.
#include <cmath>
#include <thread>

#include "dds_test_util.hpp"

namespace tactex::dds::test {
namespace {

double MaxSurfaceDistance(const hal::ObjectSpec& o, const std::vector<exploration::ContactPoint>& cloud) {
  double worst = 0.0;
  for (const auto& c : cloud) worst = std::max(worst, std::fabs(hal::AnalyticSignedDistance(o, c.p_W)));
  return worst;
}

struct RunLog {
  std::vector<GoalState> states;
  std::vector<std::uint32_t> chunks;
  std::vector<exploration::ReconfigurationEvent::Kind> events;
  std::vector<exploration::ReconfigurationEvent> event_samples;
  int progress = 0;
  GoalResult result;
};

RunLog RunGoal(const std::string& backend, const GoalSpec& goal) {
  ServiceConfig cfg = MakeConfig(backend);
  ExplorationService service(cfg);
  service.Start();
  Recorder rec;
  ExplorationClient client(ClientFor(cfg), rec.Callbacks());
  EXPECT_TRUE(client.WaitForService(kWait));
  const GoalId id = client.SendGoal(goal);
  auto st = client.WaitForEnd(id, kWait);
  EXPECT_TRUE(st.has_value());
  auto res = client.WaitForResult(id, kWait);
  EXPECT_TRUE(res.has_value());
  RunLog run;
  if (!res) return run;
  run.result = *res;
  EXPECT_TRUE(Eventually([&] {
    std::lock_guard<std::mutex> l(rec.m);
    // the client wakes WaitForEnd before it runs the status callback
    const auto& states = rec.states[id];
    return rec.chunks[id].size() == res->cloud_chunks && rec.events[id].size() == res->events.size() &&
           !states.empty() && IsTerminal(states.back());
  })) << "chunks, events or the end state missing";
  std::lock_guard<std::mutex> l(rec.m);
  run.states = rec.states[id];
  run.chunks = rec.chunks[id];
  run.events = rec.events[id];
  run.event_samples = rec.event_samples[id];
  run.progress = rec.progress[id];
  return run;
}

// the service cannot tell which backend it drives: the same goal on the ODE
// simulation and on the stub gives the same protocol sequence, one progress
// row per step, gap-free chunks, paired events and a cloud on the surface
TEST(BackendSwap, SameProtocolForOdeAndStub) {
  const GoalSpec goal = SphereGoal(250);
  const RunLog sim = RunGoal("sim", goal);
  const RunLog stub = RunGoal("stub", goal);
  const std::vector<GoalState> expected{GoalState::kAccepted, GoalState::kExecuting, GoalState::kSucceeded};
  EXPECT_EQ(sim.states, expected);
  EXPECT_EQ(stub.states, expected);
  for (const auto& [backend, r] : {std::pair<std::string, const RunLog*>{"sim", &sim}, {"stub", &stub}}) {
    SCOPED_TRACE(backend);
    EXPECT_EQ(r->result.state, GoalState::kSucceeded) << r->result.message;
    EXPECT_EQ(r->result.backend, backend);
    EXPECT_EQ(r->result.steps, 250);
    EXPECT_GT(r->progress, 0);
    EXPECT_EQ(r->result.history.size(), 250u) << "one progress row per step in the result";
    EXPECT_EQ(r->chunks.size(), r->result.cloud_chunks);
    for (std::size_t i = 0; i < r->chunks.size(); ++i) EXPECT_EQ(r->chunks[i], i);
    // events pair up: every start is followed by its end (or a large one)
    using K = exploration::ReconfigurationEvent::Kind;
    for (std::size_t i = 0; i + 1 < r->events.size(); ++i) {
      if (r->events[i] == K::kSmallStart) {
        EXPECT_TRUE(r->events[i + 1] == K::kSmallEnd || r->events[i + 1] == K::kLargeStart);
      }
      if (r->events[i] == K::kLargeStart) {
        EXPECT_EQ(r->events[i + 1], K::kLargeEnd);
      }
    }
    ASSERT_FALSE(r->result.cloud.empty());
    EXPECT_EQ(static_cast<int>(r->result.cloud.size()), r->result.contacts);
    EXPECT_LT(MaxSurfaceDistance(*goal.object, r->result.cloud), 0.01);
  }
  EXPECT_TRUE(sim.result.has_quality);
}

// Forced deadlocks (every speed below the thresholds; nothing consumed, so
// the stall escalates): a small reconfiguration at step 39, its end at 114, a
// large one at 134 and its end at 184 on both backends. Every event reaches
// the client live, in order, with the fields the result keeps of it.
TEST(BackendSwap, ReconfigurationEventsReachTheClientInOrderWithTheirFields) {
  GoalSpec goal = SphereGoal(200);
  goal.params = {{"field.d_min", 1e-6},           {"field.refine_after_stall_steps", 0},
                 {"deadlock.warmup_steps", 40},    {"deadlock.nu_tcp_min", 10},
                 {"deadlock.nu_tcp_max", 20},      {"deadlock.nu_rcp_min", 10},
                 {"deadlock.nu_rcp2_min", 1e-9},   {"deadlock.refractory_steps", 20},
                 {"deadlock.stall_steps", 100},    {"deadlock.stall_min_clusters", 100000}};
  using K = exploration::ReconfigurationEvent::Kind;
  for (const std::string backend : {"sim", "stub"}) {
    SCOPED_TRACE(backend);
    const RunLog r = RunGoal(backend, goal);
    ASSERT_EQ(r.result.state, GoalState::kSucceeded) << r.result.message;
    EXPECT_EQ(r.result.reconfigurations_small, 1);
    EXPECT_EQ(r.result.reconfigurations_large, 1);
    const std::vector<K> kinds{K::kSmallStart, K::kSmallEnd, K::kLargeStart, K::kLargeEnd};
    EXPECT_EQ(r.events, kinds);
    ASSERT_EQ(r.event_samples.size(), r.result.events.size());
    int last_step = -1;
    for (std::size_t i = 0; i < r.event_samples.size(); ++i) {
      const auto& live = r.event_samples[i];
      const auto& kept = r.result.events[i];
      EXPECT_EQ(live.kind, kept.kind) << "event " << i;
      EXPECT_EQ(live.step, kept.step) << "event " << i;
      EXPECT_EQ(live.time_s, kept.time_s) << "event " << i;
      EXPECT_EQ(live.nu_tcp, kept.nu_tcp) << "event " << i;
      EXPECT_EQ(live.nu_rcp, kept.nu_rcp) << "event " << i;
      EXPECT_GT(live.step, last_step) << "in step order";
      last_step = live.step;
      EXPECT_GT(live.time_s, 0.0);
      // a start is called by speeds below their thresholds (all forced below)
      if (live.kind == K::kSmallStart || live.kind == K::kLargeStart) {
        EXPECT_LT(live.nu_tcp, 10.0);
        EXPECT_LT(live.nu_rcp, 10.0);
      }
    }
    ASSERT_EQ(r.event_samples.size(), 4u);
    EXPECT_EQ(r.event_samples[0].step, 39);
    EXPECT_EQ(r.event_samples[2].step, 134);
  }
}

TEST(Protocol, CancelMidRunEndsCanceledWithPartialCloud) {
  ServiceConfig cfg = MakeConfig("stub");
  cfg.backend_options_yaml = "time_scale: 0.5";  // 20 ms per step: time to cancel
  ExplorationService service(cfg);
  service.Start();
  Recorder rec;
  ExplorationClient client(ClientFor(cfg), rec.Callbacks());
  ASSERT_TRUE(client.WaitForService(kWait));
  const GoalId id = client.SendGoal(SphereGoal(3000));
  ASSERT_TRUE(Eventually([&] {
    std::lock_guard<std::mutex> l(rec.m);
    return !rec.points[id].empty();
  })) << "no contacts before the cancel";
  client.Cancel(id);
  auto st = client.WaitForEnd(id, kWait);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state, GoalState::kCanceled);
  auto res = client.WaitForResult(id, kWait);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->state, GoalState::kCanceled);
  EXPECT_LT(res->steps, 3000);
  EXPECT_FALSE(res->cloud.empty());
  // the client wakes WaitForEnd before it runs the status callback
  EXPECT_TRUE(Eventually([&] {
    std::lock_guard<std::mutex> l(rec.m);
    return !rec.states[id].empty() && IsTerminal(rec.states[id].back());
  }));
  std::lock_guard<std::mutex> l(rec.m);
  const auto& s = rec.states[id];
  EXPECT_NE(std::find(s.begin(), s.end(), GoalState::kCanceling), s.end()) << "every transition is delivered";
  EXPECT_EQ(s.back(), GoalState::kCanceled);
}

TEST(Protocol, CancelAllOfClient) {
  ServiceConfig cfg = MakeConfig("stub", 1, 4);
  cfg.backend_options_yaml = "time_scale: 0.5";
  ExplorationService service(cfg);
  service.Start();
  ExplorationClient client(ClientFor(cfg));
  ASSERT_TRUE(client.WaitForService(kWait));
  const GoalId a = client.SendGoal(SphereGoal(3000));
  const GoalId b = client.SendGoal(SphereGoal(3000));  // queued behind a
  ASSERT_TRUE(Eventually([&] {
    auto s = client.GetStatus(b, 10ms);
    return s && s->state == GoalState::kAccepted;
  }));
  client.CancelAll();
  for (const GoalId& id : {a, b}) {
    auto st = client.WaitForEnd(id, kWait);
    ASSERT_TRUE(st);
    EXPECT_EQ(st->state, GoalState::kCanceled);
  }
}

TEST(Protocol, LateJoinerFetchesTheFinalStatusAndResultTwice) {
  ServiceConfig cfg = MakeConfig("stub");
  ExplorationService service(cfg);
  service.Start();
  GoalId id;
  std::size_t points = 0;
  {
    ExplorationClient client(ClientFor(cfg));
    ASSERT_TRUE(client.WaitForService(kWait));
    id = client.SendGoal(SphereGoal(150));
    auto res = client.WaitForResult(id, kWait);
    ASSERT_TRUE(res);
    points = res->cloud.size();
  }
  for (int i = 0; i < 2; ++i) {  // the result can be fetched more than once
    ExplorationClient late(ClientFor(cfg));
    ASSERT_TRUE(late.WaitForService(kWait));
    // another client's goal reaches a late joiner only when it asks
    EXPECT_FALSE(late.WaitForResult(id, std::chrono::milliseconds(300)));
    auto st = late.Command(id, CommandKind::kStatus, kWait);
    ASSERT_TRUE(st);
    EXPECT_EQ(st->state, GoalState::kSucceeded);
    EXPECT_TRUE(st->reply);
    EXPECT_EQ(st->client_id, late.client_id()) << "a reply is addressed to the asking client";
    EXPECT_NE(st->owner, late.client_id());
    auto res = late.Fetch(id, kWait);
    ASSERT_TRUE(res);
    EXPECT_EQ(res->cloud.size(), points);
  }
}

TEST(Protocol, TwoConcurrentGoalsCompleteWithTheirOwnClouds) {
  ServiceConfig cfg = MakeConfig("stub", 2, 0);
  cfg.backend_options_yaml = "time_scale: 0.1";
  ExplorationService service(cfg);
  service.Start();
  Recorder rec;
  ExplorationClient client(ClientFor(cfg), rec.Callbacks());
  ASSERT_TRUE(client.WaitForService(kWait));
  GoalSpec big = SphereGoal(400);
  // a different object; on the kinematic stub the small sphere from above
  // stalls before its first contact (docs/RESULTS.md, known problems)
  GoalSpec small;
  const scenes::Scene s = scenes::LoadScene("cylinder_r30_l90_close_horizontal");
  small.object = s.object;
  small.scene_name = s.name;
  small.max_steps = 400;
  const GoalId a = client.SendGoal(big), b = client.SendGoal(small);
  auto ra = client.WaitForResult(a, kWait), rb = client.WaitForResult(b, kWait);
  ASSERT_TRUE(ra && rb);
  EXPECT_EQ(ra->state, GoalState::kSucceeded);
  EXPECT_EQ(rb->state, GoalState::kSucceeded);
  ASSERT_FALSE(ra->cloud.empty());
  ASSERT_FALSE(rb->cloud.empty());
  EXPECT_LT(MaxSurfaceDistance(*big.object, ra->cloud), 0.01);
  EXPECT_LT(MaxSurfaceDistance(*small.object, rb->cloud), 0.01);
  EXPECT_EQ(ra->scene_name, "sphere_r50_close");
  EXPECT_EQ(rb->scene_name, "cylinder_r30_l90_close_horizontal");
}

// The keyed topics keep one live instance per retained goal; the readers'
// default resource limits (10 instances) silently lost everything of the
// 11th goal on.
TEST(Protocol, MoreGoalsThanDefaultInstanceLimitAllGetStatusAndResult) {
  ServiceConfig cfg = MakeConfig("stub", 2, 16);
  ExplorationService service(cfg);
  service.Start();
  Recorder rec;
  ExplorationClient client(ClientFor(cfg), rec.Callbacks());
  ASSERT_TRUE(client.WaitForService(kWait));
  constexpr int kGoals = 14;
  for (int i = 0; i < kGoals; ++i) {
    const GoalId id = client.SendGoal(SphereGoal(150));
    auto st = client.WaitForEnd(id, kWait);
    ASSERT_TRUE(st.has_value()) << "goal " << i;
    EXPECT_EQ(st->state, GoalState::kSucceeded) << "goal " << i;
    auto res = client.WaitForResult(id, kWait);
    ASSERT_TRUE(res.has_value()) << "goal " << i;
    EXPECT_EQ(res->steps, 150) << "goal " << i;
    EXPECT_TRUE(Eventually([&] {
      std::lock_guard<std::mutex> l(rec.m);
      return rec.chunks[id].size() == res->cloud_chunks && rec.events[id].size() == res->events.size();
    })) << "goal " << i << ": chunks or events missing";
  }
}

}  // namespace
}  // namespace tactex::dds::test

namespace tactex::dds::test {
namespace {

TEST(Protocol, LiveProgressIsDecimatedToTheConfiguredRateAndEndsWithTheLastStep) {
  ServiceConfig cfg = MakeConfig("stub");  // unpaced: thousands of steps per second
  cfg.progress_min_interval_ms = 200.0;
  ExplorationService service(cfg);
  service.Start();
  Recorder rec;
  ExplorationClient client(ClientFor(cfg), rec.Callbacks());
  ASSERT_TRUE(client.WaitForService(kWait));
  const GoalId id = client.SendGoal(SphereGoal(400));
  auto res = client.WaitForResult(id, kWait);
  ASSERT_TRUE(res);
  ASSERT_EQ(res->state, GoalState::kSucceeded) << res->message;
  EXPECT_EQ(res->history.size(), 400u) << "the result keeps every step's row";
  EXPECT_TRUE(Eventually([&] {
    std::lock_guard<std::mutex> l(rec.m);
    return rec.last_progress_step[id] == res->steps;
  })) << "the last step's progress was held back and never sent";
  std::lock_guard<std::mutex> l(rec.m);
  // first step, one per 200 ms of the run, the last step
  const int allowed = 2 + static_cast<int>(res->wall_time_s / 0.2) + 1;
  EXPECT_GE(rec.progress[id], 2);
  EXPECT_LE(rec.progress[id], allowed) << "run took " << res->wall_time_s << " s";
}

TEST(ServiceConfigProgress, IntervalIsBounded) {
  EXPECT_EQ(ParseServiceConfig("progress_min_interval_ms: 0").progress_min_interval_ms, 0.0);
  for (const char* bad : {"progress_min_interval_ms: -1", "progress_min_interval_ms: 5000",
                          "progress_min_interval_ms: .nan"}) {
    try {
      ParseServiceConfig(bad).Validate();
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("progress_min_interval_ms"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("[0, 1000]"), std::string::npos) << e.what();
    }
  }
}

TEST(Protocol, ShutdownAbortsTheRunningGoalWithAReasonAndFlushesItsResult) {
  ServiceConfig cfg = MakeConfig("stub");
  cfg.backend_options_yaml = "time_scale: 0.5";  // 20 ms per step: still running at Stop()
  auto service = std::make_unique<ExplorationService>(cfg);
  service->Start();
  Recorder rec;
  ExplorationClient client(ClientFor(cfg), rec.Callbacks());
  ASSERT_TRUE(client.WaitForService(kWait));
  const GoalId id = client.SendGoal(SphereGoal(3000));
  ASSERT_TRUE(Eventually([&] {
    std::lock_guard<std::mutex> l(rec.m);
    return rec.progress[id] > 20;
  })) << "the goal never ran";
  service->Stop();
  auto st = client.WaitForEnd(id, kWait);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state, GoalState::kAborted);
  EXPECT_EQ(st->code, ReasonCode::kShutdown);
  auto res = client.WaitForResult(id, kWait);
  ASSERT_TRUE(res) << "the result was not flushed before the service went away";
  EXPECT_EQ(res->state, GoalState::kAborted);
  EXPECT_LT(res->steps, 3000);
}

TEST(Protocol, ResultsExpireAfterTheRetentionTime) {
  ServiceConfig cfg = MakeConfig("stub");
  cfg.result_retention_s = 1.0;
  ExplorationService service(cfg);
  service.Start();
  GoalId id{};
  {
    ExplorationClient client(ClientFor(cfg));
    ASSERT_TRUE(client.WaitForService(kWait));
    id = client.SendGoal(SphereGoal(20));
    auto st = client.WaitForEnd(id, kWait);
    ASSERT_TRUE(st);
    EXPECT_EQ(st->state, GoalState::kSucceeded);
    ASSERT_TRUE(client.WaitForResult(id, kWait)) << "readable while retained";
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(3000));
  ExplorationClient late(ClientFor(cfg));
  ASSERT_TRUE(late.WaitForService(kWait));
  auto st = late.Command(id, CommandKind::kStatus, kWait);
  ASSERT_TRUE(st) << "every instance answers a status query";
  EXPECT_EQ(st->code, ReasonCode::kUnknownGoal) << "status outlived its retention time";
  EXPECT_FALSE(late.Fetch(id, kWait));
}

}  // namespace
}  // namespace tactex::dds::test
