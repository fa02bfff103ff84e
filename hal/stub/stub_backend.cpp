// Stub of the real arm + FRH-4 hand driver: joint-level commands only (the
// HAL's IK adapter supplies Cartesian control), joint states integrated from
// the commands within limits, paced on the wall clock, tactile pads against
// an analytic virtual object, and fault injection.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "stub_options.hpp"
#include "tactex/hal/analytic_ground_truth.hpp"
#include "tactex/hal/backend.hpp"
#include "tactex/hal/kinematics.hpp"

namespace tactex::hal::stub {
namespace {

using Clock = std::chrono::steady_clock;

class StubBackend final : public Backend, public JointInterface, public TactileInterface, public SceneInterface {
 public:
  std::string name() const override { return "stub"; }

  // the virtual object: analytic shapes only
  std::vector<ObjectSpec::Kind> SupportedKinds() const override {
    return {ObjectSpec::Kind::kSphere, ObjectSpec::Kind::kCylinder, ObjectSpec::Kind::kBox, ObjectSpec::Kind::kCapsule};
  }
  Status SetObject(const std::optional<ObjectSpec>& object) override {
    if (object) {
      if (object->kind == ObjectSpec::Kind::kMesh)
        return Status::Unsupported("stub backend: virtual object kind 'mesh' is not supported (sphere, box, cylinder, capsule)");
      try {
        object->Validate();
      } catch (const std::invalid_argument& e) {
        return Status::InvalidArgument(e.what());
      }
    }
    next_object_ = object;
    return Status::Ok();
  }
  SceneInterface* scene() override { return this; }

  Status OnConfigure(const BackendConfig& config) override {
    try {
      options_ = ParseStubOptions(config.options_yaml);
      options_.Validate(config.control_period_s);
    } catch (const std::invalid_argument& e) {
      return Status::InvalidArgument(e.what());
    }
    hand_ = config.hand;
    kin_ = std::make_unique<Kinematics>(hand_);
    object_ = next_object_;
    // the virtual object's exact surface, for evaluation only
    truth_ = object_ ? std::make_unique<AnalyticGroundTruth>(*object_) : nullptr;
    period_ = config.control_period_s;
    return ResolveFaults();
  }

  Status OnActivate() override {
    const int n = hand_->num_dofs();
    q_ = hand_->home_q();
    qd_ = Eigen::VectorXd::Zero(n);
    mode_.assign(n, JointCommand::Mode::kNone);
    target_ = Eigen::VectorXd::Zero(n);
    cycle_ = 0;
    start_ = Clock::now();
    return Status::Ok();
  }

  Status OnDeactivate() override {
    std::fill(mode_.begin(), mode_.end(), JointCommand::Mode::kNone);
    return Status::Ok();
  }

  Status Advance() override {
    InjectFatalFault();
    const bool missed = std::find(options_.missed_cycles.begin(), options_.missed_cycles.end(), cycle_) !=
                        options_.missed_cycles.end();
    ++cycle_;
    Pace();
    if (missed) {
      qd_.setZero();
      if (options_.missed_cycle_is_fault) return Status::Fault("stub: missed cycle " + std::to_string(cycle_ - 1));
      return Status::Ok();
    }
    Integrate();
    return Status::Ok();
  }

  double Now() const override { return cycle_ * period_; }
  JointInterface* joints() override { return this; }
  TactileInterface* pads() override { return this; }
  const GroundTruthInterface* ground_truth() const override { return truth_.get(); }

  Status ReadJoints(JointState* out) override {
    out->position = q_;
    out->velocity = qd_;
    out->effort = Eigen::VectorXd::Zero(q_.size());
    out->stamp_s = Now();
    return Status::Ok();
  }

  Status WriteJoints(const JointCommand& cmd) override {
    // each write replaces the whole command; kNone leaves a joint undriven
    for (size_t i = 0; i < mode_.size(); ++i) {
      mode_[i] = cmd.mode[i];
      target_[i] = cmd.target[i];
    }
    return Status::Ok();
  }

  Status ReadPads(std::vector<PadReading>* out) override;

 private:
  Status ResolveFaults() {
    stuck_.assign(hand_->num_dofs(), false);
    dropout_.assign(hand_->pads().size(), false);
    for (const auto& j : options_.stuck_joints) {
      const int ji = hand_->FindJoint(j);
      if (ji < 0 || hand_->joints()[ji].dof_index < 0) {
        return Status::InvalidArgument("stub option 'faults.stuck_joints': '" + j + "' is not an actuated joint");
      }
      stuck_[hand_->joints()[ji].dof_index] = true;
    }
    for (const auto& p : options_.dropout_pads) {
      const int pi = hand_->FindPad(p);
      if (pi < 0) return Status::InvalidArgument("stub option 'faults.dropout_pads': '" + p + "' is not a pad");
      dropout_[pi] = true;
    }
    return Status::Ok();
  }

