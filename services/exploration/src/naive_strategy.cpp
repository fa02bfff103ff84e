#include "tactex/exploration/naive_strategy.hpp"

namespace tactex::exploration {
namespace {

Eigen::Vector3d Toward(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double gain,
                       double v_max) {
  Eigen::Vector3d v = gain * (to - from);
  const double n = v.norm();
  if (n > v_max) v *= v_max / n;
  return v;
}

}  // namespace

NaiveStrategy::NaiveStrategy(const NaiveParams& naive, const VelocityParams& velocity)
    : naive_(naive), velocity_(velocity), rng_(naive.seed) {}

bool NaiveStrategy::StillUnvisited(const Eigen::Vector3d& t, const SourceField& field) const {
  const PointSet& a = field.attractive();
  for (std::size_t i = 0; i < a.size(); ++i)
    if ((a.At(i) - t).squaredNorm() < 1e-12) return true;
  return false;
}

void NaiveStrategy::Update(const ControlInput& in, const SourceField& field, ControlOutput* out) {
  const std::size_t n = in.fingers.size();
  targets_.resize(n, Eigen::Vector3d::Zero());
  has_target_.resize(n, false);
  since_.resize(n, 0);
  out->v_rcp_W.assign(n, Eigen::Vector3d::Zero());
  out->finger_states.assign(n, FingerState::kNonContact);
  out->normals.assign(n, NormalEstimate{});
  out->has_palm_target = false;
  out->v_tcp_W.setZero();
  const PointSet& a = field.attractive();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int with_target = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const FingerInput& f = in.fingers[i];
    for (const PadContact& c : in.contacts)
      if (c.pad == f.pad && !c.is_palm) out->finger_states[i] = FingerState::kContact;
    ++since_[i];
    if (has_target_[i] && (since_[i] > naive_.retarget_steps || !StillUnvisited(targets_[i], field)))
      has_target_[i] = false;
    if (!has_target_[i] && a.size() > 0) {
      std::uniform_int_distribution<std::size_t> pick(0, a.size() - 1);
      targets_[i] = a.At(pick(rng_));
      has_target_[i] = true;
      since_[i] = 0;
    }
    if (!has_target_[i]) continue;
    out->v_rcp_W[i] = Toward(f.p_W, targets_[i], naive_.gain, velocity_.v_max_rcp);
    mean += targets_[i];
    ++with_target;
  }
  if (with_target > 0)
    out->v_tcp_W = Toward(in.p_tcp_W, mean / with_target, naive_.gain, velocity_.v_max_tcp);
}

}  // namespace tactex::exploration
