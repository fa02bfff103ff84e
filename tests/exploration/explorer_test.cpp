// Full explorations through the HAL: the stub's virtual sphere always, the
// ODE simulation (plugin "sim") when it is built.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <ostream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "tactex/exploration/evaluation.hpp"
#include "tactex/exploration/explorer.hpp"
#include "tactex/exploration/run.hpp"
#include "tactex/exploration/source_model.hpp"
#include "tactex/exploration/naive_strategy.hpp"
#include "tactex/exploration/object_estimate.hpp"
#include "tactex/hal/analytic_ground_truth.hpp"
#include "tactex/hal/hardware_handle.hpp"

namespace tactex::exploration {
namespace {

std::shared_ptr<const hal::HandDescription> Hand() {
  return hal::HandDescription::FromUrdfFile(std::string(TACTEX_SOURCE_DIR) + "/models/tactex_hand.urdf");
}

// a sphere in front of the palm at the home configuration ("close placement")
hal::ObjectSpec SphereInFront(const hal::HandDescription& hand, double r) {
  const hal::Kinematics kin(std::shared_ptr<const hal::HandDescription>(&hand, [](auto*) {}));
  const hal::KinematicsState ks = kin.Forward(hand.home_q());
  hal::ObjectSpec o;
  o.kind = hal::ObjectSpec::Kind::kSphere;
  o.radius = r;
  o.X_WO.translation() = kin.RcpPosition(ks, hand.tcp_rcp()) + (r + 0.06) * kin.PalmNormal(ks);
  return o;
}

struct Recorder : ExplorationObserver {
  int progress = 0, contacts = 0, finished = 0, starts = 0, ends = 0;
  int last_step = -1;
  bool steps_increase = true;
  void OnProgress(const ProgressSample& p) override {
    steps_increase = steps_increase && p.step > last_step;
    last_step = p.step;
    ++progress;
  }
  void OnContacts(const std::vector<ContactPoint>& c) override { contacts += static_cast<int>(c.size()); }
  void OnReconfiguration(const ReconfigurationEvent& e) override {
    const bool start = e.kind == ReconfigurationEvent::Kind::kSmallStart || e.kind == ReconfigurationEvent::Kind::kLargeStart;
    ++(start ? starts : ends);
  }
  void OnFinished(const ExplorationResult&) override { ++finished; }
};

class StubExploration : public ::testing::Test {
 protected:
  void SetUp() override {
    hand_ = Hand();
    object_ = SphereInFront(*hand_, 0.05);
    hw_ = std::make_unique<hal::HardwareHandle>(hal::PluginLoader().Load("stub"));
    hal::BackendConfig cfg;
    cfg.hand = hand_;
    ASSERT_TRUE(hw_->SetObject(object_).ok());
    cfg.options_yaml = "time_scale: 0\n";
    ASSERT_TRUE(hw_->Configure(cfg).ok());
    ASSERT_TRUE(hw_->Activate().ok());
  }
  std::shared_ptr<const hal::HandDescription> hand_;
  hal::ObjectSpec object_;
  std::unique_ptr<hal::HardwareHandle> hw_;
};

TEST_F(StubExploration, EndsWithContactsOnTheSphereSurface) {
  ExplorationParams p;
  p.termination.max_steps = 600;
  // the defaults since the prioritised IK (before, the stub's hand stalled in
  // front of the sphere after its first touch unless d_min was 2.2 cm)
  const ObjectEstimate estimate = EstimateFromObject(object_);
  Explorer ex(*hw_, p, estimate);
  Recorder rec;
  ex.AddObserver(&rec);
  ASSERT_TRUE(ex.Run().ok());
  const ExplorationResult& r = ex.result();
  EXPECT_TRUE(ex.finished());
  EXPECT_TRUE(r.reason == TerminationReason::kStepBudget ||
              r.reason == TerminationReason::kAttractiveExhausted)
      << TerminationReasonName(r.reason);
  ASSERT_GT(r.cloud.size(), 20u);
  const Eigen::Vector3d c = object_.X_WO.translation();
  int on_surface = 0;
  for (const ContactPoint& cp : r.cloud) on_surface += std::abs((cp.p_W - c).norm() - 0.05) < 1e-3;
  EXPECT_EQ(on_surface, static_cast<int>(r.cloud.size()));
  // the field did its work: grid sources explored, fingers went to several
  // places (refined sources may have been added, so count the grid's own)
  const std::vector<Eigen::Vector3d> grid = MakeAttractiveGrid(estimate, p.field.grid_spacing);
  ASSERT_EQ(static_cast<int>(grid.size()), r.attractive_initial);
  const auto left = std::count_if(grid.begin(), grid.end(), [&](const Eigen::Vector3d& g) {
    return std::any_of(r.attractive_remaining.begin(), r.attractive_remaining.end(),
                       [&](const Eigen::Vector3d& a) { return (a - g).norm() < 1e-6; });  // stored as float
  });
  EXPECT_LT(left, r.attractive_initial);
  EXPECT_EQ(rec.finished, 1);
  EXPECT_EQ(rec.progress, r.steps);
  EXPECT_EQ(rec.contacts, static_cast<int>(r.cloud.size()));
  EXPECT_TRUE(rec.steps_increase);
  // every start counted, each with its end but for one still open when the budget ran out
  EXPECT_EQ(rec.starts, r.reconfigurations_small + r.reconfigurations_large);
  EXPECT_TRUE(rec.ends == rec.starts || rec.ends + 1 == rec.starts) << rec.starts << " starts, " << rec.ends << " ends";
}

TEST_F(StubExploration, CancelEndsTheRunCleanlyWithWhatItHas) {
  ExplorationParams p;
  Explorer ex(*hw_, p, EstimateFromObject(object_));
  for (int i = 0; i < 30; ++i) ASSERT_FALSE(ex.Step().finished);
  std::thread canceller([&] { ex.RequestCancel(); });
  canceller.join();
  const StepOutcome o = ex.Step();
  EXPECT_TRUE(o.finished);
  EXPECT_TRUE(o.status.ok());
  EXPECT_EQ(ex.result().reason, TerminationReason::kCanceled);
  EXPECT_EQ(ex.result().steps, 30);
  EXPECT_TRUE(ex.Step().finished);  // stays finished, does nothing
  EXPECT_EQ(hw_->state(), hal::HardwareHandle::State::kActive);
}

// The stub has no Cartesian capability: the explorer drives its joints by
// the prioritised differential IK (TCP, then fingertips, then the palm's
// tilt). With the default parameters that explores the sphere nearly as the
// simulation does (the sphere_r50_close scene: 0.965 on the stub, 0.954 in
// the simulation; this test's placement 0.996); on one level the
// fingertips held the TCP back (the scene: 0.658).
TEST_F(StubExploration, DefaultParametersCoverTheSphereThroughTheJointOnlyIk) {
  ExplorationParams p;
  Explorer ex(*hw_, p, EstimateFromObject(object_));
  ASSERT_TRUE(ex.Run().ok());
  ASSERT_NE(hw_->ground_truth(), nullptr);  // the stub's virtual sphere, exactly
  const CloudQuality q = EvaluateCloud(ex.result().cloud, *hw_->ground_truth());
  std::printf("stub, default parameters, 2500 steps: %zu contacts, coverage %.3f\n", ex.result().cloud.size(),
              q.coverage);
  EXPECT_GE(q.coverage, 0.95);  // measured 0.996
}

TEST_F(StubExploration, ContactTargetTerminates) {
  ExplorationParams p;
  p.termination.contact_target = 10;
  Explorer ex(*hw_, p, EstimateFromObject(object_));
  ASSERT_TRUE(ex.Run().ok());
  EXPECT_EQ(ex.result().reason, TerminationReason::kContactTarget);
  EXPECT_GE(ex.result().cloud.size(), 10u);
}

// Forced deadlocks (every speed below the thresholds, small by nu_rcp2_min)
// on a field whose sources no fingertip consumes: the explorer counts the
// steps without progress, and once stall_steps have passed the next deadlock
// is a large reconfiguration; with stall_steps 0 (the paper) none is.
TEST_F(StubExploration, ADeadlockAfterAStallEscalatesToTheLargeReconfiguration) {
  for (int stall_steps : {0, 200}) {
    ExplorationParams p;
    p.termination.max_steps = 600;
    p.field.d_min = 1e-6;  // nothing is ever consumed
    p.field.refine_after_stall_steps = 0;
    p.deadlock.warmup_steps = 40;
    p.deadlock.nu_tcp_min = 10.0;
    p.deadlock.nu_tcp_max = 20.0;  // a small one ends after max_small_steps
    p.deadlock.nu_rcp_min = 10.0;
    p.deadlock.nu_rcp2_min = 1e-9;
    p.deadlock.refractory_steps = 20;
    p.deadlock.stall_steps = stall_steps;
    p.deadlock.stall_min_clusters = 100000;  // new clusters never count as progress
    Explorer ex(*hw_, p, EstimateFromObject(object_));
    struct Events : ExplorationObserver {
      int small = 0, large = 0, first_large = -1, small_before_large = 0;
      void OnReconfiguration(const ReconfigurationEvent& e) override {
        if (e.kind == ReconfigurationEvent::Kind::kSmallStart) ++small;
        if (e.kind != ReconfigurationEvent::Kind::kLargeStart) return;
        if (large++ == 0) {
          first_large = e.step;
          small_before_large = small;
        }
      }
    } ev;
    ex.AddObserver(&ev);
    ASSERT_TRUE(ex.Run().ok());
    EXPECT_EQ(ex.result().reason, TerminationReason::kStepBudget);
    if (stall_steps == 0) {
      EXPECT_EQ(ev.large, 0);
      EXPECT_GE(ev.small, 4);
    } else {
      ASSERT_GE(ev.large, 1);
      EXPECT_GE(ev.first_large, stall_steps);
      // at the first deadlock after the stall: a small one and its refractory time later at most
      EXPECT_LE(ev.first_large, stall_steps + p.deadlock.max_small_steps + p.deadlock.refractory_steps + 1);
      EXPECT_GE(ev.small_before_large, 1);  // the first deadlocks stay small
      EXPECT_EQ(ex.result().reconfigurations_large, ev.large);
    }
  }
}

TEST(StrategyNames, ParseAndNameRoundTrip) {
  Strategy s = Strategy::kNaive;
  EXPECT_TRUE(ParseStrategy("field", &s));
  EXPECT_EQ(s, Strategy::kPotentialField);
  EXPECT_TRUE(ParseStrategy("naive", &s));
  EXPECT_EQ(s, Strategy::kNaive);
  EXPECT_FALSE(ParseStrategy("random", &s));
  EXPECT_EQ(s, Strategy::kNaive);
  EXPECT_STREQ(StrategyName(Strategy::kPotentialField), "field");
  EXPECT_STREQ(StrategyName(Strategy::kNaive), "naive");
  EXPECT_EQ(ExplorationParams{}.strategy, Strategy::kPotentialField);
}

// the comparison baseline: random unvisited grid points, no field, no
// reconfiguration; same contact recording and termination
TEST_F(StubExploration, NaiveStrategyProducesContactsOnTheSphere) {
  ExplorationParams p;
  p.strategy = Strategy::kNaive;
  p.termination.max_steps = 600;
  Explorer ex(*hw_, p, EstimateFromObject(object_));
  ASSERT_NE(ex.naive(), nullptr);
  Recorder rec;
  ex.AddObserver(&rec);
  ASSERT_TRUE(ex.Run().ok());
  const ExplorationResult& r = ex.result();
  EXPECT_TRUE(r.reason == TerminationReason::kStepBudget ||
              r.reason == TerminationReason::kAttractiveExhausted)
      << TerminationReasonName(r.reason);
  ASSERT_GT(r.cloud.size(), 20u);
  const Eigen::Vector3d c = object_.X_WO.translation();
  for (const ContactPoint& cp : r.cloud) EXPECT_NEAR((cp.p_W - c).norm(), 0.05, 1e-3);
  EXPECT_LT(static_cast<int>(r.attractive_remaining.size()), r.attractive_initial);
  EXPECT_EQ(r.reconfigurations_small + r.reconfigurations_large, 0);
  EXPECT_EQ(rec.starts + rec.ends, 0);
  EXPECT_EQ(rec.contacts, static_cast<int>(r.cloud.size()));
  // the targets are grid points of P_a
  ASSERT_EQ(ex.naive()->targets().size(), 5u);
}

TEST(NaiveStrategy, SameSeedSameTargetsAndHeadsForThem) {
  ObjectEstimate est;
  est.center_W = Eigen::Vector3d(0.3, 0.0, 0.3);
  est.extents = Eigen::Vector3d::Constant(0.1);
  ExplorationParams p;
  SourceField field(p.field, est);
  ControlInput in;
  in.p_tcp_W = Eigen::Vector3d(0.15, 0.0, 0.3);
  for (int f = 0; f < 5; ++f) {
    FingerInput fi;
    fi.finger = f;
    fi.pad = f;
    fi.p_W = Eigen::Vector3d(0.2, 0.01 * f, 0.3);
    in.fingers.push_back(fi);
  }
  NaiveStrategy a(p.naive, p.velocity), b(p.naive, p.velocity);
  ControlOutput oa, ob;
  a.Update(in, field, &oa);
  b.Update(in, field, &ob);
  ASSERT_EQ(a.targets().size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(a.targets()[i].isApprox(b.targets()[i]));
    // toward the target, within the speed limit
    EXPECT_GT(oa.v_rcp_W[i].dot(a.targets()[i] - in.fingers[i].p_W), 0.0);
    EXPECT_LE(oa.v_rcp_W[i].norm(), p.velocity.v_max_rcp + 1e-12);
  }
  EXPECT_FALSE(oa.has_palm_target);
  EXPECT_GT(oa.v_tcp_W.norm(), 0.0);
}

TEST(ExplorerErrors, InactiveHandleIsReportedNotThrown) {
  auto hw = std::make_unique<hal::HardwareHandle>(hal::PluginLoader().Load("stub"));
  hal::BackendConfig cfg;
  cfg.hand = Hand();
  ASSERT_TRUE(hw->Configure(cfg).ok());
  Explorer ex(*hw, ExplorationParams{}, ObjectEstimate{});
  EXPECT_EQ(ex.Initialise().code(), hal::Status::Code::kWrongState);
  const StepOutcome o = ex.Step();
  EXPECT_TRUE(o.finished);
  EXPECT_EQ(ex.result().reason, TerminationReason::kFault);
  ExplorationParams bad;
  bad.field.d_min = -1.0;
  EXPECT_THROW(Explorer(*hw, bad, ObjectEstimate{}), std::invalid_argument);
}

}  // namespace
}  // namespace tactex::exploration

