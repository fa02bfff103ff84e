// HardwareHandle's contract, against an in-process fake backend (no dlopen):
// a failed Configure leaves the handle unconfigured, a throwing plugin call
// becomes a fault status, fault -> deactivate -> configure recovers, a failed
// Deactivate is reported, the IK adapter reports a non-finite joint state as
// a fault instead of throwing, and a MotionCommand reaches either kind of
// backend as that kind realises it.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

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
  Eigen::VectorXd q;  // the joint positions read; empty: all 0
  bool native_cartesian = false;  // the fake then has virtual actuators
  int configures = 0;
  std::vector<std::string> writes;  // "cartesian" / "joints", in call order
  JointCommand last_joints;
  CartesianCommand last_cartesian;
};

class FakeBackend final : public Backend, public JointInterface, public TactileInterface, public CartesianInterface {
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
  CartesianInterface* cartesian() override { return s_->native_cartesian ? this : nullptr; }
  Status WriteCartesian(const CartesianCommand& c) override {
    s_->writes.push_back("cartesian");
    s_->last_cartesian = c;
    return Status::Ok();
  }
  Status ReadJoints(JointState* out) override {
    out->position = s_->q.size() == n_ ? s_->q : Eigen::VectorXd::Zero(n_);
    if (s_->nan_joints) out->position.setConstant(std::nan(""));
    out->velocity = Eigen::VectorXd::Zero(n_);
    return Status::Ok();
  }
  Status WriteJoints(const JointCommand& c) override {
    s_->writes.push_back("joints");
    s_->last_joints = c;
    return Status::Ok();
  }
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

// the controller's one command: on a joint-only backend the IK adapter
// realises the tasks and merges the joint command into the joint velocities
TEST_F(HandleContract, AMotionCommandOnAJointOnlyBackendMergesTheJointCommandIntoTheIk) {
  ASSERT_TRUE(hw_->Configure(Config()).ok());
  ASSERT_TRUE(hw_->Activate().ok());
  const int n = hand_->num_dofs();
  const Eigen::VectorXd vmax = hand_->VelocityLimits();
  const int arm = 0, finger = hand_->finger_dofs().front();
  // mid-range, away from every limit and singularity
  script_.q = 0.5 * (hand_->LowerLimits().cwiseMax(-1.0) + hand_->UpperLimits().cwiseMin(1.0));
  MotionCommand m;
  m.cartesian.rcps.push_back({hand_->tcp_rcp(), Eigen::Vector3d(0.0, 0.0, 0.01), 0.0, 1.0, 0});
  m.joints = JointCommand::Uniform(JointCommand::Mode::kNone, Eigen::VectorXd::Zero(n));
  m.joints.mode[finger] = JointCommand::Mode::kVelocity;
  m.joints.target[finger] = 100.0;  // far above its limit: clamped
  m.joints.mode[arm] = JointCommand::Mode::kPosition;
  m.joints.target[arm] = 0.3;
  ASSERT_TRUE(hw_->Write(m).ok());
  ASSERT_EQ(script_.writes, std::vector<std::string>{"joints"});
  const JointCommand& w = script_.last_joints;
  EXPECT_EQ(w.mode[arm], JointCommand::Mode::kPosition);
  EXPECT_EQ(w.target[arm], 0.3);
  EXPECT_EQ(w.mode[finger], JointCommand::Mode::kVelocity);
  EXPECT_EQ(w.target[finger], vmax[finger]);
  for (int d = 0; d < n; ++d)
    if (d != arm) {
      EXPECT_LE(std::abs(w.target[d]), vmax[d] + 1e-12) << "dof " << d;
    }
  // without the joint command: the damped least-squares solution of the task
  m.joints = JointCommand{};
  ASSERT_TRUE(hw_->Write(m).ok());
  const Kinematics& kin = hw_->kinematics();
  const KinematicsState ks = kin.Forward(script_.q);
  std::vector<RcpVelocityTask> tasks{{hand_->tcp_rcp(), Eigen::Vector3d(0.0, 0.0, 0.01), 1.0, 0}};
  DifferentialIkParams ik;
  ik.dt = Config().control_period_s;
  const Eigen::VectorXd qd = kin.SolveVelocities(ks, tasks, nullptr, ik);
  EXPECT_EQ(script_.last_joints.target, qd);
  const Eigen::Vector3d v = kin.RcpJacobian(ks, hand_->tcp_rcp()) * qd;
  EXPECT_GT(v.z(), 0.0) << v.transpose();
}

TEST_F(HandleContract, AMotionCommandOnANativeBackendWritesTheTasksThenTheJoints) {
  script_.native_cartesian = true;
  ASSERT_TRUE(hw_->Configure(Config()).ok());
  ASSERT_TRUE(hw_->Activate().ok());
  MotionCommand m;
  m.cartesian.rcps.push_back({hand_->tcp_rcp(), Eigen::Vector3d(0.0, 0.0, 0.01), 5.0});
  m.joints = JointCommand::Uniform(JointCommand::Mode::kVelocity, Eigen::VectorXd::Zero(hand_->num_dofs()));
  ASSERT_TRUE(hw_->Write(m).ok());
  EXPECT_EQ(script_.writes, (std::vector<std::string>{"cartesian", "joints"}));
  ASSERT_EQ(script_.last_cartesian.rcps.size(), 1u);
  EXPECT_EQ(script_.last_cartesian.rcps[0].max_force, 5.0);
  script_.writes.clear();
  m.joints = JointCommand{};  // none: the joints keep their command
  ASSERT_TRUE(hw_->Write(m).ok());
  EXPECT_EQ(script_.writes, std::vector<std::string>{"cartesian"});
  m.cartesian.rcps[0].weight = 0.0;
  const Status bad = hw_->Write(m);
  EXPECT_EQ(bad.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(bad.message().find("weight > 0"), std::string::npos) << bad.message();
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
