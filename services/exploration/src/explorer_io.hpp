#pragma once
// Private: the Explorer's translation between HAL readings/commands and the
// backend-free ControlCore (which RCP is which finger, joint coupling map,
// measured speeds, command assembly).

#include <vector>

#include "tactex/exploration/explorer.hpp"

namespace tactex::exploration {

struct Speeds {
  double tcp = 0.0;       ///< measured TCP speed [m/s]
  double rcp_mean = 0.0;  ///< mean measured finger RCP speed [m/s]
};

struct Explorer::Io {
  Io(const hal::HandDescription& hand, const ExplorationParams& params);

  void BuildInput(const hal::Kinematics& kin, const Eigen::VectorXd& q,
                  const std::vector<hal::PadReading>& pads, int step, ControlInput* in,
                  std::vector<Eigen::Vector3d>* rcp_p);
  /// Speeds from the RCP positions of this call and of speed_window_steps
  /// calls ago (net displacement over the elapsed time).
  Speeds MeasureSpeeds(const std::vector<Eigen::Vector3d>& rcp_p, double dt);

  /// The RCP tasks (fingers, then the TCP) and the palm target of `out`,
  /// with the weights and priority levels the IK adapter uses on a joint-only
  /// backend: the TCP first, the fingertips in the motion it leaves free.
  hal::CartesianCommand Cartesian(const ControlOutput& out) const;
  hal::JointCommand CouplingCommand(const Eigen::VectorXd& q) const;
  hal::JointCommand StopCommand() const;
  /// Velocity motors on every joint toward q_target (gain [1/s]): the finger
  /// joints at most coupling.omega_max with effort coupling.F0, the others at
  /// most their URDF velocity limit with their URDF effort. With
  /// fingers = false the finger joints follow CouplingCommand instead.
  hal::JointCommand ReturnCommand(const Eigen::VectorXd& q, const Eigen::VectorXd& q_target, double gain,
                                  bool fingers) const;
  const hal::HandDescription& hand;
  const ExplorationParams& params;
  std::vector<int> finger_rcps;  ///< RCP index per input finger (thumb..little order)
  Eigen::VectorXd coupling_k;    ///< k_j per finger dof (hand.finger_dofs() order)
  SpeedMeter speed_meter;  ///< over deadlock.speed_window_steps periods
  hal::KinematicsState ks;             ///< of the last reading
};

}  // namespace tactex::exploration
