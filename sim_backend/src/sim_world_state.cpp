// Reading the state of the world (joints, link poses, RCPs).
#include <algorithm>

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

double SimWorld::MaxJointSeparation() const {
  double worst = 0.0;
  for (const JointRec& r : joints_) {
    if (!r.hinge) continue;
    dVector3 a1, a2;
    dJointGetHingeAnchor(r.id, a1);
    dJointGetHingeAnchor2(r.id, a2);
    worst = std::max(worst, (ToEigen(a1) - ToEigen(a2)).norm());
  }
  return worst;
}

void SimWorld::ProjectJoints() {
  // joint coordinates of the solver's (slightly violated) state ...
  const size_t n = joints_.size();
  std::vector<double>& q = proj_q_;
  std::vector<double>& qd = proj_qd_;
  q.resize(n);
  qd.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const JointRec& r = joints_[k];
    q[k] = r.hinge ? dJointGetHingeAngle(r.id) : dJointGetSliderPosition(r.id);
    qd[k] = r.hinge ? dJointGetHingeAngleRate(r.id) : dJointGetSliderPositionRate(r.id);
  }
  // ... rebuild the tree from the root outward (joints_ is in topological order):
  // each child exactly where its joint puts it, with the chain's velocity
  for (size_t k = 0; k < n; ++k) {
    const JointRec& r = joints_[k];
    Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
    Eigen::Vector3d v_P = Eigen::Vector3d::Zero(), w_P = Eigen::Vector3d::Zero();
    if (r.parent_body >= 0) {
      dBodyID p = bodies_[r.parent_body];
      X_WP = BodyPose(p);
      v_P = ToEigen(dBodyGetLinearVel(p));
      w_P = ToEigen(dBodyGetAngularVel(p));
    }
    Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // the joint's motion in the parent frame
    if (r.hinge) {
      X_PJ.linear() = Eigen::AngleAxisd(q[k], r.axis_P).toRotationMatrix();
      X_PJ.translation() = r.anchor_P - X_PJ.linear() * r.anchor_P;
    } else {
      X_PJ.translation() = q[k] * r.axis_P;
    }
    const Eigen::Isometry3d X_WC = X_WP * X_PJ * r.X_PC0;
    const Eigen::Vector3d a_W = X_WP.linear() * r.axis_P, c_W = X_WC.translation();
    Eigen::Vector3d w_C = w_P, v_C = v_P + w_P.cross(c_W - X_WP.translation());
    if (r.hinge) {
      w_C += qd[k] * a_W;
      v_C += (qd[k] * a_W).cross(c_W - X_WP * r.anchor_P);
    } else {
      v_C += qd[k] * a_W;
    }
    dBodyID c = bodies_[r.child_body];
    SetBodyPose(c, X_WC);
    dBodySetLinearVel(c, v_C.x(), v_C.y(), v_C.z());
    dBodySetAngularVel(c, w_C.x(), w_C.y(), w_C.z());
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
