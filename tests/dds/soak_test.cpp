// Soak (labels: reliability, soak): 1000 short stub goals through one
// tactex-server process, each in its own worker process. Every goal gets a
// final state and a result, and the server's resident memory after the last
// goal stays within 20 MB of what it was after the first 100.
#include <deque>

#include "process_util.hpp"

namespace tactex::dds::test {
namespace {

// resident set of a process [MB], from /proc
double RssMb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return -1.0;
}

int Retained(int fallback) {
  const char* v = std::getenv("TACTEX_SOAK_RETAINED");
  if (!v) return fallback;
  const int n = std::atoi(v);
  if (n < 1 || n > 100000) {
    ADD_FAILURE() << "TACTEX_SOAK_RETAINED must be in [1, 100000], not '" << v << "'";
    return fallback;
  }
  return n;
}

TEST(Soak, AThousandStubGoalsEachGetAnEndAndAResultWithBoundedServerMemory) {
  constexpr int kGoals = 1000;
  const std::string dir = TACTEX_BINARY_DIR "/soak_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  ServiceConfig cfg = MakeConfig("stub", 2, 8);
  {
    std::ofstream y(dir + "/service.yaml");
    y << "service_name: " << cfg.service_name << "\ndomain_id: " << cfg.domain_id
      << "\nbackend: stub\nbackend_options: {time_scale: 0}\nplugin_paths: [" << TACTEX_PLUGIN_BUILD_DIR
      << "]\nmax_concurrent_goals: 2\nmax_queued_goals: 8\n"
      // the retention turns over more than 900 times (TACTEX_SOAK_RETAINED: another count)
      << "max_retained_goals: " << Retained(64) << "\n";
  }
  // every goal also goes through the server's SQLite state store
  std::string exe = TACTEX_BINARY_DIR "/apps/tactex-server", flag = "--config", file = dir + "/service.yaml",
              state_flag = "--state-dir", state = dir + "/state";
  char* argv[] = {exe.data(), flag.data(), file.data(), state_flag.data(), state.data(), nullptr};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string log = dir + "/server.log";
  posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t server = -1;
  ASSERT_EQ(posix_spawn(&server, argv[0], &fa, nullptr, argv, environ), 0);
  posix_spawn_file_actions_destroy(&fa);

  ExplorationClient client(ClientFor(cfg));
  ASSERT_TRUE(client.WaitForService(kWait)) << Slurp(log);
  std::deque<GoalId> open;
  int ended = 0, with_result = 0, succeeded = 0, rejected = 0, sent = 0;
  double rss_100 = 0.0;
  // a lost answer fails the test at once instead of stalling it
  constexpr auto kAnswer = std::chrono::milliseconds(15000);
  auto finish = [&] {
    const GoalId id = open.front();
    open.pop_front();
    auto st = client.WaitForEnd(id, kAnswer);
    if (st && st->state == GoalState::kRejected) {  // queue_full: sent again below
      ++rejected;
      return true;
    }
    auto r = client.WaitForResult(id, kAnswer);
    ended += st.has_value();
    with_result += r.has_value();
    succeeded += st && st->state == GoalState::kSucceeded;
    if (ended == 100) rss_100 = RssMb(server);
    if (!st || !r) {
      ADD_FAILURE() << "goal " << ToString(id) << " (answer " << ended << ") got " << (st ? "no result" : "no final state");
      return false;
    }
    return true;
  };
  const auto t0 = std::chrono::steady_clock::now();
  bool ok = true;
  while (ok && ended < kGoals) {
    // at most 2 running + 8 queued of ours at a time
    while (ok && open.size() >= 10) ok = finish();
    if (!ok) break;
    if (sent - rejected < kGoals) {
      open.push_back(client.SendGoal(SphereGoal(5)));
      ++sent;
    } else if (!open.empty()) {
      ok = finish();
    }
  }
  while (ok && !open.empty()) ok = finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rss_end = RssMb(server);
  std::printf("soak: %d goals in %.1f s (%.1f goals/s, %d queue_full rejections re-sent); server RSS after 100 "
              "goals %.1f MB, after %d %.1f MB\n",
              ended, seconds, ended / seconds, rejected, rss_100, ended, rss_end);
  EXPECT_EQ(ended, kGoals);
  EXPECT_EQ(with_result, kGoals);
  EXPECT_EQ(succeeded, kGoals);
  EXPECT_GT(rss_100, 0.0);
  EXPECT_LT(rss_end - rss_100, 20.0) << "server RSS grew from " << rss_100 << " MB to " << rss_end << " MB";
  kill(server, SIGTERM);
  int status = 0;
  waitpid(server, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << Slurp(log);
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);  // a failed run keeps its logs
}

}  // namespace
}  // namespace tactex::dds::test
