#include "stub_options.hpp"

#include <cmath>
#include <regex>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace tactex::hal::stub {

void StubOptions::Validate(double control_period_s) const {
  static const std::regex kPort("/dev/[A-Za-z0-9_./-]{1,64}");
  if (!std::regex_match(port, kPort)) {
    throw std::invalid_argument("stub option 'port' = '" + port + "' must be a device path like /dev/ttyFRH0");
  }
  if (!std::isfinite(rate_hz) || rate_hz < 1.0 || rate_hz > 1000.0) {
    throw std::invalid_argument("stub option 'rate_hz' = " + std::to_string(rate_hz) + " outside [1, 1000]");
  }
  if (std::abs(rate_hz * control_period_s - 1.0) > 1e-6) {
    throw std::invalid_argument("stub option 'rate_hz' = " + std::to_string(rate_hz) +
                                " does not match the control period " + std::to_string(control_period_s) + " s");
  }
  if (!std::isfinite(time_scale) || time_scale < 0.0 || time_scale > 100.0) {
    throw std::invalid_argument("stub option 'time_scale' = " + std::to_string(time_scale) + " outside [0, 100]");
  }
  for (int c : missed_cycles) {
    if (c < 0) throw std::invalid_argument("stub option 'faults.missed_cycles' has a negative cycle number");
  }
  for (auto [name, v] : {std::pair<const char*, int>{"crash_at_step", crash_at_step}, {"abort_at_step", abort_at_step},
                         {"hang_at_step", hang_at_step},
                         {"throw_at_step", throw_at_step}}) {
    if (v < -1) throw std::invalid_argument(std::string("stub option '") + name + "' = " + std::to_string(v) +
                                            " must be -1 (off) or a cycle number >= 0");
  }
}

StubOptions ParseStubOptions(const std::string& yaml) {
  StubOptions o;
  if (yaml.empty()) return o;
  YAML::Node n;
  try {
    n = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("stub options are not valid YAML: ") + e.what());
  }
  if (!n.IsMap() && !n.IsNull()) throw std::invalid_argument("stub options must be a YAML mapping");
  try {
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      if (key == "port") o.port = kv.second.as<std::string>();
      else if (key == "rate_hz") o.rate_hz = kv.second.as<double>();
      else if (key == "time_scale") o.time_scale = kv.second.as<double>();
      else if (key == "crash_at_step") o.crash_at_step = kv.second.as<int>();
      else if (key == "abort_at_step") o.abort_at_step = kv.second.as<int>();
      else if (key == "hang_at_step") o.hang_at_step = kv.second.as<int>();
      else if (key == "throw_at_step") o.throw_at_step = kv.second.as<int>();
      else if (key == "faults") {
        const auto& f = kv.second;
        if (f["dropout_pads"]) o.dropout_pads = f["dropout_pads"].as<std::vector<std::string>>();
        if (f["stuck_joints"]) o.stuck_joints = f["stuck_joints"].as<std::vector<std::string>>();
        if (f["missed_cycles"]) o.missed_cycles = f["missed_cycles"].as<std::vector<int>>();
        if (f["missed_cycle_is_fault"]) o.missed_cycle_is_fault = f["missed_cycle_is_fault"].as<bool>();
      } else {
        throw std::invalid_argument("unknown stub option '" + key +
                                    "' (allowed: port, rate_hz, time_scale, faults, crash_at_step, abort_at_step, hang_at_step, throw_at_step)");
      }
    }
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("stub options: wrong value type: ") + e.what());
  }
  return o;
}

}  // namespace tactex::hal::stub
