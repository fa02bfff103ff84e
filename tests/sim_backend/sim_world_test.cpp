// Actuation, staying alive, bad input, several worlds, loading by name.
#include <cmath>

#include <gtest/gtest.h>

#include "ode_context.hpp"
#include "sim_test_util.hpp"
#include "tactex/hal/hardware_handle.hpp"
#include "tactex/hal/plugin_loader.hpp"

namespace tactex::sim {
namespace {

using hal::JointCommand;
using test::At;

Eigen::VectorXd Q(SimBackend& b) {
  hal::JointState js;
  EXPECT_TRUE(b.ReadJoints(&js).ok());
  return js.position;
}

int Dof(const std::string& joint) { return test::Hand()->joints()[test::Hand()->FindJoint(joint)].dof_index; }

TEST(SimWorld, UncommandedHandRestsInItsHomePose) {
  auto b = test::Make(test::Config(std::nullopt));
  const Eigen::VectorXd q0 = Q(*b);
  EXPECT_LT((q0 - test::Hand()->home_q()).norm(), 1e-9);
  ASSERT_TRUE(test::Run(*b, 100).ok());
  EXPECT_LT((Q(*b) - q0).cwiseAbs().maxCoeff(), 1e-6);  // gravity compensated, held by joint friction
  EXPECT_NEAR(b->Now(), 100 * 0.04, 1e-9);
}

TEST(SimWorld, TcpVirtualActuatorTracksTheCommandedVelocity) {
  auto b = test::Make(test::Config(std::nullopt));
  const int tcp = test::Hand()->tcp_rcp();
  const Eigen::Vector3d p0 = b->world()->RcpPosition(tcp), v(0.03, 0.02, -0.05);
  ASSERT_TRUE(b->WriteCartesian(test::Push(tcp, v)).ok());
  ASSERT_TRUE(test::Run(*b, 25).ok());
  const Eigen::Vector3d d = b->world()->RcpPosition(tcp) - p0;
  EXPECT_LT((d - v * 1.0).norm(), 0.1 * v.norm()) << d.transpose();
  // an empty command releases the actuators: the hand stops
  ASSERT_TRUE(b->WriteCartesian({}).ok());
  ASSERT_TRUE(test::Run(*b, 5).ok());
  const Eigen::Vector3d p1 = b->world()->RcpPosition(tcp);
  ASSERT_TRUE(test::Run(*b, 10).ok());
  EXPECT_LT((b->world()->RcpPosition(tcp) - p1).norm(), 1e-4);
}

TEST(SimWorld, JointPositionControlReachesItsTarget) {
  auto b = test::Make(test::Config(std::nullopt));
  Eigen::VectorXd target = Q(*b);
  target[Dof("index_j1")] = 0.9;
  target[Dof("arm_j1")] = 0.2;
  ASSERT_TRUE(b->WriteJoints(JointCommand::Uniform(JointCommand::Mode::kPosition, target)).ok());
  ASSERT_TRUE(test::Run(*b, 50).ok());
  EXPECT_LT((Q(*b) - target).cwiseAbs().maxCoeff(), 0.01) << (Q(*b) - target).transpose();
}

TEST(SimWorld, PalmTurnsTowardTheTargetNormal) {
  auto b = test::Make(test::Config(std::nullopt));
  const Eigen::Vector3d n0 = b->world()->PalmNormal();
  const Eigen::Vector3d axis = n0.unitOrthogonal();
  const Eigen::Vector3d target = Eigen::AngleAxisd(0.4, axis) * n0;
  hal::CartesianCommand c;
  c.palm.enabled = true;
  c.palm.n_target_W = target;
  c.palm.gain = 2.0;
  ASSERT_TRUE(b->WriteCartesian(c).ok());
  ASSERT_TRUE(test::Run(*b, 75).ok());
  const double err = std::acos(std::min(1.0, b->world()->PalmNormal().dot(target)));
  EXPECT_LT(err, 0.05) << "palm normal still " << err << " rad off";
}

TEST(SimWorld, ADivergingBodyIsAFaultNamingItAndTheProcessGoesOn) {
  // a deliberately too strict speed limit: the first fast motion trips it
  auto b = test::Make(test::Config(std::nullopt, "max_linear_speed: 0.01"));
  const int index = test::Hand()->FindRcp("index_tip");
  ASSERT_TRUE(b->WriteCartesian(test::Push(index, {0, 0, 0.2}, 5.0)).ok());
  hal::Status s = test::Run(*b, 5);
  ASSERT_EQ(s.code(), hal::Status::Code::kFault);
  EXPECT_NE(s.message().find("body '"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("max_linear_speed"), std::string::npos) << s.message();
  // refuses to go on until re-configured
  EXPECT_EQ(b->Advance().code(), hal::Status::Code::kFault);
  EXPECT_EQ(b->WriteCartesian({}).code(), hal::Status::Code::kFault);
  ASSERT_TRUE(test::Configure(*b, test::Config(std::nullopt)).ok());
  ASSERT_TRUE(b->OnActivate().ok());
  EXPECT_TRUE(test::Run(*b, 3).ok());
}

TEST(SimWorld, ANonFiniteBodyIsCaughtBeforeOdeSeesIt) {
  auto b = test::Make(test::Config(std::nullopt));
  ASSERT_TRUE(test::Run(*b, 2).ok());
  b->world()->SetLinkVelocityForTest(test::Hand()->FindLink("middle_distal"), {std::nan(""), 0, 0});
  hal::Status s = b->Advance();
  ASSERT_EQ(s.code(), hal::Status::Code::kFault);
  EXPECT_NE(s.message().find("'middle_distal' has a non-finite state"), std::string::npos) << s.message();
  EXPECT_EQ(b->Advance().code(), hal::Status::Code::kFault);
}

// ODE's own assertions (dError / dDebug) would exit() or abort() the process
// once their handler returns; here one fires inside a physics step
// (dWorldQuickStep asserts "stepsize must be > 0") and must come back as a
// fault of that world while the process, and other worlds, go on.
TEST(SimWorld, AnOdeAssertionInAStepIsAFaultNotAnAbort) {
  auto other = test::Make(test::Config(test::Sphere({0.38, 0.0, 0.27}, 0.05)));
  auto b = test::Make(test::Config(std::nullopt));
  ASSERT_TRUE(test::Run(*b, 2).ok());
  b->world()->SetSubstepForTest(0.0);
  const hal::Status s = b->Advance();
  ASSERT_EQ(s.code(), hal::Status::Code::kFault) << s.ToString();
  EXPECT_NE(s.message().find("ODE assertion"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("stepsize"), std::string::npos) << s.message();
  EXPECT_EQ(b->Advance().code(), hal::Status::Code::kFault);
  hal::JointState js;
  EXPECT_TRUE(b->ReadJoints(&js).ok());  // reading the last state is still fine
  b.reset();
  // the other world in this process still steps, and a new one can be built
  EXPECT_TRUE(test::Run(*other, 5).ok());
  auto fresh = test::Make(test::Config(std::nullopt));
  EXPECT_TRUE(test::Run(*fresh, 5).ok());
}

std::string ConfigureError(const hal::ObjectSpec& o, const std::string& options = "") {
  SimBackend b;
  hal::Status s = test::Configure(b, test::Config(o, options));
  EXPECT_EQ(s.code(), hal::Status::Code::kInvalidArgument) << s.ToString();
  return s.message();
}

TEST(SimWorld, BadScenesAreRefusedNamingTheField) {
  hal::ObjectSpec o = test::Sphere({0.4, -0.2, 0.2}, 0.05);
  {
    SimBackend b;
    EXPECT_TRUE(test::Configure(b, test::Config(o)).ok());
  }
  hal::ObjectSpec bad = o;
  bad.radius = -0.01;
  EXPECT_NE(ConfigureError(bad).find("radius"), std::string::npos);
  bad = o;
  bad.X_WO.translation().x() = std::nan("");
  EXPECT_NE(ConfigureError(bad).find("pose"), std::string::npos);
  bad = o;
  bad.kind = hal::ObjectSpec::Kind::kMesh;
  bad.mesh_path = "/no/such/mesh.ply";
  EXPECT_NE(ConfigureError(bad).find("mesh_path"), std::string::npos);
  // an object where the index finger already is
  SimBackend probe;
  ASSERT_TRUE(test::Configure(probe, test::Config(std::nullopt)).ok());
  bad = test::Sphere(probe.world()->RcpPosition(test::Hand()->FindRcp("index_tip")), 0.02);
  const std::string msg = ConfigureError(bad);
  EXPECT_NE(msg.find("object.pose: the object intersects link '"), std::string::npos) << msg;
  EXPECT_NE(ConfigureError(o, "substeps: -1").find("substeps"), std::string::npos);
  EXPECT_NE(ConfigureError(o, "pads: {overrides: {toe_pad: {dropout: 0.1}}}").find("toe_pad"), std::string::npos);
}

TEST(SimWorld, BadCommandsAreRefused) {
  auto b = test::Make(test::Config(std::nullopt));
  JointCommand c = JointCommand::Uniform(JointCommand::Mode::kVelocity, Eigen::VectorXd::Zero(test::Hand()->num_dofs()));
  c.target[0] = INFINITY;
  EXPECT_EQ(b->WriteJoints(c).code(), hal::Status::Code::kInvalidArgument);
  hal::CartesianCommand p;
  p.palm.enabled = true;
  p.palm.n_target_W.setZero();
  EXPECT_EQ(b->WriteCartesian(p).code(), hal::Status::Code::kInvalidArgument);
}

std::vector<Eigen::VectorXd> Trajectory(SimBackend& b, int n) {
  std::vector<Eigen::VectorXd> out;
  for (int i = 0; i < n; ++i) {
    EXPECT_TRUE(b.Advance().ok());
    out.push_back(Q(b));
  }
  return out;
}

TEST(SimWorld, SeveralWorldsInOneProcessDoNotDisturbEachOther) {
  const hal::ObjectSpec o = test::Sphere({0.48, 0.03, 0.39}, 0.03);
  const int index = test::Hand()->FindRcp("index_tip");
  auto alone = test::Make(test::Config(o));
  alone->WriteCartesian(test::Push(index, {0, 0, -0.03}));
  const auto ref = Trajectory(*alone, 30);
  // interleaved with a second world doing something else
  auto a = test::Make(test::Config(o));
  auto other = test::Make(test::Config(std::nullopt));
  EXPECT_GE(OdeContext::RefCount(), 3);
  a->WriteCartesian(test::Push(index, {0, 0, -0.03}));
  other->WriteCartesian(test::Push(test::Hand()->tcp_rcp(), {0.02, 0, 0}));
  for (int i = 0; i < 30; ++i) {
    ASSERT_TRUE(other->Advance().ok());
    ASSERT_TRUE(a->Advance().ok());
    ASSERT_EQ(Q(*a), ref[i]) << "period " << i;
  }
}

TEST(SimWorld, LoadsByNameThroughThePluginLoader) {
  hal::HardwareHandle hw(hal::PluginLoader({TACTEX_PLUGIN_BUILD_DIR}).Load("sim"));
  EXPECT_EQ(hw.backend_name(), "sim");
  ASSERT_TRUE(test::Configure(hw, test::Config(test::Sphere({0.4, -0.2, 0.2}, 0.05))).ok());
  EXPECT_TRUE(hw.has_native_cartesian());
  ASSERT_NE(hw.ground_truth(), nullptr);
  EXPECT_NEAR(hw.ground_truth()->DistanceToSurface({0.4, -0.2, 0.3}), 0.05, 1e-12);
  ASSERT_TRUE(hw.Activate().ok());
  EXPECT_TRUE(hw.Advance().ok());
  EXPECT_NEAR(hw.Now(), 0.04, 1e-12);
}

}  // namespace
}  // namespace tactex::sim

namespace tactex::sim {
namespace {

TEST(SimWorld, JointLimitsHoldAgainstAFullEffortDrive) {
  auto b = test::Make(test::Config(std::nullopt));
  const int dof = Dof("index_j1");
  const Eigen::VectorXd q0 = Q(*b);
  JointCommand c = JointCommand::Uniform(JointCommand::Mode::kPosition, q0);
  c.mode[dof] = JointCommand::Mode::kVelocity;
  c.target[dof] = 3.0;
  double q_max = -1e9;
  for (int i = 0; i < 50; ++i) {
    ASSERT_TRUE(b->WriteJoints(c).ok());
    hal::Status s = b->Advance();
    ASSERT_TRUE(s.ok()) << s.ToString();
    q_max = std::max(q_max, Q(*b)[dof]);
  }
  EXPECT_LE(q_max, test::Hand()->UpperLimits()[dof] + 0.02);
  EXPECT_GT(Q(*b)[dof], test::Hand()->UpperLimits()[dof] - 0.02);
}

}  // namespace
}  // namespace tactex::sim
