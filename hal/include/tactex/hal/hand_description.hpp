#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "tactex/hal/geometry.hpp"

namespace tactex::hal {

/// Which finger an RCP or pad belongs to (kNone: TCP / palm).
enum class Finger { kThumb = 0, kIndex, kMiddle, kRing, kLittle, kNone };
const char* FingerName(Finger f);

struct Inertial {
  double mass = 0.0;                                     ///< [kg]
  Eigen::Vector3d com_L = Eigen::Vector3d::Zero();       ///< centre of mass in link frame [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();     ///< about the com, link axes [kg m^2]
};

struct LinkInfo {
  std::string name;
  int parent_joint = -1;  ///< index into joints(); -1 for the root
  Inertial inertial;
  std::vector<Shape> collisions;
};

struct MimicInfo {
  int joint = -1;           ///< index of the leader joint
  double multiplier = 1.0;
  double offset = 0.0;
};

struct JointInfo {
  enum class Type { kRevolute, kContinuous, kPrismatic, kFixed };
  std::string name;
  Type type = Type::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< joint frame in parent link frame
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();        ///< unit axis in joint frame
  double lower = 0.0, upper = 0.0;  ///< position limits [rad or m] (continuous: +-inf)
  double max_velocity = 0.0;        ///< [rad/s or m/s]
  double max_effort = 0.0;          ///< [N m or N]
  double damping = 0.0;             ///< [N m s/rad]
  double friction = 0.0;            ///< Coulomb friction [N m]
  std::optional<MimicInfo> mimic;
  int dof_index = -1;  ///< index in the generalized coordinate vector q, -1 if fixed or mimic
};

/// Robot control point: a point on a link that the exploration drives.
struct RcpInfo {
  std::string name;
  int link = -1;
  Eigen::Vector3d p_L = Eigen::Vector3d::Zero();  ///< position in link frame [m]
  Finger finger = Finger::kNone;
  /// Joint whose axis is the normal of the plane this finger moves in
  /// (paper IV.C, Fig. 2); -1 for the TCP.
  int plane_joint = -1;
  int pad = -1;  ///< the pad assigned to this RCP, -1 if none
};

/// A tactile sensor area.
struct PadInfo {
  std::string name;
  int link = -1;
  Shape shape;  ///< pad geometry; shape.X_LS is the pad frame in the link frame
  int rcp = -1;  ///< RCP fed by this pad, -1 for palm pads
  bool is_palm = false;
  /// Outward normal of the pad surface in the pad frame (palm faces).
  Eigen::Vector3d normal_S = Eigen::Vector3d::UnitZ();
};

/// Immutable description of the arm + hand: kinematic tree, limits, RCPs and
/// tactile pads, built once from one URDF (pads and RCPs read from the
/// <tactex> extension element). Throws std::invalid_argument naming the
/// offending element for malformed or inconsistent models.
class HandDescription {
 public:
  static std::shared_ptr<const HandDescription> FromUrdfFile(const std::string& path);
  static std::shared_ptr<const HandDescription> FromUrdfString(const std::string& xml);

  const std::string& name() const { return name_; }
  const std::vector<LinkInfo>& links() const { return links_; }
  /// Joints in topological order (a parent joint precedes its children).
  const std::vector<JointInfo>& joints() const { return joints_; }
  const std::vector<RcpInfo>& rcps() const { return rcps_; }
  const std::vector<PadInfo>& pads() const { return pads_; }
  /// Number of independent joint coordinates (non-fixed, non-mimic joints).
  int num_dofs() const { return static_cast<int>(dof_joints_.size()); }
  /// joints()[dof_joints()[i]] is the joint of coordinate i.
  const std::vector<int>& dof_joints() const { return dof_joints_; }
  int root_link() const { return root_link_; }
  /// Index of the TCP RCP.
  int tcp_rcp() const { return tcp_rcp_; }
  /// The joint coordinates of the arm (not the hand), in q order.
  const std::vector<int>& arm_dofs() const { return arm_dofs_; }
  /// The finger joint coordinates (paper's Θ2..Θ9), in q order.
  const std::vector<int>& finger_dofs() const { return finger_dofs_; }
  /// The palm bending coordinate (paper's Θ1), -1 if absent.
  int palm_dof() const { return palm_dof_; }
  /// The initial joint configuration declared in the model (zeros if none).
  const Eigen::VectorXd& home_q() const { return home_q_; }

  int FindLink(const std::string& name) const;   ///< -1 if absent
  int FindJoint(const std::string& name) const;  ///< -1 if absent
  int FindRcp(const std::string& name) const;    ///< -1 if absent
  int FindPad(const std::string& name) const;    ///< -1 if absent

  /// Lower/upper position limits and velocity/effort limits per coordinate.
  Eigen::VectorXd LowerLimits() const;
  Eigen::VectorXd UpperLimits() const;
  Eigen::VectorXd VelocityLimits() const;
  Eigen::VectorXd EffortLimits() const;

 private:
  friend class UrdfParser;
  HandDescription() = default;
  void Finalize();  // derives dof indices, validates; throws

  std::string name_;
  std::vector<LinkInfo> links_;
  std::vector<JointInfo> joints_;
  std::vector<RcpInfo> rcps_;
  std::vector<PadInfo> pads_;
  std::vector<int> dof_joints_, arm_dofs_, finger_dofs_;
  int palm_dof_ = -1;
  int root_link_ = -1;
  int tcp_rcp_ = -1;
  Eigen::VectorXd home_q_;
  // raw extension data, resolved in Finalize
  std::vector<std::string> arm_joint_names_;
  std::string palm_joint_name_;
  std::vector<std::pair<std::string, double>> home_positions_;
  std::vector<std::pair<std::string, std::string>> rcp_pad_names_;
};

}  // namespace tactex::hal