  // the faults a driver bug can cause: only a supervising process contains them
  void InjectFatalFault() const {
    if (cycle_ == options_.crash_at_step) std::raise(SIGSEGV);
    if (cycle_ == options_.abort_at_step) std::abort();
    if (cycle_ == options_.throw_at_step)
      throw std::runtime_error("stub: injected exception at cycle " + std::to_string(cycle_));
    if (cycle_ == options_.hang_at_step)
      while (true) std::this_thread::sleep_for(std::chrono::hours(1));
  }

  void Pace() const {
    if (options_.time_scale <= 0.0) return;
    const auto due = start_ + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(cycle_ * period_ * options_.time_scale));
    std::this_thread::sleep_until(due);
  }

  void Integrate() {
    const Eigen::VectorXd lo = hand_->LowerLimits(), hi = hand_->UpperLimits(), vmax = hand_->VelocityLimits();
    for (int i = 0; i < q_.size(); ++i) {
      double v = 0.0;
      if (mode_[i] == JointCommand::Mode::kVelocity) v = target_[i];
      if (mode_[i] == JointCommand::Mode::kPosition) v = (target_[i] - q_[i]) / period_;
      if (stuck_[i]) v = 0.0;
      v = std::clamp(v, -vmax[i], vmax[i]);
      const double q_new = std::clamp(q_[i] + v * period_, lo[i], hi[i]);
      qd_[i] = (q_new - q_[i]) / period_;
      q_[i] = q_new;
    }
  }

  bool PadContact(const KinematicsState& ks, int pad, Eigen::Vector3d* p_W) const;

  StubOptions options_;
  std::shared_ptr<const HandDescription> hand_;
  std::unique_ptr<Kinematics> kin_;
  std::optional<ObjectSpec> object_, next_object_;  // configured; set for the next Configure
  std::unique_ptr<AnalyticGroundTruth> truth_;
  double period_ = 0.04;
  Eigen::VectorXd q_, qd_, target_;
  std::vector<JointCommand::Mode> mode_;
  std::vector<bool> stuck_, dropout_;
  long cycle_ = 0;
  Clock::time_point start_;
};

// a pad touches when its surface reaches the object; the reported location is
// the surface point closest to the deepest probe point (the first contact)
bool StubBackend::PadContact(const KinematicsState& ks, int pad, Eigen::Vector3d* p_W) const {
  const PadInfo& info = hand_->pads()[pad];
  const Eigen::Isometry3d X_WS = kin_->PadPose(ks, pad);
  std::vector<std::pair<Eigen::Vector3d, double>> probes;  // point, reach
  if (info.shape.kind == Shape::Kind::kBox) {
    const Eigen::Vector3d h = 0.5 * info.shape.size;
    for (int i = -1; i <= 1; ++i) {
      for (int j = -1; j <= 1; ++j) {
        // probe the outward face of the pad on a 3 x 3 raster
        Eigen::Vector3d p = info.normal_S.cwiseProduct(h);
        const Eigen::Vector3d t1 = info.normal_S.unitOrthogonal(), t2 = info.normal_S.cross(t1);
        p += i * t1.cwiseProduct(h).norm() * t1 + j * t2.cwiseProduct(h).norm() * t2;
        probes.push_back({X_WS * p, 0.0});
      }
    }
  } else {
    probes.push_back({X_WS.translation(), info.shape.radius});
  }
  double best = 0.0;
  bool hit = false;
  for (const auto& [p, reach] : probes) {
    Eigen::Vector3d c;
    const double sd = AnalyticSignedDistance(*object_, p, &c) - reach;
    if (sd <= 0.0 && (!hit || sd < best)) {
      hit = true;
      best = sd;
      *p_W = c;
    }
  }
  return hit;
}

Status StubBackend::ReadPads(std::vector<PadReading>* out) {
  out->assign(hand_->pads().size(), PadReading{});
  if (!object_) return Status::Ok();
  const KinematicsState ks = kin_->Forward(q_);
  for (size_t i = 0; i < out->size(); ++i) {
    PadReading& r = (*out)[i];
    r.stamp_s = Now();
    if (dropout_[i]) continue;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    if (PadContact(ks, static_cast<int>(i), &p)) {
      r.in_contact = true;
      r.p_W = p;
      r.has_local = true;
      r.p_S = kin_->PadPose(ks, static_cast<int>(i)).inverse() * p;
    }
  }
  return Status::Ok();
}

}  // namespace
}  // namespace tactex::hal::stub

namespace {
tactex::hal::Backend* CreateStub() { return new tactex::hal::stub::StubBackend(); }
void DestroyStub(tactex::hal::Backend* b) { delete b; }
const TactexBackendRegistration kStubRegistration{tactex::hal::kHalAbiVersion, "stub", &CreateStub, &DestroyStub};
}  // namespace

extern "C" __attribute__((visibility("default"))) const TactexBackendRegistration* tactex_register_backend() {
  return &kStubRegistration;
}
