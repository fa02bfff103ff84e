#pragma once

#include <vector>

#include <Eigen/Core>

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

/// The speeds the deadlock filters see (paper IV.E): the mean velocity
/// vectors of the RCPs over the last `window` control periods (net
/// displacement / elapsed time), so a fingertip jittering in place reads as
/// still while a moving one reads its speed. window = 1: last period only.
class SpeedMeter {
 public:
  explicit SpeedMeter(int window);  ///< throws std::invalid_argument unless >= 1
  /// Positions of the finger RCPs followed by the TCP, and the time since the
  /// last call [s]. False (outputs untouched) on the first call or when the
  /// number of points changed: no speed yet.
  bool Update(const std::vector<Eigen::Vector3d>& p, double dt, double* tcp_speed,
              double* rcp_mean_speed);

 private:
  // rings of the last `window` positions and of the periods after each of
  // them (slot i: the positions of one call, the period that followed it);
  // no allocation once filled
  std::vector<std::vector<Eigen::Vector3d>> p_;
  std::vector<double> dt_;
  std::size_t oldest_ = 0, count_ = 0;
};

/// How long an exploration has made no progress (DeadlockParams::stall_steps,
/// not in the paper): no step with progress (a consumed attractive source, a
/// large reconfiguration) for at least `window` steps, and fewer than
/// `min_clusters` new P_r clusters over the last `window` steps.
class StallCounter {
 public:
  /// window 0: off (StepsWithoutProgress is always 0); throws
  /// std::invalid_argument for window < 0 or min_clusters < 1.
  StallCounter(int window, int min_clusters);
  /// After control step `step` (0, 1, 2, ... in order): the P_r cluster count
  /// then, and whether the step made progress.
  void Record(int step, int clusters, bool progress);
  /// Before control step `step` (the steps before it recorded): the steps since
  /// the last progress if that is a stall, else 0.
  int StepsWithoutProgress(int step) const;

 private:
  int window_, min_clusters_;
  int last_progress_ = -1;  ///< a step with progress; -1: the start counts as one
  std::vector<int> ring_;   ///< cluster counts after the last window + 1 steps
};

/// Deadlock detection and reconfiguration state machine of paper IV.E over
/// the measured TCP speed and mean RCP speed.
class DeadlockDetector {
 public:
  enum class Mode { kExploring, kSmall, kLarge };
  enum class Transition { kNone, kSmallStart, kSmallEnd, kLargeStart, kLargeEnd };

  DeadlockDetector(const DeadlockParams& params, double dt);
  /// One control step with the raw speeds [m/s]; returns what changed.
  /// steps_without_progress: how long the exploration has made no progress
  /// (DeadlockParams::stall_steps; 0 = it has, or the caller does not count).
  Transition Update(double tcp_speed, double rcp_speed, int steps_without_progress = 0);
  Mode mode() const { return mode_; }
  double nu_tcp() const { return tcp_.value(); }
  double nu_rcp() const { return rcp_.value(); }
  int steps_in_mode() const { return in_mode_; }

 private:
  Transition Enter(Mode m, Transition t);
  void ResetFilters();  ///< nu_tcp = nu_tcp_max, nu_rcp = nu_rcp_min: a hand that moves
  DeadlockParams params_;
  LowPass tcp_, rcp_;
  Mode mode_ = Mode::kExploring;
  int steps_ = 0;
  int in_mode_ = 0;
  int quiet_until_ = 0;
};

}  // namespace tactex::exploration
