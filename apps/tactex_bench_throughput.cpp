// tactex_bench_throughput: how fast one service gets through a batch of equal
// goals with 1..N slots, and what a goal's isolation costs at its start
// (docs/BENCHMARKS.md). The service and the client share this process; each
// goal runs as the service's goal_isolation says (process: a tactex-goal-worker
// per goal).
//
//   tactex_bench_throughput [--backend sim] [--scene receiver_close_horizontal]
//       [--steps 1000] [--goals 8] [--slots 1,2] [--isolation process|thread]
//       [--startup N]   (N one-step stub goals, one at a time: start-up cost)
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <sstream>
#include <string>
#include <vector>

#include "tactex/dds/exploration_client.hpp"
#include "tactex/dds/exploration_service.hpp"
#include "tactex/exploration/object_estimate.hpp"
#include "tactex/scenes/scene.hpp"

namespace tdds = tactex::dds;
using Clock = std::chrono::steady_clock;

namespace {

struct Args {
  std::string backend = "sim", scene = "receiver_close_horizontal", isolation = "process";
  int steps = 1000, goals = 8, startup = 0;
  std::vector<int> slots{1, 2};
};

[[noreturn]] void Usage(const std::string& why) {
  std::fprintf(stderr,
               "tactex_bench_throughput: %s\nusage: tactex_bench_throughput [--backend sim|stub] [--scene NAME] "
               "[--steps 1..100000] [--goals 1..1000] [--slots 1,2,...] [--isolation process|thread] [--startup N]\n",
               why.c_str());
  std::exit(2);
}

int IntArg(const char* v, const char* name, int lo, int hi) {
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  if (!end || *end || x < lo || x > hi)
    Usage(std::string(name) + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(x);
}

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) Usage(k + " needs a value");
    const char* v = argv[++i];
    if (k == "--backend") a.backend = v;
    else if (k == "--scene") a.scene = v;
    else if (k == "--isolation") a.isolation = v;
    else if (k == "--steps") a.steps = IntArg(v, "--steps", 1, 100000);
    else if (k == "--goals") a.goals = IntArg(v, "--goals", 1, 1000);
    else if (k == "--startup") a.startup = IntArg(v, "--startup", 1, 10000);
    else if (k == "--slots") {
      a.slots.clear();
      std::stringstream ss(v);
      std::string s;
      while (std::getline(ss, s, ',')) a.slots.push_back(IntArg(s.c_str(), "--slots", 1, 64));
      if (a.slots.empty()) Usage("--slots needs at least one count");
    } else {
      Usage("unknown option " + k);
    }
  }
  if (a.isolation != "process" && a.isolation != "thread") Usage("--isolation must be process or thread");
  return a;
}

tdds::ServiceConfig Config(const Args& a, const std::string& backend, int slots, int queue) {
  tdds::ServiceConfig c;
  c.service_name = "bench-" + std::to_string(getpid()) + "-" + std::to_string(slots);
  c.domain_id = 100 + static_cast<int>(getpid() % 100);
  c.backend = backend;
  c.backend_options_yaml = backend == "stub" ? "time_scale: 0" : "";
  c.max_concurrent_goals = slots;
  c.max_queued_goals = queue;
  c.goal_isolation = a.isolation;
  c.max_steps = 100000;
  return c;
}

tdds::GoalSpec Goal(const std::string& scene, int steps) {
  tdds::GoalSpec g;
  const tactex::scenes::Scene s = tactex::scenes::LoadScene(scene);
  g.object = s.object;
  g.scene_name = s.name;
  if (s.object.kind == tactex::hal::ObjectSpec::Kind::kMesh)
    g.estimate = tactex::exploration::EstimateFromMeshFile(s.object);
  g.max_steps = steps;
  return g;
}

// one service and a client of it, in this process
struct Session {
  Session(const tdds::ServiceConfig& cfg) : service(cfg), client([&] {
    tdds::ClientConfig cc;
    cc.domain_id = cfg.domain_id;
    cc.service_name = cfg.service_name;
    return cc;
  }()) {
    service.Start();
  }
  bool Ready() { return client.WaitForService(std::chrono::seconds(30)); }
  tdds::ExplorationService service;
  tdds::ExplorationClient client;
};

// runs `goals` copies of the goal with every one sent at once (the queue holds
// them all); returns the batch's wall time [s], or a negative value on a failure
double Batch(const Args& a, int slots) {
  Session s(Config(a, a.backend, slots, a.goals));
  if (!s.Ready()) return -1.0;
  const tdds::GoalSpec g = Goal(a.scene, a.steps);
  const auto t0 = Clock::now();
  std::vector<tdds::GoalId> ids;
  for (int i = 0; i < a.goals; ++i) ids.push_back(s.client.SendGoal(g));
  for (const auto& id : ids) {
    auto st = s.client.WaitForEnd(id, std::chrono::minutes(30));
    if (!st || st->state != tdds::GoalState::kSucceeded) {
      std::fprintf(stderr, "goal %s: %s\n", tdds::ToString(id).c_str(), st ? st->message.c_str() : "no answer");
      return -1.0;
    }
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  // service and client share this process: the benchmark's DDS traffic stays
  // on this host (TACTEX_DDS_LOCALHOST=0 in the environment overrides)
  setenv("TACTEX_DDS_LOCALHOST", "1", 0);
  const Args a = Parse(argc, argv);
  if (a.startup > 0) {
    // start-up cost per goal: one-step stub goals, one at a time, send -> end
    Session s(Config(a, "stub", 1, 4));
    if (!s.Ready()) return 1;
    const tdds::GoalSpec g = Goal("sphere_r50_close", 1);
    std::vector<double> ms;
    for (int i = 0; i < a.startup; ++i) {
      const auto t0 = Clock::now();
      auto st = s.client.WaitForEnd(s.client.SendGoal(g), std::chrono::seconds(60));
      if (!st || st->state != tdds::GoalState::kSucceeded) return 1;
      ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    std::printf("startup isolation=%s goals=%d send->end of a 1-step stub goal: median %.1f ms, min %.1f, max %.1f\n",
                a.isolation.c_str(), a.startup, ms[ms.size() / 2], ms.front(), ms.back());
    return 0;
  }
  double base = 0.0;
  for (int s : a.slots) {
    const double t = Batch(a, s);
    if (t < 0) return 1;
    if (base == 0.0) base = t;
    std::printf("batch backend=%s scene=%s steps=%d goals=%d isolation=%s slots=%d: %.2f s, %.1f goals/min, "
                "speed-up %.2fx against slots=%d\n",
                a.backend.c_str(), a.scene.c_str(), a.steps, a.goals, a.isolation.c_str(), s, t, 60.0 * a.goals / t,
                base / t, a.slots.front());
  }
  return 0;
}
