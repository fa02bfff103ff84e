#pragma once
// Paper IV.F, palm reorientation: the preferred palm normal n^w.

#include <Eigen/Core>

#include "tactex/exploration/params.hpp"
#include "tactex/exploration/source_model.hpp"

namespace tactex::exploration {

/// n^w = p_a^w - p_tcp, unit, where p_a^w is the centre of mass of the
/// attractive sources within palm.d_m of the TCP (all of P_a when none is
/// that close). False, and *n_target_W untouched, when palm control is off,
/// P_a is empty or the centre lies on the TCP. The HAL realises it by
/// force-limited orientation control of the TCP's pitch and roll, superimposed
/// on the RCP tasks.
bool PalmTarget(const SourceField& field, const Eigen::Vector3d& p_tcp_W, const PalmParams& palm,
                Eigen::Vector3d* n_target_W);

}  // namespace tactex::exploration
