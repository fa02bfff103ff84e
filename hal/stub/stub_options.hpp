#pragma once

#include <string>
#include <vector>

namespace tactex::hal::stub {

/// Device parameters of the (stubbed) real arm + FRH-4 driver, parsed from
/// BackendConfig::options_yaml.
struct StubOptions {
  std::string port = "/dev/ttyFRH0";  ///< serial device of the hand controller
  double rate_hz = 25.0;              ///< control rate [Hz], 1..1000; must match 1/T
  double time_scale = 1.0;            ///< wall-clock pacing factor, 0 = unpaced (tests), 0..100
  // fault injection for reliability tests
  std::vector<std::string> dropout_pads;  ///< pads that never report contact
  std::vector<std::string> stuck_joints;  ///< joints that do not move
  std::vector<int> missed_cycles;         ///< cycle numbers skipped by the "bus"
  bool missed_cycle_is_fault = false;     ///< report a missed cycle as a fault
  // faults that a supervisor must contain, at the Advance() of cycle N
  // (0-based, as missed_cycles; the start-pose move counts); -1 off
  int crash_at_step = -1;  ///< the process raises SIGSEGV
  int abort_at_step = -1;  ///< the process calls std::abort (SIGABRT, as a failed assert)
  int hang_at_step = -1;   ///< Advance() never returns
  int throw_at_step = -1;  ///< Advance() throws std::runtime_error
  /// Throws std::invalid_argument naming the field and its allowed range.
  void Validate(double control_period_s) const;
};

/// Parses YAML text (empty = defaults); throws std::invalid_argument.
StubOptions ParseStubOptions(const std::string& yaml);

}  // namespace tactex::hal::stub
