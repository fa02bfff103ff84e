#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include <chrono>
#include <ctime>

#include <nlohmann/json.hpp>

#include "tactex/exploration/param_overrides.hpp"
#include "tactex/exploration/cloud_io.hpp"
#include "tactex/exploration/params.hpp"
#include "tactex/exploration/surface.hpp"
#include "tactex/hal/analytic_ground_truth.hpp"
#include "tactex/hal/hand_description.hpp"
#include "tactex/hal/resources.hpp"
#include "tactex/scenes/scene.hpp"
#include "tactex_cli.hpp"
#include "tactex_version.hpp"

namespace tactex::cli {
namespace {

namespace fs = std::filesystem;

std::ofstream Open(const fs::path& p) {
  std::ofstream out(p);
  if (!out) throw std::runtime_error("cannot write '" + p.string() + "'");
  out << std::setprecision(9);
  return out;
}

void WriteProgress(const fs::path& p, const dds::GoalResult& r) {
  std::ofstream out = Open(p);
  out << "step,time_s,contacts,attractive_remaining,nu_tcp_mps,nu_rcp_mps,state\n";
  for (const auto& s : r.history)
    out << s.step << ',' << s.time_s << ',' << s.contacts << ',' << s.attractive_remaining << ',' << s.nu_tcp << ','
        << s.nu_rcp << ',' << exploration::ControlStateName(s.state) << '\n';
}

void WriteEvents(const fs::path& p, const dds::GoalResult& r) {
  std::ofstream out = Open(p);
  out << "step,time_s,kind,nu_tcp_mps,nu_rcp_mps\n";
  for (const auto& e : r.events)
    out << e.step << ',' << e.time_s << ',' << exploration::EventKindName(e.kind) << ',' << e.nu_tcp << ','
        << e.nu_rcp << '\n';
}

nlohmann::json ObjectJson(const hal::ObjectSpec& o) {
  const Eigen::Vector3d t = o.X_WO.translation();
  // rpy with R = Rz(yaw) Ry(pitch) Rx(roll), as a goal carries it (the same
  // numbers, so that --replay sends the same goal)
  const Eigen::Vector3d rpy = hal::RpyFromRotation(o.X_WO.rotation());
  const double roll = rpy.x(), pitch = rpy.y(), yaw = rpy.z();
  nlohmann::json j = {{"kind", hal::ObjectKindName(o.kind)},
                      {"pose", {t.x(), t.y(), t.z(), roll, pitch, yaw}},
                      {"pose_convention", "x y z [m], roll pitch yaw [rad] in the world frame; "
                                          "R = Rz(yaw) Ry(pitch) Rx(roll)"}};
  if (o.kind == hal::ObjectSpec::Kind::kBox) j["size"] = {o.size.x(), o.size.y(), o.size.z()};
  if (o.kind != hal::ObjectSpec::Kind::kBox && o.kind != hal::ObjectSpec::Kind::kMesh) j["radius"] = o.radius;
  if (o.kind == hal::ObjectSpec::Kind::kCylinder || o.kind == hal::ObjectSpec::Kind::kCapsule) j["length"] = o.length;
  if (o.kind == hal::ObjectSpec::Kind::kMesh) {
    j["mesh"] = o.mesh_path;
    j["mesh_scale"] = o.mesh_scale;
  }
  return j;
}

// the deadlock thresholds in force (defaults + this goal's overrides), for plots
nlohmann::json ThresholdsJson(const RunInfo& info) {
  exploration::ExplorationParams p;
  exploration::ApplyParamOverrides(info.params, &p);
  return {{"nu_tcp_min", p.deadlock.nu_tcp_min}, {"nu_rcp_min", p.deadlock.nu_rcp_min},
          {"nu_rcp2_min", p.deadlock.nu_rcp2_min}, {"nu_tcp_max", p.deadlock.nu_tcp_max}};
}

// the joint trajectory: one row per control period, time then every joint [rad]
void WriteJoints(const fs::path& p, const dds::GoalResult& r) {
  std::ofstream out = Open(p);
  out << "time_s";
  for (const auto& n : r.joint_names) out << ',' << n;
  out << '\n';
  const std::size_t n = r.joint_names.size();
  if (n == 0) return;
  for (std::size_t k = 0; k < r.joint_times_s.size() && (k + 1) * n <= r.joint_positions.size(); ++k) {
    out << r.joint_times_s[k];
    for (std::size_t j = 0; j < n; ++j) out << ',' << r.joint_positions[k * n + j];
    out << '\n';
  }
}

// the attractive sources left at the end (paper Fig. 6, red)
void WriteAttractive(const fs::path& p, const dds::GoalResult& r) {
  std::ofstream out = Open(p);
  out << "x,y,z\n";
  for (const auto& a : r.attractive_points) out << a.x() << ',' << a.y() << ',' << a.z() << '\n';
}

// the pad index of cloud.pcd / cloud.ply -> the pad's name, from the shipped
// hand model (null if it cannot be read)
nlohmann::json PadNames() {
  try {
    const auto hand =
        hal::HandDescription::FromUrdfFile(hal::FindResource(hal::ResourceKind::kModel, "tactex_hand.urdf"));
    nlohmann::json names = nlohmann::json::array();
    for (const auto& pad : hand->pads()) names.push_back(pad.name);
    return names;
  } catch (const std::exception&) {
    return nullptr;
  }
}

std::string UtcNow() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// report.json's layout; raise it with any change of a key's meaning or any removal
constexpr int kReportSchemaVersion = 1;

void WriteReport(const fs::path& p, const dds::GoalResult& r, const RunInfo& info) {
  nlohmann::json j;
  j["schema_version"] = kReportSchemaVersion;
  j["tactex"] = {{"version", Version()}, {"commit", Commit()}};
  j["created_utc"] = UtcNow();
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  j["host"] = host;
  j["goal_id"] = dds::ToString(r.id);
  j["backend"] = r.backend.empty() ? info.backend : r.backend;
  j["scene"] = r.scene_name.empty() ? info.scene : r.scene_name;
  j["service"] = info.service;
  j["instance"] = info.instance;
  j["instance_host"] = info.instance_host;
  j["local"] = info.local;
  j["strategy"] = info.strategy;
  if (info.object) j["object"] = ObjectJson(*info.object);
  j["thresholds"] = ThresholdsJson(info);
  if (info.params_in_force) j["params"] = ParamsJson(*info.params_in_force);
  // what the goal overrode (tactex params names), as sent
  nlohmann::json overrides = nlohmann::json::object();
  for (const auto& [name, value] : info.params) overrides[name] = value;
  j["overrides"] = overrides;
  j["backend_options"] = info.backend_options_known ? nlohmann::json(info.backend_options) : nlohmann::json(nullptr);
  j["pads"] = PadNames();
  j["final_state"] = dds::GoalStateName(r.state);
  j["partial"] = info.partial;
  j["reason"] = dds::ReasonCodeName(r.code);
  j["message"] = r.message;
  j["termination"] = exploration::TerminationReasonName(r.termination);
  j["steps"] = r.steps;
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["contacts"] = r.contacts;
  j["cloud_points"] = r.cloud.size();
  j["attractive_initial"] = r.attractive_initial;
  j["attractive_remaining"] = r.attractive_remaining;
  j["attractive_refined"] = r.attractive_refined;
  j["attractive_frame"] = "world, metres (attractive_remaining.csv)";
  j["reconfigurations"] = {{"small", r.reconfigurations_small}, {"large", r.reconfigurations_large}};
  j["cloud_chunks"] = {{"published", r.cloud_chunks}, {"received", info.chunks_received},
                       {"complete", info.chunks_complete}};
  j["loop_step_us"] = {{"mean", r.loop_step_mean_us}, {"max", r.loop_step_max_us}};
  // against the ground truth: null where there is none (a real hand) or no contact
  const bool q = r.has_quality && r.contacts > 0;
  j["coverage_5mm"] = q ? nlohmann::json(r.coverage_5mm) : nlohmann::json(nullptr);
  j["mean_error_mm"] = q ? nlohmann::json(r.mean_error_mm) : nlohmann::json(nullptr);
  j["max_error_mm"] = q ? nlohmann::json(r.max_error_mm) : nlohmann::json(nullptr);
  j["chamfer_mm"] = q ? nlohmann::json(r.chamfer_mm) : nlohmann::json(nullptr);
  std::ofstream out = Open(p);
  out << j.dump(2) << '\n';
}

}  // namespace

std::string ScenesJson() {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& name : scenes::ListScenes()) {
    const scenes::Scene s = scenes::LoadScene(name);
    list.push_back({{"name", s.name}, {"description", s.description}, {"object", ObjectJson(s.object)},
                    {"paper_attractive", s.paper_attractive}, {"paper_reconfigurations", s.paper_reconfigurations}});
  }
  return list.dump(2);
}

