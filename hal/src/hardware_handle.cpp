#include "tactex/hal/hardware_handle.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tactex::hal {
namespace {
// a plugin's exception never crosses the handle: it is the backend's fault
template <class F>
Status Barrier(const std::string& backend, const char* call, F&& f) {
  try {
    return f();
  } catch (const std::exception& e) {
    return Status::Fault("backend '" + backend + "' threw in " + call + ": " + e.what());
  } catch (...) {
    return Status::Fault("backend '" + backend + "' threw in " + call);
  }
}

double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

const char* StateName(HardwareHandle::State s) {
  switch (s) {
    case HardwareHandle::State::kUnconfigured: return "unconfigured";
    case HardwareHandle::State::kInactive: return "inactive";
    case HardwareHandle::State::kActive: return "active";
    case HardwareHandle::State::kFault: return "fault";
  }
  return "unknown";
}

HardwareHandle::HardwareHandle(LoadedBackend loaded) : loaded_(std::move(loaded)) {
  if (!loaded_.backend) throw std::invalid_argument("HardwareHandle: no backend");
  name_ = loaded_.backend->name();
}

HardwareHandle::~HardwareHandle() {
  if (state_ == State::kActive || state_ == State::kFault)
    Barrier(name_, "OnDeactivate", [&] { return loaded_.backend->OnDeactivate(); });
  ik_.reset();
  // the backend must die before its library is unloaded
  loaded_.backend.reset();
}

bool HardwareHandle::has_native_cartesian() const { return loaded_.backend->cartesian() != nullptr; }

Status HardwareHandle::Require(State s, const char* call) const {
  if (state_ == s) return Status::Ok();
  return Status::WrongState(std::string(call) + " needs state " + StateName(s) + ", backend '" + name_ +
                            "' is " + StateName(state_));
}

Status HardwareHandle::Track(Status s) {
  if (s.code() == Status::Code::kFault) state_ = State::kFault;
  return s;
}

Status HardwareHandle::Configure(const BackendConfig& config) {
  if (state_ != State::kUnconfigured && state_ != State::kInactive) return Require(State::kUnconfigured, "Configure");
  if (!config.hand) return Status::InvalidArgument("BackendConfig.hand is null");
  if (!loaded_.backend->joints() || !loaded_.backend->pads()) {
    return Status::Unsupported("backend '" + name_ + "' provides no joint or tactile interface");
  }
  // from here a failure leaves the handle unconfigured: whatever the backend
  // kept of an earlier configuration is not to be used
  state_ = State::kUnconfigured;
  ik_.reset();
  Status s = Barrier(name_, "OnConfigure", [&] { return loaded_.backend->OnConfigure(config); });
  if (!s.ok()) return s;
  hand_ = config.hand;
  kinematics_ = std::make_unique<Kinematics>(hand_);
  timing_ = AdvanceTiming{};
  if (!loaded_.backend->cartesian()) {
    DifferentialIkParams p;
    p.dt = config.control_period_s;
    ik_ = std::make_unique<DifferentialIkAdapter>(*kinematics_, loaded_.backend->joints(), p);
  }
  state_ = State::kInactive;
  return Status::Ok();
}

Status HardwareHandle::Activate() {
  if (Status s = Require(State::kInactive, "Activate"); !s.ok()) return s;
  Status s = Barrier(name_, "OnActivate", [&] { return loaded_.backend->OnActivate(); });
  if (s.ok()) state_ = State::kActive;
  advance_calls_ = 0;
  return Track(s);
}

Status HardwareHandle::Deactivate() {
  if (state_ != State::kActive && state_ != State::kFault) return Require(State::kActive, "Deactivate");
  Status s = Barrier(name_, "OnDeactivate", [&] { return loaded_.backend->OnDeactivate(); });
  // a backend that faults while deactivating stays in fault (configure it again)
  state_ = s.code() == Status::Code::kFault ? State::kFault : State::kInactive;
  return s;
}

Status HardwareHandle::ReadJoints(JointState* out) {
  if (Status s = Require(State::kActive, "ReadJoints"); !s.ok()) return s;
  return Track(Barrier(name_, "ReadJoints", [&] { return loaded_.backend->joints()->ReadJoints(out); }));
}

Status HardwareHandle::CheckJoints(const JointCommand& cmd) const {
  const auto n = static_cast<size_t>(hand_->num_dofs());
  if (cmd.mode.size() != n || static_cast<size_t>(cmd.target.size()) != n ||
      static_cast<size_t>(cmd.max_effort.size()) != n) {
    return Status::InvalidArgument("JointCommand: mode/target/max_effort must have " + std::to_string(n) + " entries");
  }
  if (!cmd.target.allFinite() || !cmd.max_effort.allFinite()) {
    return Status::InvalidArgument("JointCommand: target or max_effort is not finite");
  }
  return Status::Ok();
}

Status HardwareHandle::WriteJoints(const JointCommand& cmd) {
  if (Status s = Require(State::kActive, "WriteJoints"); !s.ok()) return s;
  if (Status s = CheckJoints(cmd); !s.ok()) return s;
  return Track(Barrier(name_, "WriteJoints", [&] { return loaded_.backend->joints()->WriteJoints(cmd); }));
}

Status HardwareHandle::ReadPads(std::vector<PadReading>* out) {
  if (Status s = Require(State::kActive, "ReadPads"); !s.ok()) return s;
  return Track(Barrier(name_, "ReadPads", [&] { return loaded_.backend->pads()->ReadPads(out); }));
}

Status HardwareHandle::CheckCartesian(const CartesianCommand& cmd) const {
  for (const auto& r : cmd.rcps) {
    if (r.rcp < 0 || r.rcp >= static_cast<int>(hand_->rcps().size())) {
      return Status::InvalidArgument("CartesianCommand: rcp index " + std::to_string(r.rcp) + " out of range [0, " +
                                     std::to_string(hand_->rcps().size() - 1) + "]");
    }
    if (!r.v_W.allFinite() || !std::isfinite(r.max_force)) {
      return Status::InvalidArgument("CartesianCommand: velocity of rcp '" + hand_->rcps()[r.rcp].name + "' is not finite");
    }
    if (!(r.weight > 0.0) || !std::isfinite(r.weight) || r.priority < -1) {
      return Status::InvalidArgument("CartesianCommand: rcp '" + hand_->rcps()[r.rcp].name +
                                     "' needs weight > 0 and priority >= -1");
    }
  }
  if (cmd.palm.enabled && (!cmd.palm.n_target_W.allFinite() || cmd.palm.n_target_W.norm() < 1e-9)) {
    return Status::InvalidArgument("CartesianCommand: palm.n_target_W must be a finite non-zero vector");
  }
  return Status::Ok();
}

Status HardwareHandle::WriteCartesian(const CartesianCommand& cmd) {
  if (Status s = Require(State::kActive, "WriteCartesian"); !s.ok()) return s;
  MotionCommand m;
  m.cartesian = cmd;
  return Write(m);
}

Status HardwareHandle::Write(const MotionCommand& cmd) {
  if (Status s = Require(State::kActive, "Write"); !s.ok()) return s;
  if (Status s = CheckCartesian(cmd.cartesian); !s.ok()) return s;
  const bool joints = !cmd.joints.mode.empty();
  if (joints) {
    if (Status s = CheckJoints(cmd.joints); !s.ok()) return s;
  }
  CartesianInterface* c = loaded_.backend->cartesian();
  if (!c) return Track(Barrier(name_, "WriteJoints", [&] { return ik_->Write(cmd); }));
  if (Status s = Track(Barrier(name_, "WriteCartesian", [&] { return c->WriteCartesian(cmd.cartesian); })); !s.ok())
    return s;
  if (!joints) return Status::Ok();
  return Track(Barrier(name_, "WriteJoints", [&] { return loaded_.backend->joints()->WriteJoints(cmd.joints); }));
}

Status HardwareHandle::Advance() {
  if (Status s = Require(State::kActive, "Advance"); !s.ok()) return s;
  auto advance = [&] { return Track(Barrier(name_, "Advance", [&] { return loaded_.backend->Advance(); })); };
  if (!timing_on_) {
    Status s = advance();
    if (on_advance_) on_advance_(++advance_calls_);
    return s;
  }
  const double t0 = ThreadCpuSeconds();
  Status s = advance();
  const double dt = ThreadCpuSeconds() - t0;
  ++timing_.calls;
  timing_.cpu_s += dt;
  timing_.max_cpu_s = std::max(timing_.max_cpu_s, dt);
  if (on_advance_) on_advance_(++advance_calls_);
  return s;
}

double HardwareHandle::Now() const { return loaded_.backend->Now(); }

SceneInterface* HardwareHandle::scene() { return loaded_.backend->scene(); }

Status HardwareHandle::SetObject(const std::optional<ObjectSpec>& object) {
  if (state_ == State::kActive) return Status::WrongState("SetObject while active: deactivate first");
  SceneInterface* s = loaded_.backend->scene();
  if (!s) {
    if (!object) return Status::Ok();
    return Status::Unsupported("backend '" + name_ + "' hosts no scene object");
  }
  return Barrier(name_, "SetObject", [&] { return s->SetObject(object); });
}

const GroundTruthInterface* HardwareHandle::ground_truth() const {
  const SceneInterface* s = loaded_.backend->scene();
  return s ? s->ground_truth() : nullptr;
}

}  // namespace tactex::hal
