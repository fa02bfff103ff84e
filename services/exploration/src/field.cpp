#include "tactex/exploration/field.hpp"

#include <algorithm>
#include <cmath>

#include <immintrin.h>

namespace tactex::exploration {
namespace {
// r^2 + eps^2 is floored at (1 um)^2: with eps = 0 (the paper's 1/r) the
// kernel stays finite at a source itself; any eps >= 1 um leaves it unchanged
constexpr float kSourceGuard2 = 1e-12f;
}  // namespace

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

double HarmonicKernel(double r, double eps) {
  return 1.0 / std::sqrt(std::max(r * r + eps * eps, static_cast<double>(kSourceGuard2)));
}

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
    acc += w[i] / std::sqrt(std::max(dx * dx + dy * dy + dz * dz + eps2, kSourceGuard2));
  }
  return acc;
}

// KernelSum at m points at once (the window's points): lanes are points, the
// sources run in order, so every point's sum is the same serial chain of float
// adds as KernelSum's, bit for bit, but 8 (AVX2) or 4 (SSE2) chains proceed
// side by side instead of one waiting on the latency of the last add. A
// single chain bounded the loop; the sum's order, and so every run, is the
// same as before (sqrt and division are exact, and neither path uses FMA).
constexpr int kChunk = 32;  // window points per KernelSums call (N = 3: 26)

__attribute__((target("avx2"))) void KernelSumsAvx2(const PointSet& s, const float* px,
                                                     const float* py, const float* pz, int m,
                                                     float eps2, float* out) {
  const std::size_t n = s.size();
  const __m256 ve = _mm256_set1_ps(eps2), vg = _mm256_set1_ps(kSourceGuard2);
  for (int k = 0; k < m; k += 8) {
    const __m256 vx = _mm256_loadu_ps(px + k), vy = _mm256_loadu_ps(py + k),
                 vz = _mm256_loadu_ps(pz + k);
    __m256 acc = _mm256_setzero_ps();
    for (std::size_t i = 0; i < n; ++i) {
      const __m256 dx = _mm256_sub_ps(vx, _mm256_broadcast_ss(&s.x[i]));
      const __m256 dy = _mm256_sub_ps(vy, _mm256_broadcast_ss(&s.y[i]));
      const __m256 dz = _mm256_sub_ps(vz, _mm256_broadcast_ss(&s.z[i]));
      __m256 d2 = _mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy));
      d2 = _mm256_max_ps(_mm256_add_ps(_mm256_add_ps(d2, _mm256_mul_ps(dz, dz)), ve), vg);
      acc = _mm256_add_ps(acc, _mm256_div_ps(_mm256_broadcast_ss(&s.w[i]), _mm256_sqrt_ps(d2)));
    }
    _mm256_storeu_ps(out + k, acc);
  }
}

void KernelSumsSse2(const PointSet& s, const float* px, const float* py, const float* pz, int m,
                    float eps2, float* out) {
  const std::size_t n = s.size();
  const __m128 ve = _mm_set1_ps(eps2), vg = _mm_set1_ps(kSourceGuard2);
  for (int k = 0; k < m; k += 4) {
    const __m128 vx = _mm_loadu_ps(px + k), vy = _mm_loadu_ps(py + k), vz = _mm_loadu_ps(pz + k);
    __m128 acc = _mm_setzero_ps();
    for (std::size_t i = 0; i < n; ++i) {
      const __m128 dx = _mm_sub_ps(vx, _mm_set1_ps(s.x[i]));
      const __m128 dy = _mm_sub_ps(vy, _mm_set1_ps(s.y[i]));
      const __m128 dz = _mm_sub_ps(vz, _mm_set1_ps(s.z[i]));
      __m128 d2 = _mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy));
      d2 = _mm_max_ps(_mm_add_ps(_mm_add_ps(d2, _mm_mul_ps(dz, dz)), ve), vg);
      acc = _mm_add_ps(acc, _mm_div_ps(_mm_set1_ps(s.w[i]), _mm_sqrt_ps(d2)));
    }
    _mm_storeu_ps(out + k, acc);
  }
}

// out[k] = KernelSum(s, p_k) for k < m, m a multiple of 8
void KernelSums(const PointSet& s, const float* px, const float* py, const float* pz, int m,
                float eps2, float* out) {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2)
    KernelSumsAvx2(s, px, py, pz, m, eps2, out);
  else
    KernelSumsSse2(s, px, py, pz, m, eps2, out);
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
      const float d2 = std::max(dx * dx + dy * dy + dz * dz + eps2, kSourceGuard2);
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
  const float eps2 = static_cast<float>(eps * eps);
  // the window's points in chunks (float, as eq. (1) is summed), each chunk
  // padded to whole SIMD blocks; the centre contributes nothing to the slope
  alignas(32) float px[kChunk], py[kChunk], pz[kChunk], sums[kChunk];
  Eigen::Vector3d offset[kChunk];
  Eigen::Vector3d num = Eigen::Vector3d::Zero();
  int m = 0;
  const auto flush = [&] {
    const int padded = (m + 7) / 8 * 8;
    for (int k = m; k < padded; ++k) px[k] = py[k] = pz[k] = 0.0f;
    double phi[kChunk] = {};
    // eq. (1) at every point, group by group in the order Potential adds them
    for (const SourceGroup& g : groups) {
      if (g.points == nullptr || g.points->size() == 0 || g.coeff == 0.0) continue;
      KernelSums(*g.points, px, py, pz, padded, eps2, sums);
      for (int k = 0; k < m; ++k) phi[k] += g.coeff * sums[k];
    }
    for (int k = 0; k < m; ++k) num += phi[k] * offset[k];
    m = 0;
  };
  for (int i = -half; i <= half; ++i) {
    for (int j = -half; j <= half; ++j) {
      for (int k = -half; k <= half; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;
        offset[m] = Eigen::Vector3d(i * h, j * h, k * h);
        const Eigen::Vector3d q = p + offset[m];
        px[m] = static_cast<float>(q.x());
        py[m] = static_cast<float>(q.y());
        pz[m] = static_cast<float>(q.z());
        if (++m == kChunk) flush();
      }
    }
  }
  if (m > 0) flush();
  // sum over the window of o_x^2 (same for every axis)
  double den = 0.0;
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
