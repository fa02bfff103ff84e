// Concurrency and crash containment over real DDS (label: reliability):
// concurrent simulation goals identical to their solo runs, a batch through
// the shipped config's two slots, injected backend faults (a SIGSEGV, a hang,
// an exception) that end only their own goal, and the shipped binaries
// (tactex-server, tactex explore) in separate processes.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "dds_test_util.hpp"
#include "tactex/exploration/object_estimate.hpp"

extern char** environ;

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

// bit for bit: the same contacts in the same order
::testing::AssertionResult SameCloud(const std::vector<exploration::ContactPoint>& a,
                                     const std::vector<exploration::ContactPoint>& b) {
  if (a.size() != b.size())
    return ::testing::AssertionFailure() << a.size() << " contacts against " << b.size();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].p_W != b[i].p_W || a[i].pad != b[i].pad || a[i].step != b[i].step)
      return ::testing::AssertionFailure() << "contact " << i << " differs: (" << a[i].p_W.transpose() << ") pad "
                                           << a[i].pad << " step " << a[i].step << " against (" << b[i].p_W.transpose()
                                           << ") pad " << b[i].pad << " step " << b[i].step;
  }
  return ::testing::AssertionSuccess();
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
  // the fault's cycle is the 450th: exploration step 450 - 60 = 390
  EXPECT_LE(last_step, kFaultCycle - 60);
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

// ---- the shipped binaries, each in its own process ----

struct Child {
  pid_t pid = -1;
  bool Alive() const { return pid > 0 && waitpid(pid, nullptr, WNOHANG) == 0; }
  int Wait() const {
    int st = 0;
    waitpid(pid, &st, 0);
    return st;
  }
};

Child Spawn(std::vector<std::string> args, const std::string& log) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  Child c;
  EXPECT_EQ(posix_spawn(&c.pid, argv[0], &fa, nullptr, argv.data(), environ), 0) << args[0];
  posix_spawn_file_actions_destroy(&fa);
  return c;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// tactex-server with these arguments, its log in dir/server.log, once it serves
Child StartServer(const std::string& dir, std::vector<std::string> args) {
  // its goal state in the test's folder, not in the user's ~/.local/state
  if (std::find(args.begin(), args.end(), "--state-dir") == args.end()) {
    args.push_back("--state-dir");
    args.push_back(dir + "/state");
  }
  args.insert(args.begin(), TACTEX_BINARY_DIR "/apps/tactex-server");
  Child server = Spawn(args, dir + "/server.log");
  EXPECT_TRUE(Eventually([&] { return Slurp(dir + "/server.log").find("serving on domain") != std::string::npos; }))
      << Slurp(dir + "/server.log");
  return server;
}

TEST(ShippedBinaries, ServerSurvivesFourConcurrentReceiverExplores) {
  const std::string bin = TACTEX_BINARY_DIR "/apps/";
  const std::string dir = TACTEX_BINARY_DIR "/reliability_cli_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string domain = std::to_string(TestDomain());
  const std::string name = UniqueName("cli");
  Child server = StartServer(
      dir, {"--config", TACTEX_SOURCE_DIR "/config/tactex_service.yaml", "--backend", "sim", "--domain", domain, "--name", name});
  std::vector<Child> clients;
  for (int i = 0; i < 4; ++i) {
    const std::string out = dir + "/explore" + std::to_string(i);
    clients.push_back(Spawn({bin + "tactex", "explore", "--domain", domain, "--service", name, "--scene",
                             "receiver_close_horizontal", "--steps", "400", "--quiet", "--timeout", "300", "--out", out},
                            out + ".log"));
  }
  for (int i = 0; i < 4; ++i) {
    const int st = clients[i].Wait();
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0)
        << "client " << i << ": " << Slurp(dir + "/explore" + std::to_string(i) + ".log");
    EXPECT_TRUE(std::filesystem::exists(dir + "/explore" + std::to_string(i) + "/cloud.pcd"));
  }
  EXPECT_TRUE(server.Alive()) << Slurp(dir + "/server.log");
  kill(server.pid, SIGTERM);
  const int st = server.Wait();
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << Slurp(dir + "/server.log");
  const std::string log = Slurp(dir + "/server.log");
  EXPECT_NE(log.find("4 succeeded"), std::string::npos) << log;
}

