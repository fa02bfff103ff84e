// Reading the state of the world (joints, link poses, RCPs).
#include "ode_util.hpp"
#include "sim_world.hpp"

namespace tactex::sim {

void SimWorld::ReadJoints(Eigen::VectorXd* q, Eigen::VectorXd* qd, Eigen::VectorXd* effort) const {
  const int n = hand_->num_dofs();
  q->resize(n);
  qd->resize(n);
  effort->resize(n);
  for (int i = 0; i < n; ++i) {
    const JointRec& r = joints_[dof_joint_rec_[i]];
    const dJointFeedback& f = r.feedback;
    if (r.hinge) {
      (*q)[i] = r.q_offset + dJointGetHingeAngle(r.id);
      (*qd)[i] = dJointGetHingeAngleRate(r.id);
      dVector3 a, anchor;
      dJointGetHingeAxis(r.id, a);
      dJointGetHingeAnchor(r.id, anchor);
      // torque on the child about the anchor, along the axis (motor + limit)
      const Eigen::Vector3d lever = ToEigen(anchor) - ToEigen(dBodyGetPosition(dJointGetBody(r.id, 0)));
      (*effort)[i] = ToEigen(a).dot(ToEigen(f.t1) - lever.cross(ToEigen(f.f1)));
    } else {
      (*q)[i] = r.q_offset + dJointGetSliderPosition(r.id);
      (*qd)[i] = dJointGetSliderPositionRate(r.id);
      dVector3 a;
      dJointGetSliderAxis(r.id, a);
      (*effort)[i] = ToEigen(a).dot(ToEigen(f.f1));
    }
  }
}

Eigen::Isometry3d SimWorld::LinkPose(int link) const {
  const LinkRec& r = links_[link];
  return r.body < 0 ? r.X_BL : BodyPose(bodies_[r.body]) * r.X_BL;
}

Eigen::Vector3d SimWorld::RcpPosition(int rcp) const {
  const hal::RcpInfo& r = hand_->rcps()[rcp];
  return LinkPose(r.link) * r.p_L;
}

Eigen::Vector3d SimWorld::PalmNormal() const {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (const hal::PadInfo& p : hand_->pads())
    if (p.is_palm) n += (LinkPose(p.link) * p.shape.X_LS).linear() * p.normal_S;
  return n.norm() > 1e-12 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
}

Eigen::Isometry3d SimWorld::ObjectPose() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (!object_geom_) return X;
  X.linear() = RotationToEigen(dGeomGetRotation(object_geom_));
  X.translation() = ToEigen(dGeomGetPosition(object_geom_));
  return X;
}

void SimWorld::SetLinkVelocityForTest(int link, const Eigen::Vector3d& v_W) {
  int b = links_[link].body;
  if (b >= 0) dBodySetLinearVel(bodies_[b], v_W.x(), v_W.y(), v_W.z());
}

}  // namespace tactex::sim
