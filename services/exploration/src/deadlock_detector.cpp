#include "tactex/exploration/deadlock_detector.hpp"

namespace tactex::exploration {

LowPass::LowPass(double tau, double dt) : a_(dt / (tau + dt)) {}

double LowPass::Update(double x) {
  y_ += a_ * (x - y_);
  return y_;
}

DeadlockDetector::DeadlockDetector(const DeadlockParams& params, double dt)
    : params_(params), tcp_(params.filter_tau, dt), rcp_(params.filter_tau, dt) {
  params_.Validate();
  quiet_until_ = params_.warmup_steps;
}

DeadlockDetector::Transition DeadlockDetector::Enter(Mode m, Transition t) {
  mode_ = m;
  in_mode_ = 0;
  return t;
}

DeadlockDetector::Transition DeadlockDetector::Update(double tcp_speed, double rcp_speed) {
  ++steps_;
  ++in_mode_;
  const double nu_tcp = tcp_.Update(tcp_speed);
  const double nu_rcp = rcp_.Update(rcp_speed);
  switch (mode_) {
    case Mode::kExploring:
      // IV.E: deadlock once nu_tcp < nu_tcp_min and nu_rcp < nu_rcp_min
      if (steps_ < quiet_until_) return Transition::kNone;
      if (nu_tcp < params_.nu_tcp_min && nu_rcp < params_.nu_rcp_min) {
        if (nu_rcp < params_.nu_rcp2_min) return Enter(Mode::kLarge, Transition::kLargeStart);
        return Enter(Mode::kSmall, Transition::kSmallStart);
      }
      return Transition::kNone;
    case Mode::kSmall:
      // until nu_tcp exceeds nu_tcp_max (bounded in time)
      if (nu_tcp > params_.nu_tcp_max || in_mode_ >= params_.max_small_steps) {
        quiet_until_ = steps_ + params_.refractory_steps;
        return Enter(Mode::kExploring, Transition::kSmallEnd);
      }
      return Transition::kNone;
    case Mode::kLarge:
      if (in_mode_ >= params_.large_steps) {
        quiet_until_ = steps_ + params_.refractory_steps;
        // the move back restarts the speed history
        tcp_.Reset(params_.nu_tcp_max);
        rcp_.Reset(params_.nu_rcp_min);
        return Enter(Mode::kExploring, Transition::kLargeEnd);
      }
      return Transition::kNone;
  }
  return Transition::kNone;
}

}  // namespace tactex::exploration
