#pragma once

#include <vector>

#include <Eigen/Core>
#include <ode/ode.h>

#include "tactex/hal/hand_description.hpp"
#include "tactex/hal/interfaces.hpp"
#include "tactex/hal/status.hpp"

namespace tactex::sim {

class SimWorld;

/// The virtual actuators of the simulation (virtual model control, paper III):
///  * joint motors: ODE hinge motors. No command: target velocity 0 with
///    fMax = URDF friction + damping * |qd| (Coulomb friction plus viscous
///    damping realised as a velocity-proportional bound of the braking torque,
///    which stays stable for gram-scale finger links where an explicit
///    -d*qd torque would not). kVelocity: the target velocity within the
///    URDF velocity limit, fMax = max_effort (or the URDF effort limit).
///    kPosition: a P controller (params.position_gain) on the same motor.
///    Mimic joints follow their leader through the same motor.
///  * RCP actuators: one dJointLMotor per RCP between its body and the world
///    (3 world axes). The LMotor drives the body's centre of mass, so the
///    commanded COM velocity is v_com = v_rcp - w x (p_rcp - p_com), which
///    makes the RCP itself move at v_rcp. The force bound applies per axis.
///  * palm orientation (paper IV.F): a dAMotorUser with two world axes
///    perpendicular to the palm normal n, driving w = gain * angle(n, n_t)
///    about n x n_t (pitch/roll only; yaw stays free), force-limited.
/// Commands stay in force until replaced; an empty Cartesian command
/// releases (disables) all Cartesian actuators.
class Actuators {
 public:
  /// Refuses wrong sizes and non-finite values; clamps targets into limits.
  hal::Status SetJointCommand(const hal::HandDescription& hand, const hal::JointCommand& cmd);
  hal::Status SetCartesianCommand(const hal::HandDescription& hand, const hal::CartesianCommand& cmd);

  /// Creates the ODE motors of `world` (called once by the world).
  void Build(SimWorld& world);
  /// Writes the motor targets for the next physics substep.
  void Apply(SimWorld& world);

 private:
  struct JointDrive {
    hal::JointCommand::Mode mode = hal::JointCommand::Mode::kNone;
    double target = 0.0;
    double max_effort = 0.0;
  };
  struct RcpDrive {
    bool active = false;
    Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
    double max_force = 0.0;
    dJointID motor = nullptr;
  };
  void ApplyJoints(SimWorld& w);
  void ApplyRcps(SimWorld& w);
  void ApplyPalm(SimWorld& w);
  double JointMotorVelocity(const SimWorld& w, int joint_rec, double* fmax) const;

  std::vector<JointDrive> drives_;  // per q coordinate
  std::vector<RcpDrive> rcps_;      // per RCP
  hal::PalmOrientationCommand palm_;
  dJointID palm_motor_ = nullptr;
  int palm_body_ = -1;
  double rcp_default_force_ = 5.0, tcp_default_force_ = 30.0, palm_default_torque_ = 3.0;
};

}  // namespace tactex::sim
