#include "actuators.hpp"

#include <algorithm>
#include <cmath>

#include "ode_util.hpp"
#include "sim_world.hpp"

namespace tactex::sim {
namespace {

using Mode = hal::JointCommand::Mode;

double Clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

double JointQ(const JointRec& r) {
  return r.q_offset + (r.hinge ? dJointGetHingeAngle(r.id) : dJointGetSliderPosition(r.id));
}
double JointQd(const JointRec& r) {
  return r.hinge ? dJointGetHingeAngleRate(r.id) : dJointGetSliderPositionRate(r.id);
}
void SetMotor(const JointRec& r, double vel, double fmax) {
  if (r.hinge) {
    dJointSetHingeParam(r.id, dParamVel, vel);
    dJointSetHingeParam(r.id, dParamFMax, fmax);
  } else {
    dJointSetSliderParam(r.id, dParamVel, vel);
    dJointSetSliderParam(r.id, dParamFMax, fmax);
  }
}

}  // namespace

hal::Status Actuators::SetJointCommand(const hal::HandDescription& hand, const hal::JointCommand& cmd) {
  const int n = hand.num_dofs();
  if (static_cast<int>(cmd.mode.size()) != n || cmd.target.size() != n)
    return hal::Status::InvalidArgument("JointCommand: mode and target need " + std::to_string(n) + " entries");
  if (cmd.max_effort.size() != 0 && cmd.max_effort.size() != n)
    return hal::Status::InvalidArgument("JointCommand.max_effort needs 0 or " + std::to_string(n) + " entries");
  if (!cmd.target.allFinite() || (cmd.max_effort.size() && !cmd.max_effort.allFinite()))
    return hal::Status::InvalidArgument("JointCommand: target and max_effort must be finite");
  std::vector<JointDrive> next(n);
  for (int i = 0; i < n; ++i) {
    const hal::JointInfo& j = hand.joints()[hand.dof_joints()[i]];
    JointDrive& d = next[i];
    d.mode = cmd.mode[i];
    d.target = cmd.target[i];
    if (d.mode == Mode::kPosition) d.target = Clamp(d.target, j.lower, j.upper);
    if (d.mode == Mode::kVelocity) d.target = Clamp(d.target, -j.max_velocity, j.max_velocity);
    double lim = j.max_effort > 0 ? j.max_effort : 1e3;
    double req = cmd.max_effort.size() ? cmd.max_effort[i] : 0.0;
    d.max_effort = req > 0 ? std::min(req, lim) : lim;
  }
  drives_ = std::move(next);
  return hal::Status::Ok();
}

hal::Status Actuators::SetCartesianCommand(const hal::HandDescription& hand, const hal::CartesianCommand& cmd) {
  const int nr = static_cast<int>(hand.rcps().size());
  for (const auto& c : cmd.rcps) {
    if (c.rcp < 0 || c.rcp >= nr)
      return hal::Status::InvalidArgument("RcpVelocityCommand.rcp " + std::to_string(c.rcp) + " outside [0, " +
                                          std::to_string(nr - 1) + "]");
    if (!c.v_W.allFinite() || !std::isfinite(c.max_force))
      return hal::Status::InvalidArgument("RcpVelocityCommand: v_W and max_force must be finite");
  }
  const auto& p = cmd.palm;
  if (p.enabled && (!p.n_target_W.allFinite() || p.n_target_W.norm() < 1e-9 || !std::isfinite(p.gain) ||
                    p.gain < 0 || !std::isfinite(p.max_torque)))
    return hal::Status::InvalidArgument("PalmOrientationCommand: n_target_W must be finite and non-zero, gain >= 0");
  for (auto& r : rcps_) r.active = false;
  for (const auto& c : cmd.rcps) {
    RcpDrive& r = rcps_[c.rcp];
    r.active = true;
    r.v_W = c.v_W;
    double def = c.rcp == hand.tcp_rcp() ? tcp_default_force_ : rcp_default_force_;
    r.max_force = c.max_force > 0 ? c.max_force : def;
  }
  palm_ = p;
  if (palm_.enabled) {
    palm_.n_target_W.normalize();
    if (palm_.max_torque <= 0) palm_.max_torque = palm_default_torque_;
  }
  return hal::Status::Ok();
}

void Actuators::Build(SimWorld& w) {
  const auto& hand = *w.hand_;
  drives_.assign(hand.num_dofs(), JointDrive{});
  rcp_default_force_ = w.params_.rcp_max_force;
  tcp_default_force_ = w.params_.tcp_max_force;
  palm_default_torque_ = w.params_.palm_max_torque;
  rcps_.assign(hand.rcps().size(), RcpDrive{});
  for (size_t i = 0; i < hand.rcps().size(); ++i) {
    int body = w.links_[hand.rcps()[i].link].body;
    if (body < 0) continue;  // an RCP on the fixed base cannot move
    dJointID m = dJointCreateLMotor(w.world_, nullptr);
    dJointAttach(m, w.bodies_[body], nullptr);
    dJointSetLMotorNumAxes(m, 3);
    dJointSetLMotorAxis(m, 0, 0, 1, 0, 0);
    dJointSetLMotorAxis(m, 1, 0, 0, 1, 0);
    dJointSetLMotorAxis(m, 2, 0, 0, 0, 1);
    dJointDisable(m);
    rcps_[i].motor = m;
  }
  int tcp = hand.tcp_rcp();
  palm_body_ = tcp >= 0 ? w.links_[hand.rcps()[tcp].link].body : -1;
  if (palm_body_ >= 0) {
    palm_motor_ = dJointCreateAMotor(w.world_, nullptr);
    dJointAttach(palm_motor_, w.bodies_[palm_body_], nullptr);
    dJointSetAMotorMode(palm_motor_, dAMotorUser);
    dJointSetAMotorNumAxes(palm_motor_, 2);
    dJointDisable(palm_motor_);
  }
}

double Actuators::JointMotorVelocity(const SimWorld& w, int jr, double* fmax) const {
  const JointRec& r = w.joints_[jr];
  const hal::JointInfo& j = w.hand_->joints()[r.joint];
  const double q = JointQ(r), qd = JointQd(r), kp = w.params_.position_gain;
  const double vmax = j.max_velocity > 0 ? j.max_velocity : 1e3;
  const double effort = j.max_effort > 0 ? j.max_effort : 1e3;
  if (j.mimic) {
    const JointRec& lr = w.joints_[w.joint_rec_of_[j.mimic->joint]];
    double q_ref = j.mimic->multiplier * JointQ(lr) + j.mimic->offset;
    *fmax = effort;
    return j.mimic->multiplier * JointQd(lr) + kp * (q_ref - q);
  }
  const JointDrive& d = drives_[j.dof_index];
  double vel = 0.0;
  switch (d.mode) {
    case Mode::kVelocity: vel = d.target; break;
    case Mode::kPosition: vel = Clamp(kp * (d.target - q), -vmax, vmax); break;
    case Mode::kNone: break;
  }
  if (d.mode != Mode::kNone) {
    // the drive itself never pushes past a limit within the next substep:
    // ODE's stop rows alone lose against a strong motor at few iterations
    *fmax = d.max_effort;
    if (j.type != hal::JointInfo::Type::kContinuous)
      vel = Clamp(vel, std::min(0.0, (j.lower - q) / w.dt_), std::max(0.0, (j.upper - q) / w.dt_));
    return vel;
  }
  // joint friction (Coulomb) + damping as a bound on the braking torque
  *fmax = j.friction + j.damping * std::abs(qd);
  return 0.0;
}

void Actuators::ApplyJoints(SimWorld& w) {
  for (size_t k = 0; k < w.joints_.size(); ++k) {
    double fmax = 0.0;
    double vel = JointMotorVelocity(w, static_cast<int>(k), &fmax);
    SetMotor(w.joints_[k], vel, fmax);
  }
}

void Actuators::ApplyRcps(SimWorld& w) {
  const auto& hand = *w.hand_;
  for (size_t i = 0; i < rcps_.size(); ++i) {
    RcpDrive& r = rcps_[i];
    if (!r.motor) continue;
    if (!r.active) {
      if (dJointIsEnabled(r.motor)) dJointDisable(r.motor);
      continue;
    }
    dBodyID b = w.bodies_[w.links_[hand.rcps()[i].link].body];
    // the LMotor moves the COM: compensate the lever arm to the RCP
    Eigen::Vector3d lever = w.RcpPosition(static_cast<int>(i)) - ToEigen(dBodyGetPosition(b));
    Eigen::Vector3d v_com = r.v_W - ToEigen(dBodyGetAngularVel(b)).cross(lever);
    dJointEnable(r.motor);
    dJointSetLMotorParam(r.motor, dParamVel, v_com.x());
    dJointSetLMotorParam(r.motor, dParamVel2, v_com.y());
    dJointSetLMotorParam(r.motor, dParamVel3, v_com.z());
    dJointSetLMotorParam(r.motor, dParamFMax, r.max_force);
    dJointSetLMotorParam(r.motor, dParamFMax2, r.max_force);
    dJointSetLMotorParam(r.motor, dParamFMax3, r.max_force);
  }
}

void Actuators::ApplyPalm(SimWorld& w) {
  if (!palm_motor_) return;
  if (!palm_.enabled) {
    if (dJointIsEnabled(palm_motor_)) dJointDisable(palm_motor_);
    return;
  }
  const Eigen::Vector3d n = w.PalmNormal();
  const Eigen::Vector3d axis = n.cross(palm_.n_target_W);
  const double angle = std::atan2(axis.norm(), n.dot(palm_.n_target_W));
  Eigen::Vector3d omega = axis.norm() > 1e-12 ? Eigen::Vector3d(palm_.gain * angle * axis.normalized())
                                              : Eigen::Vector3d::Zero();
  // two world axes spanning the plane perpendicular to n: pitch and roll
  Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  dJointEnable(palm_motor_);
  dJointSetAMotorAxis(palm_motor_, 0, 0, e1.x(), e1.y(), e1.z());
  dJointSetAMotorAxis(palm_motor_, 1, 0, e2.x(), e2.y(), e2.z());
  dJointSetAMotorParam(palm_motor_, dParamVel, omega.dot(e1));
  dJointSetAMotorParam(palm_motor_, dParamVel2, omega.dot(e2));
  dJointSetAMotorParam(palm_motor_, dParamFMax, palm_.max_torque);
  dJointSetAMotorParam(palm_motor_, dParamFMax2, palm_.max_torque);
}

void Actuators::Apply(SimWorld& w) {
  ApplyJoints(w);
  ApplyRcps(w);
  ApplyPalm(w);
}

}  // namespace tactex::sim
