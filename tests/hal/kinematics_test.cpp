#include <gtest/gtest.h>

#include <random>

#include "tactex/hal/kinematics.hpp"

namespace tactex::hal {
namespace {

class KinematicsTest : public ::testing::Test {
 protected:
  KinematicsTest()
      : hand_(HandDescription::FromUrdfFile(std::string(TACTEX_SOURCE_DIR) + "/models/tactex_hand.urdf")),
        kin_(hand_) {}

  Eigen::VectorXd RandomQ(std::mt19937& rng) const {
    Eigen::VectorXd q(hand_->num_dofs());
    const Eigen::VectorXd lo = hand_->LowerLimits(), hi = hand_->UpperLimits();
    for (int i = 0; i < q.size(); ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    return q;
  }

  std::shared_ptr<const HandDescription> hand_;
  Kinematics kin_;
};

TEST_F(KinematicsTest, RcpJacobiansMatchFiniteDifferences) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = RandomQ(rng);
    const KinematicsState s = kin_.Forward(q);
    for (int r = 0; r < static_cast<int>(hand_->rcps().size()); ++r) {
      const Eigen::MatrixXd J = kin_.RcpJacobian(s, r);
      for (int i = 0; i < q.size(); ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += 1e-6;
        qm[i] -= 1e-6;
        const Eigen::Vector3d fd = (kin_.RcpPosition(kin_.Forward(qp), r) - kin_.RcpPosition(kin_.Forward(qm), r)) / 2e-6;
        EXPECT_LT((J.col(i) - fd).norm(), 1e-6) << hand_->rcps()[r].name << " dof " << i;
      }
    }
  }
}

TEST_F(KinematicsTest, AngularJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(3);
  const Eigen::VectorXd q = RandomQ(rng);
  const int link = hand_->FindLink("palm");
  const Eigen::MatrixXd Jw = kin_.AngularJacobian(kin_.Forward(q), link);
  for (int i = 0; i < q.size(); ++i) {
    Eigen::VectorXd qp = q;
    qp[i] += 1e-6;
    const Eigen::Matrix3d dR = kin_.Forward(qp).X_WL[link].linear() * kin_.Forward(q).X_WL[link].linear().transpose();
    const Eigen::AngleAxisd aa(dR);
    EXPECT_LT((Jw.col(i) - aa.axis() * aa.angle() / 1e-6).norm(), 1e-4) << "dof " << i;
  }
}

TEST_F(KinematicsTest, DifferentialIkRealisesTheVelocityWithinLimits) {
  const KinematicsState s = kin_.Forward(hand_->home_q());
  const int index = hand_->FindRcp("index_tip");
  const Eigen::Vector3d v(0.0, 0.0, 0.03);
  DifferentialIkParams p;
  const Eigen::VectorXd qd = kin_.SolveVelocities(s, {{index, v, 1.0}}, nullptr, p);
  const Eigen::Vector3d achieved = kin_.RcpJacobian(s, index) * qd;
  EXPECT_LT((achieved - v).norm(), 0.1 * v.norm());
  EXPECT_TRUE((qd.cwiseAbs().array() <= hand_->VelocityLimits().array() + 1e-12).all());
}

TEST_F(KinematicsTest, DifferentialIkStopsAtPositionLimits) {
  Eigen::VectorXd q = hand_->home_q();
  const int dof = hand_->joints()[hand_->FindJoint("ring_j1")].dof_index;
  q[dof] = hand_->UpperLimits()[dof];
  const KinematicsState s = kin_.Forward(q);
  // a huge velocity that would need ring_j1 beyond its limit
  const int ring = hand_->FindRcp("ring_tip");
  const Eigen::MatrixXd J = kin_.RcpJacobian(s, ring);
  const Eigen::Vector3d v = 10.0 * J.col(dof);
  const Eigen::VectorXd qd = kin_.SolveVelocities(s, {{ring, v, 1.0}}, nullptr, DifferentialIkParams{});
  EXPECT_LE(qd[dof], 0.0);
}

// The exploration's pattern on a joint-only hand: the TCP moves while the
// fingertips ask to hold still in the world. On one level the fingertips'
// 15 rows outvote the TCP's 3 (35 % of the TCP velocity, measured); with the
// TCP first they move on the hand instead.
TEST_F(KinematicsTest, AFirstPriorityTcpTaskIsRealisedAgainstConflictingFingertips) {
  const KinematicsState s = kin_.Forward(hand_->home_q());
  const int tcp = hand_->tcp_rcp();
  const Eigen::Vector3d v(0.03, 0.0, 0.0);
  auto solve = [&](int finger_priority) {
    std::vector<RcpVelocityTask> tasks;
    for (int r = 0; r < static_cast<int>(hand_->rcps().size()); ++r)
      if (r != tcp) tasks.push_back({r, Eigen::Vector3d::Zero(), 1.5, finger_priority});
    tasks.push_back({tcp, v, 1.0, 0});
    return Eigen::Vector3d(kin_.RcpJacobian(s, tcp) * kin_.SolveVelocities(s, tasks, nullptr, {}));
  };
  EXPECT_LT((solve(1) - v).norm(), 0.05 * v.norm());
  EXPECT_LT(solve(0).x(), 0.5 * v.x());
}

TEST_F(KinematicsTest, ASecondPriorityFingertipTaskUsesWhatTheTcpLeavesFree) {
  const KinematicsState s = kin_.Forward(hand_->home_q());
  const int tcp = hand_->tcp_rcp(), index = hand_->FindRcp("index_tip");
  // a fingertip velocity its own finger joints can make (the index flexing)
  const int dof = hand_->joints()[hand_->FindJoint("index_j1")].dof_index;
  const Eigen::Vector3d v_rel = 0.5 * kin_.RcpJacobian(s, index).col(dof);
  const Eigen::Vector3d v_tcp(0.0, 0.02, 0.0);
  // the TCP's motion carries the fingertip: ask for both together
  const Eigen::Vector3d v_index = v_rel + kin_.RcpJacobian(s, index) *
                                              kin_.SolveVelocities(s, {{tcp, v_tcp, 1.0, 0}}, nullptr, {});
  const Eigen::VectorXd qd = kin_.SolveVelocities(s, {{tcp, v_tcp, 1.0, 0}, {index, v_index, 1.0, 1}}, nullptr, {});
  EXPECT_LT((kin_.RcpJacobian(s, tcp) * qd - v_tcp).norm(), 0.05 * v_tcp.norm());
  EXPECT_LT((kin_.RcpJacobian(s, index) * qd - v_index).norm(), 0.1 * v_index.norm());
}

TEST_F(KinematicsTest, ThePalmTaskTiltsThePalmAndLeavesItsTwistFree) {
  const KinematicsState s = kin_.Forward(hand_->home_q());
  const Eigen::Vector3d n = kin_.PalmNormal(s);
  const Eigen::Vector3d tilt = 0.2 * n.unitOrthogonal();
  const Eigen::MatrixXd Jw = kin_.AngularJacobian(s, kin_.PalmLink());
  PalmOrientationTask palm;
  palm.w_W = tilt + 0.3 * n;  // the twist part is not asked for
  const Eigen::Vector3d w = Jw * kin_.SolveVelocities(s, {}, &palm, {});
  EXPECT_LT((w - w.dot(n) * n - tilt).norm(), 0.05 * tilt.norm());
  palm.w_W = 0.3 * n;
  EXPECT_LT((Jw * kin_.SolveVelocities(s, {}, &palm, {})).norm(), 1e-9);
}

TEST_F(KinematicsTest, ANegativeTaskPriorityIsRefused) {
  const KinematicsState s = kin_.Forward(hand_->home_q());
  EXPECT_THROW(kin_.SolveVelocities(s, {{hand_->tcp_rcp(), Eigen::Vector3d::Zero(), 1.0, -1}}, nullptr, {}),
               std::invalid_argument);
}

TEST_F(KinematicsTest, PoseIkReachesATcpTargetAndPalmDirection) {
  const KinematicsState home = kin_.Forward(hand_->home_q());
  const Eigen::Vector3d target = kin_.RcpPosition(home, hand_->tcp_rcp()) + Eigen::Vector3d(-0.03, 0.05, -0.05);
  const Eigen::Vector3d n(0.0, 0.0, -1.0);
  const Eigen::VectorXd q = kin_.SolvePose(hand_->home_q(), target, n);
  const KinematicsState s = kin_.Forward(q);
  EXPECT_LT((kin_.RcpPosition(s, hand_->tcp_rcp()) - target).norm(), 2e-3);
  EXPECT_GT(kin_.PalmNormal(s).dot(n), 0.98);
  EXPECT_TRUE((q.array() >= hand_->LowerLimits().array()).all());
  EXPECT_TRUE((q.array() <= hand_->UpperLimits().array()).all());
}

TEST_F(KinematicsTest, WrongSizedConfigurationIsRefused) {
  EXPECT_THROW(kin_.Forward(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  Eigen::VectorXd q = hand_->home_q();
  q[0] = std::nan("");
  EXPECT_THROW(kin_.Forward(q), std::invalid_argument);
}

}  // namespace
}  // namespace tactex::hal