const std::vector<std::string>& OutputFileNames() {
  // the run's files, then scripts/tactex_plot.py's figures (its docstring lists them), then tactex mesh's
  static const std::vector<std::string> names{"cloud.pcd",       "cloud.ply",           "progress.csv",
                                              "events.csv",      "attractive_remaining.csv", "report.json",
                                              "joints.csv",      "progress.png",        "reconfiguration.png",
                                              "cloud.png",       "cloud_error.png",     "cloud_pads.png",
                                              "coverage.png",    "coverage.csv",        "mesh.ply"};
  return names;
}

void PrepareOutputDir(const std::string& dir, bool force) {
  const fs::path d(dir);
  std::error_code ec;
  if (fs::exists(d, ec) && !fs::is_directory(d, ec))
    throw std::invalid_argument("--out '" + dir + "' is a file, not a folder");
  fs::create_directories(d, ec);
  if (ec) throw std::invalid_argument("--out '" + dir + "': cannot create the folder (" + ec.message() + ")");
  if (access(d.c_str(), W_OK | X_OK) != 0) throw std::invalid_argument("--out '" + dir + "': the folder is not writable");
  std::vector<std::string> others;
  for (const auto& e : fs::directory_iterator(d, ec)) {
    const std::string name = e.path().filename().string();
    const auto& ours = OutputFileNames();
    if (force && std::find(ours.begin(), ours.end(), name) != ours.end()) {
      fs::remove(e.path(), ec);
      if (ec) throw std::invalid_argument("--force: cannot remove '" + e.path().string() + "' (" + ec.message() + ")");
    } else {
      others.push_back(name);
    }
  }
  if (others.empty()) return;
  std::string list;
  for (std::size_t i = 0; i < others.size() && i < 5; ++i) list += (i ? ", " : "") + others[i];
  if (others.size() > 5) list += ", ...";
  throw std::invalid_argument("--out '" + dir + "' is not empty (" + list + ")" +
                              (force ? ": --force clears only the outputs of a run, move the rest away"
                                     : ": give an empty or new folder, or --force to replace the outputs of an "
                                       "earlier run there"));
}

