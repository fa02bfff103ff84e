#include "tactex/exploration/deadlock_detector.hpp"

#include <stdexcept>
#include <string>

namespace tactex::exploration {

LowPass::LowPass(double tau, double dt) : a_(dt / (tau + dt)) {}

double LowPass::Update(double x) {
  y_ += a_ * (x - y_);
  return y_;
}

SpeedMeter::SpeedMeter(int window) : window_(static_cast<std::size_t>(window)) {
  if (window < 1) throw std::invalid_argument("SpeedMeter: window must be >= 1, got " + std::to_string(window));
}

bool SpeedMeter::Update(const std::vector<Eigen::Vector3d>& p, double dt, double* tcp_speed,
                        double* rcp_mean_speed) {
  const bool ready = !past_p_.empty() && past_p_.front().size() == p.size() && p.size() >= 2;
  if (ready) {
    past_dt_.push_back(dt);
    double t = 0.0;
    for (double d : past_dt_) t += d;
    const std::vector<Eigen::Vector3d>& old = past_p_.front();
    double rcp = 0.0;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) rcp += (p[i] - old[i]).norm() / t;
    *rcp_mean_speed = rcp / static_cast<double>(p.size() - 1);
    *tcp_speed = (p.back() - old.back()).norm() / t;
  } else {
    past_p_.clear();
    past_dt_.clear();
  }
  // window positions kept, window - 1 periods between them (the next adds one)
  past_p_.push_back(p);
  while (past_p_.size() > window_) past_p_.pop_front();
  while (past_dt_.size() + 1 > window_) past_dt_.pop_front();
  return ready;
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
