// Normal estimation, tangent projection, velocity decomposition, coupling,
// deadlock detection and parameter validation: the pure parts of IV.C-IV.G.
#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "tactex/exploration/control_core.hpp"
#include "tactex/exploration/coupling.hpp"
#include "tactex/exploration/deadlock_detector.hpp"
#include "tactex/exploration/normal_estimator.hpp"
#include "tactex/exploration/params.hpp"
#include "tactex/exploration/velocity_decomposition.hpp"

namespace tactex::exploration {
namespace {

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

TEST(NormalEstimator, PointsOnAPlaneGiveThePlaneNormal) {
  const Eigen::Vector3d n(0.2, -0.3, 0.9);
  const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.normalized().cross(t1);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  const Eigen::Vector3d pc(0.1, 0.0, 0.05);
  std::vector<Eigen::Vector3d> nb;
  for (int i = 0; i < 20; ++i) nb.push_back(pc + u(rng) * t1 + u(rng) * t2);
  const NormalEstimate e = EstimateContactNormal(pc, nb, n);
  ASSERT_TRUE(e.valid);
  EXPECT_LT(AngleDeg(e.n_W, n), 1.0);
  // the orientation follows the hint (the finger's side)
  EXPECT_LT(AngleDeg(EstimateContactNormal(pc, nb, -n).n_W, -n), 1.0);
}

TEST(NormalEstimator, NoisyPlaneWithinAFewDegrees) {
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.02, 0.02), z(-0.0002, 0.0002);
  const Eigen::Vector3d pc(0.0, 0.0, 0.0002);  // slightly proud: on the upper hull
  std::vector<Eigen::Vector3d> nb;
  for (int i = 0; i < 24; ++i) nb.emplace_back(u(rng), u(rng), z(rng));
  const NormalEstimate e = EstimateContactNormal(pc, nb, n);
  ASSERT_TRUE(e.valid);
  EXPECT_LT(AngleDeg(e.n_W, n), 5.0);
}

TEST(NormalEstimator, PointsOnASphereGiveTheRadialNormal) {
  const double r = 0.05;
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector3d dir = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d pc = r * dir;
    std::vector<Eigen::Vector3d> nb;
    while (nb.size() < 20) {
      const Eigen::Vector3d q = r * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      if ((q - pc).norm() < 0.025) nb.push_back(q);
    }
    // the finger is outside the sphere, a little beyond the contact
    const NormalEstimate e = EstimateContactNormal(pc, nb, 1.01 * pc - pc);
    ASSERT_TRUE(e.valid);
    EXPECT_TRUE(e.on_hull);
    EXPECT_LT(AngleDeg(e.n_W, dir), 5.0) << "trial " << trial;
  }
}

TEST(NormalEstimator, TooFewSourcesOrInsideTheHullGiveNoNormal) {
  const Eigen::Vector3d pc(0, 0, 0);
  std::vector<Eigen::Vector3d> three{{0.01, 0, 0}, {0, 0.01, 0}, {0, 0, 0.01}};
  EXPECT_FALSE(EstimateContactNormal(pc, three, Eigen::Vector3d::UnitZ()).valid);
  // p_c at the centre of a cube of sources is not a hull vertex
  std::vector<Eigen::Vector3d> cube;
  for (int i = 0; i < 8; ++i)
    cube.emplace_back(i & 1 ? 0.01 : -0.01, i & 2 ? 0.01 : -0.01, i & 4 ? 0.01 : -0.01);
  const NormalEstimate e = EstimateContactNormal(pc, cube, Eigen::Vector3d::UnitZ());
  EXPECT_FALSE(e.valid);
  EXPECT_FALSE(e.on_hull);
}

TEST(NormalEstimator, ACubeCornerGivesTheMeanOfItsThreeFaces) {
  // p_c at a corner of a cube of sources: its hull faces are three squares
  // (four coplanar points each), each counted once however it is triangulated
  std::vector<Eigen::Vector3d> others;
  for (int i = 1; i < 8; ++i) others.emplace_back(i & 1 ? -0.02 : 0.0, i & 2 ? -0.02 : 0.0, i & 4 ? -0.02 : 0.0);
  const NormalEstimate e = EstimateContactNormal(Eigen::Vector3d::Zero(), others, Eigen::Vector3d(1, 1, 1));
  ASSERT_TRUE(e.valid);
  EXPECT_TRUE(e.on_hull);
  EXPECT_EQ(e.num_points, 8);
  EXPECT_LT((e.n_W - Eigen::Vector3d(1, 1, 1).normalized()).norm(), 1e-9);
}

