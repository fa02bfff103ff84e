// HardwareHandle's contract, against an in-process fake backend (no dlopen):
// a failed Configure leaves the handle unconfigured, a throwing plugin call
// becomes a fault status, fault -> deactivate -> configure recovers, a failed
// Deactivate is reported, and the IK adapter reports a non-finite joint
// state as a fault instead of throwing.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "tactex/hal/hardware_handle.hpp"

namespace tactex::hal {
namespace {

// what the fake does on each call; the test sets it
struct Script {
  Status configure = Status::Ok();
  bool configure_throws = false;
  bool advance_throws = false;
  Status deactivate = Status::Ok();
  bool nan_joints = false;
  int configures = 0;
};

class FakeBackend final : public Backend, public JointInterface, public TactileInterface {
 public:
  explicit FakeBackend(Script* script) : s_(script) {}
  std::string name() const override { return "fake"; }
  Status OnConfigure(const BackendConfig& c) override {
    ++s_->configures;
    if (s_->configure_throws) throw std::runtime_error("fake configure blew up");
    n_ = c.hand->num_dofs();
    return s_->configure;
  }
  Status OnActivate() override { return Status::Ok(); }
  Status OnDeactivate() override { return s_->deactivate; }
  Status Advance() override {
    if (s_->advance_throws) throw std::logic_error("fake advance blew up");
    return Status::Ok();
  }
  double Now() const override { return 0.0; }
  JointInterface* joints() override { return this; }
  TactileInterface* pads() override { return this; }
  Status ReadJoints(JointState* out) override {
    out->position = Eigen::VectorXd::Constant(n_, s_->nan_joints ? std::nan("") : 0.0);
    out->velocity = Eigen::VectorXd::Zero(n_);
    return Status::Ok();
  }
  Status WriteJoints(const JointCommand&) override { return Status::Ok(); }
  Status ReadPads(std::vector<PadReading>* out) override {
    out->clear();
    return Status::Ok();
  }

 private:
  Script* s_;
  int n_ = 0;
};

class HandleContract : public ::testing::Test {
 protected:
  HandleContract() : hand_(HandDescription::FromUrdfFile(std::string(TACTEX_SOURCE_DIR) + "/models/tactex_hand.urdf")) {
    LoadedBackend lb;
    lb.backend = std::unique_ptr<Backend, void (*)(Backend*)>(new FakeBackend(&script_), [](Backend* b) { delete b; });
    hw_ = std::make_unique<HardwareHandle>(std::move(lb));
  }
  BackendConfig Config() const {
    BackendConfig c;
    c.hand = hand_;
    return c;
  }
  Script script_;
  std::shared_ptr<const HandDescription> hand_;
  std::unique_ptr<HardwareHandle> hw_;
};

TEST_F(HandleContract, AFailedConfigureLeavesTheHandleUnconfigured) {
  ASSERT_TRUE(hw_->Configure(Config()).ok());
  EXPECT_EQ(hw_->state(), HardwareHandle::State::kInactive);
  script_.configure = Status::InvalidArgument("fake: bad option");
  EXPECT_EQ(hw_->Configure(Config()).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(hw_->state(), HardwareHandle::State::kUnconfigured) << "the earlier configuration is not kept";
  EXPECT_EQ(hw_->Activate().code(), Status::Code::kWrongState);
  script_.configure = Status::Ok();
  script_.configure_throws = true;
  const Status thrown = hw_->Configure(Config());
  EXPECT_EQ(thrown.code(), Status::Code::kFault);
  EXPECT_NE(thrown.message().find("fake configure blew up"), std::string::npos) << thrown.message();
  EXPECT_EQ(hw_->state(), HardwareHandle::State::kUnconfigured);
}

TEST_F(HandleContract, AThrowingAdvanceIsAFaultAndDeactivateConfigureRecovers) {
  ASSERT_TRUE(hw_->Configure(Config()).ok());
  ASSERT_TRUE(hw_->Activate().ok());
  script_.advance_throws = true;
  const Status s = hw_->Advance();
  EXPECT_EQ(s.code(), Status::Code::kFault);
  EXPECT_NE(s.message().find("threw in Advance"), std::string::npos) << s.message();
  EXPECT_EQ(hw_->state(), HardwareHandle::State::kFault);
  script_.advance_throws = false;
  ASSERT_TRUE(hw_->Deactivate().ok());
  EXPECT_EQ(hw_->state(), HardwareHandle::State::kInactive);
  ASSERT_TRUE(hw_->Configure(Config()).ok());
  ASSERT_TRUE(hw_->Activate().ok());
  EXPECT_TRUE(hw_->Advance().ok());
  EXPECT_EQ(script_.configures, 2);
}

TEST_F(HandleContract, DeactivateReportsTheBackendsStatus) {
  ASSERT_TRUE(hw_->Configure(Config()).ok());
  ASSERT_TRUE(hw_->Activate().ok());
  script_.deactivate = Status::Fault("fake: brakes did not engage");
  const Status s = hw_->Deactivate();
  EXPECT_EQ(s.code(), Status::Code::kFault);
  EXPECT_EQ(s.message(), "fake: brakes did not engage");
  EXPECT_EQ(hw_->state(), HardwareHandle::State::kFault) << "a backend that faults deactivating stays in fault";
}

TEST_F(HandleContract, TheIkAdapterReportsANonFiniteJointStateAsAFault) {
  ASSERT_FALSE(hw_->has_native_cartesian());
  ASSERT_TRUE(hw_->Configure(Config()).ok());
  ASSERT_TRUE(hw_->Activate().ok());
  CartesianCommand cmd;
  cmd.rcps.push_back({hand_->tcp_rcp(), Eigen::Vector3d(0.01, 0.0, 0.0), 0.0});
  EXPECT_TRUE(hw_->WriteCartesian(cmd).ok());
  script_.nan_joints = true;
  Status s;
  EXPECT_NO_THROW(s = hw_->WriteCartesian(cmd));
  EXPECT_EQ(s.code(), Status::Code::kFault);
  EXPECT_NE(s.message().find("not"), std::string::npos) << s.message();
  EXPECT_EQ(hw_->state(), HardwareHandle::State::kFault);
}

TEST_F(HandleContract, ABackendWithoutASceneRefusesAnObjectButNotNone) {
  EXPECT_EQ(hw_->scene(), nullptr);
  EXPECT_TRUE(hw_->SetObject(std::nullopt).ok());
  const Status s = hw_->SetObject(ObjectSpec{});
  EXPECT_EQ(s.code(), Status::Code::kUnsupported);
  EXPECT_NE(s.message().find("fake"), std::string::npos) << s.message();
  EXPECT_EQ(hw_->ground_truth(), nullptr);
}

}  // namespace
}  // namespace tactex::hal
