// The parameters that switch tactex's departures from the paper off (the
// `paper` preset, docs/PAPER.md): each one's effect, and the grid that gives
// the paper's |P_a| on the shipped scenes' estimated boxes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tactex/exploration/control_core.hpp"
#include "tactex/exploration/deadlock_detector.hpp"
#include "tactex/exploration/field.hpp"
#include "tactex/exploration/palm_orientation.hpp"
#include "tactex/exploration/source_model.hpp"

namespace tactex::exploration {
namespace {

using T = DeadlockDetector::Transition;

ObjectEstimate Cube(double e) {
  ObjectEstimate est;
  est.extents = Eigen::Vector3d::Constant(e);
  return est;
}

// steps until a still TCP with the RCPs between nu_rcp2_min and nu_rcp_min
// starts a small reconfiguration
int StepsToSmallStart(DeadlockDetector* d, const DeadlockParams& p) {
  int k = 0;
  while (d->Update(0.0, 0.5 * (p.nu_rcp_min + p.nu_rcp2_min)) != T::kSmallStart && k < 1000) ++k;
  return k;
}

// at the start the filters read 0, a still hand: with no warm-up a moving hand
// starts a large reconfiguration at step 0 unless the filters start moving
TEST(PaperParams, FiltersStartingMovingNeedNoWarmUp) {
  for (bool moving : {false, true}) {
    DeadlockParams p;
    p.warmup_steps = 0;
    p.filters_start_moving = moving;
    DeadlockDetector d(p, 0.04);
    int fired = 0, first = -1;
    for (int k = 0; k < 400; ++k)
      if (d.Update(0.02, 0.03) != T::kNone) {
        ++fired;
        if (first < 0) first = k;
      }
    if (moving) {
      EXPECT_EQ(fired, 0);
    } else {
      EXPECT_EQ(first, 0);
    }
  }
  // a still hand is still found deadlocked, within the filter's decay
  DeadlockParams p;
  p.warmup_steps = 0;
  p.filters_start_moving = true;
  DeadlockDetector d(p, 0.04);
  const int k = StepsToSmallStart(&d, p);
  EXPECT_GT(k, 0);
  EXPECT_LT(k, 100);
}

// max_small_steps = 0: a small reconfiguration ends only when nu_tcp > nu_tcp_max
TEST(PaperParams, SmallReconfigurationWithoutACap) {
  for (int cap : {75, 0}) {
    DeadlockParams p;
    p.warmup_steps = 0;
    p.max_small_steps = cap;
    p.min_small_steps = 30;  // valid with no cap
    ASSERT_NO_THROW(p.Validate());
    DeadlockDetector d(p, 0.04);
    const double rcp = 0.5 * (p.nu_rcp_min + p.nu_rcp2_min);
    ASSERT_LT(StepsToSmallStart(&d, p), 500);
    int end = 1;
    for (; end < 1000; ++end)
      if (d.Update(0.0, rcp) == T::kSmallEnd) break;
    EXPECT_EQ(end, cap == 0 ? 1000 : cap);
    int fast = 1;
    while (d.mode() == DeadlockDetector::Mode::kSmall && d.Update(2.5 * p.nu_tcp_max, rcp) != T::kSmallEnd)
      ASSERT_LT(++fast, 100);
  }
}

// with no attractive source within d_m the palm target falls back to the mean
// of all of P_a, or (the paper) there is none
TEST(PaperParams, PalmFallbackToTheMeanOfPa) {
  const SourceField field(FieldParams{}, Cube(0.1));
  const Eigen::Vector3d far(0.0, 0.0, 1.0);
  Eigen::Vector3d n;
  PalmParams palm;
  ASSERT_TRUE(PalmTarget(field, far, palm, &n));
  EXPECT_LT((n + Eigen::Vector3d::UnitZ()).norm(), 1e-9);
  palm.fallback_to_mean = false;
  EXPECT_FALSE(PalmTarget(field, far, palm, &n));
  EXPECT_TRUE(PalmTarget(field, Eigen::Vector3d(0.0, 0.0, 0.08), palm, &n));  // sources within d_m
}

// clamp_speed off: eq. (2) as written, v = -k_v grad, whatever its length
TEST(PaperParams, UnclampedSpeedIsEquationTwo) {
  const Eigen::Vector3d tip(0.0, 0.0, 0.09);
  for (bool clamp : {true, false}) {
    ExplorationParams p;
    p.velocity.k_v = 1.0;
    p.velocity.clamp_speed = clamp;
    ControlCore core(p, Cube(0.1));
    ControlInput in;
    in.p_tcp_W = Eigen::Vector3d(0.0, 0.0, 0.12);
    in.fingers.push_back({1, 1, tip, Eigen::Vector3d::UnitY()});
    ControlOutput out;
    core.Update(in, &out);
    const Eigen::Vector3d eq2 = -p.velocity.k_v * core.Gradient(tip, core.field().ExplorationGroups());
    ASSERT_GT(eq2.norm(), 2.0 * p.velocity.v_max_rcp);
    if (clamp) {
      EXPECT_NEAR(out.v_rcp_W[0].norm(), p.velocity.v_max_rcp, 1e-12);
      EXPECT_LE(out.v_tcp_W.norm(), p.velocity.v_max_tcp + 1e-12);
    } else {
      EXPECT_LT((out.v_rcp_W[0] - eq2).norm(), 1e-9 * eq2.norm());
      EXPECT_GT(out.v_tcp_W.norm(), p.velocity.v_max_tcp);
    }
  }
}

// a finger in contact on the top face of the box during a small
// reconfiguration: its velocity projected onto the tangent plane (the paper)
// or P_r''s primary velocity
TEST(PaperParams, ProjectionDuringASmallReconfiguration) {
  const Eigen::Vector3d c(0.0, 0.0, 0.05), tip(0.0, 0.0, 0.056);
  double normal_part[2];
  for (int project = 0; project < 2; ++project) {
    ExplorationParams p;
    p.contact.press_speed = 0.0;
    p.contact.keep_speed = false;
    p.contact.project_in_reconfiguration = project == 1;
    ControlCore core(p, Cube(0.1));
    ControlInput touch;  // a patch of the top face felt
    for (int i = -4; i <= 4; ++i)
      for (int j = -4; j <= 4; ++j) touch.contacts.push_back({7, false, Eigen::Vector3d(0.004 * i, 0.004 * j, 0.05)});
    ControlOutput out;
    core.UpdateSources(touch, &out);
    ControlInput in;
    in.reconfiguring = true;
    in.p_tcp_W = Eigen::Vector3d(0.0, 0.0, 0.12);
    in.fingers.push_back({1, 1, tip, Eigen::Vector3d::UnitY()});
    in.contacts.push_back({1, false, c});
    core.Update(in, &out);
    ASSERT_TRUE(out.normals[0].valid);
    normal_part[project] = std::abs(out.v_rcp_W[0].dot(out.normals[0].n_W));
  }
  EXPECT_GT(normal_part[0], 1e-4);
  EXPECT_LT(normal_part[1], 1e-12);
}

// softening 0: the kernel 1/r, finite at a source itself
TEST(PaperParams, ZeroSofteningIsTheHarmonicKernelAndFiniteAtASource) {
  FieldParams f;
  f.softening = 0.0;
  EXPECT_NO_THROW(f.Validate());
  EXPECT_DOUBLE_EQ(HarmonicKernel(0.02, 0.0), 50.0);
  EXPECT_TRUE(std::isfinite(HarmonicKernel(0.0, 0.0)));
  EXPECT_NEAR(HarmonicKernel(0.0, 0.0), 1e6, 1.0);
  PointSet s;
  s.Push(Eigen::Vector3d(0.01, 0.0, 0.0), 1.0);
  s.Push(Eigen::Vector3d(0.0, 0.0, 0.0), 1.0);
  const std::vector<SourceGroup> g = {{&s, 1.0}};
  EXPECT_TRUE(std::isfinite(Potential(Eigen::Vector3d::Zero(), g, 0.0)));
  EXPECT_NEAR(Potential(Eigen::Vector3d(0.0, 0.0, 0.02), g, 0.0), 50.0 + 1.0 / std::sqrt(0.0005), 1e-2);
  EXPECT_TRUE(AnalyticGradient(Eigen::Vector3d::Zero(), g, 0.0).allFinite());
  EXPECT_TRUE(WindowGradient(Eigen::Vector3d(0.004, 0.0, 0.0), g, 0.0, 3, 0.004).allFinite());
  // the guard leaves any softening of 1 um or more unchanged
  EXPECT_EQ(HarmonicKernel(0.0, 0.006), 1.0 / 0.006);
}

// grid_margin: the grid spans the box grown on each side
TEST(PaperParams, GridMarginGrowsTheGridsBox) {
  FieldParams p;
  p.grid_spacing = 0.05;
  p.grid_margin = 0.02;
  const SourceField f(p, Cube(0.1));
  EXPECT_EQ(f.attractive_initial(), 64);  // round(0.14 / 0.05) + 1 = 4 per axis
  double far = 0.0;
  for (const Eigen::Vector3d& a : f.AttractivePoints()) far = std::max(far, a.cwiseAbs().maxCoeff());
  EXPECT_NEAR(far, 0.07, 1e-6);
  EXPECT_FALSE(f.space().Contains(Eigen::Vector3d(0.07, 0.0, 0.0), 0.0));  // the box stays the box
}

}  // namespace
}  // namespace tactex::exploration
