#pragma once

#include <string>
#include <utility>
#include <vector>

#include "tactex/exploration/params.hpp"

namespace tactex::exploration {

/// Applies client overrides of ExplorationParams by dotted name
/// ("field.d_min", "termination.max_steps", booleans as 0/1, the per-finger
/// arrays by element, "velocity.finger_weights[0]" = thumb .. "[4]" = little,
/// "coupling.k[i]" alike). Throws
/// std::invalid_argument naming an unknown parameter, a non-finite value or a
/// non-integral value for an integer. Ranges are checked by Validate().
void ApplyParamOverrides(const std::vector<std::pair<std::string, double>>& overrides,
                         ExplorationParams* params);

}  // namespace tactex::exploration
