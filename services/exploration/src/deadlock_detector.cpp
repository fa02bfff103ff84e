#include "tactex/exploration/deadlock_detector.hpp"

#include <stdexcept>
#include <string>

namespace tactex::exploration {

LowPass::LowPass(double tau, double dt) : a_(dt / (tau + dt)) {}

double LowPass::Update(double x) {
  y_ += a_ * (x - y_);
  return y_;
}

SpeedMeter::SpeedMeter(int window) {
  if (window < 1) throw std::invalid_argument("SpeedMeter: window must be >= 1, got " + std::to_string(window));
  p_.resize(static_cast<std::size_t>(window));
  dt_.resize(static_cast<std::size_t>(window));
}

bool SpeedMeter::Update(const std::vector<Eigen::Vector3d>& p, double dt, double* tcp_speed,
                        double* rcp_mean_speed) {
  const std::size_t w = p_.size();
  const bool ready = count_ > 0 && p_[oldest_].size() == p.size() && p.size() >= 2;
  if (ready) {
    // the mean velocity since the oldest kept positions: net displacement / time
    dt_[(oldest_ + count_ - 1) % w] = dt;
    double t = 0.0;
    for (std::size_t k = 0; k < count_; ++k) t += dt_[(oldest_ + k) % w];
    const std::vector<Eigen::Vector3d>& old = p_[oldest_];
    double rcp = 0.0;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) rcp += (p[i] - old[i]).norm() / t;
    *rcp_mean_speed = rcp / static_cast<double>(p.size() - 1);
    *tcp_speed = (p.back() - old.back()).norm() / t;
  } else {
    oldest_ = count_ = 0;
  }
  if (count_ == w) {  // full: the newest replaces the oldest
    p_[oldest_] = p;
    oldest_ = (oldest_ + 1) % w;
  } else {
    p_[(oldest_ + count_) % w] = p;
    ++count_;
  }
  return ready;
}

StallCounter::StallCounter(int window, int min_clusters) : window_(window), min_clusters_(min_clusters) {
  if (window < 0) throw std::invalid_argument("StallCounter: window must be >= 0, got " + std::to_string(window));
  if (min_clusters < 1)
    throw std::invalid_argument("StallCounter: min_clusters must be >= 1, got " + std::to_string(min_clusters));
  if (window > 0) ring_.assign(static_cast<std::size_t>(window) + 1, 0);
}

void StallCounter::Record(int step, int clusters, bool progress) {
  if (window_ == 0) return;
  ring_[static_cast<std::size_t>(step % (window_ + 1))] = clusters;
  if (progress) last_progress_ = step;
}

int StallCounter::StepsWithoutProgress(int step) const {
  // steps since the last progress (the start counts as progress at step -1)
  const int since = step - 1 - last_progress_;
  if (window_ == 0 || since < window_ || step <= window_) return 0;
  // counts after steps step - 1 and step - 1 - window: the clusters the last window steps added
  const int n = window_ + 1;
  const int now = ring_[static_cast<std::size_t>((step - 1) % n)];
  const int then = ring_[static_cast<std::size_t>((step - 1 - window_) % n)];
  return now - then < min_clusters_ ? since : 0;
}

DeadlockDetector::DeadlockDetector(const DeadlockParams& params, double dt)
    : params_(params), tcp_(params.filter_tau, dt), rcp_(params.filter_tau, dt) {
  params_.Validate();
  quiet_until_ = params_.warmup_steps;
  if (params_.filters_start_moving) ResetFilters();
}

void DeadlockDetector::ResetFilters() {
  tcp_.Reset(params_.nu_tcp_max);
  rcp_.Reset(params_.nu_rcp_min);
}

DeadlockDetector::Transition DeadlockDetector::Enter(Mode m, Transition t) {
  mode_ = m;
  in_mode_ = 0;
  return t;
}

DeadlockDetector::Transition DeadlockDetector::Update(double tcp_speed, double rcp_speed,
                                                     int steps_without_progress) {
  ++steps_;
  ++in_mode_;
  const double nu_tcp = tcp_.Update(tcp_speed);
  const double nu_rcp = rcp_.Update(rcp_speed);
  switch (mode_) {
    case Mode::kExploring:
      // IV.E: deadlock once nu_tcp < nu_tcp_min and nu_rcp < nu_rcp_min
      if (steps_ < quiet_until_) return Transition::kNone;
      if (nu_tcp < params_.nu_tcp_min && nu_rcp < params_.nu_rcp_min) {
        // ... the large one below nu_rcp2_min, or (not in the paper) after a
        // stall without progress, where small ones have not freed the hand
        const bool stalled = params_.stall_steps > 0 && steps_without_progress >= params_.stall_steps;
        if (nu_rcp < params_.nu_rcp2_min || stalled) return Enter(Mode::kLarge, Transition::kLargeStart);
        return Enter(Mode::kSmall, Transition::kSmallStart);
      }
      return Transition::kNone;
    case Mode::kSmall:
      // until nu_tcp exceeds nu_tcp_max (bounded in time)
      if ((nu_tcp > params_.nu_tcp_max && in_mode_ >= params_.min_small_steps) ||
          (params_.max_small_steps > 0 && in_mode_ >= params_.max_small_steps)) {
        quiet_until_ = steps_ + params_.refractory_steps;
        return Enter(Mode::kExploring, Transition::kSmallEnd);
      }
      return Transition::kNone;
    case Mode::kLarge:
      if (in_mode_ >= params_.large_steps) {
        quiet_until_ = steps_ + params_.refractory_steps;
        // the move back restarts the speed history
        ResetFilters();
        return Enter(Mode::kExploring, Transition::kLargeEnd);
      }
      return Transition::kNone;
  }
  return Transition::kNone;
}

}  // namespace tactex::exploration