TEST(ShippedBinaries, StubServerSurvivesACrashingBackend) {
  const std::string bin = TACTEX_BINARY_DIR "/apps/";
  const std::string dir = TACTEX_BINARY_DIR "/reliability_crash_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string domain = std::to_string(TestDomain());
  const std::string name = UniqueName("crash");
  Child server = StartServer(dir, {"--backend", "stub", "--domain", domain, "--name", name, "--backend-options",
                                   "{time_scale: 0, crash_at_step: 100}"});
  for (int i = 0; i < 2; ++i) {  // the crash, then the service still answers the next one
    const std::string out = dir + "/explore" + std::to_string(i);
    Child c = Spawn({bin + "tactex", "explore", "--domain", domain, "--service", name, "--scene", "sphere_r50_close",
                     "--steps", "500", "--quiet", "--timeout", "120", "--out", out},
                    out + ".log");
    const int st = c.Wait();
    const std::string log = Slurp(out + ".log");
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) != 0) << "an aborted goal exits non-zero: " << log;
    EXPECT_NE(log.find("backend_crash"), std::string::npos) << log;
  }
  EXPECT_TRUE(server.Alive()) << Slurp(dir + "/server.log");
  kill(server.pid, SIGTERM);
  server.Wait();
}


// the processes whose command line names this --parent-pid (workers of a server)
int WorkersOf(pid_t server) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    std::ifstream in(e.path() / "cmdline");
    std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    n += cmd.find("tactex-goal-worker --parent-pid " + std::to_string(server) + " ") != std::string::npos;
  }
  return n;
}

double SecondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string ReportField(const std::string& report, const std::string& key) {
  const auto k = report.find("\"" + key + "\":");
  if (k == std::string::npos) return {};
  auto v = k + key.size() + 3;
  while (v < report.size() && report[v] == ' ') ++v;
  auto e = report.find_first_of(",}\n", v);
  return report.substr(v, e - v);
}

// kill -9 of the server mid-goal: the client notices within its 3 s, writes
// what it has and exits non-zero; the goal's worker dies with the server
TEST(ShippedBinaries, ClientEndsWithPartialOutputsWhenTheServerIsKilled) {
  const std::string bin = TACTEX_BINARY_DIR "/apps/";
  const std::string dir = TACTEX_BINARY_DIR "/reliability_kill_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string domain = std::to_string(TestDomain()), name = UniqueName("kill");
  Child server = StartServer(dir, {"--backend", "stub", "--domain", domain, "--name", name});
  const std::string out = dir + "/explore";
  Child c = Spawn({bin + "tactex", "explore", "--domain", domain, "--service", name, "--scene", "sphere_r50_close",
                   "--quiet", "--out", out},
                  out + ".log");
  // paced at 40 ms a period: contacts come after ~3.5 s
  ASSERT_TRUE(Eventually([&] { return WorkersOf(server.pid) == 1; }, 10s));
  std::this_thread::sleep_for(5s);
  kill(server.pid, SIGKILL);
  const auto killed = Clock::now();
  server.Wait();
  const int st = c.Wait();
  const double took = SecondsSince(killed);
  const std::string log = Slurp(out + ".log");
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 3) << log;
  EXPECT_LT(took, 5.0) << log;
  EXPECT_NE(log.find("ABORTED (service_lost)"), std::string::npos) << log;
  const std::string report = Slurp(out + "/report.json");
  EXPECT_EQ(ReportField(report, "partial"), "true") << report;
  EXPECT_EQ(ReportField(report, "reason"), "\"service_lost\"") << report;
  EXPECT_GT(std::stoi(ReportField(report, "contacts").empty() ? "0" : ReportField(report, "contacts")), 0) << report;
  EXPECT_TRUE(std::filesystem::exists(out + "/cloud.pcd"));
  EXPECT_TRUE(Eventually([&] { return WorkersOf(server.pid) == 0; }, 5s)) << "the worker outlived its server";
  std::printf("kill -9 of the server: the client ended %.2f s later (exit 3, partial outputs)\n", took);
}

