// Runs one exploration of a scene on a backend and prints its quality and the
// CPU time the backend's Advance took (for the sim: the physics of the run):
//   tactex_explore_scene <scene> [steps] [backend] [out.pcd]
//   TACTEX_PARAMS="name=value,...": exploration parameter overrides by dotted name
//   TACTEX_SIM_OPTIONS="<yaml>": backend options (BackendConfig::options_yaml)
//   TACTEX_TRACE=N: a progress line every N steps (with the fingertips' true
//   distances to the surface where the backend has a ground truth); TACTEX_DIAG=1: contact
//   statistics against the ground truth and where the unconsumed sources lie
// (a tuning and evaluation tool; the DDS apps are the product).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tactex/exploration/cloud_io.hpp"
#include "tactex/exploration/evaluation.hpp"
#include "tactex/exploration/explorer.hpp"
#include "tactex/exploration/object_estimate.hpp"
#include "tactex/exploration/param_overrides.hpp"
#include "tactex/hal/object_spec.hpp"
#include "tactex/scenes/scene.hpp"

using namespace tactex;

namespace {
// TACTEX_TRACE=N: one line every N steps
struct Trace : exploration::ExplorationObserver {
  int every = 0;
  // TACTEX_DIAG=1: per-finger contact rate, penetration and palm standoff
  // (evaluation only: uses the ground truth, never fed to the controller)
  hal::HardwareHandle* hw = nullptr;
  const hal::ObjectSpec* object = nullptr;
  bool diag = false;
  int samples = 0;
  int touching_steps[5] = {0, 0, 0, 0, 0};
  int contact_losses[5] = {0, 0, 0, 0, 0};  // contact -> non-contact transitions
  bool was_touching[5] = {false, false, false, false, false};
  int deep_steps[5] = {0, 0, 0, 0, 0};   // RCP inside the object's surface
  double min_signed[5] = {1, 1, 1, 1, 1};
  double max_pad_offset[5] = {0, 0, 0, 0, 0};  // |contact - RCP|
  int far_steps[5] = {0, 0, 0, 0, 0};  // pad contact > 12 mm from the RCP (FK off)
  int palm_steps = 0;
  // fingertip RCP distance to the surface: < 10, 10-20, 20-40, >= 40 mm
  static constexpr double kDistBins[3] = {0.010, 0.020, 0.040};
  int dist_hist[5][4] = {};
  double tcp_min = 1.0, tcp_sum = 0.0;
  void Diagnose(const exploration::ProgressSample& p) {
    hal::JointState js;
    if (!hw->ReadJoints(&js).ok()) return;
    std::vector<hal::PadReading> pads;
    hw->ReadPads(&pads);
    const hal::Kinematics& kin = hw->kinematics();
    const auto ks = kin.Forward(js.position);
    const auto& hand = hw->hand();
    ++samples;
    for (std::size_t i = 0; i < p.fingers.size() && i < 5; ++i) {
      const bool touching = p.fingers[i] == exploration::FingerState::kContact;
      touching_steps[i] += touching;
      contact_losses[i] += was_touching[i] && !touching;
      was_touching[i] = touching;
    }
    int f = 0;
    bool palm = false;
    for (std::size_t r = 0; r < hand.rcps().size(); ++r) {
      const auto& info = hand.rcps()[r];
      const Eigen::Vector3d x = kin.RcpPosition(ks, static_cast<int>(r));
      if (static_cast<int>(r) == hand.tcp_rcp()) {
        const double d = hw->ground_truth()->DistanceToSurface(x);
        tcp_min = std::min(tcp_min, d);
        tcp_sum += d;
        continue;
      }
      f = static_cast<int>(info.finger);
      if (f < 0 || f > 4) continue;
      double sd = hw->ground_truth()->DistanceToSurface(x);
      if (object->kind == hal::ObjectSpec::Kind::kSphere)
        sd = (x - object->X_WO.translation()).norm() - object->radius;
      min_signed[f] = std::min(min_signed[f], sd);
      int bin = 0;
      while (bin < 3 && sd >= kDistBins[bin]) ++bin;
      ++dist_hist[f][bin];
      deep_steps[f] += sd < 0.0;
      if (info.pad >= 0 && info.pad < static_cast<int>(pads.size()) && pads[info.pad].in_contact)
      {
        const double off = (pads[info.pad].p_W - x).norm();
        max_pad_offset[f] = std::max(max_pad_offset[f], off);
        far_steps[f] += off > 0.012;
      }
    }
    for (std::size_t i = 0; i < pads.size() && i < hand.pads().size(); ++i)
      if (hand.pads()[i].is_palm && pads[i].in_contact) palm = true;
    palm_steps += palm;
  }
  void Report() const {
    if (!diag || samples == 0) return;
    std::printf("diag: contact rate per finger (thumb..little):");
    for (int i = 0; i < 5; ++i) std::printf(" %.2f", static_cast<double>(touching_steps[i]) / samples);
    std::printf("\ndiag: contact losses per finger:");
    for (int i = 0; i < 5; ++i) std::printf(" %d", contact_losses[i]);
    std::printf("\ndiag: RCP inside object (steps fraction):");
    for (int i = 0; i < 5; ++i) std::printf(" %.2f", static_cast<double>(deep_steps[i]) / samples);
    std::printf("\ndiag: min signed/unsigned RCP distance [mm]:");
    for (int i = 0; i < 5; ++i) std::printf(" %.1f", 1e3 * min_signed[i]);
    std::printf("\ndiag: max |pad contact - RCP| [mm]:");
    for (int i = 0; i < 5; ++i) std::printf(" %.1f", 1e3 * max_pad_offset[i]);
    std::printf("\ndiag: steps with pad contact > 12 mm from RCP:");
    for (int i = 0; i < 5; ++i) std::printf(" %d", far_steps[i]);
    std::printf("\ndiag: RCP distance to surface, fraction < 10 / 10-20 / 20-40 / >= 40 mm:");
    for (int i = 0; i < 5; ++i)
      std::printf("  %.2f/%.2f/%.2f/%.2f", static_cast<double>(dist_hist[i][0]) / samples,
                  static_cast<double>(dist_hist[i][1]) / samples,
                  static_cast<double>(dist_hist[i][2]) / samples,
                  static_cast<double>(dist_hist[i][3]) / samples);
    std::printf("\ndiag: palm contact rate %.2f, TCP distance to surface min %.1f mean %.1f mm\n",
                static_cast<double>(palm_steps) / samples, 1e3 * tcp_min, 1e3 * tcp_sum / samples);
  }
  void OnProgress(const exploration::ProgressSample& p) override {
    if (diag) Diagnose(p);
    if (every <= 0 || p.step % every != 0) return;
    int touching = 0;
    for (auto f : p.fingers) touching += f == exploration::FingerState::kContact;
    Eigen::Vector3d tcp = Eigen::Vector3d::Constant(std::nan(""));
    hal::JointState js;
    const bool have_q = hw != nullptr && hw->ReadJoints(&js).ok();
    hal::KinematicsState ks;
    if (have_q) {
      ks = hw->kinematics().Forward(js.position);
      tcp = hw->kinematics().RcpPosition(ks, hw->hand().tcp_rcp());
    }
    std::printf("step %5d %-20s nu_tcp %.4f nu_rcp %.4f contacts %5d clusters %4d P_a %2d touching %d tcp %.3f %.3f %.3f",
                p.step, exploration::ControlStateName(p.state), p.nu_tcp, p.nu_rcp, p.contacts,
                p.repulsive_clusters, p.attractive_remaining, touching, tcp.x(), tcp.y(), tcp.z());
    if (have_q && hw->ground_truth() != nullptr) {
      // fingertip RCPs' distance to the true surface [mm] (evaluation only)
      std::printf(" tips_mm");
      for (std::size_t r = 0; r < hw->hand().rcps().size(); ++r)
        if (static_cast<int>(r) != hw->hand().tcp_rcp())
          std::printf(" %.0f", 1e3 * hw->ground_truth()->DistanceToSurface(
                                         hw->kinematics().RcpPosition(ks, static_cast<int>(r))));
    }
    std::printf("\n");
  }
  void OnReconfiguration(const exploration::ReconfigurationEvent& e) override {
    if (every > 0) std::printf("  event %s at %d\n", exploration::EventKindName(e.kind), e.step);
  }
};
// TACTEX_PARAMS="name=value,...": overrides by dotted name, as a DDS goal's
// ("field.grid_spacing=0.02,init.standoff=0.056"; strategy=naive|field)
void Override(exploration::ExplorationParams* p, const std::string& spec) {
  std::vector<std::pair<std::string, double>> overrides;
  std::size_t pos = 0;
  while (pos < spec.size()) {
    const std::size_t end = std::min(spec.find(',', pos), spec.size());
    const std::string kv = spec.substr(pos, end - pos);
    const std::size_t eq = kv.find('=');
    const std::string k = kv.substr(0, eq), value = eq == std::string::npos ? "" : kv.substr(eq + 1);
    exploration::Strategy s;
    if (k == "strategy" && exploration::ParseStrategy(value, &s))
      overrides.emplace_back(k, s == exploration::Strategy::kNaive ? 1.0 : 0.0);
    else
      overrides.emplace_back(k, std::atof(value.c_str()));
    pos = end + 1;
  }
  exploration::ApplyParamOverrides(overrides, p);
  p->Validate();
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <scene> [steps] [backend] [out.pcd]\n", argv[0]);
    return 2;
  }
  scenes::Scene scene;
  try {
    scene = scenes::LoadScene(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  // the pose as a DDS goal carries it (position + roll-pitch-yaw, idl_conversion.cpp),
  // so a run here is bit for bit the run of `tactex explore --scene`
  scene.object.X_WO =
      hal::PoseFromXyzRpy(scene.object.X_WO.translation(), hal::RpyFromRotation(scene.object.X_WO.rotation()));
  exploration::ExplorationParams params;
  if (argc > 2) params.termination.max_steps = std::atoi(argv[2]);
  if (const char* o = std::getenv("TACTEX_PARAMS")) {
    try {
      Override(&params, o);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "TACTEX_PARAMS: %s\n", e.what());
      return 2;
    }
  }
  const std::string backend = argc > 3 ? argv[3] : "sim";
  hal::HardwareHandle hw(hal::PluginLoader().Load(backend));
  hw.EnableAdvanceTiming(true);
  hal::BackendConfig cfg;
  cfg.hand = hal::HandDescription::FromUrdfFile(std::string(TACTEX_SOURCE_DIR) + "/models/tactex_hand.urdf");
  if (backend == "stub") cfg.options_yaml = "time_scale: 0\n";
  if (const char* o = std::getenv("TACTEX_SIM_OPTIONS")) cfg.options_yaml = o;
  hal::Status up = hw.SetObject(scene.object);
  if (up.ok()) up = hw.Configure(cfg);
  if (up.ok()) up = hw.Activate();
  if (!up.ok()) {
    std::fprintf(stderr, "%s backend: %s\n", backend.c_str(), up.ToString().c_str());
    return 1;
  }
  // meshes: the box of the vertices in the object frame, as the CLI's goals
  // (so a sweep runs the same field as `tactex explore`)
  exploration::ObjectEstimate est;
  try {
    est = scene.object.kind == hal::ObjectSpec::Kind::kMesh ? exploration::EstimateFromMeshFile(scene.object)
                                                            : exploration::EstimateFromObject(scene.object);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  exploration::Explorer ex(hw, params, est);
  Trace trace;
  if (const char* t = std::getenv("TACTEX_TRACE")) trace.every = std::atoi(t);
  trace.hw = &hw;
  trace.object = &scene.object;
  trace.diag = std::getenv("TACTEX_DIAG") != nullptr && hw.ground_truth() != nullptr;
  ex.AddObserver(&trace);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const auto t0 = std::chrono::steady_clock::now();
  const hal::Status st = ex.Run();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& r = ex.result();
  std::printf("scene %s: %s, %d steps, %zu contacts, |P_a| %d -> %zu, reconfigurations %d small + %d large, %.1f s wall\n",
              scene.name.c_str(), exploration::TerminationReasonName(r.reason), r.steps, r.cloud.size(),
              r.attractive_initial, r.attractive_remaining.size(), r.reconfigurations_small,
              r.reconfigurations_large, wall);
  if (!st.ok()) std::printf("status: %s\n", st.ToString().c_str());
  if (const auto& t = hw.advance_timing(); t.calls > 0) {
    // the backend's share of the run, CPU time of this thread (one core)
    const double per = t.cpu_s / t.calls;
    std::printf("backend Advance: %ld periods, CPU %.0f us mean, %.0f us max; %d-step episode %.2f s, real-time factor %.0f\n",
                t.calls, 1e6 * per, 1e6 * t.max_cpu_s, params.termination.max_steps,
                per * params.termination.max_steps, cfg.control_period_s / per);
  }
  if (hw.ground_truth() != nullptr) {
    const auto q = exploration::EvaluateCloud(r.cloud, *hw.ground_truth());
    std::printf("coverage %.3f  mean dist %.2f mm  max dist %.2f mm  chamfer %.2f mm  (paper N_r %d)\n",
                q.coverage, 1e3 * q.mean_distance, 1e3 * q.max_distance, 1e3 * q.chamfer,
                scene.paper_reconfigurations);
  }
  trace.Report();
  if (trace.diag && !r.attractive_remaining.empty()) {
    // where the unconsumed attractive sources are: inside / outside the object, and their
    // spread in the object's frame (a field that cannot reach some of them shows it here)
    int inside = 0;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    for (const auto& a : r.attractive_remaining) {
      if (scene.object.kind != hal::ObjectSpec::Kind::kMesh)
        inside += hal::AnalyticSignedDistance(scene.object, a) < 0.0;
      const Eigen::Vector3d o = scene.object.X_WO.inverse() * a;
      lo = lo.cwiseMin(o);
      hi = hi.cwiseMax(o);
    }
    std::printf("diag: P_a left %zu (%d inside the object; meshes: not counted), object-frame box [%.3f %.3f %.3f] .. [%.3f %.3f %.3f]\n",
                r.attractive_remaining.size(), inside, lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
  }
  if (argc > 4) exploration::WriteCloudPcd(argv[4], r.cloud);
  return st.ok() ? 0 : 1;
}
