// tactex-goal-worker: runs one goal's backend and control loop for the
// service that started it (ServiceConfig::goal_isolation "process").
//
// Usage (by the service only): tactex-goal-worker --parent-pid PID, with fd 3
// a connected AF_UNIX stream socket speaking worker_pipe.hpp's frames. It
// reads one kJob, runs the goal with the same GoalWorker as the in-process
// path, streams heartbeats, progress, contacts and events, ends with one
// kResult and exits 0. It dies with its parent (PR_SET_PDEATHSIG) and ends
// the goal (ABORTED shutdown) when the service's end of the socket closes.
#include <sys/prctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>

#include "tactex_version.hpp"
#include "goal_validation.hpp"
#include "goal_worker.hpp"
#include "idl_conversion.hpp"
#include "tactex/dds/service_config.hpp"
#include "tactex/hal/hand_description.hpp"
#include "tactex/hal/plugin_loader.hpp"
#include "worker_pipe.hpp"

namespace {

using namespace tactex;
using namespace tactex::dds;
using namespace tactex::dds::detail;

constexpr int kFd = 3;

[[noreturn]] void Die(const std::string& why) {
  std::fprintf(stderr, "tactex-goal-worker: %s\n", why.c_str());
  std::_Exit(2);
}

// reads one frame, blocking; nothing on EOF or error
std::optional<Frame> ReadFrame(FrameParser* parser) {
  char buf[1 << 16];
  while (true) {
    if (auto f = parser->Next()) return f;
    const ssize_t n = recv(kFd, buf, sizeof buf, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return std::nullopt;
    parser->Feed(buf, static_cast<std::size_t>(n));
  }
}

// Frames of the control loop's thread, sent at each backend Advance (the
// heartbeat), at the loop's end and with the result: one send per period.
class Outlet {
 public:
  Outlet(GoalId id, std::shared_ptr<GoalOutbox> box) : id_(id), box_(std::move(box)) {}
  void Joints(const hal::JointState& js) { AppendFrame(FrameType::kJoints, EncodeJoints(js), &pending_); }
  void Progress(const exploration::ProgressSample& p, std::uint64_t stamp) {
    AppendFrame(FrameType::kProgress, EncodeProgress(ToIdl(id_, std::string(), p, stamp)), &pending_);
  }
  // sent when kFlushInterval has passed since the last send: a simulation
  // far faster than real time wakes the service at most 1 / kFlushInterval
  // times a second; at the paper's 40 ms period every period goes at once
  void Heartbeat(long advances) {
    const std::string v(reinterpret_cast<const char*>(&advances), sizeof advances);
    Drain();
    AppendFrame(FrameType::kHeartbeat, v, &pending_);
    const auto now = std::chrono::steady_clock::now();
    if (now - last_send_ < kFlushInterval) return;
    last_send_ = now;
    Send();
  }
  void Control(FrameType t) {
    Drain();
    AppendFrame(t, {}, &pending_);
    Send();
  }
  void Result(const GoalResult& r, const std::string& client_id) {
    Drain();
    msg::Result m;
    ToIdl(r, client_id, &m);
    AppendFrame(FrameType::kResult, EncodeResult(m), &pending_);
    Send();
  }

 private:
  // the outbox the GoalWorker fills: contacts, events, the start
  void Drain() {
    std::vector<exploration::ContactPoint> cloud;
    std::deque<exploration::ReconfigurationEvent> events;
    bool executing = false;
    {
      std::lock_guard<std::mutex> lock(box_->mutex);
      cloud.swap(box_->cloud);
      events.swap(box_->events);
      executing = box_->executing && !executing_sent_;
    }
    if (executing) {
      executing_sent_ = true;
      AppendFrame(FrameType::kExecuting, {}, &pending_);
    }
    constexpr std::size_t kChunk = 4096;
    for (std::size_t i = 0; i < cloud.size(); i += kChunk) {
      msg::CloudChunk c;
      c.goal_id(id_);
      const std::size_t n = std::min(kChunk, cloud.size() - i);
      for (std::size_t j = i; j < i + n; ++j) c.points().push_back(ToIdl(cloud[j]));
      AppendFrame(FrameType::kContacts, EncodeCloudChunk(c), &pending_);
    }
    std::uint32_t seq = 0;
    for (const auto& e : events) AppendFrame(FrameType::kEvent, EncodeEvent(ToIdl(id_, std::string(), seq++, e)), &pending_);
  }
  void Send() {
    if (!SendAll(kFd, pending_)) std::_Exit(3);  // the service is gone
    pending_.clear();
  }

  static constexpr std::chrono::milliseconds kFlushInterval{10};
  GoalId id_;
  std::shared_ptr<GoalOutbox> box_;
  std::string pending_;
  bool executing_sent_ = false;
  std::chrono::steady_clock::time_point last_send_{};
};

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--version") == 0) {
    std::printf("%s\n", tactex::VersionLine("tactex-goal-worker").c_str());
    return 0;
  }
  if (argc != 3 || std::strcmp(argv[1], "--parent-pid") != 0) {
    std::fprintf(stderr,
                 "tactex-goal-worker is started by tactex-server (goal_isolation: process), not by hand.\n"
                 "usage: tactex-goal-worker --parent-pid PID   (fd 3: the service's socket)\n");
    return 2;
  }
  // end with the service, even by kill -9
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (std::to_string(getppid()) != argv[2]) Die("the service that started this worker is gone");
  // descriptors the service leaked into us (its DDS sockets): not ours
  for (int fd = kFd + 1; fd < 1024; ++fd) close(fd);

