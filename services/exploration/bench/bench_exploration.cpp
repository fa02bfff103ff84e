// Cost of one exploration control update (source bookkeeping, clustering,
// gradients for all RCPs, hull normals) as contacts pile up on a sphere, and
// of the joint-only hands' differential IK.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "tactex/exploration/control_core.hpp"
#include "tactex/hal/kinematics.hpp"

namespace tactex::exploration {
namespace {

constexpr double kRadius = 0.05;

Eigen::Vector3d OnSphere(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return kRadius * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
}

// a core with `contacts` raw contacts spread over the sphere
ControlCore MakeCore(const ExplorationParams& params, int contacts) {
  ObjectEstimate est;
  est.extents = Eigen::Vector3d::Constant(2 * kRadius);
  ControlCore core(params, est);
  std::mt19937 rng(42);
  ControlInput fill;
  for (int i = 0; i < contacts; ++i) fill.contacts.push_back({5, true, OnSphere(rng)});
  ControlOutput out;
  core.Update(fill, &out);
  return core;
}

// contact of finger f at a step: sliding along its own great circle at
// 2.4 mm per step (fast: the sim's median is 0.5 mm), or anywhere (worst
// case: no normal reuse)
Eigen::Vector3d FingerContact(std::mt19937& rng, int f, int step, bool jump) {
  if (jump) return OnSphere(rng);
  const double a = step * 0.0024 / kRadius + f;
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 0.3 * f, 0.2 * f - 0.4).normalized();
  const Eigen::Vector3d u = axis.unitOrthogonal(), w = axis.cross(u);
  return kRadius * (std::cos(a) * u + std::sin(a) * w);
}

// five fingertips touching the sphere, the TCP above it, all pads reporting
ControlInput MakeStep(std::mt19937& rng, int step, bool jump) {
  ControlInput in;
  in.step = step;
  in.p_tcp_W = Eigen::Vector3d(0.0, 0.0, 0.11);
  for (int f = 0; f < 5; ++f) {
    const Eigen::Vector3d c = FingerContact(rng, f, step, jump);
    FingerInput fi;
    fi.finger = f;
    fi.pad = f;
    fi.p_W = c * (1.0 + 0.008 / kRadius);
    fi.plane_normal_W = Eigen::Vector3d::UnitY();
    in.fingers.push_back(fi);
    in.contacts.push_back({f, false, c});
  }
  in.contacts.push_back({5, true, OnSphere(rng)});
  return in;
}

void Run(benchmark::State& state, const ExplorationParams& params, bool jump = false) {
  const int n = static_cast<int>(state.range(0));
  ControlCore core = MakeCore(params, n);
  std::mt19937 rng(7);
  ControlOutput out;
  int step = 0;
  for (auto _ : state) {
    ControlInput in = MakeStep(rng, ++step, jump);
    core.Update(in, &out);
    benchmark::DoNotOptimize(out.v_tcp_W);
  }
  state.counters["clusters"] = static_cast<double>(core.field().repulsive().num_clusters());
}

void BM_ControlUpdate_Window(benchmark::State& state) { Run(state, ExplorationParams{}); }

void BM_ControlUpdate_Analytic(benchmark::State& state) {
  ExplorationParams p;
  p.velocity.analytic_gradient = true;
  Run(state, p);
}

void BM_ControlUpdate_WorstCase(benchmark::State& state) { Run(state, ExplorationParams{}, true); }

// the naive direct sum: no clustering (one cluster per contact)
void BM_ControlUpdate_Unclustered(benchmark::State& state) {
  ExplorationParams p;
  p.field.cluster_cell = 2e-4;
  Run(state, p);
}

// one contact normal from the hull of its neighbourhood (IV.D)
void BM_HullNormal(benchmark::State& state) {
  std::mt19937 rng(5);
  const Eigen::Vector3d pc = OnSphere(rng);
  std::vector<Eigen::Vector3d> nb;
  while (static_cast<int>(nb.size()) < state.range(0)) {
    const Eigen::Vector3d q = OnSphere(rng);
    if ((q - pc).norm() < 0.025) nb.push_back(q);
  }
  for (auto _ : state) benchmark::DoNotOptimize(EstimateContactNormal(pc, nb, pc));
}

// the explorer's joint-velocity command for a joint-only hand (IK only):
// five fingertips, the TCP and the palm's tilt, ranked (arg 1: TCP, then
// fingertips, then palm, as the explorer does) or on one level (arg 0)
void BM_JointIk(benchmark::State& state) {
  const auto hand = hal::HandDescription::FromUrdfFile(std::string(TACTEX_SOURCE_DIR) + "/models/tactex_hand.urdf");
  const hal::Kinematics kin(hand);
  const hal::KinematicsState ks = kin.Forward(hand->home_q());
  const bool ranked = state.range(0) != 0;
  std::vector<hal::RcpVelocityTask> tasks;
  for (int r = 0; r < static_cast<int>(hand->rcps().size()); ++r) {
    const bool tcp = r == hand->tcp_rcp();
    tasks.push_back({r, Eigen::Vector3d(0.01 * r, 0.03, -0.02), 1.0, ranked && !tcp ? 1 : 0});
  }
  hal::PalmOrientationTask palm;
  palm.w_W = Eigen::Vector3d(0.2, 0.1, 0.0);
  palm.priority = ranked ? 2 : 0;
  const hal::DifferentialIkParams p;
  for (auto _ : state) benchmark::DoNotOptimize(kin.SolveVelocities(ks, tasks, &palm, p));
}

BENCHMARK(BM_JointIk)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HullNormal)->Arg(8)->Arg(16)->Arg(24)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ControlUpdate_Window)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ControlUpdate_Analytic)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ControlUpdate_WorstCase)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ControlUpdate_Unclustered)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tactex::exploration

BENCHMARK_MAIN();
