#include "pad_sensor_model.hpp"

#include <cmath>
#include <stdexcept>

namespace tactex::sim {

PadSensorModel::PadSensorModel(const hal::HandDescription& hand, const SimParams& params) {
  pads_.assign(hand.pads().size(), params.pads);
  for (const auto& [name, p] : params.pad_overrides) {
    int i = hand.FindPad(name);
    if (i < 0) throw std::invalid_argument("sim backend option 'pads.overrides." + name + "': no such pad");
    pads_[i] = p;
  }
  for (size_t i = 0; i < pads_.size(); ++i) {
    std::seed_seq seq{params.seed, static_cast<unsigned>(i)};
    rng_.emplace_back(seq);
  }
}

std::vector<hal::PadReading> PadSensorModel::Apply(const SimWorld& world, double stamp_s) {
  const auto& raw = world.pad_contacts();
  const auto& info = world.hand().pads();
  std::vector<hal::PadReading> out(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) {
    hal::PadReading& r = out[i];
    r.stamp_s = stamp_s;
    if (!raw[i].in_contact) continue;
    const PadSensorParams& p = pads_[i];
    if (p.dropout > 0 && std::uniform_real_distribution<double>(0, 1)(rng_[i]) < p.dropout) continue;
    const Eigen::Isometry3d X_WS = world.LinkPose(info[i].link) * info[i].shape.X_LS;
    Eigen::Vector3d p_S = X_WS.inverse() * raw[i].p_W;
    if (p.noise_std_m > 0) {
      std::normal_distribution<double> g(0.0, p.noise_std_m);
      for (int k = 0; k < 3; ++k) p_S[k] += g(rng_[i]);
    }
    if (p.resolution_m > 0)
      for (int k = 0; k < 3; ++k) p_S[k] = p.resolution_m * std::round(p_S[k] / p.resolution_m);
    r.in_contact = true;
    r.has_local = true;
    r.p_S = p_S;
    r.p_W = X_WS * p_S;
  }
  return out;
}

}  // namespace tactex::sim
