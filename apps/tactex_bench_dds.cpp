// tactex_bench_dds: figures of the DDS service on one host (docs/BENCHMARKS.md).
//  1. progress latency service -> client (CLOCK_MONOTONIC stamp in the sample)
//  2. time to deliver a 10^5-point result sample (write -> taken by a reader
//     in a second process, as a client on the same host)
//  3. control-loop step time with and without a stalled subscriber
// Intraprocess delivery is switched off so samples cross the shared-memory
// transport as between two processes.
#include <cstdlib>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "dds_participant.hpp"
#include "ros2_face.hpp"
#include "tactex_ros2_ddsPubSubTypes.h"
#include "idl_conversion.hpp"
#include "tactex/dds/exploration_client.hpp"
#include "tactex/dds/exploration_service.hpp"
#include "warm_heap_reserve.hpp"

namespace tdds = tactex::dds;
namespace msg = tactex::msg;
namespace exploration = tactex::exploration;
namespace hal = tactex::hal;
using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;

namespace {

std::uint64_t NowNs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + ts.tv_nsec;
}

double Pct(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}

tdds::ServiceConfig Config(int domain, const std::string& name, const std::string& options) {
  tdds::ServiceConfig c;
  c.domain_id = domain;
  c.service_name = name;
  c.backend = "stub";
  c.backend_options_yaml = options;
  return c;
}

tdds::ClientConfig ClientOf(int domain, const std::string& service) {
  tdds::ClientConfig c;
  c.domain_id = domain;
  c.service_name = service;
  return c;
}

tdds::GoalSpec Sphere(int steps) {
  tdds::GoalSpec g;
  hal::ObjectSpec o;
  o.radius = 0.05;
  o.X_WO.translation() = Eigen::Vector3d(0.38, 0.0, 0.27);
  g.object = o;
  g.max_steps = steps;
  return g;
}

void ProgressLatency(int domain) {
  tdds::ExplorationService service(Config(domain, "bench-latency", "time_scale: 0.125"));
  service.Start();
  std::mutex m;
  std::vector<double> lat_us;
  tdds::ClientCallbacks cb;
  cb.on_progress = [&](const tdds::GoalId&, const exploration::ProgressSample&, std::uint64_t stamp) {
    const double us = (NowNs() - stamp) * 1e-3;
    std::lock_guard<std::mutex> l(m);
    lat_us.push_back(us);
  };
  tdds::ExplorationClient client(ClientOf(domain, "bench-latency"), cb);
  client.WaitForService(20s);
  const auto id = client.SendGoal(Sphere(2000));
  client.WaitForEnd(id, 600s);
  std::lock_guard<std::mutex> l(m);
  std::printf("progress latency: %zu samples, p50 %.1f us, p99 %.1f us, max %.1f us\n", lat_us.size(),
              Pct(lat_us, 0.5), Pct(lat_us, 0.99), Pct(lat_us, 1.0));
}

constexpr int kResultReps = 20;
const char* const kResultTopic = "tactex/bench/result";

// sized like the service's (keyed: one instance per goal); the defaults
// (10 instances) made every write after the 10th fail
template <class Qos>
void KeepResults(Qos& q) {
  const int keep = 64;
  q.resource_limits().max_instances = keep;
  q.resource_limits().max_samples_per_instance = 1;
  q.resource_limits().max_samples = keep;
}

// the client side of the result part, in its own process (as a client on the
// same host: its own payload pools and mapping of the writer's SHM segment).
// Prints "<taken CLOCK_MONOTONIC ns> <points>" per taken result.
int ResultReader(int domain) {
  tdds::detail::Participant sub(domain, tdds::DefaultQosProfileFile(), "bench-sub");
  std::mutex m;
  std::condition_variable cv;
  int taken_count = 0;
  msg::Result taken;  // reused, as the client does
  tdds::detail::NotifyListener listener([&](fdds::DataReader* r) {
    fdds::SampleInfo info;
    while (r->take_next_sample(&taken, &info) == tdds::detail::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::printf("%llu %zu\n", static_cast<unsigned long long>(NowNs()), taken.cloud().step().size());
      std::fflush(stdout);
      std::lock_guard<std::mutex> l(m);
      ++taken_count;
      cv.notify_all();
    }
  });
  fdds::DataReader* reader = sub.Reader<msg::ResultPubSubType>(kResultTopic, "result_reader", &listener,
                                                               [](fdds::DataReaderQos& q) { KeepResults(q); });
  // both sides matched: the first result is then not a discovery race
  while (tdds::detail::MatchedWriters(reader) == 0) std::this_thread::sleep_for(10ms);
  std::printf("ready\n");
  std::fflush(stdout);
  std::unique_lock<std::mutex> l(m);
  cv.wait_for(l, 120s, [&] { return taken_count >= kResultReps; });
  return 0;
}

