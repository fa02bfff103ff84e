#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tactex/exploration/field.hpp"
#include "tactex/exploration/source_model.hpp"

namespace tactex::exploration {
namespace {

std::vector<SourceGroup> Lone(const PointSet& s, double coeff) { return {{&s, coeff}}; }

// p is one of the points (within tol; attractive sources are stored as float)
bool Holds(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& p, double tol = 1e-6) {
  return std::any_of(points.begin(), points.end(), [&](const Eigen::Vector3d& q) { return (q - p).norm() < tol; });
}

TEST(Field, VelocityPointsTowardLoneAttractiveSource) {
  PointSet a;
  a.Push(Eigen::Vector3d(0.1, 0.05, -0.02));
  const Eigen::Vector3d p(0.0, 0.0, 0.0);
  const auto g = Lone(a, AttractiveCoefficient(1.0, 1.0));
  const Eigen::Vector3d toward = a.At(0).normalized();
  for (const Eigen::Vector3d& grad :
       {AnalyticGradient(p, g, 0.005), WindowGradient(p, g, 0.005, 3, 0.004),
        WindowGradient(p, g, 0.005, 5, 0.002)}) {
    const Eigen::Vector3d v = VelocityFromGradient(grad, 1.0, 10.0);
    EXPECT_GT(v.normalized().dot(toward), 0.999);
  }
}

TEST(Field, VelocityPointsAwayFromLoneRepulsiveSource) {
  PointSet r;
  r.Push(Eigen::Vector3d(0.0, 0.02, 0.01));
  const Eigen::Vector3d p(0.01, -0.01, 0.0);
  const auto g = Lone(r, RepulsiveCoefficient(1.0, 0.5, 1.0));
  const Eigen::Vector3d away = (p - r.At(0)).normalized();
  EXPECT_GT(VelocityFromGradient(AnalyticGradient(p, g, 0.005), 1.0, 10.0).normalized().dot(away), 0.999);
  EXPECT_GT(VelocityFromGradient(WindowGradient(p, g, 0.005, 3, 0.004), 1.0, 10.0).normalized().dot(away), 0.99);
}

TEST(Field, WindowGradientMatchesAnalyticAwayFromSources) {
  PointSet a, r;
  a.Push(Eigen::Vector3d(0.1, 0.0, 0.0));
  a.Push(Eigen::Vector3d(0.0, 0.1, 0.05));
  r.Push(Eigen::Vector3d(-0.05, 0.0, 0.02), 3.0);
  const std::vector<SourceGroup> g{{&a, -0.5}, {&r, 0.2}};
  const Eigen::Vector3d p(0.01, 0.02, 0.0);
  const Eigen::Vector3d ga = AnalyticGradient(p, g, 0.005), gw = WindowGradient(p, g, 0.005, 3, 0.002);
  EXPECT_LT((ga - gw).norm(), 0.01 * ga.norm());
}

// WindowGradient sums eq. (1) at all window points at once (SIMD across the
// points); each point's sum must stay the serial sum Potential computes, bit
// for bit, or every exploration run would change with the CPU's vector width.
TEST(Field, WindowGradientIsTheSlopeOfPotentialBitForBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.08, 0.08);
  PointSet a, r;
  for (int i = 0; i < 217; ++i) a.Push(Eigen::Vector3d(u(rng), u(rng), u(rng)));
  for (int i = 0; i < 93; ++i) r.Push(Eigen::Vector3d(u(rng), u(rng), u(rng)), 1 + i % 4);
  const std::vector<SourceGroup> g{{&a, -1.0 / 217}, {&r, 0.5 / 300}};
  for (int n : {3, 5, 7}) {
    const double h = 0.004;
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    Eigen::Vector3d num = Eigen::Vector3d::Zero();
    double den = 0.0;
    for (int i = -n / 2; i <= n / 2; ++i) {
      den += static_cast<double>(i * i) * h * h;
      for (int j = -n / 2; j <= n / 2; ++j)
        for (int k = -n / 2; k <= n / 2; ++k) {
          if (i == 0 && j == 0 && k == 0) continue;
          const Eigen::Vector3d o(i * h, j * h, k * h);
          num += Potential(p + o, g, 0.006) * o;
        }
    }
    const Eigen::Vector3d expected = num / (den * n * n);
    const Eigen::Vector3d got = WindowGradient(p, g, 0.006, n, h);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(got[c], expected[c]) << "n " << n << " axis " << c;
  }
}

TEST(Field, SpeedIsLimited) {
  const Eigen::Vector3d v = VelocityFromGradient(Eigen::Vector3d(100, 0, 0), 1.0, 0.05);
  EXPECT_NEAR(v.norm(), 0.05, 1e-12);
  EXPECT_LT(v.x(), 0.0);
}

ObjectEstimate Box(double x, double y, double z) {
  ObjectEstimate e;
  e.extents = Eigen::Vector3d(x, y, z);
  return e;
}

TEST(SourceField, GridSpansTheOrientedBox) {
  ObjectEstimate e = Box(0.1, 0.1, 0.1);
  e.center_W = Eigen::Vector3d(0.3, -0.1, 0.2);
  e.orientation_W = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  const SourceField f(FieldParams{}, e);
  for (const auto& p : f.AttractivePoints()) EXPECT_TRUE(f.space().Contains(p, 1e-6));
  EXPECT_LT((f.AttractiveMean() - e.center_W).norm(), 1e-6);
}

TEST(SourceField, EnergyIsPreservedAsSourcesChange) {
  FieldParams p;
  SourceField f(p, Box(0.1, 0.1, 0.1));
  const auto energy = [&](double* attractive, double* repulsive) {
    const auto g = f.ExplorationGroups();
    *attractive = g[0].coeff * g[0].points->TotalWeight();
    *repulsive = g[1].coeff * g[1].points->TotalWeight();
  };
  double ea, er;
  energy(&ea, &er);
  EXPECT_NEAR(ea, -p.C_a, 1e-6);
  EXPECT_EQ(er, 0.0);  // P_r empty
  for (int i = 0; i < 500; ++i) f.AddContact(Eigen::Vector3d(0.04 * std::cos(i * 0.1), 0.04 * std::sin(i * 0.1), std::fmod(0.001 * i, 0.05)));
  EXPECT_GT(f.DeleteAttractiveNear(Eigen::Vector3d(0.05, 0.05, 0.05)), 0);
  energy(&ea, &er);
  EXPECT_NEAR(ea, -p.C_a, 1e-5);
  EXPECT_NEAR(er, p.k_P * p.C_a, 1e-4);  // C_r = k_P C_a, whatever the clustering
  // reconfiguration: P_r' = P_r u P_a carries C_r in total, all repulsive
  const auto g = f.ReconfigurationGroups();
  EXPECT_GT(g[0].coeff, 0.0);
  EXPECT_NEAR(g[0].coeff * g[0].points->TotalWeight() + g[1].coeff * g[1].points->TotalWeight(),
              p.k_P * p.C_a, 1e-4);
}

TEST(SourceField, DeletesAttractiveSourcesWithinDmin) {
  FieldParams p;
  SourceField f(p, Box(0.1, 0.1, 0.1));
  const Eigen::Vector3d corner(0.05, 0.05, 0.05);
  const std::size_t n = f.attractive().size();
  ASSERT_EQ(n, static_cast<std::size_t>(f.attractive_initial()));
  EXPECT_EQ(f.DeleteAttractiveNear(corner + Eigen::Vector3d(p.d_min * 1.01, 0, 0)), 0);
  EXPECT_EQ(f.attractive().size(), n);
  EXPECT_EQ(f.DeleteAttractiveNear(corner + Eigen::Vector3d(p.d_min * 0.99, 0, 0)), 1);
  EXPECT_EQ(f.attractive().size(), n - 1);
  for (const auto& a : f.AttractivePoints()) EXPECT_GT((a - corner).norm(), p.d_min);
}

TEST(SourceField, ContactsOutsideTheExplorationSpaceAreIgnored) {
  FieldParams p;
  SourceField f(p, Box(0.1, 0.1, 0.1));
  EXPECT_TRUE(f.AddContact(Eigen::Vector3d(0.05 + 0.5 * p.exploration_margin, 0, 0)));
  EXPECT_FALSE(f.AddContact(Eigen::Vector3d(0.05 + 2.0 * p.exploration_margin, 0, 0)));
  EXPECT_EQ(f.repulsive().num_raw(), 1u);
}

TEST(SourceField, RefinementAddsCellCentresNearTheFeltSurfaceOnce) {
  FieldParams p;
  p.refine_after_stall_steps = 100;
  p.refine_rounds = 1;
  p.refine_outer_cells = 0;  // the cells of the box only (the outer layer: the next test)
  p.refine_cell_subdivision = 1;
  const ObjectEstimate box = Box(0.1, 0.1, 0.1);
  SourceField f(p, box);
  const std::vector<Eigen::Vector3d> centres = MakeGridCellCentres(box, p.grid_spacing);
  ASSERT_EQ(centres.size(), 125u);  // 6 grid points per axis: 5 cells
  for (const auto& c : centres) EXPECT_TRUE(f.space().Contains(c, 1e-9));
  // a felt patch of the plane z = -0.016: of the cell centres' layers (z = -0.04 .. 0.04 in
  // steps of 0.02) the one at -0.02 lies on it (4 mm), the one at 0 16 mm above it
  std::vector<ContactPoint> felt;
  for (double x = -0.03; x <= 0.03 + 1e-9; x += 0.004)
    for (double y = -0.03; y <= 0.03 + 1e-9; y += 0.004) {
      ContactPoint c;
      c.p_W = Eigen::Vector3d(x, y, -0.016);
      ASSERT_TRUE(f.AddContact(c.p_W));
      felt.push_back(c);
    }
  const Eigen::Vector3d tip(0.0, 0.0, 0.002);  // a fingertip at the centre (0, 0, 0): not added
  const int before = static_cast<int>(f.attractive().size());
  const int added = f.Refine({tip});
  EXPECT_GT(added, 0);
  EXPECT_EQ(static_cast<int>(f.attractive().size()), before + added);
  for (std::size_t i = before; i < f.attractive().size(); ++i) {
    const Eigen::Vector3d a = f.attractive().At(i);
    double d = 1.0;
    for (const auto& c : felt) d = std::min(d, (c.p_W - a).norm());
    EXPECT_GE(d, p.refine_near_min);
    EXPECT_LE(d, p.refine_near_max);
    EXPECT_GE((a - tip).norm(), p.d_min);
  }
  auto added_at = [&](const Eigen::Vector3d& c) {
    for (std::size_t i = before; i < f.attractive().size(); ++i)
      if ((f.attractive().At(i) - c).norm() < 1e-6) return true;  // stored as float
    return false;
  };
  // complete: every centre that qualifies by brute force was added (the voxel lookup misses none)
  for (const auto& c : centres) {
    double d = 1.0;
    for (const auto& k : felt) d = std::min(d, (k.p_W - c).norm());
    const bool qualifies = d >= p.refine_near_min && d <= p.refine_near_max && (c - tip).norm() >= p.d_min;
    EXPECT_EQ(added_at(c), qualifies) << c.transpose() << " nearest contact " << d;
  }
  EXPECT_TRUE(added_at({0.02, 0.02, 0.0})) << "16 mm above the felt patch";
  EXPECT_FALSE(added_at({0.0, 0.0, 0.0})) << "a fingertip is there";
  EXPECT_FALSE(added_at({0.0, 0.0, -0.02})) << "on the felt patch (4 mm)";
  EXPECT_FALSE(added_at({0.0, 0.0, 0.04})) << "far from anything felt";
  EXPECT_EQ(f.Refine({}), 0) << "refines once";
}

TEST(SourceField, AnOuterLayerOfCellsReachesBeyondTheBoxFaces) {
  const ObjectEstimate box = Box(0.1, 0.1, 0.1);  // 6 grid points per axis: 5 cells
  const std::vector<Eigen::Vector3d> inner = MakeGridCellCentres(box, 0.02, 0);
  const std::vector<Eigen::Vector3d> outer = MakeGridCellCentres(box, 0.02, 1);
  ASSERT_EQ(outer.size(), 343u);  // 7 per axis
  int beyond = 0;
  for (const auto& c : outer) {
    const double m = c.cwiseAbs().maxCoeff();
    if (m > 0.05) {
      EXPECT_NEAR(m, 0.06, 1e-9) << "half a spacing beyond a face";
      ++beyond;
    }
  }
  EXPECT_EQ(beyond, 343 - 125);
  for (const auto& c : inner)
    EXPECT_TRUE(Holds(outer, c, 1e-9));

  // subdivided: 14 sub-cells of 1 cm per axis, the outermost centres 1.5 cm beyond the faces
  const std::vector<Eigen::Vector3d> sub = MakeGridCellCentres(box, 0.02, 1, 2);
  ASSERT_EQ(sub.size(), 14u * 14u * 14u);
  double reach = 0.0, gap = 1.0;
  for (const auto& c : sub) {
    reach = std::max(reach, c.cwiseAbs().maxCoeff());
    if (&c != &sub.front()) gap = std::min(gap, (c - sub.front()).norm());
  }
  EXPECT_NEAR(reach, 0.065, 1e-9);
  EXPECT_NEAR(gap, 0.01, 1e-9);

  // a felt rim on the face x = +0.05 (a cylinder's cap seen from its side): only the
  // outer layer has candidates beyond it, 1 cm off the face
  FieldParams p;
  p.refine_after_stall_steps = 100;
  p.refine_rounds = 1;
  p.refine_cell_subdivision = 1;
  std::vector<ContactPoint> felt;
  for (double y = -0.04; y <= 0.04 + 1e-9; y += 0.004) {
    ContactPoint c;
    c.p_W = Eigen::Vector3d(0.045, y, 0.0);
    felt.push_back(c);
  }
  for (int layers : {0, 1}) {
    p.refine_outer_cells = layers;
    SourceField f(p, box);
    for (const auto& c : felt) ASSERT_TRUE(f.AddContact(c.p_W));
    const std::size_t before = f.attractive().size();
    ASSERT_GT(f.Refine({}), 0);
    int outside = 0;
    for (std::size_t i = before; i < f.attractive().size(); ++i) outside += f.attractive().At(i).x() > 0.05;
    if (layers == 0) EXPECT_EQ(outside, 0);
    else EXPECT_GT(outside, 0) << "candidates at x = 0.06 lie 15 mm from the rim";
  }
}

TEST(SourceField, RefinementWithTheDefaultsMatchesABruteForceSearch) {
  // the defaults (outer layer, half-size cells) and contacts that arrive one by
  // one over a curved patch, some outside the exploration space: the centres
  // added are exactly those whose nearest taken contact is in the band
  FieldParams p;
  const ObjectEstimate box = Box(0.1, 0.1, 0.1);
  SourceField f(p, box);
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Eigen::Vector3d> taken;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(g(rng), g(rng), 2.0 + g(rng)).normalized();
    const Eigen::Vector3d c = (i % 50 == 0 ? 0.2 : 0.05) * d;  // every 50th far outside
    if (f.AddContact(c)) taken.push_back(c);
  }
  ASSERT_LT(taken.size(), 400u);
  const Eigen::Vector3d tip(0.0, 0.0, 0.06);
  const std::size_t before = f.attractive().size();
  ASSERT_GT(f.Refine({tip}), 0);
  std::vector<Eigen::Vector3d> added;
  for (std::size_t i = before; i < f.attractive().size(); ++i) added.push_back(f.attractive().At(i));
  std::size_t expected = 0;
  for (const Eigen::Vector3d& c : MakeGridCellCentres(box, p.grid_spacing, p.refine_outer_cells, p.refine_cell_subdivision)) {
    double d = 1.0;
    for (const auto& k : taken) d = std::min(d, (k - c).norm());
    const bool qualifies = d >= p.refine_near_min && d <= p.refine_near_max && (c - tip).norm() >= p.d_min;
    const bool was_added = Holds(added, c);
    EXPECT_EQ(was_added, qualifies) << c.transpose() << " nearest contact " << d;
    expected += qualifies;
  }
  EXPECT_EQ(added.size(), expected);
}