TEST(NormalEstimator, AnApexGivesTheMeanOfTheFacesAroundIt) {
  // p_c the apex of a pyramid over a regular hexagon, turned: the six faces
  // around it average to the axis; the base is not one of p_c's triangles
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  const Eigen::Vector3d apex(0.1, -0.2, 0.3), axis = R * Eigen::Vector3d::UnitZ();
  std::vector<Eigen::Vector3d> base;
  for (int k = 0; k < 6; ++k) {
    const double a = k * M_PI / 3.0;
    base.push_back(apex + R * Eigen::Vector3d(0.02 * std::cos(a), 0.02 * std::sin(a), -0.008));
  }
  // a hint off the axis (the finger's side) changes nothing: every face is on it
  const NormalEstimate e = EstimateContactNormal(apex, base, axis + 0.3 * R * Eigen::Vector3d::UnitX());
  ASSERT_TRUE(e.valid);
  EXPECT_LT(std::acos(std::min(1.0, e.n_W.dot(axis))), 1e-6);
  // the apex pushed below the base's plane is inside the hull of the rest plus a point under it
  std::vector<Eigen::Vector3d> closed = base;
  closed.push_back(apex - 0.02 * axis);
  EXPECT_FALSE(EstimateContactNormal(apex - 0.012 * axis, closed, axis).valid);
}

TEST(NormalEstimator, ProjectionLiesInTheTangentPlane) {
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d v(g(rng), g(rng), g(rng));
    const Eigen::Vector3d t = ProjectOntoTangentPlane(v, n);
    EXPECT_NEAR(t.dot(n), 0.0, 1e-12);
    EXPECT_LT((v - t).cross(n).norm(), 1e-12);  // only the normal part removed
  }
}

TEST(NormalEstimator, ContactStateSlidesInTheTangentPlaneAndPresses) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d v(g(rng), g(rng), g(rng));
    const Eigen::Vector3d t = ProjectOntoTangentPlane(v, n);
    // the paper's literal projection, plus the press along -n
    const Eigen::Vector3d plain = ContactStateVelocity(v, 2.0 * n, 0.006, false);
    EXPECT_NEAR(plain.dot(n), -0.006, 1e-12);
    EXPECT_LT((plain + 0.006 * n - t).norm(), 1e-12);
    // keep_speed: same direction in the plane, the primary speed
    const Eigen::Vector3d kept = ContactStateVelocity(v, n, 0.006, true);
    EXPECT_NEAR(kept.dot(n), -0.006, 1e-12);
    const Eigen::Vector3d slide = kept + 0.006 * n;
    EXPECT_NEAR(slide.norm(), v.norm(), 1e-12);
    EXPECT_GT(slide.normalized().dot(t.normalized()), 1.0 - 1e-12);
  }
  // a primary velocity straight into the surface has no direction to slide in
  const Eigen::Vector3d n(0, 0, 1);
  EXPECT_LT((ContactStateVelocity(Eigen::Vector3d(0, 0, -0.05), n, 0.0, true)).norm(), 1e-12);
}

// Late in a run only the attractive sources inside the object remain, and
// their mean is the object's centre. The small reconfiguration's TCP goal
// taken literally at that mean pulls the palm onto the object; placed around
// the object (at the TCP's distance) it leaves the TCP to P_r', which pushes
// it off.
TEST(Reconfiguration, TcpGoalAroundTheObjectDoesNotPullThePalmOntoIt) {
  ObjectEstimate est;
  est.extents = Eigen::Vector3d::Constant(0.1);
  const Eigen::Vector3d tcp(0.0, 0.0, 0.09);
  double inward[2];
  for (int around = 0; around < 2; ++around) {
    ExplorationParams p;
    p.deadlock.tcp_goal_around_object = around == 1;
    ControlCore core(p, est);
    // consume every source but the ones within 3 cm of the centre
    ControlInput consume;
    const PointSet& a = core.field().attractive();
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a.At(i).norm() > 0.03) consume.fingers.push_back({0, 0, a.At(i), Eigen::Vector3d::UnitY()});
    ControlOutput out;
    core.UpdateSources(consume, &out);
    ASSERT_GT(core.field().attractive().size(), 0u);
    ASSERT_LT(core.field().AttractiveMean().norm(), 1e-9);
    ControlInput in;
    in.reconfiguring = true;
    in.p_tcp_W = tcp;
    core.Update(in, &out);
    inward[around] = -out.v_tcp_W.dot(tcp.normalized());
  }
  EXPECT_GT(inward[0], 0.0) << "the literal goal pulls the TCP toward the object";
  EXPECT_LT(inward[1], 0.0) << "around the object, the TCP is pushed off";
}

