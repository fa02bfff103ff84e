#include "explorer_io.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tactex/exploration/coupling.hpp"

namespace tactex::exploration {
namespace {

using Mode = hal::JointCommand::Mode;

// finger (0..4) owning coordinate `dof`: the finger whose RCP link has the
// dof's joint on its chain to the root; -1 if none
int FingerOfDof(const hal::HandDescription& h, const std::vector<int>& finger_rcps, int dof) {
  const int joint = h.dof_joints()[dof];
  for (std::size_t f = 0; f < finger_rcps.size(); ++f) {
    int link = h.rcps()[finger_rcps[f]].link;
    while (link >= 0) {
      const int pj = h.links()[link].parent_joint;
      if (pj < 0) break;
      if (pj == joint) return static_cast<int>(h.rcps()[finger_rcps[f]].finger);
      link = h.joints()[pj].parent_link;
    }
  }
  return -1;
}

hal::JointCommand Empty(int n) {
  hal::JointCommand c;
  c.mode.assign(n, Mode::kNone);
  c.target = Eigen::VectorXd::Zero(n);
  c.max_effort = Eigen::VectorXd::Zero(n);
  return c;
}

}  // namespace

Explorer::Io::Io(const hal::HandDescription& h, const ExplorationParams& p)
    : hand(h), params(p), speed_meter(p.deadlock.speed_window_steps) {
  for (int f = 0; f < 5; ++f) {
    const auto it = std::find_if(h.rcps().begin(), h.rcps().end(), [&](const hal::RcpInfo& r) {
      return static_cast<int>(r.finger) == f;
    });
    if (it == h.rcps().end())
      throw std::invalid_argument(std::string("Explorer: hand has no RCP for finger ") +
                                  hal::FingerName(static_cast<hal::Finger>(f)));
    finger_rcps.push_back(static_cast<int>(it - h.rcps().begin()));
  }
  if (h.tcp_rcp() < 0) throw std::invalid_argument("Explorer: hand has no TCP RCP");
  coupling_k = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(h.finger_dofs().size()));
  for (std::size_t j = 0; j < h.finger_dofs().size(); ++j) {
    const int f = FingerOfDof(h, finger_rcps, h.finger_dofs()[j]);
    coupling_k[static_cast<Eigen::Index>(j)] = f >= 0 ? p.coupling.k[f] : 1.0;
  }
}

void Explorer::Io::BuildInput(const hal::Kinematics& kin, const Eigen::VectorXd& q,
                              const std::vector<hal::PadReading>& pads, int step,
                              ControlInput* in, std::vector<Eigen::Vector3d>* rcp_p) {
  ks = kin.Forward(q);
  in->step = step;
  in->p_tcp_W = kin.RcpPosition(ks, hand.tcp_rcp());
  in->palm_n_W = kin.PalmNormal(ks);
  in->fingers.clear();
  rcp_p->clear();
  for (int r : finger_rcps) {
    const hal::RcpInfo& info = hand.rcps()[r];
    FingerInput f;
    f.finger = static_cast<int>(info.finger);
    f.pad = info.pad;
    f.p_W = kin.RcpPosition(ks, r);
    if (info.plane_joint >= 0) f.plane_normal_W = kin.JointAxis(ks, info.plane_joint);
    in->fingers.push_back(f);
    rcp_p->push_back(f.p_W);
  }
  rcp_p->push_back(in->p_tcp_W);
  in->contacts.clear();
  for (std::size_t i = 0; i < pads.size() && i < hand.pads().size(); ++i) {
    if (!pads[i].in_contact || !pads[i].p_W.allFinite()) continue;
    in->contacts.push_back({static_cast<int>(i), hand.pads()[i].is_palm, pads[i].p_W});
  }
}

Speeds Explorer::Io::MeasureSpeeds(const std::vector<Eigen::Vector3d>& p, double dt) {
  Speeds s;
  if (!speed_meter.Update(p, dt, &s.tcp, &s.rcp_mean)) {
    // first step: assume motion so the filters start above the thresholds
    s.tcp = params.deadlock.nu_tcp_max;
    s.rcp_mean = params.deadlock.nu_rcp_min;
  }
  return s;
}

hal::CartesianCommand Explorer::Io::Cartesian(const ControlOutput& out) const {
  hal::CartesianCommand c;
  // through the IK as the simulation's virtual actuators act, from strong to
  // weak: the TCP (30 N), the fingertips by their weights, the palm's pitch
  // and roll in what is left (its 3 N m give way to the fingertips' lever)
  for (std::size_t i = 0; i < finger_rcps.size(); ++i)
    c.rcps.push_back({finger_rcps[i], out.v_rcp_W[i], params.velocity.rcp_max_force,
                      params.velocity.finger_weights[i] + 0.5, 1});
  c.rcps.push_back({hand.tcp_rcp(), out.v_tcp_W, params.velocity.tcp_max_force, 1.0, 0});
  // IV.F: force-limited palm orientation control
  c.palm.enabled = out.has_palm_target;
  c.palm.n_target_W = out.palm_target_W;
  c.palm.gain = params.palm.gain;
  c.palm.max_torque = params.palm.max_torque;
  return c;
}

hal::JointCommand Explorer::Io::CouplingCommand(const Eigen::VectorXd& q) const {
  hal::JointCommand c = Empty(hand.num_dofs());
  if (!params.coupling.enabled || hand.finger_dofs().empty()) return c;
  Eigen::VectorXd gamma(static_cast<Eigen::Index>(hand.finger_dofs().size()));
  for (std::size_t j = 0; j < hand.finger_dofs().size(); ++j)
    gamma[static_cast<Eigen::Index>(j)] = q[hand.finger_dofs()[j]];
  // IV.G: omega_j = sgn(e_j) F(|e_j|) omega_max, force limited by F(|e_j|) F0
  const CouplingOutput co = CouplingVelocities(gamma, coupling_k, params.coupling);
  for (std::size_t j = 0; j < hand.finger_dofs().size(); ++j) {
    const int d = hand.finger_dofs()[j];
    c.mode[d] = Mode::kVelocity;
    c.target[d] = co.omega[static_cast<Eigen::Index>(j)];
    c.max_effort[d] = co.max_effort[static_cast<Eigen::Index>(j)];
  }
  return c;
}

hal::JointCommand Explorer::Io::ReturnCommand(const Eigen::VectorXd& q, const Eigen::VectorXd& q_target,
                                              double gain, bool fingers) const {
  hal::JointCommand c = fingers ? Empty(hand.num_dofs()) : CouplingCommand(q);
  const Eigen::VectorXd vmax = hand.VelocityLimits();
  std::vector<bool> finger(static_cast<std::size_t>(hand.num_dofs()), false);
  for (int d : hand.finger_dofs()) finger[d] = true;
  for (int d = 0; d < hand.num_dofs(); ++d) {
    if (finger[d] && !fingers) continue;
    const double w = finger[d] ? params.coupling.omega_max : vmax[d];
    c.mode[d] = Mode::kVelocity;
    c.target[d] = std::clamp(gain * (q_target[d] - q[d]), -w, w);
    c.max_effort[d] = finger[d] ? params.coupling.F0 : 0.0;
  }
  return c;
}

hal::JointCommand Explorer::Io::StopCommand() const {
  return hal::JointCommand::Uniform(Mode::kVelocity, Eigen::VectorXd::Zero(hand.num_dofs()));
}

}  // namespace tactex::exploration