TEST(SourceField, FurtherRefinementRoundsAddWhatTheGrownSurfaceQualifies) {
  FieldParams p;
  p.refine_after_stall_steps = 100;
  p.refine_rounds = 2;
  SourceField f(p, Box(0.1, 0.1, 0.1));
  auto patch = [&](double z) {
    std::vector<ContactPoint> felt;
    for (double x = -0.03; x <= 0.03 + 1e-9; x += 0.004) {
      ContactPoint c;
      c.p_W = Eigen::Vector3d(x, 0.0, z);
      EXPECT_TRUE(f.AddContact(c.p_W));
      felt.push_back(c);
    }
    return felt;
  };
  std::vector<ContactPoint> felt = patch(-0.016);
  const int first = f.Refine({});  // round 1: the centres 16 mm above (z = 0) and beside it
  EXPECT_GT(first, 0);
  EXPECT_FALSE(f.refined());
  const std::vector<ContactPoint> more = patch(0.036);  // the surface felt so far grows upward
  felt.insert(felt.end(), more.begin(), more.end());
  const int before = static_cast<int>(f.attractive().size());
  const int second = f.Refine({});  // round 2: now centres at z = 0.02 / 0.04 qualify too
  EXPECT_GT(second, 0);
  for (std::size_t i = before; i < f.attractive().size(); ++i)
    EXPECT_GT(f.attractive().At(i).z(), 0.01) << "z = 0 and below were added in round 1 already";
  EXPECT_TRUE(f.refined());
  EXPECT_EQ(f.Refine({}), 0) << "two rounds only";
}

