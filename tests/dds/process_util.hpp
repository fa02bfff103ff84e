#pragma once
// Test helpers for the shipped binaries (tactex-server, tactex) run as
// separate processes: spawning with a log file, waiting, reading outputs.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "dds_test_util.hpp"

extern char** environ;

namespace tactex::dds::test {

using Clock = std::chrono::steady_clock;

inline double SecondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Child {
  pid_t pid = -1;
  bool Alive() const { return pid > 0 && waitpid(pid, nullptr, WNOHANG) == 0; }
  int Wait() const {
    int st = 0;
    waitpid(pid, &st, 0);
    return st;
  }
};

/// args[0] is the program; stdout and stderr go to `log`
inline Child Spawn(std::vector<std::string> args, const std::string& log) {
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

/// A fresh folder under the build tree, and a domain and service name of
/// this test's own.
struct BinaryTest {
  std::string bin = TACTEX_BINARY_DIR "/apps/";
  std::string dir, domain, name;
  std::shared_ptr<std::vector<pid_t>> servers = std::make_shared<std::vector<pid_t>>();  // StartServer's
  explicit BinaryTest(const std::string& stem)
      : dir(TACTEX_BINARY_DIR "/reliability_" + stem + "_" + std::to_string(getpid())),
        domain(std::to_string(TestDomain())),
        name(UniqueName(stem)) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  /// a server a failed assertion left running is killed with the test; the
  /// folder stays for a failed test (its logs), else it goes
  ~BinaryTest() {
    for (pid_t p : *servers)
      if (kill(p, 0) == 0 && waitpid(p, nullptr, WNOHANG) == 0) {
        kill(p, SIGKILL);
        waitpid(p, nullptr, 0);
      }
    std::error_code ec;
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir, ec);
  }
  BinaryTest(const BinaryTest&) = delete;
  BinaryTest& operator=(const BinaryTest&) = delete;
  /// tactex-server with these arguments, its log in dir/server.log (its goal
  /// state in dir/state, not in ~/.local/state), once it serves
  Child StartServer(std::vector<std::string> args) const {
    if (std::find(args.begin(), args.end(), "--state-dir") == args.end()) {
      args.push_back("--state-dir");
      args.push_back(dir + "/state");
    }
    args.insert(args.begin(), bin + "tactex-server");
    Child server = Spawn(args, dir + "/server.log");
    servers->push_back(server.pid);
    EXPECT_TRUE(Eventually([&] { return Slurp(dir + "/server.log").find("serving on domain") != std::string::npos; }))
        << Slurp(dir + "/server.log");
    return server;
  }
  /// `tactex explore` against this test's service; its log in dir/TAG.log,
  /// outputs in dir/TAG
  Child Explore(const std::string& tag, std::vector<std::string> extra) const {
    std::vector<std::string> args{bin + "tactex", "explore", "--domain", domain, "--service", name, "--quiet",
                                  "--out", dir + "/" + tag};
    args.insert(args.end(), extra.begin(), extra.end());
    return Spawn(args, dir + "/" + tag + ".log");
  }
  std::string Log(const std::string& tag) const { return Slurp(dir + "/" + tag + ".log"); }
};

/// the processes whose command line names this --parent-pid (workers of a server)
inline int WorkersOf(pid_t server) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    std::ifstream in(e.path() / "cmdline");
    std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    n += cmd.find("tactex-goal-worker --parent-pid " + std::to_string(server) + " ") != std::string::npos;
  }
  return n;
}

/// one value of report.json, as text (e.g. `true`, `"service_lost"`)
inline std::string ReportField(const std::string& report, const std::string& key) {
  const auto k = report.find("\"" + key + "\":");
  if (k == std::string::npos) return {};
  auto v = k + key.size() + 3;
  while (v < report.size() && report[v] == ' ') ++v;
  return report.substr(v, report.find_first_of(",}\n", v) - v);
}

}  // namespace tactex::dds::test
