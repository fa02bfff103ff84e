#pragma once
// Shared fixture pieces: each test process gets its own domain (TestDomain)
// and unique service names, so ctest -j never cross-talks.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tactex/dds/exploration_client.hpp"
#include "tactex/dds/exploration_service.hpp"
#include "tactex/hal/object_spec.hpp"
#include "tactex/scenes/scene.hpp"

namespace tactex::dds::test {

// a test's DDS traffic stays on this host also when its binary is run by
// hand, without ctest's environment (UDP on 127.0.0.1, shared memory);
// the processes it spawns inherit it
inline const bool kLocalhostOnly = setenv("TACTEX_DDS_LOCALHOST", "1", 0) == 0;

using namespace std::chrono_literals;
inline constexpr auto kWait = std::chrono::milliseconds(60000);

// waits until pred() or the timeout, polling (no fixed sleeps as assertions)
template <class Pred>
inline bool Eventually(Pred pred, std::chrono::milliseconds timeout = kWait) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return pred();
}

// a domain no other running test process holds: 1..200 from the pid on, the
// first whose lock file this process can lock (held until it exits; the
// Python tests take the same locks), so two tests never share a domain
inline int TestDomain() {
  static const int domain = [] {
    const int start = static_cast<int>(getpid() % 200);
    for (int k = 0; k < 200; ++k) {
      const int d = 1 + (start + k) % 200;
      const std::string path = "/tmp/tactex-test-domain-" + std::to_string(d) + ".lock";
      const int fd = open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (flock(fd, LOCK_EX | LOCK_NB) == 0) return d;
      close(fd);
    }
    return 1 + start;
  }();
  return domain;
}

inline std::string UniqueName(const std::string& stem) {
  static std::atomic<int> n{0};
  return stem + "-" + std::to_string(getpid()) + "-" + std::to_string(n++);
}

inline ServiceConfig MakeConfig(const std::string& backend, int concurrent = 2, int queued = 4) {
  ServiceConfig c;
  c.service_name = UniqueName("svc");
  c.domain_id = TestDomain();
  c.backend = backend;
  c.plugin_paths = {TACTEX_PLUGIN_BUILD_DIR};
  c.backend_options_yaml = backend == "stub" ? "time_scale: 0" : "";
  c.max_concurrent_goals = concurrent;
  c.max_queued_goals = queued;
  return c;
}

inline ClientConfig ClientFor(const ServiceConfig& s) {
  ClientConfig c;
  c.domain_id = s.domain_id;
  c.service_name = s.service_name;
  return c;
}

/// The paper's close sphere (r = 5 cm).
inline GoalSpec SphereGoal(int steps) {
  GoalSpec g;
  const scenes::Scene s = scenes::LoadScene("sphere_r50_close");
  g.object = s.object;
  g.scene_name = s.name;
  g.max_steps = steps;
  return g;
}

// bit for bit: the same contacts in the same order
inline ::testing::AssertionResult SameCloud(const std::vector<exploration::ContactPoint>& a,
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

/// Everything one client saw of its goals, in arrival order.
struct Recorder {
  std::mutex m;
  std::map<GoalId, std::vector<GoalState>> states;
  std::map<GoalId, std::vector<std::uint32_t>> chunks;
  std::map<GoalId, std::vector<exploration::ContactPoint>> points;
  std::map<GoalId, std::vector<exploration::ReconfigurationEvent::Kind>> events;
  std::map<GoalId, std::vector<exploration::ReconfigurationEvent>> event_samples;  ///< with their fields
  std::map<GoalId, int> progress;
  std::map<GoalId, int> last_progress_step;
  ClientCallbacks Callbacks() {
    ClientCallbacks cb;
    cb.on_status = [this](const GoalStatusInfo& s) {
      std::lock_guard<std::mutex> l(m);
      states[s.id].push_back(s.state);
    };
    cb.on_progress = [this](const GoalId& id, const exploration::ProgressSample& p, std::uint64_t) {
      std::lock_guard<std::mutex> l(m);
      ++progress[id];
      last_progress_step[id] = std::max(last_progress_step[id], p.step);
    };
    cb.on_cloud = [this](const GoalId& id, std::uint32_t seq, const std::vector<exploration::ContactPoint>& p) {
      std::lock_guard<std::mutex> l(m);
      chunks[id].push_back(seq);
      points[id].insert(points[id].end(), p.begin(), p.end());
    };
    cb.on_event = [this](const GoalId& id, const exploration::ReconfigurationEvent& e) {
      std::lock_guard<std::mutex> l(m);
      events[id].push_back(e.kind);
      event_samples[id].push_back(e);
    };
    return cb;
  }
};

}  // namespace tactex::dds::test
