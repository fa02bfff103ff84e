#include "tactex/exploration/explorer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "explorer_io.hpp"

namespace tactex::exploration {

using hal::Status;

namespace {
// [1/s] large reconfiguration: joint rate per radian (or metre) from the start
// configuration (Io::ReturnCommand), RCP velocity per metre from its start position
constexpr double kLargeGain = 2.0;

// a joint command without Cartesian tasks: a native backend's virtual
// actuators are released
hal::MotionCommand JointsOnly(hal::JointCommand joints) {
  hal::MotionCommand m;
  m.joints = std::move(joints);
  return m;
}
}  // namespace

Explorer::Explorer(hal::HardwareHandle& hw, ExplorationParams params, ObjectEstimate estimate)
    : hw_(hw),
      params_((params.Validate(), params)),
      estimate_((estimate.Validate(), estimate)),
      core_(std::make_unique<ControlCore>(params_, estimate_)),
      detector_(params_.deadlock, params_.control_period),
      stall_(params_.deadlock.stall_steps, params_.deadlock.stall_min_clusters),
      io_(std::make_unique<Io>(hw.hand(), params_)) {
  result_.attractive_initial = core_->field().attractive_initial();
  if (params_.strategy == Strategy::kNaive)
    naive_ = std::make_unique<NaiveStrategy>(params_.naive, params_.velocity);
}

Explorer::~Explorer() = default;

void Explorer::AddObserver(ExplorationObserver* observer) {
  if (observer != nullptr) observers_.push_back(observer);
}

double Explorer::Period() {
  const double now = hw_.Now();
  const double dt = now - last_time_;
  last_time_ = now;
  return dt > 1e-9 ? dt : params_.control_period;
}

Status Explorer::Initialise() {
  if (initialised_) return Status::Ok();
  if (hw_.state() != hal::HardwareHandle::State::kActive)
    return Status::WrongState("Explorer::Initialise: hardware handle is not active");
  hal::JointState js;
  if (Status s = hw_.ReadJoints(&js); !s.ok()) return s;
  const hal::Kinematics& kin = hw_.kinematics();
  const hal::KinematicsState ks = kin.Forward(js.position);
  // IV.A: the TCP goes to a start pose on the side the hand comes from, palm
  // facing the estimated centre, by IK and trajectory (position) control
  const Eigen::Vector3d c = estimate_.center_W;
  Eigen::Vector3d d = kin.RcpPosition(ks, hw_.hand().tcp_rcp()) - c;
  if (d.norm() < 1e-6) d = -Eigen::Vector3d::UnitX();
  d.normalize();
  const double reach = 0.5 * estimate_.extents.maxCoeff() + params_.init.standoff;
  q_start_ = kin.SolvePose(js.position, c + reach * d, -d, params_.init.ik_iterations);
  // where the start configuration puts the fingertip RCPs: the targets of a
  // large reconfiguration that pulls them (large_open_fingers off)
  const hal::KinematicsState ks_start = kin.Forward(q_start_);
  start_rcp_W_.clear();
  for (int r : io_->finger_rcps) start_rcp_W_.push_back(kin.RcpPosition(ks_start, r));
  const int total = params_.init.move_steps + params_.init.settle_steps;
  for (int k = 1; k <= total; ++k) {
    if (cancel_.load()) break;
    const double a = std::min(1.0, static_cast<double>(k) / params_.init.move_steps);
    if (Status s = WriteJointTarget(js.position + a * (q_start_ - js.position)); !s.ok()) return s;
    if (Status s = hw_.Advance(); !s.ok()) return s;
  }
  last_time_ = hw_.Now();
  initialised_ = true;
  state_ = ControlState::kExploring;
  return Status::Ok();
}

Status Explorer::WriteJointTarget(const Eigen::VectorXd& q) {
  return hw_.Write(JointsOnly(hal::JointCommand::Uniform(hal::JointCommand::Mode::kPosition, q)));
}

StepOutcome Explorer::Step() {
  StepOutcome o;
  if (!finished_ && !initialised_) {
    if (Status s = Initialise(); !s.ok()) {
      Finish(TerminationReason::kFault, s.ToString());
      o.status = s;
    }
  }
  if (!finished_ && cancel_.load()) Finish(TerminationReason::kCanceled, "");
  if (finished_) {
    o.finished = true;
    o.step = step_;
    o.state = state_;
    return o;
  }

  ControlInput in;
  std::vector<Eigen::Vector3d> rcp_p;
  Status s = ReadAndBuildInput(&in, &rcp_p);
  if (s.ok()) {
    // IV.E: measured speeds -> low-pass filters -> deadlock state machine
    const double dt = Period();
    const Speeds sp = io_->MeasureSpeeds(rcp_p, dt);
    ControlOutput out;
    bool large = false;
    if (naive_ != nullptr) {
      // baseline: the filters still run (published), reconfiguration does not
      detector_.Update(sp.tcp, sp.rcp_mean);
      core_->UpdateSources(in, &out);
      naive_->Update(in, core_->field(), &out);
    } else {
      HandleTransition(detector_.Update(sp.tcp, sp.rcp_mean, stall_.StepsWithoutProgress(step_)));
      in.reconfiguring = detector_.mode() == DeadlockDetector::Mode::kSmall;
      core_->Update(in, &out);
      stall_.Record(step_, static_cast<int>(core_->field().repulsive().num_clusters()),
                    out.deleted_attractive > 0 || detector_.mode() == DeadlockDetector::Mode::kLarge);
      large = detector_.mode() == DeadlockDetector::Mode::kLarge;
    }
    finger_states_ = out.finger_states;
    s = large ? WriteLargeReconfiguration(rcp_p) : WriteExploration(out);
    if (s.ok()) s = hw_.Advance();
    ++step_;
    Publish(out, detector_.nu_tcp(), detector_.nu_rcp());
  }
  if (!s.ok()) {
    Finish(TerminationReason::kFault, s.ToString());
  } else if (TerminationReason r = CheckTermination(); r != TerminationReason::kNone) {
    Finish(r, "");
  }
  o.status = s;
  o.finished = finished_;
  o.step = step_;
  o.state = state_;
  return o;
}

Status Explorer::Run() {
  StepOutcome o;
  while (!(o = Step()).finished) {
  }
  return o.status;
}

Status Explorer::ReadAndBuildInput(ControlInput* in, std::vector<Eigen::Vector3d>* rcp_p) {
  hal::JointState js;
  if (Status s = hw_.ReadJoints(&js); !s.ok()) return s;
  if (!js.position.allFinite()) return Status::Fault("Explorer: joint positions are not finite");
  std::vector<hal::PadReading> pads;
  if (Status s = hw_.ReadPads(&pads); !s.ok()) return s;
  q_now_ = js.position;
  for (ExplorationObserver* o : observers_) o->OnJointState(js);
  io_->BuildInput(hw_.kinematics(), q_now_, pads, step_, in, rcp_p);
  return Status::Ok();
}

Status Explorer::WriteExploration(const ControlOutput& out) {
  hal::MotionCommand m;
  m.cartesian = io_->Cartesian(out);
  m.joints = io_->CouplingCommand(q_now_);
  return hw_.Write(m);
}

Status Explorer::WriteLargeReconfiguration(const std::vector<Eigen::Vector3d>& rcp_p) {
  // IV.E: back to the initial configuration, by velocity-limited and
  // force-limited joint motors toward it (a trajectory in joint space that a
  // hand pressed onto the object cannot snap through), the fingers either
  // opened by their joints (large_open_fingers) or each RCP pulled toward its
  // start position by its Cartesian task
  hal::MotionCommand m;
  const bool open_fingers = params_.deadlock.large_open_fingers;
  m.joints = io_->ReturnCommand(q_now_, q_start_, kLargeGain, open_fingers);
  if (!open_fingers) {
    ControlOutput out;
    for (std::size_t i = 0; i < start_rcp_W_.size(); ++i)
      out.v_rcp_W.push_back(
          VelocityFromGradient(-kLargeGain * (start_rcp_W_[i] - rcp_p[i]), 1.0, params_.velocity.v_max_rcp));
    m.cartesian = io_->Cartesian(out);
    m.cartesian.rcps.pop_back();  // the TCP goes by the arm's joints
  }
  return hw_.Write(m);
}

void Explorer::HandleTransition(DeadlockDetector::Transition t) {
  using T = DeadlockDetector::Transition;
  using K = ReconfigurationEvent::Kind;
  if (t == T::kNone) return;
  ReconfigurationEvent ev;
  ev.step = step_;
  ev.time_s = hw_.Now();
  ev.nu_tcp = detector_.nu_tcp();
  ev.nu_rcp = detector_.nu_rcp();
  switch (t) {
    case T::kSmallStart:
      ev.kind = K::kSmallStart;
      state_ = ControlState::kReconfiguring;
      ++result_.reconfigurations_small;
      break;
    case T::kSmallEnd:
      ev.kind = K::kSmallEnd;
      state_ = ControlState::kExploring;
      break;
    case T::kLargeStart:
      ev.kind = K::kLargeStart;
      state_ = ControlState::kLargeReconfiguring;
      ++result_.reconfigurations_large;
      break;
    case T::kLargeEnd:
      ev.kind = K::kLargeEnd;
      state_ = ControlState::kExploring;
      break;
    case T::kNone: break;
  }
  for (ExplorationObserver* o : observers_) o->OnReconfiguration(ev);
}

void Explorer::Publish(const ControlOutput& out, double nu_tcp, double nu_rcp) {
  if (!out.new_contacts.empty())
    for (ExplorationObserver* o : observers_) o->OnContacts(out.new_contacts);
  ProgressSample p;
  p.step = step_;
  p.time_s = hw_.Now();
  p.contacts = static_cast<int>(core_->cloud().size());
  p.attractive_remaining = static_cast<int>(core_->field().attractive().size());
  p.attractive_initial = core_->field().attractive_initial();
  p.repulsive_clusters = static_cast<int>(core_->field().repulsive().num_clusters());
  p.nu_tcp = nu_tcp;
  p.nu_rcp = nu_rcp;
  p.state = state_;
  p.fingers = out.finger_states;
  for (ExplorationObserver* o : observers_) o->OnProgress(p);
}

TerminationReason Explorer::CheckTermination() const {
  const TerminationParams& t = params_.termination;
  const auto& f = core_->field();
  if (t.stop_when_exhausted && f.attractive().size() == 0)
    return TerminationReason::kAttractiveExhausted;
  if (t.contact_target > 0 && static_cast<int>(core_->cloud().size()) >= t.contact_target)
    return TerminationReason::kContactTarget;
  if (t.coverage_target > 0.0 && f.attractive_initial() > 0 &&
      1.0 - static_cast<double>(f.attractive().size()) / f.attractive_initial() >= t.coverage_target)
    return TerminationReason::kCoverageTarget;
  if (t.no_contact_steps > 0 && step_ >= t.no_contact_steps && core_->cloud().empty())
    return TerminationReason::kNoContact;
  if (step_ >= t.max_steps) return TerminationReason::kStepBudget;
  return TerminationReason::kNone;
}

void Explorer::Finish(TerminationReason reason, const std::string& message) {
  if (finished_) return;
  finished_ = true;
  state_ = ControlState::kFinished;
  // leave the hand still (best effort; a faulted handle refuses)
  if (hw_.state() == hal::HardwareHandle::State::kActive) hw_.Write(JointsOnly(io_->StopCommand()));
  result_.reason = reason;
  result_.message = message;
  result_.steps = step_;
  result_.sim_time_s = hw_.Now();
  result_.cloud = core_->cloud();
  result_.attractive_remaining = core_->field().AttractivePoints();
  result_.attractive_initial = core_->field().attractive_initial();
  result_.attractive_refined = core_->field().attractive_refined();
  for (ExplorationObserver* o : observers_) o->OnFinished(result_);
}

}  // namespace tactex::exploration