std::vector<std::string> WriteOutputs(const std::string& dir, const dds::GoalResult& r, const RunInfo& info) {
  const fs::path d(dir);
  fs::create_directories(d);
  std::vector<std::string> files;
  const fs::path pcd = d / "cloud.pcd", ply = d / "cloud.ply";
  if (!exploration::WriteCloudPcd(pcd.string(), r.cloud)) throw std::runtime_error("cannot write " + pcd.string());
  if (!exploration::WriteCloudPly(ply.string(), r.cloud)) throw std::runtime_error("cannot write " + ply.string());
  files = {pcd.string(), ply.string()};
  WriteProgress(d / "progress.csv", r);
  WriteEvents(d / "events.csv", r);
  WriteAttractive(d / "attractive_remaining.csv", r);
  WriteJoints(d / "joints.csv", r);
  WriteReport(d / "report.json", r, info);
  for (const char* f : {"progress.csv", "events.csv", "attractive_remaining.csv", "joints.csv", "report.json"}) {
    files.push_back((d / f).string());
  }
  return files;
}

int MakeMesh(const std::string& run_dir, int depth) {
  const fs::path d(run_dir);
  std::vector<exploration::ContactPoint> cloud;
  if (!exploration::ReadCloud((d / "cloud.pcd").string(), &cloud))
    throw std::invalid_argument("mesh: cannot read '" + (d / "cloud.pcd").string() + "' (a run folder of tactex explore)");
  exploration::SurfaceParams sp;
  sp.depth = depth;
  const exploration::SurfaceMesh m = exploration::ReconstructSurface(cloud, sp);
  const fs::path ply = d / "mesh.ply";
  if (!exploration::WriteMeshPly(ply.string(), m)) throw std::runtime_error("cannot write " + ply.string());
  nlohmann::json surface = {{"file", "mesh.ply"},
                            {"method", "Poisson (PCL), depth " + std::to_string(depth)},
                            {"points_used", m.points_used},
                            {"vertices", m.vertices.size()},
                            {"triangles", m.triangles.size()},
                            {"mean_distance_mm", nullptr},
                            {"max_distance_mm", nullptr}};
  // against the true surface, for an analytic object of report.json
  nlohmann::json report;
  const fs::path rj = d / "report.json";
  {
    std::ifstream in(rj);
    if (in) in >> report;
  }
  std::string truth = "none (no report.json object)";
  try {
    const Replay r = ReadReplay(rj.string());
    const dds::GoalSpec g = MakeGoal(r.object);
    if (g.object && g.object->kind != hal::ObjectSpec::Kind::kMesh) {
      const hal::AnalyticGroundTruth gt(*g.object);
      double sum = 0.0, worst = 0.0;
      for (const auto& v : m.vertices) {
        const double e = std::abs(gt.DistanceToSurface(v));
        sum += e;
        worst = std::max(worst, e);
      }
      if (!m.vertices.empty()) {
        surface["mean_distance_mm"] = 1e3 * sum / m.vertices.size();
        surface["max_distance_mm"] = 1e3 * worst;
      }
      truth = hal::ObjectKindName(g.object->kind);
    } else {
      truth = "none (a mesh object: no analytic surface)";
    }
  } catch (const std::exception& e) {
    truth = std::string("none (") + e.what() + ")";
  }
  if (report.is_object()) {
    report["surface"] = surface;
    std::ofstream out = Open(rj);
    out << report.dump(2) << '\n';
  }
  std::cout << ply.string() << ": " << m.vertices.size() << " vertices, " << m.triangles.size() << " triangles from "
            << m.points_used << " contacts with a normal";
  if (!surface["mean_distance_mm"].is_null())
    std::cout << "; distance to the true " << truth << ": mean " << surface["mean_distance_mm"].get<double>()
              << " mm, max " << surface["max_distance_mm"].get<double>() << " mm";
  std::cout << "\n";
  return 0;
}

}  // namespace tactex::cli

namespace tactex::cli {

std::string ServiceListing(const std::vector<dds::ServiceDescription>& services, const std::string& service,
                           bool json) {
  nlohmann::json arr = nlohmann::json::array();
  std::ostringstream text;
  for (const auto& s : services) {
    if (!service.empty() && s.name != service) continue;
    if (json) {
      arr.push_back({{"name", s.name}, {"instance", s.instance}, {"host", s.host}, {"pid", s.pid},
                     {"backend", s.backend}, {"running", s.running}, {"max_concurrent_goals", s.max_concurrent_goals},
                     {"queued", s.queued}, {"max_queued_goals", s.max_queued_goals}});
      continue;
    }
    text << s.name << "  instance " << s.instance << "  host " << s.host << "  pid " << s.pid << "  backend "
         << s.backend << "  running " << s.running << "/" << s.max_concurrent_goals << "  queued " << s.queued << "/"
         << s.max_queued_goals << "\n";
  }
  return json ? arr.dump(2) + "\n" : text.str();
}

}  // namespace tactex::cli