// one line from the reader process, or false after `timeout_ms`
bool ReadLine(FILE* f, int fd, int timeout_ms, char* buf, int n) {
  pollfd p{fd, POLLIN, 0};
  if (poll(&p, 1, timeout_ms) <= 0) return false;
  return std::fgets(buf, n, f) != nullptr;
}

// `warm`: as the service, keep a resident heap block for the next result's
// payload (refilled after each result, outside the timed write -> take)
void BigResult(int domain, const char* self, bool warm) {
  int out[2];
  if (pipe(out) != 0) return;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_addclose(&fa, out[0]);
  const std::string dom = std::to_string(domain);
  char* args[] = {const_cast<char*>(self), const_cast<char*>("result-reader"), const_cast<char*>(dom.c_str()), nullptr};
  pid_t child = 0;
  if (posix_spawn(&child, "/proc/self/exe", &fa, nullptr, args, environ) != 0) {
    std::printf("cannot start the reader process\n");
    return;
  }
  close(out[1]);
  FILE* from_reader = fdopen(out[0], "r");
  tdds::detail::Participant pub(domain, tdds::DefaultQosProfileFile(), "bench-pub");
  fdds::DataWriter* w = pub.Writer<msg::ResultPubSubType>(kResultTopic, "result_writer",
                                                         [](fdds::DataWriterQos& q) { KeepResults(q); });
  while (tdds::detail::MatchedReaders(w) == 0) std::this_thread::sleep_for(10ms);
  char line[128];
  if (!ReadLine(from_reader, out[0], 20000, line, sizeof line)) std::printf("reader not ready\n");
  msg::Result res;
  std::vector<exploration::ContactPoint> cloud(100000);
  for (std::size_t i = 0; i < cloud.size(); ++i) cloud[i].p_W.x() = static_cast<double>(i);
  tdds::detail::ToIdl(cloud, &res.cloud());  // as the service converts it
  const std::size_t serialized = msg::Result::getCdrSerializedSize(res);
  tdds::detail::WarmHeapReserve reserve(warm ? tdds::ServiceConfig{}.result_warm_reserve_mb << 20 : 0);
  reserve.Refill();
  std::vector<double> ms, write_ms;
  std::size_t got_points = 0;
  for (int rep = 0; rep < kResultReps; ++rep) {
    res.goal_id()[0] = static_cast<std::uint8_t>(rep);
    msg::Result key;  // as the service does: register with the key alone
    key.goal_id(res.goal_id());
    const fdds::InstanceHandle_t h = w->register_instance(&key);
    const std::uint64_t t0 = NowNs();
    if (!w->write(&res, h)) std::printf("write %d failed\n", rep);
    write_ms.push_back((NowNs() - t0) * 1e-6);
    unsigned long long got_ns = 0;
    if (!ReadLine(from_reader, out[0], 10000, line, sizeof line) ||
        std::sscanf(line, "%llu %zu", &got_ns, &got_points) != 2)
      continue;
    ms.push_back((got_ns - t0) * 1e-6);
    reserve.Refill(serialized);
  }
  std::printf("10^5-point result (%zu points, %.1f MB serialized, reader in another process, %s): p50 %.2f ms,"
              " first %.2f ms, max %.2f ms, %zu of %d taken (write() call p50 %.2f ms, first %.2f ms)\n",
              got_points, static_cast<double>(serialized) / 1e6,
              warm ? "warm writer heap" : "no warm reserve", Pct(ms, 0.5), ms.empty() ? 0.0 : ms.front(),
              Pct(ms, 1.0), ms.size(), kResultReps, Pct(write_ms, 0.5), write_ms.front());
  fclose(from_reader);
  int status = 0;
  waitpid(child, &status, 0);
}

