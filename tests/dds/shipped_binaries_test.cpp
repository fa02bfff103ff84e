// The shipped binaries, each in its own process (label: reliability): a
// server that survives concurrent and crashing goals, kill -9 of the server
// or of a client mid-goal, Ctrl-C, --timeout, an unknown service name, a
// restart on the same state directory, fetch after a restart.
#include <thread>

#include "process_util.hpp"

namespace tactex::dds::test {
namespace {

TEST(ShippedBinaries, ServerSurvivesFourConcurrentReceiverExplores) {
  const BinaryTest t("cli");
  const std::string &bin = t.bin, &dir = t.dir, &domain = t.domain, &name = t.name;
  Child server = t.StartServer(
      {"--config", TACTEX_SOURCE_DIR "/config/tactex_service.yaml", "--backend", "sim", "--domain", domain, "--name", name});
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
  const BinaryTest t("crash");
  const std::string &bin = t.bin, &dir = t.dir, &domain = t.domain, &name = t.name;
  Child server = t.StartServer({"--backend", "stub", "--domain", domain, "--name", name, "--backend-options",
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


// kill -9 of the server mid-goal: the client notices within its 3 s, writes
// what it has and exits non-zero; the goal's worker dies with the server
TEST(ShippedBinaries, ClientEndsWithPartialOutputsWhenTheServerIsKilled) {
  const BinaryTest t("kill");
  const std::string &bin = t.bin, &dir = t.dir, &domain = t.domain, &name = t.name;
  Child server = t.StartServer({"--backend", "stub", "--domain", domain, "--name", name});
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
  const BinaryTest t("int");
  const std::string &bin = t.bin, &dir = t.dir, &domain = t.domain, &name = t.name;
  Child server = t.StartServer({"--backend", "stub", "--domain", domain, "--name", name, "--backend-options",
                                   "{time_scale: 0.25, hang_at_step: 400}", "--step-timeout", "30"});
  auto explore = [&](const std::string& tag) {
    const std::string out = dir + "/" + tag;
    return Spawn({bin + "tactex", "explore", "--domain", domain, "--service", name, "--scene", "sphere_r50_close",
                  "--quiet", "--out", out},
                 out + ".log");
  };
  auto sent = [&](const std::string& tag) {  // the goal is out (the client may start slowly under load)
    return Eventually([&] { return Slurp(dir + "/" + tag + ".log").find("sent to") != std::string::npos; }, 30s);
  };
  {  // running: the cancel is answered, the outputs are the service's result
    Child c = explore("once");
    ASSERT_TRUE(sent("once")) << Slurp(dir + "/once.log");
    std::this_thread::sleep_for(1000ms);  // 10 ms a period: cycle ~100 of 400
    const auto t0 = Clock::now();
    kill(c.pid, SIGINT);
    const int st = c.Wait();
    EXPECT_LT(SecondsSince(t0), 2.0);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 4) << Slurp(dir + "/once.log");
    EXPECT_TRUE(std::filesystem::exists(dir + "/once/report.json"));
  }
  {  // the backend hangs (cycle 400, ~4 s in): no answer comes, the client writes what it has
    Child c = explore("hung");
    ASSERT_TRUE(sent("hung")) << Slurp(dir + "/hung.log");
    std::this_thread::sleep_for(5s);
    const auto t0 = Clock::now();
    kill(c.pid, SIGINT);
    const int st = c.Wait();
    EXPECT_LT(SecondsSince(t0), 2.0);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 130) << Slurp(dir + "/hung.log");
    EXPECT_EQ(ReportField(Slurp(dir + "/hung/report.json"), "partial"), "true");
  }
  {  // twice: at once
    Child c = explore("twice");
    ASSERT_TRUE(sent("twice")) << Slurp(dir + "/twice.log");
    std::this_thread::sleep_for(5s);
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
  const BinaryTest t("timeout");
  const std::string &bin = t.bin, &dir = t.dir, &domain = t.domain, &name = t.name;
  Child server = t.StartServer({"--backend", "stub", "--domain", domain, "--name", name});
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
  const BinaryTest t("client_" + policy);
  const std::string &bin = t.bin, &dir = t.dir, &domain = t.domain, &name = t.name;
  {
    std::ofstream y(dir + "/service.yaml");
    y << "client_lost_policy: " << policy << "\nbackend_options: {time_scale: 0.25}\n";
  }
  Child server = t.StartServer({"--config", dir + "/service.yaml", "--backend", "stub", "--domain", domain, "--name",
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
  const BinaryTest t("name");
  const std::string &bin = t.bin, &dir = t.dir, &domain = t.domain, &name = t.name;
  Child server = t.StartServer({"--backend", "stub", "--domain", domain, "--name", name});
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
  const BinaryTest t("restart");
  const std::string &dir = t.dir, &domain = t.domain, &name = t.name;
  const std::vector<std::string> args{"--backend", "stub", "--domain", domain, "--name", name, "--backend-options",
                                      "{time_scale: 0.5}"};
  Child first = t.StartServer(args);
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

  Child second = t.StartServer(args);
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

  // and new goals run (sent by the client that knows only the new instance:
  // `client`, which waits through restarts, still counts the killed one as
  // alive and may pick it as the least loaded)
  const GoalId fresh = resend.SendGoal(SphereGoal(50));
  auto end_fresh = resend.WaitForEnd(fresh, kWait);
  ASSERT_TRUE(end_fresh.has_value());
  EXPECT_EQ(end_fresh->state, GoalState::kSucceeded);
  kill(second.pid, SIGTERM);
  second.Wait();
}


// kill -9 after a goal finished, restart: `tactex fetch` from another client
// writes the same cloud as the explore that ran it
TEST(ShippedBinaries, FetchAfterARestartWritesTheSameCloud) {
  const BinaryTest t("fetch");
  const std::string &bin = t.bin, &dir = t.dir, &domain = t.domain, &name = t.name;
  const std::vector<std::string> args{"--backend", "stub", "--domain", domain, "--name", name, "--backend-options",
                                      "{time_scale: 0}"};
  Child first = t.StartServer(args);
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
  Child second = t.StartServer(args);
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
