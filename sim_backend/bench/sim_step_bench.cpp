// One control period (T = 0.04 s, all physics substeps) of the full arm + hand
// pressing onto an object, through the backend's Advance().
//   ninja -C build-sim tactex_bench_sim && build-sim/sim_backend/tactex_bench_sim
#include <cstdlib>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include <random>

#include "capsule_mesh_collider.hpp"
#include "object_model.hpp"
#include "ode_context.hpp"
#include "ode_trimesh.hpp"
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
  c.options_yaml = options;
  if (!b->SetObject(object).ok() || !b->OnConfigure(c).ok() || !b->OnActivate().ok()) return nullptr;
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
// One finger-link capsule (r 8.5 mm, 3.3 cm) against the receiver's mesh, as
// a link lies on or near it: centred 0.5-1.5 radii above a surface sample
// along its face normal, the axis within 30 degrees of the tangent plane.
struct CapsuleQueries {
  std::shared_ptr<sim::ObjectModel> object;
  std::vector<Eigen::Vector3d> a, b;
  double r = 0.0085, length = 0.033;
  CapsuleQueries() {
    hal::ObjectSpec o = scenes::LoadScene("receiver_close_horizontal").object;
    o.X_WO = Eigen::Isometry3d::Identity();
    object = std::make_shared<sim::ObjectModel>(o);
    const sim::TriangleMesh& m = object->mesh();
    std::mt19937 rng(7);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(0.5 * r, 1.5 * r), tilt(-0.5, 0.5);
    for (const Eigen::Vector3d& p : object->SampleSurface(4000, 3)) {
      Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
      double best = 1e9;
      for (const auto& t : m.triangles) {
        const auto &v0 = m.vertices[t[0]], &v1 = m.vertices[t[1]], &v2 = m.vertices[t[2]];
        const double d = sim::PointTriangleDistance(p, v0, v1, v2);
        if (d < best) {
          best = d;
          n = (v1 - v0).cross(v2 - v0).normalized();
        }
      }
      Eigen::Vector3d w(g(rng), g(rng), g(rng));
      const Eigen::Vector3d tangent = (w - w.dot(n) * n).normalized();
      const Eigen::Vector3d axis = (tangent + std::tan(tilt(rng)) * n).normalized();
      const Eigen::Vector3d c = p + u(rng) * n;
      a.push_back(c - 0.5 * length * axis);
      b.push_back(c + 0.5 * length * axis);
    }
  }
};
void HitCounters(benchmark::State& state, long hits, long contacts) {
  state.counters["hit_fraction"] = static_cast<double>(hits) / state.iterations();
  state.counters["contacts_per_hit"] = hits ? static_cast<double>(contacts) / hits : 0.0;
}

const CapsuleQueries& Queries() {
  static CapsuleQueries q;
  return q;
}

void BM_CapsuleMesh_Tactex(benchmark::State& state) {
  const CapsuleQueries& q = Queries();
  const sim::CapsuleMeshCollider collider(q.object->mesh());
  sim::MeshContact out[3];
  size_t i = 0;
  long hits = 0, contacts = 0;
  for (auto _ : state) {
    const int n = collider.Collide(q.a[i], q.b[i], q.r, 3, 0.001, out);
    benchmark::DoNotOptimize(out[0].depth);
    hits += n > 0;
    contacts += n;
    i = (i + 1) % q.a.size();
  }
  HitCounters(state, hits, contacts);
}

// the same queries through ODE's capsule-trimesh collider (first contacts, as the world calls it)
void BM_CapsuleMesh_Ode(benchmark::State& state) {
  const CapsuleQueries& q = Queries();
  sim::OdeContext ode;
  sim::OdeContext::PrepareThread();
  const sim::OdeTriMeshData data(q.object->mesh());
  dGeomID mesh = dCreateTriMesh(nullptr, data.id(), nullptr, nullptr, nullptr);
  dGeomID cap = dCreateCapsule(nullptr, q.r, q.length);
  dContactGeom out[3];
  size_t i = 0;
  long hits = 0, contacts = 0;
  for (auto _ : state) {
    const Eigen::Vector3d c = 0.5 * (q.a[i] + q.b[i]), z = (q.b[i] - q.a[i]).normalized();
    dMatrix3 R;
    dRFromZAxis(R, z.x(), z.y(), z.z());
    dGeomSetPosition(cap, c.x(), c.y(), c.z());
    dGeomSetRotation(cap, R);
    const int n = dCollide(cap, mesh, 3 | CONTACTS_UNIMPORTANT, out, sizeof(dContactGeom));
    benchmark::DoNotOptimize(out[0].depth);
    hits += n > 0;
    contacts += n;
    i = (i + 1) % q.a.size();
  }
  HitCounters(state, hits, contacts);
  dGeomDestroy(cap);
  dGeomDestroy(mesh);
}

BENCHMARK(BM_CapsuleMesh_Tactex);
BENCHMARK(BM_CapsuleMesh_Ode);
// A fixed 2500 periods per run: the pressing's state depends on how long it
// has run, so a time-bounded run would time a different stretch of it.
BENCHMARK(BM_SimControlPeriod_Opts)->Unit(benchmark::kMicrosecond)->Iterations(kEpisodeSteps);
BENCHMARK(BM_SimControlPeriod_Sphere)->Unit(benchmark::kMicrosecond)->Iterations(kEpisodeSteps);
BENCHMARK(BM_SimControlPeriod_Cylinder)->Unit(benchmark::kMicrosecond)->Iterations(kEpisodeSteps);
BENCHMARK(BM_SimControlPeriod_ReceiverMesh)->Unit(benchmark::kMicrosecond)->Iterations(kEpisodeSteps);
BENCHMARK(BM_SimControlPeriod_Sphere_Substeps40)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimControlPeriod_Sphere_Direct2)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
