#pragma once
// One way to run an exploration: load the backend, set the scene object,
// configure, activate, explore to the end, deactivate, evaluate. The DDS goal
// worker, the tuning tool and the tests all run explorations through it.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tactex/exploration/evaluation.hpp"
#include "tactex/exploration/explorer.hpp"
#include "tactex/exploration/object_estimate.hpp"
#include "tactex/hal/hardware_handle.hpp"
#include "tactex/hal/plugin_loader.hpp"

namespace tactex::exploration {

struct RunSpec {
  std::string backend = "sim";     ///< plugin name, as PluginLoader::Load takes it
  std::string backend_options_yaml;  ///< BackendConfig::options_yaml
  std::shared_ptr<const hal::HandDescription> hand;  ///< required
  /// the object of a backend with a scene (simulation, stub); nullopt: none
  std::optional<hal::ObjectSpec> object;
  ObjectEstimate estimate;   ///< what the controller knows of the object (IV.A)
  ExplorationParams params;  ///< params.control_period is also the backend's period
  bool evaluate = true;      ///< the cloud's quality against the backend's ground truth, if any
  bool time_backend = false;  ///< HardwareHandle::EnableAdvanceTiming
};

/// Hooks into a run, each optional, all called on the running thread.
struct RunHooks {
  /// after Activate, before the first step
  std::function<void(hal::HardwareHandle&, Explorer&)> on_start;
  /// polled before every step; true cancels the exploration (kCanceled)
  std::function<bool()> cancel;
  /// HardwareHandle::SetAdvanceCallback for the run
  std::function<void(long)> on_advance;
  /// after the last step, before Deactivate
  std::function<void()> on_loop_end;
};

struct RunReport {
  /// how far the run got: a failure before kExplore leaves `result` empty
  enum class Stage { kLoad, kConfigure, kActivate, kExplore };
  Stage stage = Stage::kLoad;
  /// the failed stage's status, or the exploration's last step's
  hal::Status status;
  /// an exception out of the controller or the backend while exploring
  /// (result is then the partial state at that step); empty: none
  std::string thrown;
  ExplorationResult result;
  std::optional<CloudQuality> quality;  ///< with RunSpec::evaluate, a ground truth and contacts
  hal::HardwareHandle::AdvanceTiming advance;  ///< with RunSpec::time_backend
  double step_mean_us = 0.0, step_max_us = 0.0;  ///< wall time of Explorer::Step
  bool ok() const { return stage == Stage::kExplore && status.ok() && thrown.empty(); }
};

const char* RunStageName(RunReport::Stage s);

/// Runs `spec` to its end with `observers` attached (not owned, may be
/// empty). Never throws for a failure of the backend or the controller: the
/// report says which stage failed and why.
RunReport RunExploration(const RunSpec& spec, const hal::PluginLoader& plugins,
                         const std::vector<ExplorationObserver*>& observers, const RunHooks& hooks = {});

}  // namespace tactex::exploration
