// One control period (T = 0.04 s, all physics substeps) of the full arm + hand
// pressing onto an object, through the backend's Advance().
//   ninja -C build-sim tactex_bench_sim && build-sim/sim_backend/tactex_bench_sim
#include <cstdlib>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "sim_backend.hpp"
#include "tactex/hal/hand_description.hpp"
#include "tactex/scenes/scene.hpp"

namespace {

using namespace tactex;

constexpr int kEpisodeSteps = 2500;  // paper section V

std::shared_ptr<const hal::HandDescription> Hand() {
  static auto hand = hal::HandDescription::FromUrdfFile(TACTEX_SOURCE_DIR "/models/tactex_hand.urdf");
  return hand;
}

// every fingertip and the TCP pushed toward the object's centre
hal::CartesianCommand PressOnto(sim::SimBackend& b, const Eigen::Vector3d& target, double speed) {
  hal::CartesianCommand c;
  for (size_t i = 0; i < Hand()->rcps().size(); ++i) {
    Eigen::Vector3d d = target - b.world()->RcpPosition(static_cast<int>(i));
    c.rcps.push_back({static_cast<int>(i), speed * d.normalized(), 0.0});
  }
  return c;
}

int PadsInContact(sim::SimBackend& b) {
  std::vector<hal::PadReading> r;
  b.ReadPads(&r);
  int n = 0;
  for (const auto& p : r) n += p.in_contact;
  return n;
}

// object below the hand's home pose; the hand closes onto it before timing
std::unique_ptr<sim::SimBackend> Setup(hal::ObjectSpec object, const std::string& options) {
  auto b = std::make_unique<sim::SimBackend>();
  hal::BackendConfig c;
  c.hand = Hand();
  c.object = object;
  c.options_yaml = options;
  if (!b->OnConfigure(c).ok() || !b->OnActivate().ok()) return nullptr;
  const Eigen::Vector3d centre = object.X_WO.translation();
  for (int k = 0; k < 150; ++k) {
    b->WriteCartesian(PressOnto(*b, centre, 0.05));
    if (!b->Advance().ok()) return nullptr;
  }
  return b;
}

hal::ObjectSpec BenchObject(const std::string& scene) {
  hal::ObjectSpec o = scenes::LoadScene(scene).object;
  // directly under the fingers of the home pose so that the hand reaches it
  o.X_WO.translation() = Eigen::Vector3d(0.44, 0.0, 0.36);
  return o;
}

void Run(benchmark::State& state, const std::string& scene, const std::string& options) {
  auto b = Setup(BenchObject(scene), options);
  if (!b) {
    state.SkipWithError("setup failed");
    return;
  }
  const Eigen::Vector3d centre = b->world()->ObjectPose().translation();
  long contacts = 0, joints = 0;
  for (auto _ : state) {
    b->WriteCartesian(PressOnto(*b, centre, 0.01));
    if (!b->Advance().ok()) {
      state.SkipWithError("fault");
      break;
    }
    contacts += PadsInContact(*b);
    joints += b->world()->num_contacts();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["steps_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["rtf"] = benchmark::Counter(n * 0.04, benchmark::Counter::kIsRate);
  state.counters["episode_s"] =
      benchmark::Counter(n / kEpisodeSteps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["pads_in_contact"] = n > 0 ? contacts / n : 0.0;
  state.counters["contact_joints"] = n > 0 ? joints / n : 0.0;
}

void BM_SimControlPeriod_Sphere(benchmark::State& s) { Run(s, "sphere_r50_close", ""); }
void BM_SimControlPeriod_Cylinder(benchmark::State& s) { Run(s, "cylinder_r30_l90_close_horizontal", ""); }
void BM_SimControlPeriod_ReceiverMesh(benchmark::State& s) { Run(s, "receiver_close_horizontal", ""); }
void BM_SimControlPeriod_Sphere_Substeps40(benchmark::State& s) { Run(s, "sphere_r50_close", "substeps: 40"); }
void BM_SimControlPeriod_Sphere_Direct2(benchmark::State& s) { Run(s, "sphere_r50_close", "{solver: direct, substeps: 2}"); }

// TACTEX_SIM_OPTIONS (backend options) on TACTEX_BENCH_SCENE (default the sphere)
void BM_SimControlPeriod_Opts(benchmark::State& s) {
  const char* o = std::getenv("TACTEX_SIM_OPTIONS");
  const char* scene = std::getenv("TACTEX_BENCH_SCENE");
  Run(s, scene ? scene : "sphere_r50_close", o ? o : "");
}
BENCHMARK(BM_SimControlPeriod_Opts)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimControlPeriod_Sphere)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimControlPeriod_Cylinder)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimControlPeriod_ReceiverMesh)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimControlPeriod_Sphere_Substeps40)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimControlPeriod_Sphere_Direct2)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
