// RunExploration, the one sequence every run goes through: each stage's
// failure is reported with the stage and the backend's reason, a cancel hook
// ends the run as canceled, a backend fault mid-run keeps the partial cloud,
// and a run here is the run of a hand-written sequence bit for bit.
#include <gtest/gtest.h>

#include <string>

#include "tactex/exploration/run.hpp"

namespace tactex::exploration {
namespace {

RunSpec StubSphere() {
  RunSpec s;
  s.backend = "stub";
  s.backend_options_yaml = "time_scale: 0\n";
  s.hand = hal::HandDescription::FromUrdfFile(std::string(TACTEX_SOURCE_DIR) + "/models/tactex_hand.urdf");
  hal::ObjectSpec o;
  o.kind = hal::ObjectSpec::Kind::kSphere;
  o.radius = 0.05;
  o.X_WO.translation() = Eigen::Vector3d(0.38, 0.0, 0.27);
  s.object = o;
  s.estimate = EstimateFromObject(o);
  s.params.termination.max_steps = 200;
  return s;
}

TEST(RunExploration, AnUnknownBackendFailsAtLoadNamingIt) {
  RunSpec s = StubSphere();
  s.backend = "no_such_backend";
  const RunReport r = RunExploration(s, hal::PluginLoader(), {});
  EXPECT_EQ(r.stage, RunReport::Stage::kLoad);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.status.message().find("no_such_backend"), std::string::npos) << r.status.ToString();
}

TEST(RunExploration, AnObjectKindTheBackendCannotHostFailsAtConfigureAsUnsupported) {
  RunSpec s = StubSphere();
  s.object->kind = hal::ObjectSpec::Kind::kMesh;
  s.object->mesh_path = std::string(TACTEX_SOURCE_DIR) + "/models/objects/telephone_receiver.obj";
  const RunReport r = RunExploration(s, hal::PluginLoader(), {});
  EXPECT_EQ(r.stage, RunReport::Stage::kConfigure);
  EXPECT_EQ(r.status.code(), hal::Status::Code::kUnsupported) << r.status.ToString();
}

TEST(RunExploration, RunsToTheBudgetWithObserversHooksAndQuality) {
  RunSpec s = StubSphere();
  struct Count : ExplorationObserver {
    int progress = 0, finished = 0;
    void OnProgress(const ProgressSample&) override { ++progress; }
    void OnFinished(const ExplorationResult&) override { ++finished; }
  } count;
  int started = 0, ended = 0;
  long advances = 0;
  RunHooks h;
  h.on_start = [&](hal::HardwareHandle& hw, Explorer&) { started += hw.state() == hal::HardwareHandle::State::kActive; };
  h.on_advance = [&](long n) { advances = n; };
  h.on_loop_end = [&] { ++ended; };
  const RunReport r = RunExploration(s, hal::PluginLoader(), {&count}, h);
  ASSERT_TRUE(r.ok()) << RunStageName(r.stage) << ": " << r.status.ToString() << r.thrown;
  EXPECT_EQ(r.result.reason, TerminationReason::kStepBudget);
  EXPECT_EQ(r.result.steps, 200);
  EXPECT_EQ(count.progress, 200);
  EXPECT_EQ(count.finished, 1);
  EXPECT_EQ(started, 1);
  EXPECT_EQ(ended, 1);
  EXPECT_GT(advances, 200) << "the initial move's periods count too";
  ASSERT_TRUE(r.quality.has_value()) << "the stub's virtual object is a ground truth";
  EXPECT_GT(r.quality->coverage, 0.0);
  EXPECT_GT(r.step_mean_us, 0.0);
}

TEST(RunExploration, TheCancelHookEndsTheRunAsCanceledWithItsContacts) {
  RunSpec s = StubSphere();
  s.params.termination.max_steps = 100000;
  int steps = 0;
  struct Steps : ExplorationObserver {
    int* n;
    explicit Steps(int* c) : n(c) {}
    void OnProgress(const ProgressSample& p) override { *n = p.step; }
  } obs(&steps);
  RunHooks h;
  h.cancel = [&] { return steps >= 150; };
  const RunReport r = RunExploration(s, hal::PluginLoader(), {&obs}, h);
  EXPECT_TRUE(r.ok()) << r.status.ToString();
  EXPECT_EQ(r.result.reason, TerminationReason::kCanceled);
  EXPECT_LE(r.result.steps, 151);
  EXPECT_FALSE(r.result.cloud.empty());
}

TEST(RunExploration, ABackendFaultMidRunEndsItWithThePartialCloud) {
  RunSpec s = StubSphere();
  s.backend_options_yaml = "{time_scale: 0, throw_at_step: 250}";
  s.params.termination.max_steps = 1000;
  const RunReport r = RunExploration(s, hal::PluginLoader(), {});
  EXPECT_EQ(r.stage, RunReport::Stage::kExplore);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.result.reason, TerminationReason::kFault);
  EXPECT_EQ(r.status.code(), hal::Status::Code::kFault) << r.status.ToString();
  EXPECT_LT(r.result.steps, 1000);
  EXPECT_FALSE(r.result.cloud.empty()) << "the contacts before the fault are kept";
}

// the same exploration written out by hand gives the same cloud
TEST(RunExploration, IsTheHandWrittenSequenceBitForBit) {
  const RunSpec s = StubSphere();
  const RunReport r = RunExploration(s, hal::PluginLoader(), {});
  ASSERT_TRUE(r.ok());
  hal::HardwareHandle hw(hal::PluginLoader().Load("stub"));
  hal::BackendConfig cfg;
  cfg.hand = s.hand;
  cfg.options_yaml = s.backend_options_yaml;
  ASSERT_TRUE(hw.SetObject(s.object).ok());
  ASSERT_TRUE(hw.Configure(cfg).ok());
  ASSERT_TRUE(hw.Activate().ok());
  Explorer ex(hw, s.params, s.estimate);
  ASSERT_TRUE(ex.Run().ok());
  ASSERT_EQ(ex.result().cloud.size(), r.result.cloud.size());
  for (std::size_t i = 0; i < r.result.cloud.size(); ++i)
    ASSERT_EQ(ex.result().cloud[i].p_W, r.result.cloud[i].p_W) << "contact " << i;
}

}  // namespace
}  // namespace tactex::exploration
