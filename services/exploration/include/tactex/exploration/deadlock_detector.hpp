#pragma once

#include "tactex/exploration/params.hpp"

namespace tactex::exploration {

/// First-order low-pass filter y += a (x - y), a = T / (tau + T).
class LowPass {
 public:
  LowPass(double tau, double dt);
  double Update(double x);
  void Reset(double y) { y_ = y; }
  double value() const { return y_; }

 private:
  double a_;
  double y_ = 0.0;
};

/// Deadlock detection and reconfiguration state machine of paper IV.E over
/// the measured TCP speed and mean RCP speed.
class DeadlockDetector {
 public:
  enum class Mode { kExploring, kSmall, kLarge };
  enum class Transition { kNone, kSmallStart, kSmallEnd, kLargeStart, kLargeEnd };

  DeadlockDetector(const DeadlockParams& params, double dt);
  /// One control step with the raw speeds [m/s]; returns what changed.
  Transition Update(double tcp_speed, double rcp_speed);
  Mode mode() const { return mode_; }
  double nu_tcp() const { return tcp_.value(); }
  double nu_rcp() const { return rcp_.value(); }
  int steps_in_mode() const { return in_mode_; }

 private:
  Transition Enter(Mode m, Transition t);
  DeadlockParams params_;
  LowPass tcp_, rcp_;
  Mode mode_ = Mode::kExploring;
  int steps_ = 0;
  int in_mode_ = 0;
  int quiet_until_ = 0;
};

}  // namespace tactex::exploration