// palm.yield_in_contact: with a palm pad touching, the TCP velocity keeps no
// part along the palm normal (into the object); without contact, or with the
// option off, it is the fingers' weighted velocity unchanged.
TEST(PalmYield, TheTcpDoesNotPushATouchingPalmIntoTheObject) {
  ObjectEstimate est;
  est.extents = Eigen::Vector3d::Constant(0.1);
  ControlInput in;
  in.p_tcp_W = Eigen::Vector3d(0.0, 0.0, 0.12);
  in.fingers.push_back({1, 1, Eigen::Vector3d(0.02, 0.0, 0.09), Eigen::Vector3d::UnitY()});
  in.fingers.push_back({2, 2, Eigen::Vector3d(-0.02, 0.0, 0.09), Eigen::Vector3d::UnitY()});
  const auto v_tcp = [&](bool yield, bool palm_contact, const Eigen::Vector3d& n) {
    ExplorationParams p;
    p.palm.yield_in_contact = yield;
    ControlCore core(p, est);
    ControlInput i = in;
    i.palm_n_W = n;
    if (palm_contact) i.contacts.push_back({5, true, Eigen::Vector3d(0.0, 0.0, 0.11)});
    ControlOutput out;
    core.Update(i, &out);
    return out.v_tcp_W;
  };
  const Eigen::Vector3d free = v_tcp(false, false, Eigen::Vector3d::Zero());
  ASSERT_GT(free.norm(), 1e-4);
  const Eigen::Vector3d n = (free + Eigen::Vector3d(free.y(), -free.x(), 0.0)).normalized();
  ASSERT_GT(free.dot(n), 0.0);
  EXPECT_NEAR(v_tcp(true, true, n).dot(n), 0.0, 1e-12);
  EXPECT_LT((v_tcp(true, true, n) - (free - free.dot(n) * n)).norm(), 1e-12);
  EXPECT_LT((v_tcp(true, false, n) - free).norm(), 1e-12);   // no palm contact
  EXPECT_LT((v_tcp(false, true, n) - free).norm(), 1e-12);   // option off
  EXPECT_LT((v_tcp(true, true, -n) - free).norm(), 1e-12);   // moving away: kept
}

TEST(VelocityDecomposition, SplitsAgainstTheFingerPlane) {
  const Eigen::Vector3d axis(0.0, 2.0, 0.0);  // unnormalised joint axis
  const Eigen::Vector3d v(0.3, -0.4, 0.5);
  const DecomposedVelocity d = Decompose(v, axis);
  EXPECT_LT((d.v_cs + d.v_cs_perp - v).norm(), 1e-12);
  EXPECT_NEAR(d.v_cs.y(), 0.0, 1e-12);
  EXPECT_NEAR(d.v_cs_perp.x(), 0.0, 1e-12);
  EXPECT_NEAR(d.v_cs_perp.y(), -0.4, 1e-12);
}

TEST(VelocityDecomposition, TcpFollowsTheHeavierFingers) {
  // thumb/index/middle push +x, ring/little push -x
  std::vector<DecomposedVelocity> parts(5);
  for (int i = 0; i < 5; ++i) parts[i].v_cs = Eigen::Vector3d(i < 3 ? 0.01 : -0.01, 0, 0);
  const VelocityParams p;
  const std::vector<double> w(p.finger_weights.begin(), p.finger_weights.end());
  EXPECT_GT(TcpVelocity(parts, w, 1.0, 1.0).x(), 0.0);
  // k_c scales the two column blocks separately
  std::vector<DecomposedVelocity> perp(5);
  for (auto& q : perp) q.v_cs_perp = Eigen::Vector3d(0, 0, 0.01);
  EXPECT_NEAR(TcpVelocity(perp, w, 1.0, 0.5).z(), 0.005, 1e-12);
  EXPECT_NEAR(TcpVelocity(perp, w, 1.0, 0.0).norm(), 0.0, 1e-15);
}

