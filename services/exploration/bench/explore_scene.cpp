// Runs one exploration of a shipped scene on a backend (RunExploration) and
// prints its report as one JSON object on stdout: termination, steps,
// contacts, sources, reconfigurations, the cloud's quality where the backend
// has a ground truth, the CPU time of the backend's Advance (for the sim: the
// physics of the run) and the wall time.
//   tactex_explore_scene SCENE [STEPS] [BACKEND] [OUT.pcd] [options]
//     --steps N              step budget (termination.max_steps), default 2500
//     --backend NAME         backend plugin, default sim
//     --pcd FILE             write the cloud as PCD
//     --param NAME=VALUE     exploration parameter by dotted name, as a DDS
//                            goal's; repeatable, or several joined by commas;
//                            strategy=naive|field
//     --backend-options YAML BackendConfig::options_yaml (stub default
//                            "time_scale: 0")
//     --trace N              a progress line on stderr every N steps, with the
//                            fingertips' true distances to the surface where
//                            the backend has a ground truth
//     --diag                 contact statistics against the ground truth and
//                            where the unconsumed sources lie, on stderr, and
//                            as "diag" in the JSON
// A tuning and evaluation tool (scripts/tactex_sweep.py reads its JSON); the
// DDS apps are the product.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "tactex_version.hpp"
#include "tactex/exploration/cloud_io.hpp"
#include "tactex/exploration/evaluation.hpp"
#include "tactex/exploration/explorer.hpp"
#include "tactex/exploration/run.hpp"
#include "tactex/exploration/object_estimate.hpp"
#include "tactex/exploration/param_overrides.hpp"
#include "tactex/hal/object_spec.hpp"
#include "tactex/hal/resources.hpp"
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
  // per finger (thumb..little) unless named otherwise
  nlohmann::json Json() const {
    nlohmann::json j;
    if (samples == 0) return j;
    auto per_finger = [&](auto f) {
      nlohmann::json a = nlohmann::json::array();
      for (int i = 0; i < 5; ++i) a.push_back(f(i));
      return a;
    };
    const double n = samples;
    j["contact_rate"] = per_finger([&](int i) { return touching_steps[i] / n; });
    j["contact_losses"] = per_finger([&](int i) { return contact_losses[i]; });
    j["rcp_inside_fraction"] = per_finger([&](int i) { return deep_steps[i] / n; });
    j["min_signed_distance_mm"] = per_finger([&](int i) { return 1e3 * min_signed[i]; });
    j["max_pad_offset_mm"] = per_finger([&](int i) { return 1e3 * max_pad_offset[i]; });
    j["steps_pad_offset_over_12mm"] = per_finger([&](int i) { return far_steps[i]; });
    // fraction of steps at < 10 / 10-20 / 20-40 / >= 40 mm from the surface
    j["distance_histogram"] = per_finger([&](int i) {
      return nlohmann::json::array({dist_hist[i][0] / n, dist_hist[i][1] / n, dist_hist[i][2] / n, dist_hist[i][3] / n});
    });
    j["palm_contact_rate"] = palm_steps / n;
    j["tcp_distance_min_mm"] = 1e3 * tcp_min;
    j["tcp_distance_mean_mm"] = 1e3 * tcp_sum / n;
    return j;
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
    std::fprintf(stderr, "step %5d %-20s nu_tcp %.4f nu_rcp %.4f contacts %5d clusters %4d P_a %2d touching %d tcp %.3f %.3f %.3f",
                p.step, exploration::ControlStateName(p.state), p.nu_tcp, p.nu_rcp, p.contacts,
                p.repulsive_clusters, p.attractive_remaining, touching, tcp.x(), tcp.y(), tcp.z());
    if (have_q && hw->ground_truth() != nullptr) {
      // fingertip RCPs' distance to the true surface [mm] (evaluation only)
      std::fprintf(stderr, " tips_mm");
      for (std::size_t r = 0; r < hw->hand().rcps().size(); ++r)
        if (static_cast<int>(r) != hw->hand().tcp_rcp())
          std::fprintf(stderr, " %.0f", 1e3 * hw->ground_truth()->DistanceToSurface(
                                         hw->kinematics().RcpPosition(ks, static_cast<int>(r))));
    }
    std::fprintf(stderr, "\n");
  }
  void OnReconfiguration(const exploration::ReconfigurationEvent& e) override {
    if (every > 0) std::fprintf(stderr, "  event %s at %d\n", exploration::EventKindName(e.kind), e.step);
  }
};
// the whole of `text` as a number (no trailing characters)
bool ParseWhole(const std::string& text, double* out) {
  std::size_t used = 0;
  try {
    *out = std::stod(text, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used > 0 && used == text.size();
}

// "a=1,b=2" or repeated: exploration overrides by dotted name, as a DDS
// goal's ("field.grid_spacing=0.02,init.standoff=0.056"; strategy=naive|field)
void Override(exploration::ExplorationParams* p, const std::vector<std::string>& specs) {
  std::vector<std::pair<std::string, double>> overrides;
  for (const std::string& spec : specs) {
    std::size_t pos = 0;
    while (pos < spec.size()) {
      const std::size_t end = std::min(spec.find(',', pos), spec.size());
      const std::string kv = spec.substr(pos, end - pos);
      pos = end + 1;
      if (kv.empty()) continue;
      const std::size_t eq = kv.find('=');
      if (eq == std::string::npos) throw std::invalid_argument("--param wants NAME=VALUE, got '" + kv + "'");
      const std::string k = kv.substr(0, eq), value = kv.substr(eq + 1);
      exploration::Strategy s;
      if (k == "strategy") {
        if (!exploration::ParseStrategy(value, &s))
          throw std::invalid_argument("strategy = '" + value + "' must be one of field, naive");
        overrides.emplace_back(k, s == exploration::Strategy::kNaive ? 1.0 : 0.0);
        continue;
      }
      double v = 0.0;
      if (!ParseWhole(value, &v)) throw std::invalid_argument(k + " = '" + value + "' is not a number");
      overrides.emplace_back(k, v);
    }
  }
  exploration::ApplyParamOverrides(overrides, p);
  p->Validate();
}

struct Args {
  std::string scene, backend = "sim", pcd, backend_options;
  int steps = 2500, trace = 0;
  bool diag = false, backend_options_set = false;
  std::vector<std::string> params;
};

int ParseInt(const std::string& name, const std::string& v, int lo, int hi) {
  double x = 0.0;
  if (!ParseWhole(v, &x) || x != std::floor(x) || x < lo || x > hi)
    throw std::invalid_argument(name + " = '" + v + "' must be an integer in [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  return static_cast<int>(x);
}

Args Parse(int argc, char** argv) {
  Args a;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--steps") a.steps = ParseInt("--steps", value(), 1, 100000000);
    else if (arg == "--backend") a.backend = value();
    else if (arg == "--pcd") a.pcd = value();
    else if (arg == "--param") a.params.push_back(value());
    else if (arg == "--backend-options") a.backend_options = value(), a.backend_options_set = true;
    else if (arg == "--trace") a.trace = ParseInt("--trace", value(), 0, 100000000);
    else if (arg == "--diag") a.diag = true;
    else if (arg.rfind("--", 0) == 0) throw std::invalid_argument("unknown option " + arg);
    else positional.push_back(arg);
  }
  if (positional.empty() || positional.size() > 4) throw std::invalid_argument("wants SCENE [STEPS] [BACKEND] [OUT.pcd]");
  a.scene = positional[0];
  if (positional.size() > 1) a.steps = ParseInt("STEPS", positional[1], 1, 100000000);
  if (positional.size() > 2) a.backend = positional[2];
  if (positional.size() > 3) a.pcd = positional[3];
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--version") {
    std::printf("%s\n", tactex::VersionLine("tactex_explore_scene").c_str());
    return 0;
  }
  Args args;
  scenes::Scene scene;
  exploration::RunSpec spec;
  try {
    args = Parse(argc, argv);
    scene = scenes::LoadScene(args.scene);
    spec.params.termination.max_steps = args.steps;
    Override(&spec.params, args.params);
    // the pose as a DDS goal carries it (position + roll-pitch-yaw, idl_conversion.cpp),
    // so a run here is bit for bit the run of `tactex explore --scene`
    scene.object.X_WO =
        hal::PoseFromXyzRpy(scene.object.X_WO.translation(), hal::RpyFromRotation(scene.object.X_WO.rotation()));
    // meshes: the box of the vertices in the object frame, as the CLI's goals
    // (so a sweep runs the same field as `tactex explore`)
    spec.estimate = scene.object.kind == hal::ObjectSpec::Kind::kMesh ? exploration::EstimateFromMeshFile(scene.object)
                                                                      : exploration::EstimateFromObject(scene.object);
    spec.hand = hal::HandDescription::FromUrdfFile(hal::FindResource(hal::ResourceKind::kModel, "tactex_hand.urdf"));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tactex_explore_scene: %s\n"
                 "usage: %s SCENE [STEPS] [BACKEND] [OUT.pcd] [--steps N] [--backend NAME] [--pcd FILE]\n"
                 "       [--param NAME=VALUE]... [--backend-options YAML] [--trace N] [--diag]\n",
                 e.what(), argv[0]);
    return 2;
  }
  spec.backend = args.backend;
  spec.object = scene.object;
  spec.time_backend = true;
  spec.backend_options_yaml = args.backend_options_set ? args.backend_options
                              : args.backend == "stub"  ? "time_scale: 0\n"
                                                        : "";
  Trace trace;
  trace.every = args.trace;
  trace.object = &scene.object;
  exploration::RunHooks hooks;
  hooks.on_start = [&](hal::HardwareHandle& hw, exploration::Explorer&) {
    trace.hw = &hw;
    trace.diag = args.diag && hw.ground_truth() != nullptr;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const exploration::RunReport rep = exploration::RunExploration(spec, hal::PluginLoader(), {&trace}, hooks);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rep.stage != exploration::RunReport::Stage::kExplore) {
    std::fprintf(stderr, "%s backend, %s: %s\n", args.backend.c_str(), exploration::RunStageName(rep.stage),
                 rep.status.ToString().c_str());
    return 1;
  }
  const auto& r = rep.result;
  nlohmann::json j;
  j["scene"] = scene.name;
  j["backend"] = args.backend;
  j["ok"] = rep.ok();
  j["status"] = rep.thrown.empty() ? rep.status.ToString() : "exception: " + rep.thrown;
  j["termination"] = exploration::TerminationReasonName(r.reason);
  j["steps"] = r.steps;
  j["contacts"] = r.cloud.size();
  j["attractive_initial"] = r.attractive_initial;
  j["attractive_remaining"] = r.attractive_remaining.size();
  j["reconfigurations_small"] = r.reconfigurations_small;
  j["reconfigurations_large"] = r.reconfigurations_large;
  j["paper_reconfigurations"] = scene.paper_reconfigurations;
  j["wall_s"] = wall;
  if (rep.advance.calls > 0) {
    // the backend's share of the run, CPU time of this thread (one core)
    const double per = rep.advance.cpu_s / static_cast<double>(rep.advance.calls);
    j["advance"] = {{"periods", rep.advance.calls},
                    {"cpu_mean_us", 1e6 * per},
                    {"cpu_max_us", 1e6 * rep.advance.max_cpu_s},
                    {"real_time_factor", spec.params.control_period / per}};
  }
  if (rep.quality) {
    j["quality"] = {{"coverage", rep.quality->coverage},
                    {"mean_distance_mm", 1e3 * rep.quality->mean_distance},
                    {"max_distance_mm", 1e3 * rep.quality->max_distance},
                    {"chamfer_mm", 1e3 * rep.quality->chamfer}};
  }
  if (trace.diag) {
    nlohmann::json d = trace.Json();
    if (!r.attractive_remaining.empty()) {
      // where the unconsumed attractive sources are: inside the object (analytic
      // shapes only) and their box in the object's frame
      int inside = 0;
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
      for (const auto& a : r.attractive_remaining) {
        if (scene.object.kind != hal::ObjectSpec::Kind::kMesh)
          inside += hal::AnalyticSignedDistance(scene.object, a) < 0.0;
        const Eigen::Vector3d o = scene.object.X_WO.inverse() * a;
        lo = lo.cwiseMin(o);
        hi = hi.cwiseMax(o);
      }
      d["attractive_left_inside"] = inside;
      d["attractive_left_box_O"] = {{lo.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), hi.z()}};
    }
    j["diag"] = d;
  }
  std::printf("%s\n", j.dump(2).c_str());
  if (!args.pcd.empty()) exploration::WriteCloudPcd(args.pcd, r.cloud);
  return rep.ok() ? 0 : 1;
}
