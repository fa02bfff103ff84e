#pragma once

#include <Eigen/Core>

#include "tactex/exploration/params.hpp"

namespace tactex::exploration {

/// F of paper IV.G: strictly increasing [0,1] -> [0,1], F(x) = x^exponent
/// (argument clamped to [0,1]).
double CouplingShape(double x, double exponent);

struct CouplingOutput {
  Eigen::VectorXd omega;       ///< omega_j [rad/s]
  Eigen::VectorXd max_effort;  ///< F_max = F(|e_j|) F0 [N m], > 0
};

/// Paper IV.G: gamma_bar = mean(gamma), e_j = k_j (gamma_bar - gamma_j) / gamma_max,
/// omega_j = sgn(e_j) F(|e_j|) omega_max. gamma and k have the same size.
CouplingOutput CouplingVelocities(const Eigen::VectorXd& gamma, const Eigen::VectorXd& k,
                                  const CouplingParams& params);

}  // namespace tactex::exploration
