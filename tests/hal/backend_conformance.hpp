#pragma once
// HAL conformance suite: every backend must pass it. Include this header in
// one test file and instantiate it:
//   INSTANTIATE_TEST_SUITE_P(Stub, BackendConformance,
//                            ::testing::Values(ConformanceCase{"stub", "time_scale: 0"}));

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>

#include "tactex/hal/hardware_handle.hpp"

namespace tactex::hal::testing {

struct ConformanceCase {
  std::string backend;
  std::string options_yaml;
};

inline std::ostream& operator<<(std::ostream& os, const ConformanceCase& c) { return os << c.backend; }

class BackendConformance : public ::testing::TestWithParam<ConformanceCase> {
 protected:
  void SetUp() override {
    hand_ = HandDescription::FromUrdfFile(std::string(TACTEX_SOURCE_DIR) + "/models/tactex_hand.urdf");
    kin_ = std::make_unique<Kinematics>(hand_);
    hw_ = std::make_unique<HardwareHandle>(PluginLoader({TACTEX_PLUGIN_BUILD_DIR}).Load(GetParam().backend));
    index_ = hand_->FindRcp("index_tip");
    ASSERT_GE(index_, 0);
  }

  BackendConfig Config() const {
    BackendConfig c;
    c.hand = hand_;
    c.options_yaml = GetParam().options_yaml;
    return c;
  }
  // a sphere 2 cm ahead of the index fingertip (home pose) along +x
  ObjectSpec Sphere() const {
    ObjectSpec s;
    s.radius = 0.03;
    const Eigen::Vector3d tip = kin_->RcpPosition(kin_->Forward(hand_->home_q()), index_);
    s.X_WO.translation() = tip + Eigen::Vector3d(0.02 + 0.03 + 0.008, 0.0, 0.0);
    return s;
  }

  void Start(bool with_object = true) {
    ASSERT_TRUE(hw_->SetObject(with_object ? std::optional<ObjectSpec>(Sphere()) : std::nullopt).ok());
    ASSERT_TRUE(hw_->Configure(Config()).ok());
    ASSERT_TRUE(hw_->Activate().ok());
  }

  Eigen::VectorXd Q() {
    JointState js;
    EXPECT_TRUE(hw_->ReadJoints(&js).ok());
    return js.position;
  }

  // joint command: velocity v on one dof, all others hold their position
  JointCommand OneJointVelocity(int dof, double v, const Eigen::VectorXd& q_hold) const {
    JointCommand c = JointCommand::Uniform(JointCommand::Mode::kPosition, q_hold);
    c.mode[dof] = JointCommand::Mode::kVelocity;
    c.target[dof] = v;
    return c;
  }