// Ctrl-C ends the client within 2 s (cancel, outputs); a second one at once,
// even while the backend hangs and the cancel cannot complete
TEST(ShippedBinaries, CtrlCEndsTheClientWithinTwoSecondsAndASecondOneAtOnce) {
  const std::string bin = TACTEX_BINARY_DIR "/apps/";
  const std::string dir = TACTEX_BINARY_DIR "/reliability_int_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string domain = std::to_string(TestDomain()), name = UniqueName("int");
  Child server = StartServer(dir, {"--backend", "stub", "--domain", domain, "--name", name, "--backend-options",
                                   "{time_scale: 0.25, hang_at_step: 400}", "--step-timeout", "30"});
  auto explore = [&](const std::string& tag) {
    const std::string out = dir + "/" + tag;
    return Spawn({bin + "tactex", "explore", "--domain", domain, "--service", name, "--scene", "sphere_r50_close",
                  "--quiet", "--out", out},
                 out + ".log");
  };
  {  // running: the cancel is answered, the outputs are the service's result
    Child c = explore("once");
    std::this_thread::sleep_for(1500ms);  // 10 ms a period: cycle ~120 of 400
    const auto t0 = Clock::now();
    kill(c.pid, SIGINT);
    const int st = c.Wait();
    EXPECT_LT(SecondsSince(t0), 2.0);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 4) << Slurp(dir + "/once.log");
    EXPECT_TRUE(std::filesystem::exists(dir + "/once/report.json"));
  }
  {  // the backend hangs (cycle 400, ~4 s in): no answer comes, the client writes what it has
    Child c = explore("hung");
    std::this_thread::sleep_for(6s);
    const auto t0 = Clock::now();
    kill(c.pid, SIGINT);
    const int st = c.Wait();
    EXPECT_LT(SecondsSince(t0), 2.0);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 130) << Slurp(dir + "/hung.log");
    EXPECT_EQ(ReportField(Slurp(dir + "/hung/report.json"), "partial"), "true");
  }
  {  // twice: at once
    Child c = explore("twice");
    std::this_thread::sleep_for(6s);
    const auto t0 = Clock::now();
    kill(c.pid, SIGINT);
    std::this_thread::sleep_for(100ms);
    kill(c.pid, SIGINT);
    const int st = c.Wait();
    EXPECT_LT(SecondsSince(t0), 0.6);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 130) << Slurp(dir + "/twice.log");
  }
  EXPECT_TRUE(server.Alive());
  kill(server.pid, SIGKILL);
  server.Wait();
}

// --timeout: cancel, and the outputs of what arrived
TEST(ShippedBinaries, TimeoutWritesPartialOutputs) {
  const std::string bin = TACTEX_BINARY_DIR "/apps/";
  const std::string dir = TACTEX_BINARY_DIR "/reliability_timeout_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string domain = std::to_string(TestDomain()), name = UniqueName("to");
  Child server = StartServer(dir, {"--backend", "stub", "--domain", domain, "--name", name});
  const std::string out = dir + "/explore";
  Child c = Spawn({bin + "tactex", "explore", "--domain", domain, "--service", name, "--scene", "sphere_r50_close",
                   "--quiet", "--timeout", "5", "--out", out},
                  out + ".log");
  const int st = c.Wait();
  const std::string log = Slurp(out + ".log");
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 3) << log;
  EXPECT_NE(log.find("timeout"), std::string::npos) << log;
  const std::string report = Slurp(out + "/report.json");
  EXPECT_EQ(ReportField(report, "partial"), "true") << report;
  EXPECT_GT(std::stoi(ReportField(report, "steps").empty() ? "0" : ReportField(report, "steps")), 0) << report;
  kill(server.pid, SIGTERM);
  server.Wait();
}


// kill -9 of a client mid-goal: its participant's 3 s lease runs out and the
// service cancels its goal (client_lost_policy cancel); with keep, it runs on
class ClientLost : public ::testing::TestWithParam<std::string> {};