TEST(Coupling, SignsAndLimits) {
  CouplingParams p;
  p.omega_max = 0.5;
  p.gamma_max = 0.5;
  p.F0 = 0.3;
  Eigen::VectorXd gamma(4), k(4);
  gamma << 0.0, 0.2, 0.4, 2.0;  // mean 0.65
  k << 1.0, 1.0, 0.0, 1.0;
  const CouplingOutput o = CouplingVelocities(gamma, k, p);
  EXPECT_GT(o.omega[0], 0.0);  // below the mean: driven up
  EXPECT_GT(o.omega[1], 0.0);
  EXPECT_EQ(o.omega[2], 0.0);  // k_j = 0: uncoupled
  EXPECT_LT(o.omega[3], 0.0);  // above the mean: driven down
  // |e| = 1.35/0.5 > 1 saturates at omega_max and F0
  EXPECT_NEAR(o.omega[3], -p.omega_max, 1e-12);
  EXPECT_NEAR(o.max_effort[3], p.F0, 1e-12);
  for (int j = 0; j < 4; ++j) {
    EXPECT_LE(std::abs(o.omega[j]), p.omega_max + 1e-12);
    EXPECT_GT(o.max_effort[j], 0.0);
    EXPECT_LE(o.max_effort[j], p.F0 + 1e-12);
  }
  // larger error, larger speed (F strictly increasing)
  EXPECT_GT(o.omega[0], o.omega[1]);
  EXPECT_LT(CouplingShape(0.2, 2.0), CouplingShape(0.3, 2.0));
  EXPECT_EQ(CouplingShape(0.0, 1.0), 0.0);
  EXPECT_EQ(CouplingShape(1.0, 1.0), 1.0);
  // equal angles: at rest
  const CouplingOutput z = CouplingVelocities(Eigen::VectorXd::Constant(8, 0.3), Eigen::VectorXd::Ones(8), p);
  EXPECT_LT(z.omega.cwiseAbs().maxCoeff(), 1e-12);
}

using T = DeadlockDetector::Transition;

TEST(DeadlockDetector, FiresOnAStalledTraceNotOnAMovingOne) {
  const DeadlockParams p;
  DeadlockDetector moving(p, 0.04), stalled(p, 0.04);
  int fired_moving = 0, first_stall = -1;
  for (int k = 0; k < 400; ++k) {
    if (moving.Update(0.02 + 0.01 * std::sin(0.1 * k), 0.03) != T::kNone) ++fired_moving;
    // moves for 100 steps, then the hand clings: tiny speeds (above nu_rcp2_min)
    const bool stall = k >= 100;
    const T t = stalled.Update(stall ? 0.0005 : 0.02, stall ? 0.002 : 0.03);
    if (t == T::kSmallStart && first_stall < 0) first_stall = k;
  }
  EXPECT_EQ(fired_moving, 0);
  EXPECT_GT(first_stall, 100);
  EXPECT_LT(first_stall, 200);
}

