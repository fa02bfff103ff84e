// The goal protocol's promises that need several processes or a flood
// (label reliability): a pool of two tactex-server instances under one name
// runs each goal exactly once; 200 goals in 3 s and 100 sequential goals all
// get their final state and result; a second client receives none of the
// first client's payload; a kill -9 mid-goal leaves its partial cloud
// fetchable after the restart; `tactex explore --local` is invisible to
// `tactex list` from another process.
#include <fstream>
#include <set>

#include "process_util.hpp"

namespace tactex::dds::test {
namespace {

using namespace std::chrono_literals;

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// a service config file for tactex-server in dir (stub, unpaced)
std::string WriteConfig(const BinaryTest& t, int concurrent, int queued, const std::string& extra = "") {
  const std::string path = t.dir + "/service.yaml";
  std::ofstream y(path);
  y << "service_name: " << t.name << "\ndomain_id: " << t.domain << "\nbackend: stub\nbackend_options: {time_scale: 0}"
    << "\nplugin_paths: [" << TACTEX_PLUGIN_BUILD_DIR << "]\nmax_concurrent_goals: " << concurrent
    << "\nmax_queued_goals: " << queued << "\n" << extra;
  return path;
}

// two instances under one name: each of 10 goals runs on exactly one of
// them, and both get some; `tactex list` shows both
TEST(Pool, EachGoalRunsOnExactlyOneInstanceAndBothServe) {
  const BinaryTest t("pool");
  const std::vector<std::string> args{"--backend", "stub", "--domain", t.domain, "--name", t.name,
                                      "--backend-options", "{time_scale: 0.05}", "--max-goals", "1"};
  Child a = t.StartServer(args);
  std::filesystem::rename(t.dir + "/server.log", t.dir + "/a.log");
  Child b = t.StartServer(args);
  std::filesystem::rename(t.dir + "/server.log", t.dir + "/b.log");

  ClientConfig cc;
  cc.domain_id = TestDomain();
  cc.service_name = t.name;
  ExplorationClient client(cc);
  ASSERT_TRUE(client.WaitForService(kWait));
  ASSERT_TRUE(Eventually([&] { return client.Instances().size() == 2; })) << "the client sees both instances";
  std::vector<GoalId> ids;
  std::map<std::string, int> per_instance;
  for (int i = 0; i < 10; ++i) {
    ids.push_back(client.SendGoal(SphereGoal(60)));
    ++per_instance[client.InstanceOf(ids.back())];
  }
  for (const GoalId& id : ids) {
    auto st = client.WaitForEnd(id, kWait);
    ASSERT_TRUE(st);
    EXPECT_EQ(st->state, GoalState::kSucceeded) << st->message;
    EXPECT_EQ(st->instance, client.InstanceOf(id)) << "the goal ended on the instance it was sent to";
    ASSERT_TRUE(client.WaitForResult(id, kWait));
  }
  const std::string la = Slurp(t.dir + "/a.log"), lb = Slurp(t.dir + "/b.log");
  int on_a = 0, on_b = 0;
  for (const GoalId& id : ids) {
    const int na = Count(la, ToString(id) + " from " + client.client_id() + " ACCEPTED");
    const int nb = Count(lb, ToString(id) + " from " + client.client_id() + " ACCEPTED");
    EXPECT_EQ(na + nb, 1) << ToString(id) << " accepted " << na << " times by a and " << nb << " times by b";
    on_a += na;
    on_b += nb;
  }
  std::printf("pool: 10 goals, %d ran on instance a, %d on b, each accepted once\n", on_a, on_b);
  EXPECT_GE(on_a, 3) << "the least-loaded choice spreads the goals";
  EXPECT_GE(on_b, 3);
  EXPECT_EQ(per_instance.size(), 2u);

  std::string listed;
  for (int i = 0; i < 5 && Count(listed, t.name + "  instance ") < 2; ++i) {  // a list listens 1.5 s
    Child list = Spawn({t.bin + "tactex", "list", "--domain", t.domain}, t.dir + "/list.log");
    ASSERT_EQ(list.Wait(), 0);
    listed = Slurp(t.dir + "/list.log");
  }
  EXPECT_EQ(Count(listed, t.name + "  instance "), 2) << listed;
  EXPECT_NE(listed.find("pid " + std::to_string(a.pid)), std::string::npos) << listed;
  EXPECT_NE(listed.find("pid " + std::to_string(b.pid)), std::string::npos) << listed;
  kill(a.pid, SIGTERM);
  kill(b.pid, SIGTERM);
  a.Wait();
  b.Wait();
}

// 200 goals within 3 s from one client, then 100 sequential goals from the
// same long-lived client: every goal gets its final state, every accepted
// one its result
TEST(Load, TwoHundredGoalsInThreeSecondsThenAHundredSequentialAllAnswered) {
  const BinaryTest t("load");
  Child server = t.StartServer({"--config", WriteConfig(t, 2, 256)});
  ClientConfig cc;
  cc.domain_id = TestDomain();
  cc.service_name = t.name;
  ExplorationClient client(cc);
  ASSERT_TRUE(client.WaitForService(kWait));
  std::vector<GoalId> burst;
  const auto start = Clock::now();
  for (int i = 0; i < 200; ++i) {
    burst.push_back(client.SendGoal(SphereGoal(20)));
    std::this_thread::sleep_until(start + (i + 1) * 15ms);  // 200 in 3 s
  }
  EXPECT_LT(SecondsSince(start), 3.5);
  int rejected = 0, results = 0;
  for (const GoalId& id : burst) {
    auto st = client.WaitForEnd(id, 120s);
    ASSERT_TRUE(st) << "goal " << ToString(id) << " never got a final state";
    ASSERT_TRUE(IsTerminal(st->state)) << ToString(id) << " last seen " << GoalStateName(st->state);
    if (st->state == GoalState::kRejected) {
      ++rejected;
      continue;
    }
    EXPECT_EQ(st->state, GoalState::kSucceeded) << st->message;
    results += client.WaitForResult(id, 30s).has_value();
  }
  const double burst_s = SecondsSince(start);
  EXPECT_EQ(rejected, 0) << "258 places: none of 200 is refused";
  EXPECT_EQ(results, 200 - rejected);
  const auto seq_start = Clock::now();
  for (int i = 0; i < 100; ++i) {
    const GoalId id = client.SendGoal(SphereGoal(20));
    auto st = client.WaitForEnd(id, 30s);
    ASSERT_TRUE(st && st->state == GoalState::kSucceeded) << "sequential goal " << i << " "
                                                          << (st ? GoalStateName(st->state) : "no final state");
    ASSERT_TRUE(client.WaitForResult(id, 30s)) << "sequential goal " << i << " has no result";
  }
  std::printf("load: 200 goals sent in 3 s, all %d final states and results in %.1f s; then 100 sequential in "
              "%.1f s\n", results, burst_s, SecondsSince(seq_start));
  kill(server.pid, SIGTERM);
  server.Wait();
}

// a second client on the domain receives none of the first client's goal
// samples (status, progress, cloud, events, result); asked, it gets the
// state, and the result only by fetching it
TEST(Privacy, ASecondClientReceivesNoneOfTheFirstClientsPayload) {
  ServiceConfig cfg = MakeConfig("stub");
  cfg.backend_options_yaml = "time_scale: 0.05";
  ExplorationService service(cfg);
  service.Start();
  std::atomic<int> seen{0};
  ClientCallbacks spy;
  spy.on_status = [&](const GoalStatusInfo&) { ++seen; };
  spy.on_progress = [&](const GoalId&, const exploration::ProgressSample&, std::uint64_t) { ++seen; };
  spy.on_cloud = [&](const GoalId&, std::uint32_t, const std::vector<exploration::ContactPoint>&) { ++seen; };
  spy.on_event = [&](const GoalId&, const exploration::ReconfigurationEvent&) { ++seen; };
  ExplorationClient other(ClientFor(cfg), spy);
  ASSERT_TRUE(other.WaitForService(kWait));

  std::atomic<int> own_progress{0}, own_chunks{0};
  ClientCallbacks mine;
  mine.on_progress = [&](const GoalId&, const exploration::ProgressSample&, std::uint64_t) { ++own_progress; };
  mine.on_cloud = [&](const GoalId&, std::uint32_t, const std::vector<exploration::ContactPoint>&) { ++own_chunks; };
  ExplorationClient client(ClientFor(cfg), mine);
  ASSERT_TRUE(client.WaitForService(kWait));
  const GoalId id = client.SendGoal(SphereGoal(300));
  auto st = client.WaitForEnd(id, kWait);
  ASSERT_TRUE(st && st->state == GoalState::kSucceeded);
  auto res = client.WaitForResult(id, kWait);
  ASSERT_TRUE(res);
  EXPECT_GT(own_progress.load(), 0);
  EXPECT_GT(own_chunks.load(), 0);
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(seen.load(), 0) << "the other client received samples of a goal not its own";
  EXPECT_FALSE(other.WaitForResult(id, 100ms));
  auto asked = other.Command(id, CommandKind::kStatus, kWait);
  ASSERT_TRUE(asked);
  EXPECT_EQ(asked->state, GoalState::kSucceeded);
  EXPECT_EQ(asked->owner, client.client_id());
  EXPECT_FALSE(other.WaitForResult(id, 100ms)) << "a status query brings no result";
  EXPECT_EQ(seen.load(), 0) << "a reply is not a status of the goal";
}

// kill -9 while a goal runs, restart: the goal's contacts so far are in the
// store and come back as its result, ABORTED service_restart, to its client
// and to `tactex fetch` from another process
TEST(ShippedBinaries, AKilledServersRunningGoalLeavesItsPartialCloudFetchable) {
  const BinaryTest t("partial");
  const std::vector<std::string> args{"--backend", "stub", "--domain", t.domain, "--name", t.name,
                                      "--backend-options", "{time_scale: 0.5}"};
  Child first = t.StartServer(args);
  ClientConfig cc;
  cc.domain_id = TestDomain();
  cc.service_name = t.name;
  cc.service_lost_after_ms = 600000;  // this client waits through the restart
  std::atomic<int> chunks{0};
  ClientCallbacks cb;
  cb.on_cloud = [&](const GoalId&, std::uint32_t, const std::vector<exploration::ContactPoint>& p) {
    if (!p.empty()) ++chunks;
  };
  ExplorationClient client(cc, cb);
  ASSERT_TRUE(client.WaitForService(kWait));
  const GoalId id = client.SendGoal(SphereGoal(5000));
  ASSERT_TRUE(Eventually([&] { return chunks.load() > 0; }, 20s)) << "no contacts streamed";
  std::this_thread::sleep_for(2500ms);  // past a checkpoint period
  kill(first.pid, SIGKILL);
  first.Wait();
  std::filesystem::rename(t.dir + "/server.log", t.dir + "/server1.log");
  Child second = t.StartServer(args);
  auto st = client.WaitForEnd(id, 30s);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state, GoalState::kAborted);
  EXPECT_EQ(st->code, ReasonCode::kServiceRestart) << st->message;
  auto res = client.WaitForResult(id, 30s);
  ASSERT_TRUE(res) << "the re-delivered goal's answer carries its stored partial result";
  EXPECT_GT(res->cloud.size(), 0u);
  EXPECT_EQ(res->code, ReasonCode::kServiceRestart);
  std::printf("partial: %d chunks streamed before the kill, %zu contacts in the stored partial result\n",
              chunks.load(), res->cloud.size());

