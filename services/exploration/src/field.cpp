#include "tactex/exploration/field.hpp"

#include <algorithm>
#include <cmath>

namespace tactex::exploration {

void PointSet::Clear() {
  x.clear();
  y.clear();
  z.clear();
  w.clear();
}

void PointSet::Push(const Eigen::Vector3d& p, double weight) {
  x.push_back(static_cast<float>(p.x()));
  y.push_back(static_cast<float>(p.y()));
  z.push_back(static_cast<float>(p.z()));
  w.push_back(static_cast<float>(weight));
}

void PointSet::Set(std::size_t i, const Eigen::Vector3d& p, double weight) {
  x[i] = static_cast<float>(p.x());
  y[i] = static_cast<float>(p.y());
  z[i] = static_cast<float>(p.z());
  w[i] = static_cast<float>(weight);
}

void PointSet::SwapRemove(std::size_t i) {
  const std::size_t last = size() - 1;
  x[i] = x[last];
  y[i] = y[last];
  z[i] = z[last];
  w[i] = w[last];
  x.pop_back();
  y.pop_back();
  z.pop_back();
  w.pop_back();
}

double PointSet::TotalWeight() const {
  double s = 0.0;
  for (float v : w) s += v;
  return s;
}

double HarmonicKernel(double r, double eps) { return 1.0 / std::sqrt(r * r + eps * eps); }

namespace {

// sum_i w_i / sqrt(|p - p_i|^2 + eps^2) over one set; a plain loop that
// g++ vectorises with -fno-math-errno
float KernelSum(const PointSet& s, float px, float py, float pz, float eps2) {
  const std::size_t n = s.size();
  const float* x = s.x.data();
  const float* y = s.y.data();
  const float* z = s.z.data();
  const float* w = s.w.data();
  float acc = 0.0f;
  for (std::size_t i = 0; i < n; ++i) {
    const float dx = px - x[i], dy = py - y[i], dz = pz - z[i];
    acc += w[i] / std::sqrt(dx * dx + dy * dy + dz * dz + eps2);
  }
  return acc;
}

}  // namespace

double Potential(const Eigen::Vector3d& p, const std::vector<SourceGroup>& groups, double eps) {
  double phi = 0.0;
  for (const SourceGroup& g : groups) {
    if (g.points == nullptr || g.points->size() == 0 || g.coeff == 0.0) continue;
    phi += g.coeff * KernelSum(*g.points, static_cast<float>(p.x()), static_cast<float>(p.y()),
                               static_cast<float>(p.z()), static_cast<float>(eps * eps));
  }
  return phi;
}

Eigen::Vector3d AnalyticGradient(const Eigen::Vector3d& p, const std::vector<SourceGroup>& groups,
                                 double eps) {
  Eigen::Vector3d grad = Eigen::Vector3d::Zero();
  const float px = static_cast<float>(p.x()), py = static_cast<float>(p.y()),
              pz = static_cast<float>(p.z()), eps2 = static_cast<float>(eps * eps);
  for (const SourceGroup& g : groups) {
    if (g.points == nullptr || g.points->size() == 0 || g.coeff == 0.0) continue;
    const PointSet& s = *g.points;
    float gx = 0.0f, gy = 0.0f, gz = 0.0f;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const float dx = px - s.x[i], dy = py - s.y[i], dz = pz - s.z[i];
      const float d2 = dx * dx + dy * dy + dz * dz + eps2;
      // d/dp of (d2)^(-1/2) = -(p - p_i) (d2)^(-3/2)
      const float f = s.w[i] / (d2 * std::sqrt(d2));
      gx -= f * dx;
      gy -= f * dy;
      gz -= f * dz;
    }
    grad += g.coeff * Eigen::Vector3d(gx, gy, gz);
  }
  return grad;
}

Eigen::Vector3d WindowGradient(const Eigen::Vector3d& p, const std::vector<SourceGroup>& groups,
                               double eps, int n, double h) {
  // least-squares slope over the symmetric window: g_x = sum phi_k o_kx / sum o_kx^2
  const int half = n / 2;
  Eigen::Vector3d num = Eigen::Vector3d::Zero();
  double den = 0.0;
  for (int i = -half; i <= half; ++i) {
    for (int j = -half; j <= half; ++j) {
      for (int k = -half; k <= half; ++k) {
        const Eigen::Vector3d o(i * h, j * h, k * h);
        if (i == 0 && j == 0 && k == 0) continue;  // contributes nothing to the slope
        const double phi = Potential(p + o, groups, eps);
        num += phi * o;
      }
    }
  }
  // sum over the window of o_x^2 (same for every axis)
  for (int i = -half; i <= half; ++i) den += static_cast<double>(i * i) * h * h;
  den *= static_cast<double>(n * n);
  return num / den;
}

Eigen::Vector3d VelocityFromGradient(const Eigen::Vector3d& grad, double k_v, double v_max) {
  // eq. (2): v = -k_v grad(phi)
  Eigen::Vector3d v = -k_v * grad;
  const double s = v.norm();
  if (!std::isfinite(s)) return Eigen::Vector3d::Zero();
  if (s > v_max) v *= v_max / s;
  return v;
}

double AttractiveCoefficient(double C_a, double count) {
  return count > 0.0 ? -C_a / count : 0.0;
}

double RepulsiveCoefficient(double C_a, double k_P, double count) {
  return count > 0.0 ? k_P * C_a / count : 0.0;
}

}  // namespace tactex::exploration