  std::shared_ptr<const HandDescription> hand_;
  std::unique_ptr<Kinematics> kin_;
  std::unique_ptr<HardwareHandle> hw_;
  int index_ = -1;
};

TEST_P(BackendConformance, LifecycleOrderIsEnforced) {
  JointState js;
  EXPECT_EQ(hw_->Activate().code(), Status::Code::kWrongState);
  EXPECT_EQ(hw_->ReadJoints(&js).code(), Status::Code::kWrongState);
  EXPECT_EQ(hw_->Advance().code(), Status::Code::kWrongState);
  ASSERT_TRUE(hw_->Configure(Config()).ok());
  EXPECT_EQ(hw_->state(), HardwareHandle::State::kInactive);
  EXPECT_EQ(hw_->Deactivate().code(), Status::Code::kWrongState);
  EXPECT_EQ(hw_->WriteCartesian({}).code(), Status::Code::kWrongState);
  ASSERT_TRUE(hw_->Activate().ok());
  EXPECT_EQ(hw_->Activate().code(), Status::Code::kWrongState);
  EXPECT_EQ(hw_->Configure(Config()).code(), Status::Code::kWrongState);
  EXPECT_TRUE(hw_->ReadJoints(&js).ok());
  EXPECT_EQ(js.position.size(), hand_->num_dofs());
  EXPECT_TRUE(hw_->Advance().ok());
  ASSERT_TRUE(hw_->Deactivate().ok());
  EXPECT_EQ(hw_->Advance().code(), Status::Code::kWrongState);
}

TEST_P(BackendConformance, BadCommandsAreRefused) {
  Start();
  JointCommand short_cmd;
  EXPECT_EQ(hw_->WriteJoints(short_cmd).code(), Status::Code::kInvalidArgument);
  CartesianCommand bad;
  bad.rcps.push_back({99, Eigen::Vector3d::Zero(), 0.0});
  EXPECT_EQ(hw_->WriteCartesian(bad).code(), Status::Code::kInvalidArgument);
  bad.rcps[0] = {index_, Eigen::Vector3d(std::nan(""), 0, 0), 0.0};
  EXPECT_EQ(hw_->WriteCartesian(bad).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(hw_->state(), HardwareHandle::State::kActive);
}

TEST_P(BackendConformance, JointLimitsAreHonoured) {
  Start(false);
  const int dof = hand_->joints()[hand_->FindJoint("index_j1")].dof_index;
  const double upper = hand_->UpperLimits()[dof];
  const Eigen::VectorXd q0 = Q();
  for (int i = 0; i < 50; ++i) {
    ASSERT_TRUE(hw_->WriteJoints(OneJointVelocity(dof, 3.0, q0)).ok());
    ASSERT_TRUE(hw_->Advance().ok());
  }
  const Eigen::VectorXd q = Q();
  EXPECT_LE(q[dof], upper + 0.02);
  EXPECT_GT(q[dof], upper - 0.1) << "the joint should have reached its limit";
}

TEST_P(BackendConformance, CommandedJointVelocityIsReached) {
  Start(false);
  const int dof = hand_->arm_dofs().front();
  const Eigen::VectorXd q0 = Q();
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(hw_->WriteJoints(OneJointVelocity(dof, 0.3, q0)).ok());
    ASSERT_TRUE(hw_->Advance().ok());
  }
  JointState js;
  ASSERT_TRUE(hw_->ReadJoints(&js).ok());
  EXPECT_NEAR(js.velocity[dof], 0.3, 0.03);
  EXPECT_NEAR(js.position[dof] - q0[dof], 0.3 * 10 * 0.04, 0.04);
}

TEST_P(BackendConformance, CartesianCommandMovesRcpInCommandedDirection) {
  Start(false);
  const Eigen::Vector3d p0 = kin_->RcpPosition(kin_->Forward(Q()), index_);
  const Eigen::Vector3d v(0.0, 0.0, 0.05);
  for (int i = 0; i < 10; ++i) {
    CartesianCommand cmd;
    cmd.rcps.push_back({index_, v, 0.0});
    ASSERT_TRUE(hw_->WriteCartesian(cmd).ok());
    ASSERT_TRUE(hw_->Advance().ok());
  }
  const Eigen::Vector3d d = kin_->RcpPosition(kin_->Forward(Q()), index_) - p0;
  EXPECT_GT(d.norm(), 0.005) << "moved only " << d.norm() << " m";
  EXPECT_GT(d.normalized().dot(v.normalized()), 0.9) << "moved along " << d.transpose();
}

TEST_P(BackendConformance, PadTouchingObjectReportsPointOnItsSurface) {
  Start();
  const ObjectSpec sphere = Sphere();
  const int pad = hand_->rcps()[index_].pad;
  std::vector<PadReading> pads;
  ASSERT_TRUE(hw_->ReadPads(&pads).ok());
  ASSERT_EQ(pads.size(), hand_->pads().size());
  EXPECT_FALSE(pads[pad].in_contact) << "no contact before moving";
  bool touched = false;
  for (int i = 0; i < 100 && !touched; ++i) {
    CartesianCommand cmd;
    cmd.rcps.push_back({index_, Eigen::Vector3d(0.04, 0.0, 0.0), 0.0});
    ASSERT_TRUE(hw_->WriteCartesian(cmd).ok());
    ASSERT_TRUE(hw_->Advance().ok());
    ASSERT_TRUE(hw_->ReadPads(&pads).ok());
    touched = pads[pad].in_contact;
  }
  ASSERT_TRUE(touched) << "the index pad never touched the sphere";
  EXPECT_LT(std::abs(AnalyticSignedDistance(sphere, pads[pad].p_W)), 1e-3);
  for (size_t i = 0; i < pads.size(); ++i) {
    if (hand_->pads()[i].is_palm) {
      EXPECT_FALSE(pads[i].in_contact) << hand_->pads()[i].name;
    }
  }
}

// the scene capability's kinds are what SetObject accepts; an object kind the
// backend does not build is refused before any configuration, with the kind named
TEST_P(BackendConformance, SceneKindsAreWhatSetObjectAccepts) {
  SceneInterface* scene = hw_->scene();
  ASSERT_NE(scene, nullptr) << "every shipped backend hosts an object";
  const std::vector<ObjectSpec::Kind> kinds = scene->SupportedKinds();
  EXPECT_FALSE(kinds.empty());
  for (ObjectSpec::Kind k : {ObjectSpec::Kind::kSphere, ObjectSpec::Kind::kCylinder, ObjectSpec::Kind::kBox,
                             ObjectSpec::Kind::kCapsule, ObjectSpec::Kind::kMesh}) {
    ObjectSpec o = Sphere();
    o.kind = k;
    if (k == ObjectSpec::Kind::kMesh) o.mesh_path = std::string(TACTEX_SOURCE_DIR) + "/models/objects/telephone_receiver.obj";
    const bool supported = std::find(kinds.begin(), kinds.end(), k) != kinds.end();
    const Status st = hw_->SetObject(o);
    if (supported) {
      EXPECT_TRUE(st.ok()) << ObjectKindName(k) << ": " << st.ToString();
    } else {
      EXPECT_EQ(st.code(), Status::Code::kUnsupported) << ObjectKindName(k);
      EXPECT_NE(st.message().find(ObjectKindName(k)), std::string::npos) << st.message();
    }
  }
  ASSERT_TRUE(hw_->SetObject(Sphere()).ok());
  ASSERT_TRUE(hw_->Configure(Config()).ok());
  ASSERT_TRUE(hw_->Activate().ok());
  EXPECT_EQ(hw_->SetObject(Sphere()).code(), Status::Code::kWrongState) << "not while active";
  ASSERT_NE(hw_->ground_truth(), nullptr);
  EXPECT_NEAR(hw_->ground_truth()->DistanceToSurface(Sphere().X_WO.translation()), Sphere().radius, 1e-9);
}

}  // namespace tactex::hal::testing
