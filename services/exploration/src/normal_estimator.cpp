#include "tactex/exploration/normal_estimator.hpp"

#include <Eigen/Eigenvalues>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/surface/convex_hull.h>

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

  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(pts.size());
  for (const auto& p : pts) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::ConvexHull<pcl::PointXYZ> hull;
  hull.setInputCloud(cloud);
  hull.setDimension(3);
  pcl::PointCloud<pcl::PointXYZ> hull_pts;
  std::vector<pcl::Vertices> polygons;
  hull.reconstruct(hull_pts, polygons);
  if (polygons.empty()) return est;

  // find p_c among the hull vertices (float coordinates)
  int vc = -1;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < hull_pts.size(); ++i) {
    const Eigen::Vector3d h(hull_pts[i].x, hull_pts[i].y, hull_pts[i].z);
    centroid += h;
    if (vc < 0 && (h - p_c).squaredNorm() < 1e-12) vc = static_cast<int>(i);
  }
  if (vc < 0) return est;  // not on the hull: caller uses the primary velocity
  centroid /= static_cast<double>(hull_pts.size());

  // mean of the outward normals of the triangles containing p_c (Fig. 4);
  // faces turned away from the finger (the patch's far side) are skipped
  Eigen::Vector3d facing = Eigen::Vector3d::Zero(), all = Eigen::Vector3d::Zero();
  for (const pcl::Vertices& poly : polygons) {
    const auto& v = poly.vertices;
    if (v.size() < 3 || std::find(v.begin(), v.end(), vc) == v.end()) continue;
    const auto P = [&](int k) {
      return Eigen::Vector3d(hull_pts[v[k]].x, hull_pts[v[k]].y, hull_pts[v[k]].z);
    };
    Eigen::Vector3d n = (P(1) - P(0)).cross(P(2) - P(0));
    if (n.norm() < 1e-15) continue;
    n.normalize();
    if (n.dot(P(0) - centroid) < 0.0) n = -n;  // outward of the hull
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
