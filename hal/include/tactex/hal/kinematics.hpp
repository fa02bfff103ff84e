#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tactex/hal/hand_description.hpp"

namespace tactex::hal {

/// Poses of every link for one configuration (the "data" beside the
/// immutable HandDescription "model").
struct KinematicsState {
  Eigen::VectorXd q;                    ///< generalized coordinates
  std::vector<Eigen::Isometry3d> X_WL;  ///< pose of each link in world
  std::vector<double> joint_q;          ///< position of every joint (incl. mimic), 0 for fixed
};

/// One Cartesian velocity task for the differential IK.
struct RcpVelocityTask {
  int rcp = -1;                                    ///< index into HandDescription::rcps()
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();   ///< desired RCP velocity in world [m/s]
  double weight = 1.0;                             ///< within its priority level
  /// 0 is served first; a task of a higher level acts only in the joint
  /// motion the lower levels leave free (their null space), as an arm that
  /// carries the hand and fingers that move on it.
  int priority = 0;
};

/// Angular-velocity task for the palm (paper IV.F): its pitch and roll, the
/// components perpendicular to the palm normal; the twist about the normal is
/// left to the other tasks.
struct PalmOrientationTask {
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();  ///< desired palm angular velocity [rad/s]
  double weight = 1.0;                            ///< within its priority level
  int priority = 0;                               ///< as RcpVelocityTask::priority
};

struct DifferentialIkParams {
  double damping = 0.02;        ///< DLS damping lambda [m]
  double dt = 0.04;             ///< horizon used to keep q inside its limits [s]
  double limit_margin = 0.01;   ///< stay this far inside position limits [rad]
  void Validate() const;        ///< throws std::invalid_argument naming the field
};

/// Forward kinematics, Jacobians and damped-least-squares differential IK
/// over a HandDescription. Stateless: every method is const.
class Kinematics {
 public:
  explicit Kinematics(std::shared_ptr<const HandDescription> hand);

  const HandDescription& hand() const { return *hand_; }
  /// Throws std::invalid_argument if q has the wrong size or is not finite.
  KinematicsState Forward(const Eigen::VectorXd& q) const;
  Eigen::Vector3d RcpPosition(const KinematicsState& s, int rcp) const;
  /// World position of a point given in a link frame.
  Eigen::Vector3d PointPosition(const KinematicsState& s, int link, const Eigen::Vector3d& p_L) const;
  /// 3 x num_dofs positional Jacobian of a point fixed to a link.
  Eigen::MatrixXd PointJacobian(const KinematicsState& s, int link, const Eigen::Vector3d& p_L) const;
  Eigen::MatrixXd RcpJacobian(const KinematicsState& s, int rcp) const;
  /// 3 x num_dofs angular Jacobian of a link.
  Eigen::MatrixXd AngularJacobian(const KinematicsState& s, int link) const;
  /// World axis of a joint (unit).
  Eigen::Vector3d JointAxis(const KinematicsState& s, int joint) const;
  /// The link the palm task turns: that of the first palm pad, else the TCP's.
  int PalmLink() const;
  /// Mean outward normal of the palm pads in world (paper IV.F), unit.
  Eigen::Vector3d PalmNormal(const KinematicsState& s) const;
  /// Pose of a pad frame in world.
  Eigen::Isometry3d PadPose(const KinematicsState& s, int pad) const;

  /// Joint velocities that best realise the tasks (weighted DLS per priority
  /// level, each level in the null space of the ones before), scaled so that
  /// no velocity limit is exceeded and q + qd*dt stays within limits.
  /// Throws std::invalid_argument for a negative priority.
  Eigen::VectorXd SolveVelocities(const KinematicsState& s,
                                  const std::vector<RcpVelocityTask>& tasks,
                                  const PalmOrientationTask* palm,
                                  const DifferentialIkParams& params) const;

  /// Iterative position IK for the TCP position and palm normal direction,
  /// starting from q0; returns the configuration reached (within limits).
  Eigen::VectorXd SolvePose(const Eigen::VectorXd& q0, const Eigen::Vector3d& p_tcp_W,
                            const Eigen::Vector3d& palm_normal_W, int iterations = 300) const;

 private:
  std::shared_ptr<const HandDescription> hand_;
};

}  // namespace tactex::hal