  FrameParser parser;
  auto job = ReadFrame(&parser);
  if (!job || job->type != FrameType::kJob) Die("no job frame on fd 3");
  std::string yaml;
  msg::GoalRequest request;
  if (!DecodeJob(job->payload, &yaml, &request)) Die("malformed job frame");

  ServiceConfig config;
  ValidGoal goal;
  std::shared_ptr<const hal::HandDescription> hand;
  std::unique_ptr<hal::PluginLoader> loader;
  GoalLimits limits;
  std::optional<Rejection> why;
  try {
    config = ParseServiceConfig(yaml);
    hand = hal::HandDescription::FromUrdfFile(config.urdf_path);
    loader = std::make_unique<hal::PluginLoader>(config.plugin_paths);
    limits.config = &config;
    // the service checked the kind against its backend already
    for (int k = 0; k <= 4; ++k) limits.supported_kinds.push_back(static_cast<hal::ObjectSpec::Kind>(k));
    for (const std::string& d : config.mesh_dirs) {
      std::error_code ec;
      const auto c = std::filesystem::weakly_canonical(d, ec);
      if (!ec) limits.mesh_dirs.push_back(c.string());
    }
    why = ValidateGoal(request, limits, &goal);
  } catch (const std::exception& e) {
    why = Rejection{ReasonCode::kBackendFault, std::string("goal worker set-up: ") + e.what()};
  }

  auto box = std::make_shared<GoalOutbox>();
  Outlet out(request.goal_id(), box);
  if (why) {
    GoalResult r;
    r.id = request.goal_id();
    r.state = GoalState::kAborted;
    r.code = why->code;
    r.message = why->message;
    out.Result(r, request.client_id().to_string());
    return 0;
  }

  WorkerEnv env;
  env.hand = hand;
  env.loader = loader.get();
  env.backend = config.backend;
  env.backend_options_yaml = config.backend_options_yaml;
  env.control_period_s = config.control_period_s;
  env.evaluate_quality = config.evaluate_quality;
  env.progress_min_interval_ns = 0;  // every row to the service, which throttles the wire
  env.write_progress = [&out](const exploration::ProgressSample& p, std::uint64_t stamp) {
    out.Progress(p, stamp);
    return true;
  };
  env.on_advance = [&out](long n) { out.Heartbeat(n); };
  env.on_loop_end = [&out] { out.Control(FrameType::kLoopEnded); };
  if (config.ros2_face) env.write_joints = [&out](const hal::JointState& js) { out.Joints(js); };
  const std::string client_id = goal.client_id;
  GoalWorker worker(std::move(goal), env, box, [] {});

  // the service's commands; its end closing means it is shutting down
  std::thread commands([&worker, &parser] {
    while (auto f = ReadFrame(&parser)) {
      if (f->type == FrameType::kCancel) worker.Cancel();
      if (f->type == FrameType::kAbort) {
        ReasonCode code = ReasonCode::kShutdown;
        std::string why_text;
        if (DecodeAbort(f->payload, &code, &why_text)) worker.Abort(code, why_text);
      }
    }
    worker.Abort(ReasonCode::kShutdown, "the service closed the goal's worker connection");
  });
  commands.detach();

  worker.Run();
  GoalResult r;
  {
    std::lock_guard<std::mutex> lock(box->mutex);
    r = std::move(box->result);
  }
  out.Result(r, client_id);
  std::fflush(stderr);
  std::_Exit(0);  // the command thread is blocked in recv: no orderly teardown needed
}
