#include "tactex/hal/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/QR>

namespace tactex::hal {
namespace {

// damped least squares: qd = J^T (J J^T + lambda^2 I)^-1 b
Eigen::VectorXd Dls(const Eigen::MatrixXd& J, const Eigen::VectorXd& b, double lambda) {
  const Eigen::MatrixXd A = J * J.transpose() + lambda * lambda * Eigen::MatrixXd::Identity(J.rows(), J.rows());
  return J.transpose() * A.ldlt().solve(b);
}

}  // namespace

int Kinematics::PalmLink() const {
  for (const auto& p : hand_->pads()) {
    if (p.is_palm) return p.link;
  }
  return hand_->rcps()[hand_->tcp_rcp()].link;
}

Eigen::VectorXd Kinematics::SolveVelocities(const KinematicsState& s, const std::vector<RcpVelocityTask>& tasks,
                                            const PalmOrientationTask* palm,
                                            const DifferentialIkParams& params) const {
  const auto& h = *hand_;
  const int n = h.num_dofs();
  std::vector<int> levels;  // the priorities present, lowest first
  for (const auto& t : tasks) levels.push_back(t.priority);
  if (palm) levels.push_back(palm->priority);
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  if (!levels.empty() && levels.front() < 0)
    throw std::invalid_argument("SolveVelocities: task priority " + std::to_string(levels.front()) +
                                " must be >= 0");
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(n);
  // the joint motion the levels served so far leave free (I at first)
  Eigen::MatrixXd N = Eigen::MatrixXd::Identity(n, n);
  for (std::size_t li = 0; li < levels.size(); ++li) {
    const int level = levels[li];
    int rows = palm && palm->priority == level ? 3 : 0;
    for (const auto& t : tasks) rows += t.priority == level ? 3 : 0;
    Eigen::MatrixXd J(rows, n);
    Eigen::VectorXd b(rows);
    int r = 0;
    for (const auto& t : tasks) {
      if (t.priority != level) continue;
      J.middleRows(r, 3) = t.weight * RcpJacobian(s, t.rcp);
      b.segment(r, 3) = t.weight * t.v_W;
      r += 3;
    }
    if (palm && palm->priority == level) {
      // pitch and roll only (IV.F): the twist about the palm normal stays
      // free for the other tasks, as with the simulation's two-axis motor
      const Eigen::Vector3d nrm = PalmNormal(s);
      const Eigen::Matrix3d tilt = Eigen::Matrix3d::Identity() - nrm * nrm.transpose();
      J.middleRows(r, 3) = palm->weight * tilt * AngularJacobian(s, PalmLink());
      b.segment(r, 3) = palm->weight * tilt * palm->w_W;
    }
    // this level's tasks, less what the levels before already do, within N
    const Eigen::MatrixXd JN = J * N;
    qd += Dls(JN, b - J * qd, params.damping);  // in the range of (J N)^T: inside N
    if (li + 1 < levels.size()) {
      // an exact projector (not the damped one: its leaks, amplified by the
      // next level's damped solve, undid a TCP task), so the next levels
      // cannot disturb what this one asked for
      // an orthonormal basis of JN's row space (rank-revealing QR of its transpose)
      Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(JN.transpose());
      qr.setThreshold(1e-9);
      const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, qr.rank());
      N -= Q * Q.transpose();
    }
  }
  // velocity limits: scale the whole vector so the direction is kept
  const Eigen::VectorXd vmax = h.VelocityLimits();
  const double ratio = (qd.cwiseAbs().array() / vmax.array()).maxCoeff();
  if (ratio > 1.0) qd /= ratio;
  // position limits: never step beyond the limit (minus margin) within dt
  const Eigen::VectorXd lo = h.LowerLimits(), hi = h.UpperLimits();
  for (int i = 0; i < n; ++i) {
    const double up = (hi[i] - params.limit_margin - s.q[i]) / params.dt;
    const double down = (lo[i] + params.limit_margin - s.q[i]) / params.dt;
    qd[i] = std::clamp(qd[i], std::min(down, 0.0), std::max(up, 0.0));
  }
  return qd;
}

Eigen::VectorXd Kinematics::SolvePose(const Eigen::VectorXd& q0, const Eigen::Vector3d& p_tcp_W,
                                      const Eigen::Vector3d& palm_normal_W, int iterations) const {
  const auto& h = *hand_;
  const Eigen::VectorXd lo = h.LowerLimits(), hi = h.UpperLimits();
  const Eigen::Vector3d n_target = palm_normal_W.normalized();
  Eigen::VectorXd q = q0;
  const int palm_link = PalmLink();
  for (int it = 0; it < iterations; ++it) {
    const KinematicsState s = Forward(q);
    const Eigen::Vector3d e_p = p_tcp_W - RcpPosition(s, h.tcp_rcp());
    const Eigen::Vector3d n = PalmNormal(s);
    const Eigen::Vector3d e_w = n.cross(n_target);  // sin(angle) * axis
    if (e_p.norm() < 1e-4 && e_w.norm() < 1e-3) break;
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, h.num_dofs());
    Eigen::MatrixXd Jp = RcpJacobian(s, h.tcp_rcp());
    Eigen::MatrixXd Jw = AngularJacobian(s, palm_link);
    // only the arm moves during trajectory control
    for (int dof : h.arm_dofs()) {
      J.block(0, dof, 3, 1) = Jp.col(dof);
      J.block(3, dof, 3, 1) = 0.1 * Jw.col(dof);  // 10 cm per radian
    }
    Eigen::VectorXd b(6);
    b << e_p, 0.1 * e_w;
    Eigen::VectorXd dq = Dls(J, b, 0.01);
    const double step = dq.cwiseAbs().maxCoeff();
    if (step > 0.2) dq *= 0.2 / step;
    q = (q + dq).cwiseMax(lo).cwiseMin(hi);
  }
  return q;
}

}  // namespace tactex::hal