// interval_ms: the service's progress_min_interval_ms (0: progress every step)
void StalledSubscriber(int domain, double interval_ms) {
  const std::string name = "bench-stall-" + std::to_string(static_cast<int>(interval_ms * 1000));
  tdds::ServiceConfig cfg = Config(domain, name, "time_scale: 0");
  cfg.progress_min_interval_ms = interval_ms;
  tdds::ExplorationService service(cfg);
  service.Start();
  tdds::ExplorationClient client(ClientOf(domain, name));
  client.WaitForService(20s);
  auto run = [&] {
    const auto id = client.SendGoal(Sphere(1500));
    return client.WaitForResult(id, 600s).value_or(tdds::GoalResult{});
  };
  run();  // warm-up
  const tdds::GoalResult free_run = run();
  // the loop writes progress itself: one more progress reader (not stalled)
  // costs it one more send per written sample, separately from any stall
  tdds::detail::Participant extra(domain, tdds::DefaultQosProfileFile(), "extra");
  extra.Reader<msg::ProgressPubSubType>(tdds::detail::TopicName(name, "progress"), "progress_reader", nullptr);
  std::this_thread::sleep_for(1s);
  const tdds::GoalResult extra_run = run();
  tdds::GoalResult stalled_run;
  {
    tdds::detail::Participant stalled(domain, tdds::DefaultQosProfileFile(), "stalled");
    auto stall = [](fdds::DataReaderQos& q) {
      q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      q.resource_limits().max_samples = 1;
      q.resource_limits().max_instances = 1;
      q.resource_limits().max_samples_per_instance = 1;
    };
    using tdds::detail::TopicName;
    stalled.Reader<msg::CloudChunkPubSubType>(TopicName(name, "cloud"), "cloud_reader", nullptr, stall);
    stalled.Reader<msg::ProgressPubSubType>(TopicName(name, "progress"), "progress_reader", nullptr, stall);
    stalled.Reader<msg::ReconfigurationEventPubSubType>(TopicName(name, "events"), "event_reader", nullptr, stall);
    stalled.Reader<msg::GoalStatusPubSubType>(TopicName(name, "status"), "status_reader", nullptr, stall);
    stalled.Reader<msg::ResultPubSubType>(TopicName(name, "result"), "result_reader", nullptr, stall);
    std::this_thread::sleep_for(1s);
    stalled_run = run();
  }
  // control: the same goal again once the stalled readers are gone
  std::this_thread::sleep_for(1s);
  const tdds::GoalResult after_run = run();
  std::printf("control-loop step (stub, unpaced, %d steps, progress_min_interval_ms %g), mean: free %.1f us,"
              " one more progress reader %.1f us, plus a stalled subscriber on every topic %.1f us,"
              " stalled subscribers gone again %.1f us (goal wall time %.3f / %.3f / %.3f / %.3f s)\n",
              free_run.steps, interval_ms, free_run.loop_step_mean_us, extra_run.loop_step_mean_us,
              stalled_run.loop_step_mean_us, after_run.loop_step_mean_us, free_run.wall_time_s,
              extra_run.wall_time_s, stalled_run.wall_time_s, after_run.wall_time_s);
}

