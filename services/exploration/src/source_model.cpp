#include "tactex/exploration/source_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace tactex::exploration {

// ---------------------------------------------------------------- clusters

RepulsiveClusters::RepulsiveClusters(double cell, double neighbour_radius)
    : cell_(cell), coarse_(neighbour_radius + cell) {}

std::int64_t RepulsiveClusters::KeyOf(const Eigen::Vector3d& p, double cell, int di, int dj, int dk) {
  return Key(static_cast<int>(std::floor(p.x() / cell)) + di,
             static_cast<int>(std::floor(p.y() / cell)) + dj,
             static_cast<int>(std::floor(p.z() / cell)) + dk);
}

std::int64_t RepulsiveClusters::Key(int i, int j, int k) {
  // 21 bits per axis: +-1e6 cells, far beyond any hand workspace
  const auto u = [](int v) { return static_cast<std::int64_t>(v + (1 << 20)) & 0x1FFFFF; };
  return (u(i) << 42) | (u(j) << 21) | u(k);
}

void RepulsiveClusters::Add(const Eigen::Vector3d& p) {
  auto [it, inserted] = index_.try_emplace(KeyOf(p, cell_), static_cast<std::uint32_t>(sum_.size()));
  if (inserted) {
    // the centroid stays inside its cell, so within one cell of this point:
    // coarse cells of edge radius + cell find it from any query in 3x3x3
    coarse_index_[KeyOf(p, coarse_)].push_back(it->second);
    sum_.push_back(p);
    set_.Push(p, 1.0);
  } else {
    const std::uint32_t c = it->second;
    sum_[c] += p;
    const double count = set_.w[c] + 1.0;
    set_.Set(c, sum_[c] / count, count);
  }
  ++raw_;
}

void RepulsiveClusters::Clear() {
  index_.clear();
  coarse_index_.clear();
  sum_.clear();
  set_.Clear();
  raw_ = 0;
}

std::vector<Eigen::Vector3d> RepulsiveClusters::Within(const Eigen::Vector3d& p, double radius,
                                                       int max_count) const {
  std::vector<std::pair<double, Eigen::Vector3d>> found;
  const double r2 = radius * radius;
  const int r = static_cast<int>(std::ceil((radius + cell_) / coarse_));
  for (int i = -r; i <= r; ++i)
    for (int j = -r; j <= r; ++j)
      for (int k = -r; k <= r; ++k) {
        const auto it = coarse_index_.find(KeyOf(p, coarse_, i, j, k));
        if (it == coarse_index_.end()) continue;
        for (std::uint32_t c : it->second) {
          const Eigen::Vector3d q = set_.At(c);
          const double d2 = (q - p).squaredNorm();
          if (d2 < r2) found.emplace_back(d2, q);
        }
      }
  const auto by_distance = [](const auto& a, const auto& b) { return a.first < b.first; };
  if (static_cast<int>(found.size()) > max_count) {
    std::nth_element(found.begin(), found.begin() + max_count, found.end(), by_distance);
    found.resize(max_count);
  }
  std::sort(found.begin(), found.end(), by_distance);
  std::vector<Eigen::Vector3d> out;
  out.reserve(found.size());
  for (const auto& f : found) out.push_back(f.second);
  return out;
}

// ---------------------------------------------------------------- space

bool ExplorationSpace::Contains(const Eigen::Vector3d& p_W, double margin) const {
  const Eigen::Vector3d p_B = X_WB.inverse() * p_W;
  return (p_B.cwiseAbs().array() <= (half_extents.array() + margin)).all();
}

namespace {

// the estimated box's frame
Eigen::Isometry3d BoxFrame(const ObjectEstimate& est) {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = est.orientation_W.normalized().toRotationMatrix();
  X_WB.translation() = est.center_W;
  return X_WB;
}

// per axis round(e / spacing) + 1 grid points spanning the box (paper IV.A)
int GridPoints(const ObjectEstimate& est, double spacing, int axis) {
  return static_cast<int>(std::lround(est.extents[axis] / spacing)) + 1;
}

}  // namespace

