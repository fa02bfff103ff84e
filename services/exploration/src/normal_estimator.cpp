#include "tactex/exploration/normal_estimator.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace tactex::exploration {
namespace {

// a neighbourhood thinner than this (relative std dev across / along) is a plane
constexpr double kFlatRatio = 1e-3;

Eigen::Vector3d Oriented(const Eigen::Vector3d& n, const Eigen::Vector3d& hint) {
  return n.dot(hint) < 0.0 ? Eigen::Vector3d(-n) : n;
}

// PCA of the points: the direction of least spread, the thinness ratio
// (least / most spread) and the line ratio (middle / most spread)
Eigen::Vector3d LeastSpread(const std::vector<Eigen::Vector3d>& pts, double* ratio,
                            double* line) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const Eigen::Vector3d ev = es.eigenvalues().cwiseMax(0.0);
  *ratio = ev[2] > 0.0 ? std::sqrt(ev[0] / ev[2]) : 0.0;
  *line = ev[2] > 0.0 ? std::sqrt(ev[1] / ev[2]) : 0.0;
  return es.eigenvectors().col(0);
}

}  // namespace

NormalEstimate EstimateContactNormal(const Eigen::Vector3d& p_c,
                                     const std::vector<Eigen::Vector3d>& neighbours,
                                     const Eigen::Vector3d& hint) {
  NormalEstimate est;
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(neighbours.size() + 1);
  pts.push_back(p_c);
  for (const auto& q : neighbours)
    if ((q - p_c).squaredNorm() > 1e-12) pts.push_back(q);
  est.num_points = static_cast<int>(pts.size());
  // IV.D: a hull only when |P_r^s| > 4
  if (pts.size() <= 4) return est;

  double ratio = 0.0, line = 0.0;
  const Eigen::Vector3d n_flat = LeastSpread(pts, &ratio, &line);
  if (line < kFlatRatio) return est;  // collinear: no normal
  if (ratio < kFlatRatio) {
    // flat neighbourhood: qhull's 3-d hull is degenerate, the plane is the hull
    est.valid = est.on_hull = true;
    est.n_W = Oriented(n_flat, hint).normalized();
    return est;
  }

  // the hull triangles that contain p_c: (p_c, q_j, q_k) is one when every
  // other point lies on one side of its plane, that side being the inside.
  // For points in general position these are the facets around the vertex
  // p_c that qhull would give; a plane several triangles share (coplanar
  // points) counts once. p_c inside the hull: no triangle. Against PCL's
  // ConvexHull on 20 000 random sphere patches: the same validity in all but
  // one case, normals within 2.2 deg (mean 0.0002 deg; docs/RESULTS.md).
  const std::size_t m = pts.size();
  double scale = 0.0;
  for (const auto& p : pts) scale = std::max(scale, (p - p_c).norm());
  const double tol = 1e-9 * scale;
  std::vector<Eigen::Vector3d> faces;  // outward unit normals, one per plane
  for (std::size_t j = 1; j < m; ++j)
    for (std::size_t k = j + 1; k < m; ++k) {
      Eigen::Vector3d n = (pts[j] - p_c).cross(pts[k] - p_c);
      const double len = n.norm();
      if (len < 1e-12 * scale * scale) continue;  // p_c, q_j, q_k collinear
      n /= len;
      bool front = false, back = false;
      for (std::size_t l = 1; l < m && !(front && back); ++l) {
        if (l == j || l == k) continue;
        const double d = n.dot(pts[l] - p_c);
        front = front || d > tol;
        back = back || d < -tol;
      }
      if (front && back) continue;  // points on both sides: not a hull face
      if (front) n = -n;            // outward: away from the others
      if (std::none_of(faces.begin(), faces.end(), [&](const Eigen::Vector3d& f) { return f.dot(n) > 1.0 - 1e-9; }))
        faces.push_back(n);
    }
  if (faces.empty()) return est;  // not on the hull: caller uses the primary velocity
  // ... and p_c must be a vertex, as in qhull's output: a point inside a face or
  // an edge (coplanar with a face's points, as contacts on one flat triangle of
  // a mesh are) has a plane through it that other points lie on. At a vertex
  // the sum of its faces' normals has every other point strictly behind it.
  Eigen::Vector3d cone = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& n : faces) cone += n;
  if (cone.norm() < 1e-9) return est;
  cone.normalize();
  for (std::size_t l = 1; l < m; ++l)
    if (cone.dot(pts[l] - p_c) > -tol) return est;

  // mean of the outward normals of the triangles containing p_c (Fig. 4);
  // faces turned away from the finger (the patch's far side) are skipped
  Eigen::Vector3d facing = Eigen::Vector3d::Zero(), all = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& n : faces) {
    if (n.dot(hint) > 0.0) facing += n;
    all += Oriented(n, hint);
  }
  const Eigen::Vector3d sum = facing.norm() > 1e-9 ? facing : all;
  if (sum.norm() < 1e-9) return est;
  est.valid = est.on_hull = true;
  est.n_W = sum.normalized();
  return est;
}

Eigen::Vector3d ProjectOntoTangentPlane(const Eigen::Vector3d& v, const Eigen::Vector3d& n) {
  const double nn = n.squaredNorm();
  if (nn < 1e-18) return v;
  return v - (v.dot(n) / nn) * n;
}

Eigen::Vector3d ContactStateVelocity(const Eigen::Vector3d& v, const Eigen::Vector3d& n,
                                     double press_speed, bool keep_speed) {
  const Eigen::Vector3d u = n.normalized();
  Eigen::Vector3d t = ProjectOntoTangentPlane(v, u);
  const double nt = t.norm();
  if (keep_speed && nt > 1e-9) t *= v.norm() / nt;
  return t - press_speed * u;
}

}  // namespace tactex::exploration
