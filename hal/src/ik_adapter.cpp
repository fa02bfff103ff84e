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
  JointState js;
  if (Status s = joints_->ReadJoints(&js); !s.ok()) return s;
  if (js.position.size() != kin_.hand().num_dofs() || !js.position.allFinite())
    return Status::Fault("IK adapter: the backend's joint state is not " + std::to_string(kin_.hand().num_dofs()) +
                         " finite positions");
  const KinematicsState ks = kin_.Forward(js.position);
  std::vector<RcpVelocityTask> tasks;
  tasks.reserve(cmd.rcps.size());
  // the TCP first, the fingertips in the joint motion that leaves free, the
  // palm last: the order of the native virtual actuators' strength
  for (const auto& r : cmd.rcps) tasks.push_back({r.rcp, r.v_W, 1.0, r.rcp == kin_.hand().tcp_rcp() ? 0 : 1});
  PalmOrientationTask palm;
  if (cmd.palm.enabled) {
    // angular velocity turning the palm normal toward the target (IV.F)
    const Eigen::Vector3d n = kin_.PalmNormal(ks);
    const Eigen::Vector3d t = cmd.palm.n_target_W.normalized();
    const Eigen::Vector3d axis = n.cross(t);
    const double angle = std::atan2(axis.norm(), n.dot(t));
    palm.w_W = axis.norm() > 1e-9 ? Eigen::Vector3d(axis.normalized() * angle * cmd.palm.gain) : Eigen::Vector3d::Zero();
    palm.priority = 2;  // orientation is the weakest task: after the fingertips
  }
  const Eigen::VectorXd qd = kin_.SolveVelocities(ks, tasks, cmd.palm.enabled ? &palm : nullptr, params_);
  if (!qd.allFinite()) return Status::Fault("IK adapter: the joint velocities solved are not finite");
  JointCommand jc = JointCommand::Uniform(JointCommand::Mode::kVelocity, qd);
  return joints_->WriteJoints(jc);
}

}  // namespace tactex::hal