TEST_P(ClientLost, AKilledClientsGoalIsCanceledOrKeptByPolicy) {
  const std::string policy = GetParam();
  const std::string bin = TACTEX_BINARY_DIR "/apps/";
  const std::string dir = TACTEX_BINARY_DIR "/reliability_client_" + policy + "_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string domain = std::to_string(TestDomain()), name = UniqueName("cl");
  {
    std::ofstream y(dir + "/service.yaml");
    y << "client_lost_policy: " << policy << "\nbackend_options: {time_scale: 0.25}\n";
  }
  Child server = StartServer(dir, {"--config", dir + "/service.yaml", "--backend", "stub", "--domain", domain, "--name",
                                   name});
  const std::string out = dir + "/explore";
  Child c = Spawn({bin + "tactex", "explore", "--domain", domain, "--service", name, "--scene", "sphere_r50_close",
                   "--steps", "600", "--quiet", "--out", out},
                  out + ".log");
  ASSERT_TRUE(Eventually([&] { return Slurp(dir + "/server.log").find("ACCEPTED") != std::string::npos; }, 10s));
  std::this_thread::sleep_for(1s);
  kill(c.pid, SIGKILL);
  c.Wait();
  const auto killed = Clock::now();
  if (policy == "cancel") {
    EXPECT_TRUE(Eventually([&] { return Slurp(dir + "/server.log").find(" CANCELED") != std::string::npos; }, 10s))
        << Slurp(dir + "/server.log");
    const double took = SecondsSince(killed);
    EXPECT_LT(took, 5.0) << Slurp(dir + "/server.log");
    EXPECT_NE(Slurp(dir + "/server.log").find("left the domain"), std::string::npos);
    std::printf("client killed: its goal CANCELED %.2f s later\n", took);
  } else {
    // 660 periods at 10 ms: the goal ends by itself ~7 s after it started
    EXPECT_TRUE(Eventually([&] { return Slurp(dir + "/server.log").find(" SUCCEEDED") != std::string::npos; }, 30s))
        << Slurp(dir + "/server.log");
    EXPECT_EQ(Slurp(dir + "/server.log").find("canceling"), std::string::npos);
  }
  EXPECT_TRUE(server.Alive());
  kill(server.pid, SIGTERM);
  server.Wait();
}

INSTANTIATE_TEST_SUITE_P(Policy, ClientLost, ::testing::Values("cancel", "keep"),
                         [](const auto& info) { return info.param; });


// a goal to a service name no one serves: the client says so and names the
// services it did find
TEST(ShippedBinaries, AGoalToAnUnknownServiceListsTheServicesFound) {
  const std::string bin = TACTEX_BINARY_DIR "/apps/";
  const std::string dir = TACTEX_BINARY_DIR "/reliability_name_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string domain = std::to_string(TestDomain()), name = UniqueName("named");
  Child server = StartServer(dir, {"--backend", "stub", "--domain", domain, "--name", name});
  const std::string out = dir + "/explore";
  Child c = Spawn({bin + "tactex", "explore", "--domain", domain, "--service", name + "-typo", "--scene",
                   "sphere_r50_close", "--quiet", "--out", out},
                  out + ".log");
  const int st = c.Wait();
  const std::string log = Slurp(out + ".log");
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 2) << log;
  EXPECT_NE(log.find("no service '" + name + "-typo'"), std::string::npos) << log;
  EXPECT_NE(log.find("services seen: "), std::string::npos) << log;
  EXPECT_NE(log.find(name), std::string::npos) << log;
  kill(server.pid, SIGTERM);
  server.Wait();
}