// a fingertip jittering 2 mm back and forth each period while the TCP creeps:
// instantaneous speed 0.05 m/s, no progress; the windowed meter sees it still
TEST(SpeedMeter, JitterInPlaceReadsStillAndSteadyMotionKeepsItsSpeed) {
  SpeedMeter instant(1), windowed(12);
  const double dt = 0.04;
  double tcp = -1, rcp = -1, tcp12 = -1, rcp12 = -1;
  std::vector<Eigen::Vector3d> p(2);
  for (int k = 0; k < 40; ++k) {
    p[0] = Eigen::Vector3d((k % 2) * 0.002, 0, 0);       // jitter
    p[1] = Eigen::Vector3d(0, 0, 0.0001 * k);             // TCP at 2.5 mm/s
    const bool a = instant.Update(p, dt, &tcp, &rcp), b = windowed.Update(p, dt, &tcp12, &rcp12);
    EXPECT_EQ(a, k > 0);
    EXPECT_EQ(b, k > 0);
  }
  EXPECT_NEAR(rcp, 0.05, 1e-9);
  EXPECT_LT(rcp12, 0.002 / (11 * dt) + 1e-9);  // at most one jitter amplitude over the window
  EXPECT_NEAR(tcp, 0.0025, 1e-9);
  EXPECT_NEAR(tcp12, 0.0025, 1e-9);
  // steady sliding at 0.03 m/s reads the same through either
  for (int k = 0; k < 20; ++k) {
    p[0] = Eigen::Vector3d(0.0012 * k, 0, 0);
    instant.Update(p, dt, &tcp, &rcp);
    windowed.Update(p, dt, &tcp12, &rcp12);
  }
  EXPECT_NEAR(rcp, 0.03, 1e-9);
  EXPECT_NEAR(rcp12, 0.03, 1e-9);
  // a different number of points restarts it
  std::vector<Eigen::Vector3d> q(3, Eigen::Vector3d::Zero());
  EXPECT_FALSE(windowed.Update(q, dt, &tcp12, &rcp12));
  EXPECT_THROW(SpeedMeter(0), std::invalid_argument);
}

TEST(DeadlockDetector, SmallReconfigurationEndsAboveTheUpperTcpThreshold) {
  DeadlockParams p;
  p.warmup_steps = 0;
  DeadlockDetector d(p, 0.04);
  int k = 0;
  while (d.Update(0.0, 0.5 * (p.nu_rcp_min + p.nu_rcp2_min)) != T::kSmallStart) ASSERT_LT(++k, 500);
  EXPECT_EQ(d.mode(), DeadlockDetector::Mode::kSmall);
  int end = 0;
  for (; end < p.max_small_steps; ++end)
    if (d.Update(2.5 * p.nu_tcp_max, 0.5 * (p.nu_rcp_min + p.nu_rcp2_min)) == T::kSmallEnd) break;
  EXPECT_LT(end, p.max_small_steps - 1);
  EXPECT_EQ(d.mode(), DeadlockDetector::Mode::kExploring);
  EXPECT_GT(d.nu_tcp(), p.nu_tcp_max);
}

