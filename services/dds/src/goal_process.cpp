#include "goal_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include "idl_conversion.hpp"
#include "worker_pipe.hpp"

extern char** environ;

namespace tactex::dds::detail {
namespace {

using Clock = std::chrono::steady_clock;

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::string Describe(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = sigabbrev_np(sig);
    return std::string("killed by signal ") + std::to_string(sig) + (name ? std::string(" (SIG") + name + ")" : "");
  }
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  return "ended (status " + std::to_string(status) + ")";
}

// waits for the child up to `limit`, then kills it; returns its wait status
int Reap(pid_t pid, Clock::duration limit) {
  int status = 0;
  const auto until = Clock::now() + limit;
  while (true) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r < 0 && errno != EINTR) return 0;
    if (Clock::now() >= until) {
      kill(pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      return status;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace

// What the supervisor received from its worker so far: the partial outputs.
struct GoalProcess::Session {
  std::vector<exploration::ContactPoint> cloud;
  std::vector<exploration::ProgressSample> history;
  std::vector<exploration::ReconfigurationEvent> events;
  long advances = 0;
  bool executing = false, loop_ended = false;
  std::optional<GoalResult> result;
};

GoalProcess::GoalProcess(msg::GoalRequest request, std::string scene_name, ProcessEnv env,
                         std::shared_ptr<GoalOutbox> box, std::function<void()> notify)
    : request_(std::move(request)), id_(request_.goal_id()), scene_name_(std::move(scene_name)), env_(std::move(env)),
      box_(std::move(box)), notify_(std::move(notify)) {}

void GoalProcess::Run() {
  GoalResult r;
  try {
    r = Supervise();
  } catch (const std::exception& e) {
    r.state = GoalState::kAborted;
    r.code = ReasonCode::kBackendFault;
    r.message = std::string("goal supervisor: ") + e.what();
  }
  r.id = id_;
  r.backend = env_.backend;
  r.scene_name = scene_name_;
  {
    std::lock_guard<std::mutex> lock(box_->mutex);
    r.dropped_samples += box_->dropped;
    box_->result = std::move(r);
    box_->done = true;
  }
  notify_();
}

GoalResult GoalProcess::Supervise() {
  const auto t0 = Clock::now();
  auto fail = [&](ReasonCode code, const std::string& why) {
    GoalResult r;
    r.state = GoalState::kAborted;
    r.code = code;
    r.message = why;
    r.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return r;
  };

  int sv[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    return fail(ReasonCode::kBackendFault, std::string("worker socket: ") + std::strerror(errno));
  // the worker's end becomes its fd 3; dup2 onto itself would keep CLOEXEC
  int child_fd = sv[1];
  if (child_fd == 3) {
    child_fd = fcntl(sv[1], F_DUPFD_CLOEXEC, 10);
    close(sv[1]);
  }
  const int fd = sv[0];
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, child_fd, 3);
  posix_spawn_file_actions_adddup2(&fa, 2, 1);  // its stdout (plugins' chatter) to the service's stderr
  const std::string ppid = std::to_string(getpid());
  const std::string exe = env_.worker_executable;
  std::vector<char*> argv{const_cast<char*>(exe.c_str()), const_cast<char*>("--parent-pid"),
                          const_cast<char*>(ppid.c_str()), nullptr};
  // its own process group (a terminal's Ctrl-C reaches the service, which
  // then ends its goals in order), no signals blocked (tactex-server blocks
  // SIGINT/SIGTERM for sigwait), default dispositions
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&fa);
  close(child_fd);
  if (rc != 0) {
    close(fd);
    return fail(ReasonCode::kBackendFault, "cannot start the goal worker '" + exe + "': " + std::strerror(rc));
  }

  std::string job;
  AppendFrame(FrameType::kJob, EncodeJob(env_.config_yaml, request_), &job);
  SendAll(fd, job);  // a failure shows as the worker's end below

  Session s;
  FrameParser parser;
  ProgressThrottle throttle(env_.progress_min_interval_ns);
  bool cancel_sent = false, abort_sent = false, timed_out = false;
  std::string timeout_what = "start (worker start, backend configure and activate)";
  auto deadline = Clock::now() + Seconds(env_.start_timeout_s);
  std::vector<char> buf(1 << 16);

  auto handle = [&](Frame& f) {
    const auto now = Clock::now();
    switch (f.type) {
      case FrameType::kHeartbeat:
        ++s.advances;
        deadline = now + Seconds(env_.step_timeout_s);
        timeout_what = "next control period";
        break;
      case FrameType::kExecuting: {
        s.executing = true;
        std::lock_guard<std::mutex> lock(box_->mutex);
        box_->executing = true;
      }
        notify_();
        break;
      case FrameType::kProgress: {
        msg::Progress m;
        if (!Decode(f.payload, &m)) throw std::runtime_error("malformed progress frame from the worker");
        s.history.push_back(FromIdl(m));
        const std::uint64_t ns = MonotonicNs();
        if (env_.write_progress && throttle.Admit(ns) && !env_.write_progress(s.history.back(), ns)) {
          std::lock_guard<std::mutex> lock(box_->mutex);
          ++box_->dropped;
        }
        break;
      }
      case FrameType::kContacts: {
        msg::CloudChunk m;
        if (!Decode(f.payload, &m)) throw std::runtime_error("malformed contacts frame from the worker");
        const std::size_t first = s.cloud.size();
        for (const auto& p : m.points()) s.cloud.push_back(FromIdl(p));
        std::lock_guard<std::mutex> lock(box_->mutex);
        if (box_->cloud.size() + m.points().size() > GoalOutbox::kMaxPendingPoints) {
          box_->dropped += static_cast<std::uint32_t>(m.points().size());
        } else {
          box_->cloud.insert(box_->cloud.end(), s.cloud.begin() + static_cast<long>(first), s.cloud.end());
        }
        break;
      }
      case FrameType::kEvent: {
        msg::ReconfigurationEvent m;
        if (!Decode(f.payload, &m)) throw std::runtime_error("malformed event frame from the worker");
        s.events.push_back(FromIdl(m));
        {
          std::lock_guard<std::mutex> lock(box_->mutex);
          if (box_->events.size() >= GoalOutbox::kMaxPendingEvents) ++box_->dropped;
          else box_->events.push_back(s.events.back());
        }
        notify_();
        break;
      }
      case FrameType::kJoints: {
        hal::JointState js;
        if (!DecodeJoints(f.payload, &js)) throw std::runtime_error("malformed joints frame from the worker");
        if (env_.write_joints) env_.write_joints(js);
        break;
      }
      case FrameType::kLoopEnded:
        s.loop_ended = true;
        deadline = now + Seconds(env_.start_timeout_s);
        timeout_what = "end (quality evaluation and result)";
        break;
      case FrameType::kResult: {
        msg::Result m;
        if (!Decode(f.payload, &m)) throw std::runtime_error("malformed result frame from the worker");
        s.result = FromIdl(m);
        break;
      }
      default:
        throw std::runtime_error("unknown frame type " + std::to_string(static_cast<int>(f.type)) +
                                 " from the worker");
    }
  };

  while (!s.result) {
    if (cancel_.load() && !cancel_sent) {
      std::string c;
      AppendFrame(FrameType::kCancel, {}, &c);
      SendAll(fd, c);
      cancel_sent = true;
    }
    if (abort_.is_set() && !abort_sent) {
      std::string a;
      AppendFrame(FrameType::kAbort, EncodeAbort(abort_.code(), abort_.why()), &a);
      SendAll(fd, a);
      abort_sent = true;
    }
    const auto now = Clock::now();
    if (now >= deadline) {
      timed_out = true;
      kill(pid, SIGKILL);
      break;
    }
    // wake at least every 50 ms for cancels and aborts
    const auto wait = std::min<Clock::duration>(deadline - now, std::chrono::milliseconds(50));
    pollfd p{fd, POLLIN, 0};
    const int pr = poll(&p, 1, static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(wait).count()) + 1);
    if (pr < 0 && errno != EINTR) break;
    if (pr <= 0) continue;
    const ssize_t n = recv(fd, buf.data(), buf.size(), 0);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n <= 0) break;  // the worker is gone
    parser.Feed(buf.data(), static_cast<std::size_t>(n));
    try {
      while (auto f = parser.Next()) {
        handle(*f);
        if (s.result) break;
      }
    } catch (const std::exception&) {
      kill(pid, SIGKILL);  // a worker that speaks garbage is not trusted further
      break;
    }
  }
  close(fd);
  const int status = Reap(pid, s.result ? Seconds(5.0) : Seconds(1.0));
  if (env_.write_progress && throttle.TakeUnsent() && !s.history.empty())
    env_.write_progress(s.history.back(), MonotonicNs());
  if (s.result) {
    GoalResult r = std::move(*s.result);
    r.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return r;
  }

