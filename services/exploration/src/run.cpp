#include "tactex/exploration/run.hpp"

#include <algorithm>
#include <chrono>
#include <exception>

namespace tactex::exploration {
namespace {

using Clock = std::chrono::steady_clock;

// what a run needs to know of an exploration that an exception cut short
class Tracker final : public ExplorationObserver {
 public:
  void OnProgress(const ProgressSample& p) override {
    step = p.step;
    time_s = p.time_s;
  }
  void OnReconfiguration(const ReconfigurationEvent& e) override {
    small += e.kind == ReconfigurationEvent::Kind::kSmallStart;
    large += e.kind == ReconfigurationEvent::Kind::kLargeStart;
  }
  int step = 0, small = 0, large = 0;
  double time_s = 0.0;
};

ExplorationResult Partial(const Explorer& ex, const Tracker& t, const std::string& thrown) {
  ExplorationResult r;
  r.reason = TerminationReason::kFault;
  r.message = "exploration failed: " + thrown;
  r.steps = t.step;
  r.sim_time_s = t.time_s;
  r.cloud = ex.core().cloud();
  r.attractive_remaining = ex.core().field().AttractivePoints();
  r.attractive_initial = ex.core().field().attractive_initial();
  r.reconfigurations_small = t.small;
  r.reconfigurations_large = t.large;
  return r;
}

std::string What(std::exception_ptr e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "unknown exception";
  }
}

}  // namespace

const char* RunStageName(RunReport::Stage s) {
  switch (s) {
    case RunReport::Stage::kLoad: return "load";
    case RunReport::Stage::kConfigure: return "configure";
    case RunReport::Stage::kActivate: return "activate";
    case RunReport::Stage::kExplore: return "explore";
  }
  return "unknown";
}

RunReport RunExploration(const RunSpec& spec, const hal::PluginLoader& plugins,
                         const std::vector<ExplorationObserver*>& observers, const RunHooks& hooks) {
  RunReport rep;
  std::unique_ptr<hal::HardwareHandle> hw;
  try {
    hw = std::make_unique<hal::HardwareHandle>(plugins.Load(spec.backend));
  } catch (...) {
    rep.status = hal::Status::Fault(What(std::current_exception()));
    return rep;
  }
  hw->EnableAdvanceTiming(spec.time_backend);
  rep.stage = RunReport::Stage::kConfigure;
  hal::BackendConfig cfg;
  cfg.hand = spec.hand;
  cfg.control_period_s = spec.params.control_period;
  cfg.options_yaml = spec.backend_options_yaml;
  rep.status = hw->SetObject(spec.object);
  if (rep.status.ok()) rep.status = hw->Configure(cfg);
  if (!rep.status.ok()) return rep;
  rep.stage = RunReport::Stage::kActivate;
  rep.status = hw->Activate();
  if (!rep.status.ok()) return rep;

  rep.stage = RunReport::Stage::kExplore;
  std::unique_ptr<Explorer> ex;
  try {
    ex = std::make_unique<Explorer>(*hw, spec.params, spec.estimate);
  } catch (...) {
    rep.thrown = What(std::current_exception());
    rep.result.reason = TerminationReason::kFault;
    rep.result.message = "exploration failed: " + rep.thrown;
    hw->Deactivate();
    return rep;
  }
  Tracker tracker;
  ex->AddObserver(&tracker);
  for (ExplorationObserver* o : observers) ex->AddObserver(o);
  if (hooks.on_start) hooks.on_start(*hw, *ex);
  if (hooks.on_advance) hw->SetAdvanceCallback(hooks.on_advance);

  double sum_us = 0.0;
  long timed = 0;
  StepOutcome out;
  while (true) {
    if (hooks.cancel && hooks.cancel()) ex->RequestCancel();
    const auto s0 = Clock::now();
    try {
      out = ex->Step();
    } catch (...) {
      rep.thrown = What(std::current_exception());
    }
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - s0).count();
    sum_us += us;
    rep.step_max_us = std::max(rep.step_max_us, us);
    ++timed;
    if (!rep.thrown.empty() || out.finished || !out.status.ok()) break;
  }
  rep.step_mean_us = timed > 0 ? sum_us / static_cast<double>(timed) : 0.0;
  rep.status = out.status;
  if (hooks.on_loop_end) hooks.on_loop_end();
  hw->SetAdvanceCallback({});
  hw->Deactivate();
  rep.result = rep.thrown.empty() ? ex->result() : Partial(*ex, tracker, rep.thrown);
  rep.advance = hw->advance_timing();
  if (spec.evaluate && hw->ground_truth() != nullptr && !rep.result.cloud.empty())
    rep.quality = EvaluateCloud(rep.result.cloud, *hw->ground_truth());
  return rep;
}

}  // namespace tactex::exploration