std::vector<Eigen::Vector3d> MakeAttractiveGrid(const ObjectEstimate& est, double spacing) {
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = GridPoints(est, spacing, a);
  const Eigen::Isometry3d X_WB = BoxFrame(est);
  std::vector<Eigen::Vector3d> grid;
  grid.reserve(static_cast<std::size_t>(n[0] * n[1] * n[2]));
  const auto coord = [&](int a, int i) {
    return n[a] == 1 ? 0.0 : -0.5 * est.extents[a] + est.extents[a] * i / (n[a] - 1);
  };
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k)
        grid.push_back(X_WB * Eigen::Vector3d(coord(0, i), coord(1, j), coord(2, k)));
  return grid;
}

std::vector<Eigen::Vector3d> MakeGridCellCentres(const ObjectEstimate& est, double spacing,
                                                int outer_cells, int subdivision) {
  // the grid's axis a has points[a] points (MakeAttractiveGrid), so points[a] - 1
  // cells, plus outer_cells layers of cells of the same size outside the box on
  // either side; each cell split into subdivision^3 equal ones; an axis of one
  // point keeps that point
  int points[3], lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    points[a] = GridPoints(est, spacing, a);
    lo[a] = points[a] == 1 ? 0 : -outer_cells * subdivision;
    hi[a] = points[a] == 1 ? 1 : (points[a] - 1 + outer_cells) * subdivision;
  }
  const Eigen::Isometry3d X_WB = BoxFrame(est);
  const auto coord = [&](int a, int i) {
    return points[a] == 1 ? 0.0
                          : -0.5 * est.extents[a] + est.extents[a] * (i + 0.5) / ((points[a] - 1) * subdivision);
  };
  std::vector<Eigen::Vector3d> c;
  c.reserve(static_cast<std::size_t>((hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2])));
  for (int i = lo[0]; i < hi[0]; ++i)
    for (int j = lo[1]; j < hi[1]; ++j)
      for (int k = lo[2]; k < hi[2]; ++k) c.push_back(X_WB * Eigen::Vector3d(coord(0, i), coord(1, j), coord(2, k)));
  return c;
}

// ---------------------------------------------------------------- field

SourceField::SourceField(const FieldParams& params, const ObjectEstimate& est,
                         double neighbour_radius)
    : params_(params), repulsive_(params.cluster_cell, neighbour_radius) {
  params_.Validate();
  est.Validate();
  space_.X_WB = BoxFrame(est);
  space_.half_extents = 0.5 * est.extents;
  // the grid's box: the estimate grown by grid_margin on each side
  ObjectEstimate grid_box = est;
  grid_box.extents += Eigen::Vector3d::Constant(2.0 * params_.grid_margin);
  for (const Eigen::Vector3d& p : MakeAttractiveGrid(grid_box, params_.grid_spacing)) {
    attractive_.Push(p, 1.0);
    delete_r2_.push_back(params_.d_min * params_.d_min);
  }
  attractive_initial_ = static_cast<int>(attractive_.size());
  if (params_.refine_after_stall_steps > 0) {
    const double h = params_.refine_near_max;
    for (const Eigen::Vector3d& c : MakeGridCellCentres(grid_box, params_.grid_spacing, params_.refine_outer_cells,
                                                        params_.refine_cell_subdivision)) {
      candidate_voxels_[RepulsiveClusters::KeyOf(c, h)].push_back(static_cast<std::uint32_t>(candidates_.size()));
      candidates_.push_back({c, std::numeric_limits<double>::infinity(), false});
    }
  }
}

int SourceField::Refine(const std::vector<Eigen::Vector3d>& fingertips_W) {
  if (refined()) return 0;
  ++rounds_;
  const double lo2 = params_.refine_near_min * params_.refine_near_min;
  const double hi2 = params_.refine_near_max * params_.refine_near_max;
  const double dmin2 = params_.d_min * params_.d_min;
  const double r = params_.refine_d_min > 0.0 ? params_.refine_d_min : params_.d_min;
  int added = 0;
  for (Candidate& c : candidates_) {
    // near the surface felt so far, but not on a spot already touched
    if (c.added || c.nearest2 < lo2 || c.nearest2 > hi2) continue;
    bool free = true;
    for (const Eigen::Vector3d& f : fingertips_W) free = free && (f - c.p_W).squaredNorm() >= dmin2;
    if (!free) continue;
    attractive_.Push(c.p_W, 1.0);
    delete_r2_.push_back(r * r);
    c.added = true;
    ++added;
  }
  attractive_refined_ += added;
  if (refined()) {  // the last round: nothing reads the candidates again
    candidates_.clear();
    candidate_voxels_.clear();
  }
  return added;
}

