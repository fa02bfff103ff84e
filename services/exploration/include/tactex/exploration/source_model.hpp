#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "tactex/exploration/field.hpp"
#include "tactex/exploration/params.hpp"
#include "tactex/exploration/types.hpp"

namespace tactex::exploration {

/// P_r clustered incrementally in Euclidean space (paper IV.B, "for
/// computational reasons"): a voxel hash of cells of edge `cell`, each holding
/// the centroid of its raw contacts and their count as weight. The cluster
/// count is bounded by the explored surface area / cell^2, not by contacts.
class RepulsiveClusters {
 public:
  /// cell: cluster edge [m]; neighbour_radius: the largest radius Within()
  /// is asked for (sizes a coarse index so a query touches 27 coarse cells).
  RepulsiveClusters(double cell, double neighbour_radius = 0.025);
  void Add(const Eigen::Vector3d& p_W);
  void Clear();
  const PointSet& centroids() const { return set_; }
  std::size_t num_clusters() const { return set_.size(); }
  std::size_t num_raw() const { return raw_; }
  /// Centroids within radius of p, nearest first, at most max_count.
  std::vector<Eigen::Vector3d> Within(const Eigen::Vector3d& p_W, double radius, int max_count) const;
  /// Key of the voxel of edge cell holding p, shifted by (di, dj, dk) voxels.
  static std::int64_t KeyOf(const Eigen::Vector3d& p, double cell, int di = 0, int dj = 0, int dk = 0);

 private:
  static std::int64_t Key(int i, int j, int k);
  double cell_;
  double coarse_;
  std::unordered_map<std::int64_t, std::uint32_t> index_;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> coarse_index_;
  std::vector<Eigen::Vector3d> sum_;
  PointSet set_;
  std::size_t raw_ = 0;
};

/// The exploration space (paper IV.A): the oriented estimated box and the
/// uniform grid of attractive sources over it.
struct ExplorationSpace {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< box frame
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  bool Contains(const Eigen::Vector3d& p_W, double margin) const;
};

/// The attractive grid over the box: per axis round(e / spacing) + 1 points
/// spanning it (one at the centre for an extent below spacing / 2).
std::vector<Eigen::Vector3d> MakeAttractiveGrid(const ObjectEstimate& est, double spacing);
/// The centres of that grid's cells (per axis the midpoints of neighbouring
/// grid points; the centre for an axis with one point), with outer_cells
/// layers of cells of the same size outside the box, each cell split into
/// subdivision^3 equal cells whose centres are returned.
std::vector<Eigen::Vector3d> MakeGridCellCentres(const ObjectEstimate& est, double spacing,
                                                int outer_cells = 0, int subdivision = 1);

/// State of the dynamic potential field (paper IV.B): P_a and clustered P_r.
class SourceField {
 public:
  SourceField(const FieldParams& params, const ObjectEstimate& est,
              double neighbour_radius = 0.025);

  const ExplorationSpace& space() const { return space_; }
  const PointSet& attractive() const { return attractive_; }
  const RepulsiveClusters& repulsive() const { return repulsive_; }
  int attractive_initial() const { return attractive_initial_; }
  /// sources the refinement rounds added to the grid's (IV.B)
  int attractive_refined() const { return attractive_refined_; }

  /// Adds a repulsive source when p lies inside the exploration space.
  bool AddContact(const Eigen::Vector3d& p_W);
  /// Deletes every attractive source closer than d_min to p; returns how many.
  int DeleteAttractiveNear(const Eigen::Vector3d& p_W);
  /// Grid refinement (FieldParams::refine_*): adds the cell centres whose
  /// nearest contact (of those AddContact took) lies in [refine_near_min,
  /// refine_near_max] and that are d_min or farther from every fingertip;
  /// returns how many. Each call is one of refine_rounds rounds (a centre is
  /// added at most once); later calls add nothing. O(centres) per round:
  /// AddContact keeps each centre's nearest distance up to date (the centres
  /// within refine_near_max of the contact, through a voxel hash) until the
  /// last round, which frees them.
  int Refine(const std::vector<Eigen::Vector3d>& fingertips_W);
  bool refined() const { return rounds_ >= params_.refine_rounds; }

  /// Groups for eq. (1) in exploration: P_a with c_a, P_r with c_r.
  std::vector<SourceGroup> ExplorationGroups() const;
  /// Groups for reconfiguration (IV.E): P_r' = P_r u P_a, all repulsive.
  std::vector<SourceGroup> ReconfigurationGroups() const;
  /// Mean of the remaining attractive sources (the box centre if none).
  Eigen::Vector3d AttractiveMean() const;
  /// Their mean weighted by each one's distance to the nearest contact
  /// cluster, capped at cap (the box centre if none).
  Eigen::Vector3d AttractiveMeanByNovelty(double cap) const;
  /// Centre of mass of the attractive sources within d of p; false if none.
  bool AttractiveMeanWithin(const Eigen::Vector3d& p_W, double d, Eigen::Vector3d* out) const;
  std::vector<Eigen::Vector3d> AttractivePoints() const;

 private:
  FieldParams params_;
  ExplorationSpace space_;
  PointSet attractive_;
  RepulsiveClusters repulsive_;
  int attractive_initial_ = 0;
  int attractive_refined_ = 0;
  std::vector<double> delete_r2_;  ///< per attractive source: squared consumption radius
  /// Refinement candidates: the cell centres, each one's squared distance to
  /// the nearest contact within refine_near_max (else infinity), whether it
  /// was added, and the centres by voxel of edge refine_near_max
  struct Candidate {
    Eigen::Vector3d p_W;
    double nearest2;
    bool added;
  };
  std::vector<Candidate> candidates_;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> candidate_voxels_;
  int rounds_ = 0;
};

}  // namespace tactex::exploration
