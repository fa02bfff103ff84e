#include "goal_worker.hpp"

#include <chrono>
#include <time.h>

#include "tactex/exploration/run.hpp"

namespace tactex::dds::detail {
namespace {

using Clock = std::chrono::steady_clock;

GoalResult Aborted(ReasonCode code, const std::string& why) {
  GoalResult r;
  r.state = GoalState::kAborted;
  r.code = code;
  r.message = why;
  return r;
}

}  // namespace

std::uint64_t MonotonicNs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + ts.tv_nsec;
}

// runs on the control loop's thread: copy, short lock, notify, return.
// Progress is written here directly: a hand-off to the publisher thread cost
// a wake-up plus a second runnable thread on 2 cores (docs/BENCHMARKS.md).
// It is decimated to one write per env.progress_min_interval_ns, so the cost
// of each progress reader is bounded by that rate, not by the step rate.
class GoalWorker::Observer final : public exploration::ExplorationObserver {
 public:
  Observer(GoalOutbox* box, const std::function<void()>& notify, const WorkerEnv& env)
      : box_(box), notify_(notify), env_(env), throttle_(env.progress_min_interval_ns) {}
  void OnProgress(const exploration::ProgressSample& p) override {
    history.push_back(p);
    if (!env_.write_progress) return;
    const std::uint64_t now = MonotonicNs();
    if (throttle_.Admit(now)) Write(p, now);  // else history.back() goes out later or in FlushProgress
  }
  /// after the last step: the final step's progress goes out if it was held back
  void FlushProgress() {
    if (throttle_.TakeUnsent() && !history.empty()) Write(history.back(), MonotonicNs());
  }
  void OnJointState(const hal::JointState& js) override {
    joint_times.push_back(js.stamp_s);
    for (int j = 0; j < js.position.size(); ++j) joint_positions.push_back(static_cast<float>(js.position[j]));
    if (env_.write_joints) env_.write_joints(js);
  }
  void OnContacts(const std::vector<exploration::ContactPoint>& c) override {
    std::lock_guard<std::mutex> lock(box_->mutex);
    if (box_->cloud.size() + c.size() > GoalOutbox::kMaxPendingPoints) {
      box_->dropped += static_cast<std::uint32_t>(c.size());
      return;
    }
    box_->cloud.insert(box_->cloud.end(), c.begin(), c.end());
  }
  void OnReconfiguration(const exploration::ReconfigurationEvent& e) override {
    events.push_back(e);
    {
      std::lock_guard<std::mutex> lock(box_->mutex);
      if (box_->events.size() >= GoalOutbox::kMaxPendingEvents) {
        ++box_->dropped;
        return;
      }
      box_->events.push_back(e);
    }
    notify_();
  }
  std::vector<exploration::ProgressSample> history;
  std::vector<exploration::ReconfigurationEvent> events;
  std::vector<double> joint_times;
  std::vector<float> joint_positions;

 private:
  void Write(const exploration::ProgressSample& p, std::uint64_t now) {
    if (!env_.write_progress(p, now)) {
      std::lock_guard<std::mutex> lock(box_->mutex);
      ++box_->dropped;
    }
  }
  GoalOutbox* box_;
  const std::function<void()>& notify_;
  const WorkerEnv& env_;
  ProgressThrottle throttle_;
};

GoalWorker::GoalWorker(ValidGoal goal, WorkerEnv env, std::shared_ptr<GoalOutbox> box, std::function<void()> notify)
    : goal_(std::move(goal)), env_(std::move(env)), box_(std::move(box)), notify_(std::move(notify)) {}

void GoalWorker::Run() {
  GoalResult r;
  try {
    r = Execute();
  } catch (const std::exception& e) {
    r = Aborted(ReasonCode::kBackendFault, std::string("exploration failed: ") + e.what());
  } catch (...) {
    r = Aborted(ReasonCode::kBackendFault, "exploration failed: unknown exception");
  }
  Finish(std::move(r));
}

void GoalWorker::Finish(GoalResult r) {
  r.id = goal_.spec.id;
  r.backend = env_.backend;
  r.scene_name = goal_.spec.scene_name;
  {
    std::lock_guard<std::mutex> lock(box_->mutex);
    r.dropped_samples = box_->dropped;
    box_->result = std::move(r);
    box_->done = true;
  }
  notify_();
}