  Child f = Spawn({t.bin + "tactex", "fetch", "--domain", t.domain, "--service", t.name, ToString(id), "--out",
                   t.dir + "/fetched"},
                  t.dir + "/fetch.log");
  ASSERT_EQ(f.Wait(), 0) << Slurp(t.dir + "/fetch.log");
  const std::string report = Slurp(t.dir + "/fetched/report.json");
  EXPECT_EQ(ReportField(report, "partial"), "true") << report;
  EXPECT_EQ(ReportField(report, "contacts"), std::to_string(res->cloud.size())) << report;
  kill(second.pid, SIGTERM);
  second.Wait();
}

// `tactex explore --local` talks to its in-process service over a private
// transport: `tactex list` in another process on the same domain does not
// see it, while it sees a tactex-server
TEST(Locality, ALocalExploreIsNotVisibleFromAnotherProcess) {
  const BinaryTest t("local");
  Child server = t.StartServer({"--backend", "stub", "--domain", t.domain, "--name", t.name});
  Child local = Spawn({t.bin + "tactex", "explore", "--local", "--backend", "stub", "--backend-options",
                       "{time_scale: 0.2}", "--domain", t.domain, "--scene", "sphere_r50_close", "--steps", "1500",
                       "--quiet", "--out", t.dir + "/local"},
                      t.dir + "/local.log");
  ASSERT_TRUE(Eventually([&] { return t.Log("local").find("sent to") != std::string::npos; }, 30s)) << t.Log("local");
  std::string listed;
  for (int i = 0; i < 5 && listed.find(t.name) == std::string::npos; ++i) {  // a list listens 1.5 s
    Child list = Spawn({t.bin + "tactex", "list", "--domain", t.domain}, t.dir + "/list.log");
    ASSERT_EQ(list.Wait(), 0);
    listed = Slurp(t.dir + "/list.log");
  }
  EXPECT_NE(listed.find(t.name), std::string::npos) << "the list must see the ordinary server:\n" << listed;
  EXPECT_EQ(listed.find("local-" + std::to_string(local.pid)), std::string::npos)
      << "the --local service was visible:\n" << listed;
  EXPECT_TRUE(local.Alive()) << "the local run ended before the list ran: " << t.Log("local");
  EXPECT_EQ(WEXITSTATUS(local.Wait()), 0) << t.Log("local");
  kill(server.pid, SIGTERM);
  server.Wait();
}

}  // namespace
}  // namespace tactex::dds::test