// What the ROS 2 face costs the control loop (stub, unpaced: the step is
// cheapest there, so a per-step cost shows most): the face off, on with no
// ROS 2 reader, on with an RViz-like reader set (/joint_states, contacts,
// feedback, status), and on with a stalled reader on /joint_states and
// contacts. Goals go through the native client (the face follows them).
void Ros2FaceCost(int domain, int repeats) {
  using tdds::detail::Participant;
  const int steps = 5000;
  auto measure = [&](bool face, const char* readers, double joints_interval_ms = 0.0) {
    const std::string name = std::string("bench_ros2_") + (face ? "on_" : "off_") + readers +
                             std::to_string(static_cast<int>(joints_interval_ms));
    tdds::ServiceConfig cfg = Config(domain, name, "time_scale: 0");
    cfg.ros2_face = face;
    cfg.ros2_joint_states_min_interval_ms = joints_interval_ms;
    cfg.goal_isolation = "thread";
    tdds::ExplorationService service(cfg);
    service.Start();
    tdds::ExplorationClient client(ClientOf(domain, name));
    client.WaitForService(20s);
    Participant ros(domain, tdds::DefaultQosProfileFile(), "ros2-subscriber");
    const tdds::detail::Ros2Names n(name);
    namespace sm = sensor_msgs::msg::dds_;
    auto stall = [](fdds::DataReaderQos& q) {
      q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      q.resource_limits().max_samples = q.resource_limits().max_instances = 1;
      q.resource_limits().max_samples_per_instance = 1;
    };
    std::vector<fdds::DataReader*> rs;
    if (std::string(readers) == "rviz") {
      rs.push_back(ros.Reader<sm::JointState_PubSubType>(n.joint_states, "ros2_topic_reader", nullptr));
      rs.push_back(ros.Reader<sm::PointCloud2_PubSubType>(n.contacts, "ros2_topic_reader", nullptr));
      rs.push_back(ros.Reader<tactex_msgs::action::dds_::Explore_FeedbackMessage_PubSubType>(
          n.feedback, "ros2_topic_reader", nullptr));
      rs.push_back(
          ros.Reader<action_msgs::msg::dds_::GoalStatusArray_PubSubType>(n.status, "ros2_status_reader", nullptr));
    } else if (std::string(readers) == "stalled") {
      rs.push_back(ros.Reader<sm::JointState_PubSubType>(n.joint_states, "ros2_topic_reader", nullptr, stall));
      rs.push_back(ros.Reader<sm::PointCloud2_PubSubType>(n.contacts, "ros2_topic_reader", nullptr, stall));
    }
    std::this_thread::sleep_for(1s);  // discovery
    auto run = [&] {
      const auto id = client.SendGoal(Sphere(steps));
      return client.WaitForResult(id, 600s).value_or(tdds::GoalResult{});
    };
    run();  // warm-up
    std::vector<double> step_us, wall_s;
    for (int i = 0; i < repeats; ++i) {
      const tdds::GoalResult r = run();
      step_us.push_back(r.loop_step_mean_us);
      wall_s.push_back(r.wall_time_s);
    }
    std::printf("ROS 2 face %-3s, readers %-7s, joint states every %4.1f ms (0: period): control-loop step mean over "
                "%d goals of %d steps: median %.1f us (min %.1f, max %.1f); goal wall time median %.3f s\n",
                face ? "on" : "off", readers, joints_interval_ms, repeats, steps, Pct(step_us, 0.5), Pct(step_us, 0.0),
                Pct(step_us, 1.0), Pct(wall_s, 0.5));
  };
  measure(false, "none");
  measure(true, "none");
  measure(true, "rviz");
  measure(true, "stalled");
  measure(true, "rviz", 10.0);
}

}  // namespace

// tactex_bench_dds [latency] [result] [result-cold] [stall] [ros2]: the named parts
// only (default all but result-cold, the result without the warm reserve);
// `result-reader DOMAIN` is the result part's reader process (started by it)
int main(int argc, char** argv) {
  // service and client share this process: the benchmark's DDS traffic stays
  // on this host (TACTEX_DDS_LOCALHOST=0 in the environment overrides)
  setenv("TACTEX_DDS_LOCALHOST", "1", 0);
  auto want = [&](const char* part) {
    if (argc < 2) return true;
    for (int i = 1; i < argc; ++i)
      if (std::string(argv[i]) == part) return true;
    return false;
  };
  eprosima::fastrtps::LibrarySettingsAttributes lib;
  lib.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(lib);
  if (argc == 3 && std::string(argv[1]) == "result-reader") return ResultReader(std::atoi(argv[2]));
  const int domain = 1 + static_cast<int>(getpid() % 200);
  if (want("latency")) ProgressLatency(domain);
  if (want("result")) BigResult(domain, argv[0], true);
  if (argc >= 2 && want("result-cold")) BigResult(domain, argv[0], false);
  if (argc >= 2 && want("ros2")) Ros2FaceCost(domain, 7);
  if (want("stall")) {
    StalledSubscriber(domain, 0.0);  // every step on the wire (before progress_min_interval_ms)
    StalledSubscriber(domain, tdds::ServiceConfig{}.progress_min_interval_ms);
  }
  return 0;
}