// kill -9 and restart on the same state directory: the goal the old server
// was running is re-delivered by its still-waiting client and answered
// ABORTED service_restart, never run again; a goal that had finished is
// answered from the store with its result
TEST(ShippedBinaries, ARestartedServerNeverRunsAGoalAcceptedBefore) {
  const std::string dir = TACTEX_BINARY_DIR "/reliability_restart_" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string domain = std::to_string(TestDomain()), name = UniqueName("restart");
  const std::vector<std::string> args{"--backend", "stub", "--domain", domain, "--name", name, "--backend-options",
                                      "{time_scale: 0.5}"};
  Child first = StartServer(dir, args);
  ClientConfig cc;
  cc.domain_id = TestDomain();
  cc.service_name = name;
  cc.service_lost_after_ms = 600000;  // this client waits through the restart
  ExplorationClient client(cc);
  ASSERT_TRUE(client.WaitForService(kWait));
  const GoalId done = client.SendGoal(SphereGoal(100));
  auto end_done = client.WaitForEnd(done, kWait);
  ASSERT_TRUE(end_done && end_done->state == GoalState::kSucceeded);
  auto res_done = client.WaitForResult(done, kWait);
  ASSERT_TRUE(res_done.has_value());
  const GoalId running = client.SendGoal(SphereGoal(2500));
  ASSERT_TRUE(Eventually([&] {
    auto st = client.GetStatus(running, 100ms);
    return st && st->state == GoalState::kExecuting;
  }));
  std::this_thread::sleep_for(500ms);
  kill(first.pid, SIGKILL);
  first.Wait();
  std::filesystem::rename(dir + "/server.log", dir + "/server1.log");

  Child second = StartServer(dir, args);
  auto end_running = client.WaitForEnd(running, 30s);
  ASSERT_TRUE(end_running.has_value());
  EXPECT_EQ(end_running->state, GoalState::kAborted);
  EXPECT_EQ(end_running->code, ReasonCode::kServiceRestart) << end_running->message;
  const std::string log = Slurp(dir + "/server.log");
  EXPECT_EQ(log.find(ToString(running) + " from " + client.client_id() + " ACCEPTED"), std::string::npos)
      << "the restarted server ran the old goal again:\n" << log;
  EXPECT_NE(log.find("1 goal(s) alive at the last stop end ABORTED service_restart"), std::string::npos) << log;

  // the finished goal, sent again under the same client id: the stored answer
  ClientConfig again = cc;
  again.client_id = client.client_id();
  ExplorationClient resend(again);
  ASSERT_TRUE(resend.WaitForService(kWait));
  GoalSpec same = SphereGoal(100);
  same.id = done;
  resend.SendGoal(same);
  auto end_again = resend.WaitForEnd(done, 30s);
  ASSERT_TRUE(end_again.has_value());
  EXPECT_EQ(end_again->state, GoalState::kSucceeded);
  auto res_again = resend.WaitForResult(done, 30s);
  ASSERT_TRUE(res_again.has_value());
  EXPECT_TRUE(SameCloud(res_again->cloud, res_done->cloud));
  EXPECT_EQ(Slurp(dir + "/server.log").find(ToString(done) + " from " + client.client_id() + " ACCEPTED"),
            std::string::npos);

  // and new goals run
  const GoalId fresh = client.SendGoal(SphereGoal(50));
  auto end_fresh = client.WaitForEnd(fresh, kWait);
  ASSERT_TRUE(end_fresh.has_value());
  EXPECT_EQ(end_fresh->state, GoalState::kSucceeded);
  kill(second.pid, SIGTERM);
  second.Wait();
}


// kill -9 after a goal finished, restart: `tactex fetch` from another client
// writes the same cloud as the explore that ran it
TEST(ShippedBinaries, FetchAfterARestartWritesTheSameCloud) {
  const std::string bin = TACTEX_BINARY_DIR "/apps/";
  const std::string dir = TACTEX_BINARY_DIR "/reliability_fetch_" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string domain = std::to_string(TestDomain()), name = UniqueName("fetch");
  const std::vector<std::string> args{"--backend", "stub", "--domain", domain, "--name", name, "--backend-options",
                                      "{time_scale: 0}"};
  Child first = StartServer(dir, args);
  Child c = Spawn({bin + "tactex", "explore", "--domain", domain, "--service", name, "--scene", "sphere_r50_close",
                   "--steps", "400", "--quiet", "--out", dir + "/explore"},
                  dir + "/explore.log");
  ASSERT_EQ(c.Wait(), 0) << Slurp(dir + "/explore.log");
  const std::string log = Slurp(dir + "/explore.log");
  const auto g = log.find("goal ");
  ASSERT_NE(g, std::string::npos);
  const std::string goal_id = log.substr(g + 5, 36);
  kill(first.pid, SIGKILL);
  first.Wait();
  std::filesystem::rename(dir + "/server.log", dir + "/server1.log");
  Child second = StartServer(dir, args);
  Child f = Spawn({bin + "tactex", "fetch", "--domain", domain, "--service", name, goal_id, "--out", dir + "/fetched"},
                  dir + "/fetch.log");
  ASSERT_EQ(f.Wait(), 0) << Slurp(dir + "/fetch.log") << Slurp(dir + "/server.log");
  const std::string a = Slurp(dir + "/explore/cloud.pcd"), b = Slurp(dir + "/fetched/cloud.pcd");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b) << "the fetched cloud differs from the explored one";
  EXPECT_EQ(Slurp(dir + "/explore/progress.csv"), Slurp(dir + "/fetched/progress.csv"));
  kill(second.pid, SIGTERM);
  second.Wait();
}

}  // namespace
}  // namespace tactex::dds::test