GoalResult GoalWorker::Execute() {
  const auto t0 = Clock::now();
  exploration::RunSpec spec;
  spec.backend = env_.backend;
  spec.backend_options_yaml = env_.backend_options_yaml;
  spec.hand = env_.hand;
  spec.object = goal_.spec.object;
  spec.estimate = goal_.estimate;
  spec.params = goal_.params;
  spec.params.control_period = env_.control_period_s;
  spec.evaluate = env_.evaluate_quality;
  Observer observer(box_.get(), notify_, env_);
  exploration::RunHooks hooks;
  hooks.on_start = [&](hal::HardwareHandle&, exploration::Explorer&) {
    {
      std::lock_guard<std::mutex> lock(box_->mutex);
      box_->executing = true;
    }
    notify_();
  };
  hooks.cancel = [&] { return cancel_.load() || abort_.is_set(); };
  hooks.on_advance = env_.on_advance;
  hooks.on_loop_end = [&] {
    observer.FlushProgress();
    if (env_.on_loop_end) env_.on_loop_end();
  };
  const exploration::RunReport rep = exploration::RunExploration(spec, *env_.loader, {&observer}, hooks);
  using Stage = exploration::RunReport::Stage;
  switch (rep.stage) {
    case Stage::kLoad: return Aborted(ReasonCode::kBackendFault, "exploration failed: " + rep.status.message());
    case Stage::kConfigure:
      return Aborted(rep.status.code() == hal::Status::Code::kUnsupported ? ReasonCode::kUnsupported
                                                                          : ReasonCode::kBackendFault,
                     "backend configure: " + rep.status.ToString());
    case Stage::kActivate: return Aborted(ReasonCode::kBackendFault, "backend activate: " + rep.status.ToString());
    case Stage::kExplore: break;
  }
  const exploration::ExplorationResult& er = rep.result;
  GoalResult r;
  r.termination = er.reason;
  r.message = er.message;
  if (abort_.is_set()) {
    r.state = GoalState::kAborted;
    r.code = abort_.code();
    r.message = abort_.why();
  } else if (!rep.status.ok() || er.reason == exploration::TerminationReason::kFault) {
    r.state = GoalState::kAborted;
    r.code = ReasonCode::kBackendFault;
    if (r.message.empty()) r.message = rep.status.ToString();
  } else if (er.reason == exploration::TerminationReason::kNoContact) {
    r.state = GoalState::kAborted;
    r.code = ReasonCode::kNoContact;
    r.message = "no contact in the first " + std::to_string(er.steps) +
                " steps (termination.no_contact_steps): is the object within the hand's reach, above the ground?";
  } else if (er.reason == exploration::TerminationReason::kCanceled) {
    r.state = GoalState::kCanceled;
    r.message = "canceled by the client";
  } else {
    r.state = GoalState::kSucceeded;
    r.message = exploration::TerminationReasonName(er.reason);
  }
  r.steps = er.steps;
  r.sim_time_s = er.sim_time_s;
  r.contacts = static_cast<int>(er.cloud.size());
  r.cloud = er.cloud;
  r.attractive_initial = er.attractive_initial;
  r.attractive_refined = er.attractive_refined;
  r.attractive_remaining = static_cast<int>(er.attractive_remaining.size());
  r.attractive_points = er.attractive_remaining;
  for (int j : env_.hand->dof_joints()) r.joint_names.push_back(env_.hand->joints()[j].name);
  if (observer.joint_positions.size() == observer.joint_times.size() * r.joint_names.size()) {
    r.joint_times_s = std::move(observer.joint_times);
    r.joint_positions = std::move(observer.joint_positions);
  }
  r.reconfigurations_small = er.reconfigurations_small;
  r.reconfigurations_large = er.reconfigurations_large;
  r.history = std::move(observer.history);
  r.events = std::move(observer.events);
  r.loop_step_mean_us = rep.step_mean_us;
  r.loop_step_max_us = rep.step_max_us;
  if (rep.quality) {
    r.has_quality = true;
    r.coverage_5mm = rep.quality->coverage;
    r.mean_error_mm = 1e3 * rep.quality->mean_distance;
    r.max_error_mm = 1e3 * rep.quality->max_distance;
    r.chamfer_mm = 1e3 * rep.quality->chamfer;
  }
  r.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

}  // namespace tactex::dds::detail
