// Who may do what (label security): only a goal's sender can cancel it (a
// cancel token, with and without DDS Security), per-client quotas, and with
// DDS Security on (certificates from scripts/make_security.sh): a secure goal
// end to end, strangers and an observer kept out, nothing readable in the
// shared-memory segments.
#include <fstream>
#include <set>
#include <sstream>

#include "dds_participant.hpp"
#include "idl_conversion.hpp"
#include "process_util.hpp"

namespace tactex::dds::test {
namespace {

using namespace std::chrono_literals;

std::optional<GoalStatusInfo> WaitState(ExplorationClient& c, const GoalId& id, GoalState s) {
  std::optional<GoalStatusInfo> st;
  Eventually([&] {
    st = c.GetStatus(id, 50ms);
    return st && st->state == s;
  });
  return st;
}

// an in-process stub service (paced at half speed) and two clients of it
struct TwoClients {
  ServiceConfig cfg;
  ExplorationService service;
  ExplorationClient a, b;
  explicit TwoClients(ServiceConfig c)
      : cfg(std::move(c)), service(cfg), a(ClientFor(cfg)), b(ClientFor(cfg)) {
    service.Start();
    EXPECT_TRUE(a.WaitForService(kWait));
    EXPECT_TRUE(b.WaitForService(kWait));
  }
};

ServiceConfig HalfSpeed(ServiceConfig c) {
  c.backend_options_yaml = "time_scale: 0.5";
  return c;
}

// B cannot cancel A's goal, neither by its id nor with cancel-all; with the
// token A hands out, anyone can
TEST(Ownership, OnlyTheSenderOrItsTokenCancelsAGoal) {
  TwoClients two(HalfSpeed(MakeConfig("stub")));
  ExplorationClient &a = two.a, &b = two.b;
  const ServiceConfig& cfg = two.cfg;
  const GoalId id = a.SendGoal(SphereGoal(5000));
  ASSERT_TRUE(WaitState(a, id, GoalState::kExecuting));

  auto st = b.Command(id, CommandKind::kCancel, kWait);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state, GoalState::kRejected);
  EXPECT_EQ(st->code, ReasonCode::kNotOwner) << st->message;
  // B claiming A's client id does not help: the proof is the token
  ClientConfig forged = ClientFor(cfg);
  forged.client_id = a.client_id();
  ExplorationClient f(forged);
  ASSERT_TRUE(f.WaitForService(kWait));
  f.CancelAll();
  b.CancelAll();
  std::this_thread::sleep_for(1s);
  auto still = a.GetStatus(id, 100ms);
  ASSERT_TRUE(still);
  EXPECT_EQ(still->state, GoalState::kExecuting) << "someone else's cancel-all ended A's goal";

  // the token A hands out lets another process cancel it
  auto by_token = b.Command(id, CommandKind::kCancel, kWait, a.CancelToken(id));
  ASSERT_TRUE(by_token);
  EXPECT_NE(by_token->code, ReasonCode::kNotOwner) << by_token->message;
  auto end = a.WaitForEnd(id, kWait);
  ASSERT_TRUE(end);
  EXPECT_EQ(end->state, GoalState::kCanceled);
  // another client under A's id received the replies to A's and B's
  // commands (addressed to that id); its own query gets its own answer
  auto now = f.Command(id, CommandKind::kStatus, kWait);
  ASSERT_TRUE(now);
  EXPECT_EQ(now->state, GoalState::kCanceled) << "an older command's reply was taken for this one";
}

// a client at its quota is refused with the limit named, and waits for its
// running quota while another client's goal starts at once
TEST(Quota, AClientOverItsLimitIsRejectedAndAnotherStillServed) {
  ServiceConfig cfg = HalfSpeed(MakeConfig("stub", 2, 8));
  cfg.max_running_goals_per_client = 1;
  cfg.max_queued_goals_per_client = 1;
  TwoClients two(cfg);
  ExplorationClient &a = two.a, &b = two.b;
  const GoalId a1 = a.SendGoal(SphereGoal(5000));
  ASSERT_TRUE(WaitState(a, a1, GoalState::kExecuting));
  const GoalId a2 = a.SendGoal(SphereGoal(5000));
  auto q = a.GetStatus(a2, kWait);
  ASSERT_TRUE(q);
  EXPECT_EQ(q->state, GoalState::kAccepted) << "a slot is free, but a is at its running quota: queued";
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(a.GetStatus(a2, 10ms)->state, GoalState::kAccepted);
  const GoalId a3 = a.SendGoal(SphereGoal(50));
  auto r = a.WaitForEnd(a3, kWait);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->state, GoalState::kRejected);
  EXPECT_EQ(r->code, ReasonCode::kQuota);
  EXPECT_NE(r->message.find("max_queued_goals_per_client is 1"), std::string::npos) << r->message;
  const GoalId b1 = b.SendGoal(SphereGoal(5000));
  EXPECT_TRUE(WaitState(b, b1, GoalState::kExecuting)) << "another client's goal takes the free slot";
  a.CancelAll();
  b.CancelAll();
  EXPECT_TRUE(a.WaitForEnd(a1, kWait));
  EXPECT_TRUE(b.WaitForEnd(b1, kWait));
}