TEST(SourceField, NoveltyWeightedMeanLeansToTheLeastExploredSources) {
  // a long box: the sources along its axis; one end felt all over, the other not at all
  ObjectEstimate e = Box(0.02, 0.02, 0.16);
  FieldParams p;
  SourceField f(p, e);
  for (double z = 0.02; z <= 0.08 + 1e-9; z += 0.004)
    for (double x : {-0.01, 0.01}) ASSERT_TRUE(f.AddContact({x, 0.012, z}));
  EXPECT_NEAR(f.AttractiveMean().z(), 0.0, 1e-6) << "the plain mean: the centre";
  EXPECT_LT(f.AttractiveMeanByNovelty(0.025).z(), -0.01) << "toward the unfelt end";
}

TEST(SourceField, RefinedSourcesAreConsumedWithinTheirOwnRadius) {
  FieldParams p;
  p.refine_after_stall_steps = 100;
  p.refine_d_min = 0.008;
  p.refine_cell_subdivision = 1;  // a candidate at the centre (0, 0, 0)
  SourceField f(p, Box(0.1, 0.1, 0.1));
  std::vector<ContactPoint> felt(1);
  felt[0].p_W = Eigen::Vector3d(0.0, 0.0, -0.016);  // the centre (0, 0, 0) lies 16 mm above it
  ASSERT_TRUE(f.AddContact(felt[0].p_W));
  const std::size_t before = f.attractive().size();
  ASSERT_GT(f.Refine({}), 0);
  const std::size_t after = f.attractive().size();
  // 10 mm from the centre: inside d_min (12 mm) but outside refine_d_min (8 mm)
  f.DeleteAttractiveNear({0.0, 0.010, 0.0});
  EXPECT_EQ(f.attractive().size(), after) << "10 mm: outside the refined source's 8 mm (and no grid source within 12 mm)";
  f.DeleteAttractiveNear({0.0, 0.006, 0.0});
  EXPECT_EQ(f.attractive().size(), after - 1) << "6 mm: the refined centre is consumed";
  EXPECT_GE(f.attractive().size(), before);
}

TEST(SourceField, RefinementParametersAreValidated) {
  FieldParams p;
  p.refine_near_min = 0.03;  // above refine_near_max
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = FieldParams{};
  p.refine_after_stall_steps = -1;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

TEST(RepulsiveClusters, CountBoundedByAreaAndWeightsSumToContacts) {
  RepulsiveClusters c(0.01);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (int i = 0; i < 20000; ++i) c.Add(0.05 * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
  EXPECT_EQ(c.num_raw(), 20000u);
  EXPECT_NEAR(c.centroids().TotalWeight(), 20000.0, 1e-3);
  // sphere area / cell^2 ~ 314; shell crossing cells add a factor < 3
  EXPECT_LT(c.num_clusters(), 1000u);
  const auto near = c.Within(Eigen::Vector3d(0.05, 0, 0), 0.02, 10);
  ASSERT_EQ(near.size(), 10u);
  for (std::size_t i = 1; i < near.size(); ++i)
    EXPECT_LE((near[i - 1] - Eigen::Vector3d(0.05, 0, 0)).norm(), (near[i] - Eigen::Vector3d(0.05, 0, 0)).norm());
}

}  // namespace
}  // namespace tactex::exploration
