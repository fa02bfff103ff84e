#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace tactex::exploration {

/// Weighted point sources in structure-of-arrays form (float, so the 1/r sums
/// vectorise). Weight = number of raw sources a cluster stands for.
struct PointSet {
  std::vector<float> x, y, z, w;
  std::size_t size() const { return x.size(); }
  void Clear();
  void Push(const Eigen::Vector3d& p, double weight = 1.0);
  void Set(std::size_t i, const Eigen::Vector3d& p, double weight);
  void SwapRemove(std::size_t i);  ///< O(1), order not kept
  Eigen::Vector3d At(std::size_t i) const { return {x[i], y[i], z[i]}; }
  double TotalWeight() const;
};

/// One group of sources sharing the coefficient c of Phi = c * Psi.
struct SourceGroup {
  const PointSet* points = nullptr;
  double coeff = 0.0;  ///< c_a < 0 (attractive) or c_r > 0 (repulsive)
};

/// Harmonic kernel Psi(r) = 1 / sqrt(r^2 + eps^2) (paper IV.B, softened).
double HarmonicKernel(double r, double eps);

/// eq. (1): Phi(p) = sum_groups c * sum_i w_i Psi(|p - p_i|).
double Potential(const Eigen::Vector3d& p_W, const std::vector<SourceGroup>& groups, double eps);

/// Exact gradient of eq. (1) at p.
Eigen::Vector3d AnalyticGradient(const Eigen::Vector3d& p_W, const std::vector<SourceGroup>& groups,
                                 double eps);

/// The paper's N^3 potential window centred on p (IV.B/C): eq. (1) at every
/// window point, then the least-squares slope of the window (for N = 3 this is
/// a smoothed central difference). n odd >= 3, spacing h [m].
Eigen::Vector3d WindowGradient(const Eigen::Vector3d& p_W, const std::vector<SourceGroup>& groups,
                               double eps, int n, double h);

/// eq. (2): v = -k_v grad(Phi), limited to |v| <= v_max.
Eigen::Vector3d VelocityFromGradient(const Eigen::Vector3d& grad, double k_v, double v_max);

/// Field energy preservation (IV.B): c_a = -C_a / |P_a| (attractive, negative
/// potential) and c_r = C_r / |P_r| with C_r = k_P C_a; 0 for an empty set.
double AttractiveCoefficient(double C_a, double count);
double RepulsiveCoefficient(double C_a, double k_P, double count);

}  // namespace tactex::exploration
