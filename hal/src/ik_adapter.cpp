#include <algorithm>
#include <cmath>

#include "tactex/hal/hardware_handle.hpp"

namespace tactex::hal {

JointCommand JointCommand::Uniform(Mode m, const Eigen::VectorXd& target) {
  JointCommand c;
  c.mode.assign(static_cast<size_t>(target.size()), m);
  c.target = target;
  c.max_effort = Eigen::VectorXd::Zero(target.size());
  return c;
}

DifferentialIkAdapter::DifferentialIkAdapter(const Kinematics& kin, JointInterface* joints, DifferentialIkParams p)
    : kin_(kin), joints_(joints), params_(p) {
  params_.Validate();
}

Status DifferentialIkAdapter::WriteCartesian(const CartesianCommand& cmd) {
  MotionCommand m;
  m.cartesian = cmd;
  return Write(m);
}

Status DifferentialIkAdapter::Write(const MotionCommand& cmd) {
  const HandDescription& hand = kin_.hand();
  const int n = hand.num_dofs();
  const CartesianCommand& c = cmd.cartesian;
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(n);
  if (!c.rcps.empty() || c.palm.enabled) {
    JointState js;
    if (Status s = joints_->ReadJoints(&js); !s.ok()) return s;
    if (js.position.size() != n || !js.position.allFinite())
      return Status::Fault("IK adapter: the backend's joint state is not " + std::to_string(n) + " finite positions");
    const KinematicsState ks = kin_.Forward(js.position);
    std::vector<RcpVelocityTask> tasks;
    tasks.reserve(c.rcps.size());
    // by default the TCP first, the fingertips in the joint motion that leaves
    // free, the palm last: the order of the native virtual actuators' strength
    for (const auto& r : c.rcps)
      tasks.push_back({r.rcp, r.v_W, r.weight, r.priority >= 0 ? r.priority : (r.rcp == hand.tcp_rcp() ? 0 : 1)});
    PalmOrientationTask palm;
    palm.priority = 2;  // orientation is the weakest task: after the fingertips
    if (c.palm.enabled) {
      // angular velocity turning the palm normal toward the target (IV.F);
      // the angle and the axis do not depend on the target's length
      const Eigen::Vector3d n_W = kin_.PalmNormal(ks);
      const Eigen::Vector3d axis = n_W.cross(c.palm.n_target_W);
      const double angle = std::atan2(axis.norm(), n_W.dot(c.palm.n_target_W));
      if (axis.norm() > 1e-9) palm.w_W = c.palm.gain * angle * axis.normalized();
    }
    qd = kin_.SolveVelocities(ks, tasks, c.palm.enabled ? &palm : nullptr, params_);
    if (!qd.allFinite()) return Status::Fault("IK adapter: the joint velocities solved are not finite");
  }
  JointCommand jc = JointCommand::Uniform(JointCommand::Mode::kVelocity, qd);
  if (!cmd.joints.mode.empty()) {
    for (int d = 0; d < n; ++d) {
      if (cmd.joints.mode[d] == JointCommand::Mode::kVelocity) {
        jc.target[d] += cmd.joints.target[d];
      } else if (cmd.joints.mode[d] == JointCommand::Mode::kPosition) {
        jc.mode[d] = JointCommand::Mode::kPosition;
        jc.target[d] = cmd.joints.target[d];
        jc.max_effort[d] = cmd.joints.max_effort[d];
      }
    }
  }
  const Eigen::VectorXd vmax = hand.VelocityLimits();
  for (int d = 0; d < n; ++d)
    if (jc.mode[d] == JointCommand::Mode::kVelocity) jc.target[d] = std::clamp(jc.target[d], -vmax[d], vmax[d]);
  return joints_->WriteJoints(jc);
}

}  // namespace tactex::hal