  // no result: the partial outputs received so far
  GoalResult r;
  r.state = GoalState::kAborted;
  r.termination = exploration::TerminationReason::kFault;
  const int step = s.history.empty() ? 0 : s.history.back().step;
  // what the service saw: the worker sends every 10 ms, so the last few
  // periods before a crash or hang may be missing from these counts
  const std::string where = "after " + std::to_string(s.advances) + " control periods seen (step " +
                            std::to_string(step) + "), pid " + std::to_string(pid);
  if (timed_out) {
    r.code = ReasonCode::kBackendTimeout;
    const double limit = s.advances == 0 || s.loop_ended ? env_.start_timeout_s : env_.step_timeout_s;
    char limit_s[32];
    std::snprintf(limit_s, sizeof limit_s, "%g", limit);
    r.message = "watchdog: the " + timeout_what + " took longer than " + limit_s + " s; the worker was killed " + where;
  } else {
    r.code = ReasonCode::kBackendCrash;
    r.message = "the backend's worker process " + Describe(status) + " " + where;
  }
  r.steps = step;
  r.sim_time_s = s.history.empty() ? 0.0 : s.history.back().time_s;
  r.contacts = static_cast<int>(s.cloud.size());
  if (!s.history.empty()) {
    r.attractive_initial = s.history.back().attractive_initial;
    r.attractive_remaining = s.history.back().attractive_remaining;
  }
  for (const auto& e : s.events) {
    r.reconfigurations_small += e.kind == exploration::ReconfigurationEvent::Kind::kSmallStart;
    r.reconfigurations_large += e.kind == exploration::ReconfigurationEvent::Kind::kLargeStart;
  }
  r.cloud = std::move(s.cloud);
  r.history = std::move(s.history);
  r.events = std::move(s.events);
  r.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

}  // namespace tactex::dds::detail
