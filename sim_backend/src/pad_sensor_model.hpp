#pragma once

#include <random>
#include <vector>

#include "sim_params.hpp"
#include "sim_world.hpp"
#include "tactex/hal/interfaces.hpp"

namespace tactex::sim {

/// Turns the raw first contact of each pad into a HAL PadReading through the
/// pad's sensor model: dropout, Gaussian location noise, then quantisation
/// of the location in the pad frame. Seeded per pad; applied once per
/// control period so repeated reads return the same values.
class PadSensorModel {
 public:
  /// Throws std::invalid_argument for an override naming an unknown pad.
  PadSensorModel(const hal::HandDescription& hand, const SimParams& params);

  std::vector<hal::PadReading> Apply(const SimWorld& world, double stamp_s);

 private:
  std::vector<PadSensorParams> pads_;
  std::vector<std::mt19937> rng_;
};

}  // namespace tactex::sim