// with min_small_steps the same fast TCP ends it only after that many steps
TEST(DeadlockDetector, SmallReconfigurationLastsAtLeastMinSmallSteps) {
  for (int min_steps : {0, 30}) {
    DeadlockParams p;
    p.warmup_steps = 0;
    p.min_small_steps = min_steps;
    DeadlockDetector d(p, 0.04);
    int k = 0;
    while (d.Update(0.0, 0.5 * (p.nu_rcp_min + p.nu_rcp2_min)) != T::kSmallStart) ASSERT_LT(++k, 500);
    int end = 1;
    for (; end <= p.max_small_steps; ++end)
      if (d.Update(2.5 * p.nu_tcp_max, 0.5 * (p.nu_rcp_min + p.nu_rcp2_min)) == T::kSmallEnd) break;
    if (min_steps == 0) EXPECT_LT(end, 15);
    else EXPECT_EQ(end, min_steps);
  }
  DeadlockParams bad;
  bad.min_small_steps = bad.max_small_steps + 1;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

TEST(DeadlockDetector, VeryLowRcpSpeedTriggersTheLargeReconfiguration) {
  DeadlockParams p;
  p.warmup_steps = 0;
  DeadlockDetector d(p, 0.04);
  T t = T::kNone;
  for (int k = 0; k < 500 && t == T::kNone; ++k) t = d.Update(0.0, 0.0);
  EXPECT_EQ(t, T::kLargeStart);
  int k = 0;
  while (d.Update(0.0, 0.0) != T::kLargeEnd) ASSERT_LE(++k, p.large_steps);
  EXPECT_EQ(d.mode(), DeadlockDetector::Mode::kExploring);
}

// the counter reports a stall only after `window` steps without progress and
// with fewer than min_clusters new clusters over exactly the last `window` steps
TEST(StallCounter, CountsStepsWithoutProgressOverItsWindow) {
  StallCounter off(0, 3);
  for (int k = 0; k < 500; ++k) off.Record(k, 0, false);
  EXPECT_EQ(off.StepsWithoutProgress(500), 0);

  const int w = 10;
  StallCounter c(w, 3);
  for (int k = 0; k < w; ++k) {
    EXPECT_EQ(c.StepsWithoutProgress(k), 0) << "step " << k;  // the start counts as progress
    c.Record(k, 5, false);
  }
  EXPECT_EQ(c.StepsWithoutProgress(w), 0);  // steps 0..w-1: w steps, but no count before step 0
  c.Record(w, 5, false);
  EXPECT_EQ(c.StepsWithoutProgress(w + 1), w + 1);  // steps 0..w without progress, no new cluster
  // two new clusters within the window: still a stall (fewer than 3); three: not
  c.Record(w + 1, 7, false);
  EXPECT_EQ(c.StepsWithoutProgress(w + 2), w + 2);
  c.Record(w + 2, 8, false);
  EXPECT_EQ(c.StepsWithoutProgress(w + 3), 0);
  // ... until those clusters leave the window: the counts after step k - 1 and k - 1 - w
  for (int k = w + 3; k <= 2 * w + 1; ++k) {
    EXPECT_EQ(c.StepsWithoutProgress(k), 0) << "step " << k;
    c.Record(k, 8, false);
  }
  EXPECT_EQ(c.StepsWithoutProgress(2 * w + 2), 2 * w + 2);  // 8 - 7: one new cluster in the window
  // progress (a consumed source) restarts the count: a stall again w steps after it
  c.Record(2 * w + 2, 8, true);
  for (int k = 2 * w + 3; k <= 3 * w + 2; ++k) {
    EXPECT_EQ(c.StepsWithoutProgress(k), 0) << "step " << k;
    c.Record(k, 8, false);
  }
  EXPECT_EQ(c.StepsWithoutProgress(3 * w + 3), w);
  EXPECT_THROW(StallCounter(-1, 3), std::invalid_argument);
  EXPECT_THROW(StallCounter(10, 0), std::invalid_argument);
}

// a deadlock the RCP speed alone calls small becomes a large reconfiguration
// once the caller reports stall_steps without progress (0 = the paper's rule)
TEST(DeadlockDetector, ADeadlockAfterAStallWithoutProgressStartsTheLargeReconfiguration) {
  const double rcp = 0.5 * (DeadlockParams{}.nu_rcp_min + DeadlockParams{}.nu_rcp2_min);
  for (int stall_steps : {0, 150}) {
    for (int without_progress : {0, 149, 150, 400}) {
      DeadlockParams p;  // default warm-up: the filtered RCP speed is up to rcp by then
      p.stall_steps = stall_steps;
      DeadlockDetector d(p, 0.04);
      T t = T::kNone;
      for (int k = 0; k < 500 && t == T::kNone; ++k) t = d.Update(0.0, rcp, without_progress);
      const bool large = stall_steps > 0 && without_progress >= stall_steps;
      EXPECT_EQ(t, large ? T::kLargeStart : T::kSmallStart)
          << "stall_steps " << stall_steps << ", steps without progress " << without_progress;
    }
  }
  // no deadlock without low speeds, however long the stall
  DeadlockDetector moving(DeadlockParams{}, 0.04);
  for (int k = 0; k < 400; ++k) EXPECT_EQ(moving.Update(0.03, 0.03, 1000), T::kNone);
  DeadlockParams bad;
  bad.stall_steps = -1;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = DeadlockParams{};
  bad.stall_min_clusters = 0;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

TEST(Params, DefaultsAreValidAndErrorsNameTheField) {
  EXPECT_NO_THROW(ExplorationParams{}.Validate());
  ExplorationParams p;
  p.field.k_P = 1.5;
  try {
    p.Validate();
    FAIL() << "k_P = 1.5 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("field.k_P"), std::string::npos) << e.what();
  }
  ExplorationParams q;
  q.velocity.window_n = 4;
  EXPECT_THROW(q.Validate(), std::invalid_argument);
  ExplorationParams r;
  r.deadlock.nu_rcp2_min = r.deadlock.nu_rcp_min * 2;
  EXPECT_THROW(r.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace tactex::exploration
