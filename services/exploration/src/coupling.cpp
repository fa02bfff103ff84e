#include "tactex/exploration/coupling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tactex::exploration {

double CouplingShape(double x, double exponent) {
  return std::pow(std::clamp(x, 0.0, 1.0), exponent);
}

CouplingOutput CouplingVelocities(const Eigen::VectorXd& gamma, const Eigen::VectorXd& k,
                                  const CouplingParams& p) {
  if (gamma.size() != k.size()) throw std::invalid_argument("CouplingVelocities: size mismatch");
  CouplingOutput out;
  out.omega = Eigen::VectorXd::Zero(gamma.size());
  out.max_effort = Eigen::VectorXd::Zero(gamma.size());
  if (gamma.size() == 0) return out;
  const double mean = gamma.mean();
  for (Eigen::Index j = 0; j < gamma.size(); ++j) {
    // IV.G: e_j = k_j (gamma_bar - gamma_j) / gamma_max
    const double e = k[j] * (mean - gamma[j]) / p.gamma_max;
    const double f = CouplingShape(std::abs(e), p.exponent);
    // omega_j = sgn(e_j) F(|e_j|) omega_max
    out.omega[j] = (e > 0.0 ? 1.0 : (e < 0.0 ? -1.0 : 0.0)) * f * p.omega_max;
    // F_max = F(|e_j|) F0; kept > 0 since <= 0 means "URDF limit" to the HAL
    out.max_effort[j] = std::max(f * p.F0, 1e-6);
  }
  return out;
}

}  // namespace tactex::exploration
