#include "tactex/hal/hand_description.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "urdf_parser.hpp"

namespace tactex::hal {
namespace {

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument("URDF " + where + ": " + what);
}

template <typename T>
int FindByName(const std::vector<T>& v, const std::string& name) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void ValidateJoint(const JointInfo& j) {
  const std::string where = "joint '" + j.name + "'";
  if (j.type == JointInfo::Type::kFixed || j.mimic) return;
  const bool bounded = j.type != JointInfo::Type::kContinuous;
  if (bounded && (!std::isfinite(j.lower) || !std::isfinite(j.upper))) Fail(where + " <limit>", "lower/upper are not finite");
  if (bounded && j.lower >= j.upper) {
    Fail(where + " <limit>", "lower (" + std::to_string(j.lower) + ") must be below upper (" + std::to_string(j.upper) + ")");
  }
  if (!std::isfinite(j.max_velocity) || j.max_velocity <= 0) Fail(where + " <limit>", "velocity must be finite and > 0");
  if (!std::isfinite(j.max_effort) || j.max_effort <= 0) Fail(where + " <limit>", "effort must be finite and > 0");
  if (!std::isfinite(j.damping) || j.damping < 0) Fail(where + " <dynamics>", "damping must be finite and >= 0");
  if (!std::isfinite(j.friction) || j.friction < 0) Fail(where + " <dynamics>", "friction must be finite and >= 0");
}

}  // namespace

const char* FingerName(Finger f) {
  switch (f) {
    case Finger::kThumb: return "thumb";
    case Finger::kIndex: return "index";
    case Finger::kMiddle: return "middle";
    case Finger::kRing: return "ring";
    case Finger::kLittle: return "little";
    case Finger::kNone: return "none";
  }
  return "none";
}

std::shared_ptr<const HandDescription> HandDescription::FromUrdfFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("URDF file '" + path + "' cannot be opened");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return FromUrdfString(ss.str());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

std::shared_ptr<const HandDescription> HandDescription::FromUrdfString(const std::string& xml) {
  return UrdfParser::Parse(xml);
}

int HandDescription::FindLink(const std::string& n) const { return FindByName(links_, n); }
int HandDescription::FindJoint(const std::string& n) const { return FindByName(joints_, n); }
int HandDescription::FindRcp(const std::string& n) const { return FindByName(rcps_, n); }
int HandDescription::FindPad(const std::string& n) const { return FindByName(pads_, n); }

void HandDescription::Finalize() {
  for (const auto& j : joints_) ValidateJoint(j);
  for (auto& j : joints_) {
    if (j.type == JointInfo::Type::kFixed || j.mimic) continue;
    j.dof_index = static_cast<int>(dof_joints_.size());
    dof_joints_.push_back(static_cast<int>(&j - joints_.data()));
  }
  for (const auto& jn : arm_joint_names_) {
    const int dof = joints_[FindJoint(jn)].dof_index;
    if (dof < 0) Fail("<tactex><arm>", "joint '" + jn + "' is fixed or mimic");
    arm_dofs_.push_back(dof);
  }
  if (!palm_joint_name_.empty()) {
    palm_dof_ = joints_[FindJoint(palm_joint_name_)].dof_index;
    if (palm_dof_ < 0) Fail("<tactex><palm>", "joint '" + palm_joint_name_ + "' is fixed or mimic");
  }
  for (int i = 0; i < num_dofs(); ++i) {
    if (i != palm_dof_ && std::find(arm_dofs_.begin(), arm_dofs_.end(), i) == arm_dofs_.end()) {
      finger_dofs_.push_back(i);
    }
  }
  home_q_ = Eigen::VectorXd::Zero(num_dofs());
  for (const auto& [jn, v] : home_positions_) {
    const JointInfo& j = joints_[FindJoint(jn)];
    if (j.dof_index < 0) Fail("<tactex><home joint='" + jn + "'>", "joint is fixed or mimic");
    if (v < j.lower || v > j.upper) Fail("<tactex><home joint='" + jn + "'>", "position is outside the joint limits");
    home_q_[j.dof_index] = v;
  }
  for (int i = 0; i < num_dofs(); ++i) {
    const JointInfo& j = joints_[dof_joints_[i]];
    home_q_[i] = std::clamp(home_q_[i], j.lower, j.upper);
  }
  for (const auto& [rn, pn] : rcp_pad_names_) {
    const int pad = FindPad(pn);
    if (pad < 0) Fail("<tactex><rcp name='" + rn + "'>", "pad '" + pn + "' is not defined");
    const int rcp = FindRcp(rn);
    if (pads_[pad].rcp >= 0) Fail("<tactex><pad name='" + pn + "'>", "is assigned to two RCPs");
    rcps_[rcp].pad = pad;
    pads_[pad].rcp = rcp;
  }
  for (size_t i = 0; i < rcps_.size(); ++i) {
    if (rcps_[i].finger == Finger::kNone) {
      if (tcp_rcp_ >= 0) Fail("<tactex><rcp name='" + rcps_[i].name + "'>", "a second RCP without finger (only the TCP has none)");
      tcp_rcp_ = static_cast<int>(i);
    }
  }
  if (tcp_rcp_ < 0) Fail("<tactex>", "declares no TCP (an <rcp> without a finger attribute)");
}

namespace {
Eigen::VectorXd Collect(const HandDescription& d, double JointInfo::*field) {
  Eigen::VectorXd v(d.num_dofs());
  for (int i = 0; i < d.num_dofs(); ++i) v[i] = d.joints()[d.dof_joints()[i]].*field;
  return v;
}
}  // namespace

Eigen::VectorXd HandDescription::LowerLimits() const { return Collect(*this, &JointInfo::lower); }
Eigen::VectorXd HandDescription::UpperLimits() const { return Collect(*this, &JointInfo::upper); }
Eigen::VectorXd HandDescription::VelocityLimits() const { return Collect(*this, &JointInfo::max_velocity); }
Eigen::VectorXd HandDescription::EffortLimits() const { return Collect(*this, &JointInfo::max_effort); }

}  // namespace tactex::hal
