#include <gtest/gtest.h>

#include <chrono>

#include "tactex/hal/hardware_handle.hpp"

namespace tactex::hal {
namespace {

class StubBackendTest : public ::testing::Test {
 protected:
  StubBackendTest()
      : hand_(HandDescription::FromUrdfFile(std::string(TACTEX_SOURCE_DIR) + "/models/tactex_hand.urdf")),
        hw_(PluginLoader({TACTEX_PLUGIN_BUILD_DIR}).Load("stub")) {}

  Status Configure(const std::string& yaml, std::optional<ObjectSpec> object = std::nullopt) {
    BackendConfig c;
    c.hand = hand_;
    c.options_yaml = yaml;
    const Status set = hw_.SetObject(object);
    if (!set.ok()) return set;
    return hw_.Configure(c);
  }

  std::shared_ptr<const HandDescription> hand_;
  HardwareHandle hw_;
};

TEST_F(StubBackendTest, DeviceParametersAreValidatedLikeARealDriver) {
  Status s = Configure("port: COM3\ntime_scale: 0");
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("port"), std::string::npos) << s.message();
  s = Configure("rate_hz: 100\ntime_scale: 0");
  EXPECT_NE(s.message().find("rate_hz"), std::string::npos) << s.message();
  s = Configure("time_scale: -1");
  EXPECT_NE(s.message().find("time_scale"), std::string::npos) << s.message();
  s = Configure("warp: 9");
  EXPECT_NE(s.message().find("unknown stub option 'warp'"), std::string::npos) << s.message();
  s = Configure("faults: {stuck_joints: [knee]}");
  EXPECT_NE(s.message().find("knee"), std::string::npos) << s.message();
  s = Configure("crash_at_step: -3");
  EXPECT_NE(s.message().find("'crash_at_step' = -3 must be -1 (off) or a cycle number >= 0"), std::string::npos)
      << s.message();
  s = Configure("hang_at_step: soon");
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(hw_.state(), HardwareHandle::State::kUnconfigured);
  EXPECT_TRUE(Configure("time_scale: 0").ok());
}

TEST_F(StubBackendTest, MeshObjectsAreUnsupported) {
  ObjectSpec mesh;
  mesh.kind = ObjectSpec::Kind::kMesh;
  mesh.mesh_path = "phone.obj";
  EXPECT_EQ(Configure("time_scale: 0", mesh).code(), Status::Code::kUnsupported);
}

TEST_F(StubBackendTest, StuckJointDoesNotMove) {
  ASSERT_TRUE(Configure("time_scale: 0\nfaults: {stuck_joints: [index_j1]}").ok());
  ASSERT_TRUE(hw_.Activate().ok());
  const int dof = hand_->joints()[hand_->FindJoint("index_j1")].dof_index;
  Eigen::VectorXd v = Eigen::VectorXd::Constant(hand_->num_dofs(), 0.5);
  JointState before, after;
  hw_.ReadJoints(&before);
  for (int i = 0; i < 5; ++i) {
    hw_.WriteJoints(JointCommand::Uniform(JointCommand::Mode::kVelocity, v));
    hw_.Advance();
  }
  hw_.ReadJoints(&after);
  EXPECT_DOUBLE_EQ(after.position[dof], before.position[dof]);
  EXPECT_GT(after.position[dof + 1], before.position[dof + 1]);
}

TEST_F(StubBackendTest, MissedCycleCanBeReportedAsFault) {
  ASSERT_TRUE(Configure("time_scale: 0\nfaults: {missed_cycles: [2], missed_cycle_is_fault: true}").ok());
  ASSERT_TRUE(hw_.Activate().ok());
  EXPECT_TRUE(hw_.Advance().ok());
  EXPECT_TRUE(hw_.Advance().ok());
  Status s = hw_.Advance();
  EXPECT_EQ(s.code(), Status::Code::kFault);
  EXPECT_EQ(hw_.state(), HardwareHandle::State::kFault);
  EXPECT_EQ(hw_.Advance().code(), Status::Code::kWrongState);
  EXPECT_TRUE(hw_.Deactivate().ok());
}

TEST_F(StubBackendTest, DroppedOutPadNeverReportsContact) {
  // a huge sphere that swallows the whole hand: every pad would touch
  ObjectSpec big;
  big.radius = 1.5;
  big.X_WO.translation() = Eigen::Vector3d(0.4, 0.0, 0.4);
  ASSERT_TRUE(Configure("time_scale: 0\nfaults: {dropout_pads: [index_pad]}", big).ok());
  ASSERT_TRUE(hw_.Activate().ok());
  std::vector<PadReading> pads;
  ASSERT_TRUE(hw_.ReadPads(&pads).ok());
  EXPECT_FALSE(pads[hand_->FindPad("index_pad")].in_contact);
  EXPECT_TRUE(pads[hand_->FindPad("middle_pad")].in_contact);
}

}  // namespace
}  // namespace tactex::hal

namespace tactex::hal {
namespace {

TEST_F(StubBackendTest, CyclesArePacedOnTheWallClock) {
  // 25 Hz at time_scale 0.5: ten cycles take at least 10 * 0.04 * 0.5 s
  ASSERT_TRUE(Configure("rate_hz: 25\ntime_scale: 0.5").ok());
  ASSERT_TRUE(hw_.Activate().ok());
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(hw_.Advance().ok());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(wall, 0.19);
  EXPECT_NEAR(hw_.Now(), 0.4, 1e-9);
}

}  // namespace
}  // namespace tactex::hal