// A certificate set for this test (scripts/make_security.sh) and a secure
// tactex-server using it
struct SecureSetup {
  BinaryTest t;
  std::string certs;
  explicit SecureSetup(const std::string& stem) : t(stem), certs(t.dir + "/certs") {
    const std::string cmd = std::string(TACTEX_SOURCE_DIR) + "/scripts/make_security.sh " + certs +
                            " service alice bob observer > " + t.dir + "/certs.log 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << Slurp(t.dir + "/certs.log");
  }
  ClientConfig Client(const std::string& who) const {
    ClientConfig cc;
    cc.domain_id = TestDomain();
    cc.service_name = t.name;
    if (!who.empty()) cc.security_dir = certs + "/" + who;
    return cc;
  }
  Child Server(double time_scale) const {
    return t.StartServer({"--backend", "stub", "--domain", t.domain, "--name", t.name, "--backend-options",
                          "{time_scale: " + std::to_string(time_scale) + "}", "--security", certs + "/service"});
  }
};

// the script's certificates: a secure goal end to end; a participant without
// certificates sees nothing of the service; one whose permissions lack the
// goal topic cannot write goals; the secure goal is unaffected
TEST(Security, SecureGoalSucceedsStrangersAndObserversAreKeptOut) {
  const SecureSetup s("secure");
  Child server = s.Server(0.2);
  ExplorationClient alice(s.Client("alice"));
  EXPECT_EQ(alice.client_id(), "alice") << "the client id is the certificate's CN";
  ASSERT_TRUE(alice.WaitForService(kWait)) << Slurp(s.t.dir + "/server.log");
  const GoalId id = alice.SendGoal(SphereGoal(400));

  ExplorationClient stranger(s.Client(""));
  const auto t0 = Clock::now();
  EXPECT_FALSE(stranger.WaitForService(10s)) << "a participant without certificates found the secure service";
  EXPECT_GE(SecondsSince(t0), 9.5);
  EXPECT_TRUE(stranger.SeenServices().empty());
  EXPECT_THROW(stranger.SendGoal(SphereGoal(50)), std::runtime_error) << "no instance to address";
  EXPECT_THROW(ExplorationClient{s.Client("observer")}, std::runtime_error)
      << "the observer's permissions do not allow writing goals";
  const auto seen = ExplorationClient::ListServices(TestDomain(), 2000ms, {}, s.certs + "/observer");
  ASSERT_EQ(seen.size(), 1u) << "the observer may read the announcements";
  EXPECT_EQ(seen[0].name, s.t.name);

  auto st = alice.WaitForEnd(id, kWait);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state, GoalState::kSucceeded) << st->message;
  ASSERT_TRUE(alice.WaitForResult(id, kWait));
  kill(server.pid, SIGTERM);
  server.Wait();
}

// with security, the client id is the sender's certificate CN: bob cannot
// send under alice's id (the library refuses, and the service rejects a raw
// sample that tries), nor cancel her goal
TEST(Security, IdentityIsTheCertificateAndOwnershipHolds) {
  const SecureSetup s("identity");
  Child server = s.Server(0.5);
  ClientConfig as_alice = s.Client("bob");
  as_alice.client_id = "alice";
  EXPECT_THROW(ExplorationClient{as_alice}, std::invalid_argument);

  ExplorationClient alice(s.Client("alice")), bob(s.Client("bob"));
  ASSERT_TRUE(alice.WaitForService(kWait));
  ASSERT_TRUE(bob.WaitForService(kWait));
  const GoalId id = alice.SendGoal(SphereGoal(5000));
  ASSERT_TRUE(Eventually([&] {
    auto st = alice.GetStatus(id, 50ms);
    return st && st->state == GoalState::kExecuting;
  }));
  auto refused = bob.Command(id, CommandKind::kCancel, kWait);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->code, ReasonCode::kNotOwner) << refused->message;
  bob.CancelAll();

  // a raw goal from bob's participant that claims to be alice's
  detail::Participant raw(TestDomain(), DefaultQosProfileFile(), "raw-bob", {}, s.certs + "/bob");
  auto* w = raw.Writer<msg::GoalRequestPubSubType>(detail::TopicName(s.t.name, "goal"), "goal_writer");
  ASSERT_TRUE(Eventually([&] { return detail::MatchedReaders(w) > 0; }));
  GoalSpec forged = SphereGoal(50);
  forged.id = NewGoalId();
  msg::GoalRequest m = detail::ToIdl(forged, s.t.name, "alice");
  m.instance(alice.InstanceOf(id));
  ASSERT_TRUE(w->write(&m));
  ASSERT_TRUE(Eventually([&] {
    return Slurp(s.t.dir + "/server.log").find(ToString(forged.id) + " from alice REJECTED") != std::string::npos;
  })) << Slurp(s.t.dir + "/server.log");
  EXPECT_NE(Slurp(s.t.dir + "/server.log").find("is not the CN 'bob'"), std::string::npos);

  std::this_thread::sleep_for(500ms);
  auto still = alice.GetStatus(id, 100ms);
  ASSERT_TRUE(still);
  EXPECT_EQ(still->state, GoalState::kExecuting) << "bob ended alice's goal";
  alice.Cancel(id);
  auto end = alice.WaitForEnd(id, kWait);
  ASSERT_TRUE(end);
  EXPECT_EQ(end->state, GoalState::kCanceled);

  // the result goes to its owner only; bob may still ask for its state
  auto fetched = bob.Command(id, CommandKind::kFetch, kWait);
  ASSERT_TRUE(fetched);
  EXPECT_EQ(fetched->code, ReasonCode::kNotOwner) << fetched->message;
  EXPECT_FALSE(bob.WaitForResult(id, 500ms));
  auto state = bob.Command(id, CommandKind::kStatus, kWait);
  ASSERT_TRUE(state);
  EXPECT_EQ(state->state, GoalState::kCanceled);
  // alice's certificate, from another process: `tactex fetch` writes the outputs
  Child f = Spawn({s.t.bin + "tactex", "fetch", "--domain", s.t.domain, "--service", s.t.name, "--security",
                   s.certs + "/alice", ToString(id), "--out", s.t.dir + "/fetched"},
                  s.t.dir + "/fetch.log");
  const int fst = f.Wait();
  EXPECT_TRUE(WIFEXITED(fst) && WEXITSTATUS(fst) == 0) << Slurp(s.t.dir + "/fetch.log");
  EXPECT_EQ(ReportField(Slurp(s.t.dir + "/fetched/report.json"), "final_state"), "\"CANCELED\"");
  kill(server.pid, SIGTERM);
  server.Wait();
}

