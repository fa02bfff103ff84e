#pragma once

#include <string>
#include <utility>
#include <vector>

#include "tactex/exploration/params.hpp"

namespace tactex::exploration {

/// Applies client overrides of ExplorationParams by dotted name, the names of
/// ExplorationParams::Visit (`tactex params` lists them): "field.d_min",
/// "termination.max_steps", booleans as 0/1, "strategy" as 0 (field) or 1
/// (naive), the per-finger arrays by element, "velocity.finger_weights[0]" =
/// thumb .. "[4]" = little, "coupling.k[i]" alike. Throws
/// std::invalid_argument naming the field and what it accepts for an unknown
/// parameter, a non-finite value, a non-integral value for an integer or an
/// enum, or a bool other than 0/1. Ranges are checked by Validate().
void ApplyParamOverrides(const std::vector<std::pair<std::string, double>>& overrides,
                         ExplorationParams* params);

}  // namespace tactex::exploration
