#include "tactex/hal/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tactex::hal {

void DifferentialIkParams::Validate() const {
  auto check = [](const char* f, double v, double lo, double hi) {
    if (!std::isfinite(v) || v < lo || v > hi) {
      throw std::invalid_argument(std::string("DifferentialIkParams.") + f + " = " + std::to_string(v) +
                                  " outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
  };
  check("damping", damping, 1e-6, 10.0);
  check("dt", dt, 1e-4, 10.0);
  check("limit_margin", limit_margin, 0.0, 0.5);
}

Kinematics::Kinematics(std::shared_ptr<const HandDescription> hand) : hand_(std::move(hand)) {
  if (!hand_) throw std::invalid_argument("Kinematics: hand description is null");
}

KinematicsState Kinematics::Forward(const Eigen::VectorXd& q) const {
  const auto& h = *hand_;
  if (q.size() != h.num_dofs()) {
    throw std::invalid_argument("Kinematics::Forward: q has " + std::to_string(q.size()) +
                                " entries, the model has " + std::to_string(h.num_dofs()) + " dofs");
  }
  if (!q.allFinite()) throw std::invalid_argument("Kinematics::Forward: q is not finite");
  KinematicsState s;
  s.q = q;
  s.X_WL.assign(h.links().size(), Eigen::Isometry3d::Identity());
  s.joint_q.assign(h.joints().size(), 0.0);
  for (size_t ji = 0; ji < h.joints().size(); ++ji) {
    const JointInfo& j = h.joints()[ji];
    double qj = 0.0;
    if (j.dof_index >= 0) {
      qj = q[j.dof_index];
    } else if (j.mimic) {
      qj = j.mimic->multiplier * s.joint_q[j.mimic->joint] + j.mimic->offset;
    }
    s.joint_q[ji] = qj;
    Eigen::Isometry3d X_JC = Eigen::Isometry3d::Identity();
    if (j.type == JointInfo::Type::kPrismatic) {
      X_JC.translation() = j.axis_J * qj;
    } else if (j.type != JointInfo::Type::kFixed) {
      X_JC.linear() = Eigen::AngleAxisd(qj, j.axis_J).toRotationMatrix();
    }
    s.X_WL[j.child_link] = s.X_WL[j.parent_link] * j.X_PJ * X_JC;
  }
  return s;
}

Eigen::Vector3d Kinematics::PointPosition(const KinematicsState& s, int link, const Eigen::Vector3d& p_L) const {
  return s.X_WL.at(link) * p_L;
}

Eigen::Vector3d Kinematics::RcpPosition(const KinematicsState& s, int rcp) const {
  const RcpInfo& r = hand_->rcps().at(rcp);
  return PointPosition(s, r.link, r.p_L);
}

Eigen::Vector3d Kinematics::JointAxis(const KinematicsState& s, int joint) const {
  const JointInfo& j = hand_->joints().at(joint);
  return (s.X_WL[j.parent_link].linear() * j.X_PJ.linear() * j.axis_J).normalized();
}

namespace {

// adds col to the dof driving joint j (directly or through a mimic)
void AddColumn(const JointInfo& j, const std::vector<JointInfo>& joints, const Eigen::Vector3d& col,
               Eigen::MatrixXd* J) {
  if (j.dof_index >= 0) {
    J->col(j.dof_index) += col;
  } else if (j.mimic) {
    const JointInfo& leader = joints[j.mimic->joint];
    if (leader.dof_index >= 0) J->col(leader.dof_index) += j.mimic->multiplier * col;
  }
}

}  // namespace

Eigen::MatrixXd Kinematics::PointJacobian(const KinematicsState& s, int link, const Eigen::Vector3d& p_L) const {
  const auto& joints = hand_->joints();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, hand_->num_dofs());
  const Eigen::Vector3d p_W = s.X_WL.at(link) * p_L;
  for (int ji = hand_->links()[link].parent_joint; ji >= 0; ji = hand_->links()[joints[ji].parent_link].parent_joint) {
    const JointInfo& j = joints[ji];
    if (j.type == JointInfo::Type::kFixed) continue;
    const Eigen::Isometry3d X_WJ = s.X_WL[j.parent_link] * j.X_PJ;
    const Eigen::Vector3d a_W = X_WJ.linear() * j.axis_J;
    const Eigen::Vector3d col = j.type == JointInfo::Type::kPrismatic ? a_W : a_W.cross(p_W - X_WJ.translation());
    AddColumn(j, joints, col, &J);
  }
  return J;
}

Eigen::MatrixXd Kinematics::RcpJacobian(const KinematicsState& s, int rcp) const {
  const RcpInfo& r = hand_->rcps().at(rcp);
  return PointJacobian(s, r.link, r.p_L);
}

Eigen::MatrixXd Kinematics::AngularJacobian(const KinematicsState& s, int link) const {
  const auto& joints = hand_->joints();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, hand_->num_dofs());
  for (int ji = hand_->links()[link].parent_joint; ji >= 0; ji = hand_->links()[joints[ji].parent_link].parent_joint) {
    const JointInfo& j = joints[ji];
    if (j.type == JointInfo::Type::kFixed || j.type == JointInfo::Type::kPrismatic) continue;
    AddColumn(j, joints, s.X_WL[j.parent_link].linear() * j.X_PJ.linear() * j.axis_J, &J);
  }
  return J;
}

Eigen::Isometry3d Kinematics::PadPose(const KinematicsState& s, int pad) const {
  const PadInfo& p = hand_->pads().at(pad);
  return s.X_WL.at(p.link) * p.shape.X_LS;
}

Eigen::Vector3d Kinematics::PalmNormal(const KinematicsState& s) const {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < hand_->pads().size(); ++i) {
    if (hand_->pads()[i].is_palm) n += PadPose(s, static_cast<int>(i)).linear() * hand_->pads()[i].normal_S;
  }
  if (n.norm() < 1e-9) {
    // no palm pads: the TCP link's z axis
    n = s.X_WL[hand_->rcps()[hand_->tcp_rcp()].link].linear().col(2);
  }
  return n.normalized();
}

}  // namespace tactex::hal