namespace tactex::exploration {
namespace {

// The paper's reference sphere, cylinders and telephone receiver in the ODE
// simulation (the poses of scenes sphere_r50_close,
// cylinder_r30_l90_close_horizontal, cylinder_r30_l160_close_horizontal and
// receiver_close_horizontal) and the shape set's torus (models/shapes/shape_torus.yaml),
// 2500 steps with the default parameters, five start poses, run by
// RunExploration as the service runs a goal. Each coverage floor is set below
// the mean this test's own runs reach (docs/RESULTS.md, "Quality floor in CI";
// the scenes through the service differ: the pose's float rounding differs,
// and one run is a sample of a chaotic process), by about the standard
// deviation of a five-pose mean (0.03-0.05). The sphere's coverage after 1000
// steps (mean 0.565 here) has its own floor; the distance ceiling is the largest
// contact distance to the true surface any of the five runs may have (reached:
// sphere 15.9 mm, receiver 14.5 mm; the fingers sink into the object, RESULTS.md).
struct FloorCase {
  const char* name;
  hal::ObjectSpec object;
  double coverage_floor;
  int max_reconfigurations;  // the paper's N_r for the scene (the torus: the long cylinder's)
  double coverage_1000_floor = 0.0;   // mean coverage of the contacts of steps <= 1000; 0 = not checked
  double max_distance_ceiling = 0.0;  // [m] over the five runs; 0 = not checked
};
void PrintTo(const FloorCase& c, std::ostream* os) { *os << c.name; }

FloorCase Sphere() {
  FloorCase c{"sphere_r50_close", {}, 0.92, 12, 0.52, 0.017};
  c.object.kind = hal::ObjectSpec::Kind::kSphere;
  c.object.radius = 0.05;
  c.object.X_WO.translation() = Eigen::Vector3d(0.38, 0.0, 0.27);
  return c;
}

FloorCase Receiver() {
  FloorCase c{"receiver_close_horizontal", {}, 0.88, 19, 0.0, 0.016};
  c.object.kind = hal::ObjectSpec::Kind::kMesh;
  c.object.mesh_path = std::string(TACTEX_SOURCE_DIR) + "/models/objects/telephone_receiver.obj";
  c.object.X_WO.translation() = Eigen::Vector3d(0.38, 0.0, 0.27);
  c.object.X_WO.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return c;
}

// a cylinder r = 3 cm lying across the hand, as the scenes place it
FloorCase HorizontalCylinder(const char* name, double length, double floor, int max_reconfigurations) {
  FloorCase c{name, {}, floor, max_reconfigurations};
  c.object.kind = hal::ObjectSpec::Kind::kCylinder;
  c.object.radius = 0.03;
  c.object.length = length;
  c.object.X_WO.translation() = Eigen::Vector3d(0.38, 0.0, 0.27);
  c.object.X_WO.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return c;
}
// the shape set's torus (R 4 cm, tube 1.4 cm), ring upright across the hand, as its scene places it
FloorCase Torus() {
  FloorCase c{"shape_torus", {}, 0.85, 25};
  c.object.kind = hal::ObjectSpec::Kind::kMesh;
  c.object.mesh_path = std::string(TACTEX_SOURCE_DIR) + "/models/objects/shapes/torus.obj";
  c.object.X_WO.translation() = Eigen::Vector3d(0.38, 0.0, 0.27);
  c.object.X_WO.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return c;
}

FloorCase Cylinder() { return HorizontalCylinder("cylinder_r30_l90_close_horizontal", 0.09, 0.89, 13); }
FloorCase LongCylinder() { return HorizontalCylinder("cylinder_r30_l160_close_horizontal", 0.16, 0.81, 25); }

// coverage of the contacts made up to `step` (an analytic object's exact surface)
double CoverageUpTo(const std::vector<ContactPoint>& cloud, int step, const hal::ObjectSpec& object) {
  std::vector<Eigen::Vector3d> early;
  for (const auto& c : cloud)
    if (c.step <= step) early.push_back(c.p_W);
  return EvaluateCloud(early, hal::AnalyticGroundTruth(object)).coverage;
}

class SimExploration : public ::testing::TestWithParam<FloorCase> {};

TEST_P(SimExploration, ReachesTheMeasuredCoverageFloor) {
  const auto available = hal::PluginLoader().Available();
  if (std::find(available.begin(), available.end(), "sim") == available.end())
    GTEST_SKIP() << "sim backend not built";
  const FloorCase& c = GetParam();
  // one run is a sample of a chaotic process (coverage 0.36-0.72 for 4 mm of
  // start pose): the floor is on the mean over five start poses
  double sum = 0.0, sum_1000 = 0.0, max_distance = 0.0;
  const double standoffs[] = {0.054, 0.057, 0.060, 0.063, 0.066};
  for (double standoff : standoffs) {
    RunSpec spec;
    spec.backend = "sim";
    spec.hand = Hand();
    spec.object = c.object;
    spec.params.init.standoff = standoff;
    const bool mesh = c.object.kind == hal::ObjectSpec::Kind::kMesh;
    spec.estimate = mesh ? EstimateFromMeshFile(c.object) : EstimateFromObject(c.object);
    const RunReport rep = RunExploration(spec, hal::PluginLoader(), {});
    ASSERT_TRUE(rep.ok()) << RunStageName(rep.stage) << ": " << rep.status.ToString() << rep.thrown;
    ASSERT_TRUE(rep.quality.has_value()) << "the sim has a ground truth";
    const CloudQuality& q = *rep.quality;
    double at_1000 = 0.0;
    if (c.coverage_1000_floor > 0) at_1000 = CoverageUpTo(rep.result.cloud, 1000, c.object);
    std::printf("%s standoff %.3f: coverage %.3f, at step 1000 %.3f, largest distance %.2f mm\n", c.name, standoff,
                q.coverage, at_1000, 1e3 * q.max_distance);
    sum += q.coverage;
    sum_1000 += at_1000;
    max_distance = std::max(max_distance, q.max_distance);
    EXPECT_EQ(rep.result.steps, 2500);  // the full budget, P_a does not end it
    EXPECT_LT(q.mean_distance, 0.002);
    EXPECT_LE(rep.result.reconfigurations_small + rep.result.reconfigurations_large, c.max_reconfigurations);
  }
  const double mean = sum / std::size(standoffs);
  RecordProperty("mean_coverage", std::to_string(mean));
  EXPECT_GE(mean, c.coverage_floor) << c.name;
  if (c.coverage_1000_floor > 0) {
    EXPECT_GE(sum_1000 / std::size(standoffs), c.coverage_1000_floor) << c.name;
  }
  if (c.max_distance_ceiling > 0) {
    EXPECT_LE(max_distance, c.max_distance_ceiling) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(PaperObjects, SimExploration, ::testing::Values(Sphere(), Cylinder(), LongCylinder(), Receiver()),
                         [](const ::testing::TestParamInfo<FloorCase>& i) {
                           return std::string(i.param.name);
                         });
INSTANTIATE_TEST_SUITE_P(ShapeSet, SimExploration, ::testing::Values(Torus()),
                         [](const ::testing::TestParamInfo<FloorCase>& i) {
                           return std::string(i.param.name);
                         });

}  // namespace
}  // namespace tactex::exploration

namespace tactex::exploration {
namespace {

// A large reconfiguration on the ODE backend (forced by thresholds every
// speed is below) carries the hand back to its start configuration, without a
// fault, and exploration resumes: through the RCP actuators, or (the default)
// with the fingers opened by their joint motors and only the TCP's actuator.
class LargeReconfiguration : public ::testing::TestWithParam<bool> {};

TEST_P(LargeReconfiguration, ReturnsToTheStartWithoutAFault) {
  const auto available = hal::PluginLoader().Available();
  if (std::find(available.begin(), available.end(), "sim") == available.end())
    GTEST_SKIP() << "sim backend not built";
  auto hw = std::make_unique<hal::HardwareHandle>(hal::PluginLoader().Load("sim"));
  hal::BackendConfig cfg;
  cfg.hand = Hand();
  hal::ObjectSpec o;
  o.kind = hal::ObjectSpec::Kind::kSphere;
  o.radius = 0.032;
  o.X_WO.translation() = Eigen::Vector3d(0.37, 0.0, 0.28);  // scene sphere_r32_close
  ASSERT_TRUE(hw->SetObject(o).ok());
  ASSERT_TRUE(hw->Configure(cfg).ok());
  ASSERT_TRUE(hw->Activate().ok());
  ExplorationParams p;
  p.termination.max_steps = 400;
  p.deadlock.warmup_steps = 150;  // first in contact, then a deadlock at once
  p.deadlock.nu_tcp_min = 10.0;
  p.deadlock.nu_tcp_max = 20.0;
  p.deadlock.nu_rcp_min = 10.0;
  p.deadlock.nu_rcp2_min = 5.0;  // below every speed: large
  p.deadlock.refractory_steps = 1000;
  p.deadlock.large_open_fingers = GetParam();
  Explorer ex(*hw, p, EstimateFromObject(o));
  struct EndPose : ExplorationObserver {
    hal::HardwareHandle* hw = nullptr;
    Eigen::Vector3d tcp_at_end = Eigen::Vector3d::Constant(1e9);
    Eigen::VectorXd q_at_start, q_at_end;
    int contacts_at_start = -1, contacts = 0;
    void OnProgress(const ProgressSample& s) override { contacts = s.contacts; }
    void OnReconfiguration(const ReconfigurationEvent& e) override {
      hal::JointState js;
      if (!hw->ReadJoints(&js).ok()) return;
      if (e.kind == ReconfigurationEvent::Kind::kLargeStart) {
        contacts_at_start = contacts;
        q_at_start = js.position;
      }
      if (e.kind != ReconfigurationEvent::Kind::kLargeEnd) return;
      q_at_end = js.position;
      tcp_at_end = hw->kinematics().RcpPosition(hw->kinematics().Forward(js.position), hw->hand().tcp_rcp());
    }
  } obs;
  obs.hw = hw.get();
  ex.AddObserver(&obs);
  ASSERT_TRUE(ex.Run().ok()) << ex.result().message;
  EXPECT_EQ(ex.result().reconfigurations_large, 1);
  EXPECT_GT(obs.contacts_at_start, 0) << "the hand was on the object when it started";
  const hal::Kinematics& kin = hw->kinematics();
  const Eigen::Vector3d tcp_start =
      kin.RcpPosition(kin.Forward(ex.start_configuration()), hw->hand().tcp_rcp());
  EXPECT_LT((obs.tcp_at_end - tcp_start).norm(), 0.02);
  EXPECT_EQ(ex.result().steps, 400);
  ASSERT_EQ(obs.q_at_end.size(), ex.start_configuration().size());
  for (int d : hw->hand().finger_dofs()) {
    const double before = std::abs(obs.q_at_start[d] - ex.start_configuration()[d]);
    const double after = std::abs(obs.q_at_end[d] - ex.start_configuration()[d]);
    // by their joint motors every finger joint goes most of the way back (up
    // to 1.3 rad at <= omega_max in large_steps periods)
    if (GetParam()) {
      EXPECT_LT(after, std::min(0.2, std::max(0.02, 0.5 * before))) << "finger dof " << d;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, LargeReconfiguration, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return std::string(i.param ? "FingersOpenedByJoints" : "RcpActuators");
                         });

}  // namespace
}  // namespace tactex::exploration
