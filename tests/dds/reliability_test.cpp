// Concurrency and crash containment over real DDS (label: reliability):
// concurrent simulation goals identical to their solo runs, a batch through
// the shipped config's two slots, injected backend faults (a SIGSEGV, an
// abort, a hang, an exception) that end only their own goal, the watchdog,
// retention turnover. The shipped binaries: shipped_binaries_test.cpp.
#include <cmath>
#include <deque>
#include <thread>

#include "dds_test_util.hpp"
#include "tactex/exploration/object_estimate.hpp"

namespace tactex::dds::test {
namespace {

using Clock = std::chrono::steady_clock;

ServiceConfig ShippedConfig(const std::string& backend) {
  ServiceConfig c = LoadServiceConfig(TACTEX_SOURCE_DIR "/config/tactex_service.yaml");
  c.service_name = UniqueName("rel");
  c.domain_id = TestDomain();
  c.backend = backend;
  c.plugin_paths = {TACTEX_PLUGIN_BUILD_DIR};
  return c;
}

GoalSpec SceneGoal(const std::string& scene, int steps) {
  GoalSpec g;
  const scenes::Scene s = scenes::LoadScene(scene);
  g.object = s.object;
  if (s.object.kind == hal::ObjectSpec::Kind::kMesh) g.estimate = exploration::EstimateFromMeshFile(s.object);
  g.scene_name = s.name;
  g.max_steps = steps;
  return g;
}

struct Outcome {
  GoalId id{};
  GoalStatusInfo end;
  GoalResult result;
};

// sends the goals with at most `window` unfinished at a time; waits for each
// goal's end and result
std::vector<Outcome> RunWindow(ExplorationClient& client, const std::vector<GoalSpec>& goals, std::size_t window) {
  std::vector<Outcome> out(goals.size());
  std::deque<std::size_t> open;
  auto finish = [&](std::size_t i) {
    auto st = client.WaitForEnd(out[i].id, kWait);
    EXPECT_TRUE(st.has_value()) << "goal " << i << " got no final state";
    if (st) out[i].end = *st;
    auto r = client.WaitForResult(out[i].id, kWait);
    EXPECT_TRUE(r.has_value()) << "goal " << i << " got no result";
    if (r) out[i].result = std::move(*r);
  };
  for (std::size_t i = 0; i < goals.size(); ++i) {
    if (open.size() >= window) {
      finish(open.front());
      open.pop_front();
    }
    out[i].id = client.SendGoal(goals[i]);
    open.push_back(i);
  }
  for (std::size_t i : open) finish(i);
  return out;
}

// process: the shipped default; thread: several ODE worlds stepped in one
// process (per-world threading implementation, locked dRand and trimesh cache)
class SideBySide : public ::testing::TestWithParam<std::string> {};

TEST_P(SideBySide, SimGoalsMatchTheirSoloRunsBitForBit) {
  ServiceConfig cfg = ShippedConfig("sim");
  ASSERT_EQ(cfg.max_concurrent_goals, 2) << "the shipped config runs two goals at once";
  ASSERT_EQ(cfg.goal_isolation, "process");
  cfg.goal_isolation = GetParam();
  ExplorationService service(cfg);
  service.Start();
  ExplorationClient client(ClientFor(cfg));
  ASSERT_TRUE(client.WaitForService(kWait));
  // the receiver mesh is the scene whose concurrent runs crashed the service
  const std::vector<GoalSpec> goals{SceneGoal("receiver_close_horizontal", 300), SceneGoal("receiver_medium_45deg", 300),
                                    SceneGoal("sphere_r50_close", 300), SceneGoal("cylinder_r40_l40_close_vertical", 300)};
  std::vector<Outcome> solo;
  for (const auto& g : goals) solo.push_back(RunWindow(client, {g}, 1).front());
  for (std::size_t i = 0; i < goals.size(); ++i) {
    ASSERT_EQ(solo[i].end.state, GoalState::kSucceeded) << solo[i].end.message;
    ASSERT_FALSE(solo[i].result.cloud.empty()) << goals[i].scene_name;
  }
  for (std::size_t n : {2u, 4u}) {
    const std::vector<GoalSpec> batch(goals.begin(), goals.begin() + static_cast<long>(n));
    const std::vector<Outcome> together = RunWindow(client, batch, n);
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(together[i].end.state, GoalState::kSucceeded) << n << " at once, " << goals[i].scene_name << ": "
                                                             << together[i].end.message;
      EXPECT_TRUE(SameCloud(together[i].result.cloud, solo[i].result.cloud))
          << n << " at once, " << goals[i].scene_name;
      EXPECT_EQ(together[i].result.steps, solo[i].result.steps);
    }
  }
  EXPECT_TRUE(service.running());
  // the service counts a goal just after its end state went out
  EXPECT_TRUE(Eventually([&] { return service.stats().goals_succeeded == 10u; }, 10s));
  EXPECT_EQ(service.stats().goals_aborted, 0u);
}

INSTANTIATE_TEST_SUITE_P(Isolation, SideBySide, ::testing::Values("process", "thread"),
                         [](const auto& info) { return info.param; });

TEST(Concurrency, TwentySimGoalsThroughTheShippedTwoSlots) {
  ServiceConfig cfg = ShippedConfig("sim");
  ExplorationService service(cfg);
  service.Start();
  ExplorationClient client(ClientFor(cfg));
  ASSERT_TRUE(client.WaitForService(kWait));
  std::vector<GoalSpec> goals;
  const char* scenes[] = {"receiver_close_horizontal", "sphere_r32_close", "cylinder_r30_l90_close_horizontal",
                          "receiver_distant_vertical"};
  for (int i = 0; i < 20; ++i) goals.push_back(SceneGoal(scenes[i % 4], 150));
  // all twenty in flight but the queue's bound: 2 running + 8 queued
  const std::vector<Outcome> out =
      RunWindow(client, goals, static_cast<std::size_t>(cfg.max_concurrent_goals + cfg.max_queued_goals));
  int ok = 0;
  for (const auto& o : out) {
    EXPECT_EQ(o.end.state, GoalState::kSucceeded) << o.end.message;
    ok += o.end.state == GoalState::kSucceeded && o.result.steps == 150;
  }
  EXPECT_EQ(ok, 20);
  EXPECT_EQ(service.stats().goals_aborted, 0u);
  EXPECT_EQ(service.stats().goals_rejected, 0u);
}

// One injected fault per run. Goal A (long) reaches the faulty control period;
// goal B starts while A runs and ends before its own run could reach it, so it
// runs beside A's fault; goal C is sent after A's end.
struct Fault {
  const char* option;
  ReasonCode code;
  const char* message_part;
};

class InjectedFault : public ::testing::TestWithParam<Fault> {};

TEST_P(InjectedFault, EndsOnlyItsOwnGoalWithTheReasonAndThePartialCloud) {
  const Fault f = GetParam();
  constexpr int kFaultCycle = 450;  // stub cycles, the 60-period start-pose move included
  constexpr double kStepTimeout = 1.0;
  ServiceConfig cfg = MakeConfig("stub", 2, 4);
  cfg.backend_options_yaml = std::string("{time_scale: 0.05, ") + f.option + ": " + std::to_string(kFaultCycle) + "}";
  cfg.backend_step_timeout_s = kStepTimeout;
  ExplorationService service(cfg);
  service.Start();
  Recorder rec;
  ExplorationClient client(ClientFor(cfg), rec.Callbacks());
  ASSERT_TRUE(client.WaitForService(kWait));

  const GoalId a = client.SendGoal(SphereGoal(2500));
  ASSERT_TRUE(Eventually([&] {
    std::lock_guard<std::mutex> l(rec.m);
    return rec.last_progress_step[a] >= 150;
  })) << "goal A never got going";
  const GoalId b = client.SendGoal(SphereGoal(250));  // 310 cycles < kFaultCycle
  int last_step = -1;  // A's last progress before the fault
  auto end_a = client.WaitForEnd(a, kWait);
  ASSERT_TRUE(end_a.has_value());
  EXPECT_EQ(end_a->state, GoalState::kAborted);
  EXPECT_EQ(end_a->code, f.code) << ReasonCodeName(end_a->code) << ": " << end_a->message;
  EXPECT_NE(end_a->message.find(f.message_part), std::string::npos) << end_a->message;
  {
    std::lock_guard<std::mutex> l(rec.m);
    last_step = rec.last_progress_step[a];
  }
  // the fault's cycle is the 450th: exploration step 450 - 60 = 390; a fault
  // status (the thrown exception, caught by the handle's barrier) ends the
  // loop after that step's row, 391
  EXPECT_LE(last_step, kFaultCycle - 60 + 1);
  EXPECT_GE(last_step, kFaultCycle - 60 - 10);  // the worker sends every 10 ms (5 stub cycles here)
  auto res_a = client.WaitForResult(a, kWait);
  ASSERT_TRUE(res_a.has_value());
  EXPECT_EQ(res_a->state, GoalState::kAborted);
  EXPECT_GT(res_a->contacts, 0) << "the partial cloud of the goal so far";
  EXPECT_EQ(static_cast<int>(res_a->cloud.size()), res_a->contacts);
  EXPECT_GE(res_a->steps, kFaultCycle - 60 - 10);
  EXPECT_FALSE(res_a->history.empty());
  EXPECT_TRUE(Eventually([&] {
    std::lock_guard<std::mutex> l(rec.m);
    return static_cast<int>(rec.points[a].size()) == res_a->contacts;
  })) << "the streamed cloud reaches the client too";

  auto end_b = client.WaitForEnd(b, kWait);
  ASSERT_TRUE(end_b.has_value());
  EXPECT_EQ(end_b->state, GoalState::kSucceeded) << end_b->message;
  const auto res_b = client.WaitForResult(b, kWait);
  ASSERT_TRUE(res_b.has_value());
  EXPECT_EQ(res_b->steps, 250);

  const GoalId c = client.SendGoal(SphereGoal(200));
  auto end_c = client.WaitForEnd(c, kWait);
  ASSERT_TRUE(end_c.has_value());
  EXPECT_EQ(end_c->state, GoalState::kSucceeded) << end_c->message;
  EXPECT_TRUE(service.running());
  std::printf("%s: A ended %s after %d steps with %d contacts\n", f.option, ReasonCodeName(end_a->code), last_step,
              res_a->contacts);
}

INSTANTIATE_TEST_SUITE_P(
    Stub, InjectedFault,
    ::testing::Values(Fault{"crash_at_step", ReasonCode::kBackendCrash, "killed by signal 11"},
                      Fault{"abort_at_step", ReasonCode::kBackendCrash, "killed by signal 6"},
                      Fault{"hang_at_step", ReasonCode::kBackendTimeout, "watchdog"},
                      Fault{"throw_at_step", ReasonCode::kBackendFault, "injected exception at cycle 450"}),
    [](const auto& info) { return std::string(info.param.option).substr(0, 5); });

TEST(Watchdog, AHangEndsTheGoalWithinTheDeadline) {
  constexpr double kStepTimeout = 1.5;
  ServiceConfig cfg = MakeConfig("stub", 1, 2);
  cfg.backend_options_yaml = "{time_scale: 0, hang_at_step: 100}";
  cfg.backend_step_timeout_s = kStepTimeout;
  ExplorationService service(cfg);
  service.Start();
  ExplorationClient client(ClientFor(cfg));
  ASSERT_TRUE(client.WaitForService(kWait));
  const auto t0 = Clock::now();
  const GoalId a = client.SendGoal(SphereGoal(1000));
  auto end = client.WaitForEnd(a, kWait);
  const double took = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_TRUE(end.has_value());
  EXPECT_EQ(end->code, ReasonCode::kBackendTimeout) << end->message;
  // unpaced, 100 cycles take well under a second: the rest is the deadline
  EXPECT_GE(took, kStepTimeout);
  EXPECT_LT(took, kStepTimeout + 5.0);
  std::printf("hang at cycle 100: ABORTED backend_timeout %.2f s after the goal was sent (deadline %.1f s)\n", took,
              kStepTimeout);
}

// Ended goals leave the writers' histories when retention drops them (by
// count here): a long-lived service keeps answering beyond the instance
// budget its writers were sized with (max_retained + slots + queue + 64).
TEST(Retention, ServiceKeepsAnsweringLongAfterTheRetainedGoalsTurnedOver) {
  ServiceConfig cfg = MakeConfig("stub", 2, 4);
  cfg.max_retained_goals = 5;
  cfg.goal_isolation = "thread";  // the same service code, 0.05 s per goal
  ExplorationService service(cfg);
  service.Start();
  ExplorationClient client(ClientFor(cfg));
  ASSERT_TRUE(client.WaitForService(kWait));
  int ended = 0, results = 0;
  for (int i = 0; i < 120; ++i) {
    const GoalId id = client.SendGoal(SphereGoal(5));
    auto st = client.WaitForEnd(id, 10s);
    auto r = client.WaitForResult(id, 10s);
    ended += st.has_value() && st->state == GoalState::kSucceeded;
    results += r.has_value();
    if (!st || !r) ADD_FAILURE() << "goal " << i << (st ? " got no result" : " got no final state");
    if (!st) break;
  }
  EXPECT_EQ(ended, 120);
  EXPECT_EQ(results, 120);
  EXPECT_EQ(service.stats().failed_writes, 0u);
}

}  // namespace
}  // namespace tactex::dds::test