bool SourceField::AddContact(const Eigen::Vector3d& p_W) {
  if (!p_W.allFinite() || !space_.Contains(p_W, params_.exploration_margin)) return false;
  repulsive_.Add(p_W);
  // a centre whose nearest contact is within refine_near_max lies in this
  // contact's voxel or a neighbouring one
  if (!candidates_.empty())
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dk = -1; dk <= 1; ++dk) {
          const auto it = candidate_voxels_.find(RepulsiveClusters::KeyOf(p_W, params_.refine_near_max, di, dj, dk));
          if (it == candidate_voxels_.end()) continue;
          for (std::uint32_t k : it->second) {
            Candidate& c = candidates_[k];
            c.nearest2 = std::min(c.nearest2, (p_W - c.p_W).squaredNorm());
          }
        }
  return true;
}

int SourceField::DeleteAttractiveNear(const Eigen::Vector3d& p_W) {
  int deleted = 0;
  for (std::size_t i = 0; i < attractive_.size();) {
    if ((attractive_.At(i) - p_W).squaredNorm() < delete_r2_[i]) {
      attractive_.SwapRemove(i);
      delete_r2_[i] = delete_r2_.back();
      delete_r2_.pop_back();
      ++deleted;
    } else {
      ++i;
    }
  }
  return deleted;
}

std::vector<SourceGroup> SourceField::ExplorationGroups() const {
  // energy preservation (IV.B): c_a = C_a/|P_a|, c_r = C_r/|P_r|, C_r = k_P C_a
  const double n_a = static_cast<double>(attractive_.size());
  const double n_r = static_cast<double>(repulsive_.num_raw());
  return {{&attractive_, AttractiveCoefficient(params_.C_a, n_a)},
          {&repulsive_.centroids(), RepulsiveCoefficient(params_.C_a, params_.k_P, n_r)}};
}

std::vector<SourceGroup> SourceField::ReconfigurationGroups() const {
  // IV.E: P_r' = P_r u P_a, every source repulsive, energy C_r over |P_r'|
  const double n = static_cast<double>(attractive_.size() + repulsive_.num_raw());
  const double c = RepulsiveCoefficient(params_.C_a, params_.k_P, n);
  return {{&attractive_, c}, {&repulsive_.centroids(), c}};
}

Eigen::Vector3d SourceField::AttractiveMean() const {
  if (attractive_.size() == 0) return space_.X_WB.translation();
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < attractive_.size(); ++i) s += attractive_.At(i);
  return s / static_cast<double>(attractive_.size());
}

Eigen::Vector3d SourceField::AttractiveMeanByNovelty(double cap) const {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  double w_sum = 0.0;
  for (std::size_t i = 0; i < attractive_.size(); ++i) {
    const Eigen::Vector3d a = attractive_.At(i);
    const std::vector<Eigen::Vector3d> near = repulsive_.Within(a, cap, 1);
    const double w = near.empty() ? cap : (near[0] - a).norm();
    s += w * a;
    w_sum += w;
  }
  if (w_sum <= 0.0) return AttractiveMean();
  return s / w_sum;
}

bool SourceField::AttractiveMeanWithin(const Eigen::Vector3d& p_W, double d,
                                       Eigen::Vector3d* out) const {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  int n = 0;
  for (std::size_t i = 0; i < attractive_.size(); ++i) {
    const Eigen::Vector3d a = attractive_.At(i);
    if ((a - p_W).norm() < d) {
      s += a;
      ++n;
    }
  }
  if (n == 0) return false;
  *out = s / n;
  return true;
}

std::vector<Eigen::Vector3d> SourceField::AttractivePoints() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(attractive_.size());
  for (std::size_t i = 0; i < attractive_.size(); ++i) out.push_back(attractive_.At(i));
  return out;
}

}  // namespace tactex::exploration