// the contents of the Fast DDS shared-memory segments these processes map
// (each participant's own, where its outgoing samples are, and the ones it
// reads from), as one string
std::string MappedShm(const std::vector<pid_t>& pids) {
  std::set<std::string> files;
  for (pid_t pid : pids) {
    std::istringstream maps(Slurp("/proc/" + std::to_string(pid) + "/maps"));
    std::string line;
    while (std::getline(maps, line)) {
      const auto p = line.find("/dev/shm/fastrtps_");
      if (p != std::string::npos) files.insert(line.substr(p));
    }
  }
  std::string all;
  for (const auto& f : files) all += Slurp(f);
  return all;
}

// a marker sent in a goal's scene name is in the shared-memory segments the
// goal crossed without security, and nowhere in them with it
TEST(Security, GoalDataIsEncryptedOnTheWire) {
  const SecureSetup s("encrypted");
  for (const bool secure : {false, true}) {
    SCOPED_TRACE(secure ? "security on" : "security off");
    const std::string marker = "MARK" + std::to_string(getpid()) + (secure ? "SECURE" : "OPEN") + "XQZ";
    std::vector<std::string> args{"--backend", "stub", "--domain", s.t.domain, "--name", s.t.name + (secure ? "s" : "o"),
                                  "--backend-options", "{time_scale: 0}"};
    if (secure) {
      args.push_back("--security");
      args.push_back(s.certs + "/service");
    }
    Child server = s.t.StartServer(args);
    ClientConfig cc = s.Client(secure ? "alice" : "");
    cc.service_name = s.t.name + (secure ? "s" : "o");
    {
      ExplorationClient client(cc);
      ASSERT_TRUE(client.WaitForService(kWait));
      // up to 5 goals: a segment's buffers are reused, so one scan can miss
      // the clear marker; the encrypted case must miss it every time
      bool found = false;
      std::size_t scanned = 0;
      for (int i = 0; i < 5 && !found; ++i) {
        GoalSpec g = SphereGoal(100);
        g.scene_name = marker;
        const GoalId id = client.SendGoal(g);
        auto st = client.WaitForEnd(id, kWait);
        ASSERT_TRUE(st && st->state == GoalState::kSucceeded);
        auto r = client.WaitForResult(id, kWait);
        ASSERT_TRUE(r);
        EXPECT_EQ(r->scene_name, marker);
        const std::string shm = MappedShm({getpid(), server.pid});
        scanned += shm.size();
        found = shm.find(marker) != std::string::npos;
      }
      EXPECT_GT(scanned, 0u) << "no shared-memory segment mapped";
      if (secure) EXPECT_FALSE(found) << "the marker crossed shared memory in clear";
      else EXPECT_TRUE(found) << "the check cannot see clear data: it proves nothing";
    }
    kill(server.pid, SIGTERM);
    server.Wait();
    std::filesystem::rename(s.t.dir + "/server.log", s.t.dir + (secure ? "/server_s.log" : "/server_o.log"));
  }
}

}  // namespace
}  // namespace tactex::dds::test
