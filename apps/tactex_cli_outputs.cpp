#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "tactex/exploration/param_overrides.hpp"
#include "tactex/exploration/cloud_io.hpp"
#include "tactex/exploration/params.hpp"
#include "tactex/scenes/scene.hpp"
#include "tactex_cli.hpp"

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
  // rpy with R = Rz(yaw) Ry(pitch) Rx(roll), as hal::PoseFromXyzRpy
  const Eigen::Matrix3d R = o.X_WO.rotation();
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2)), yaw = std::atan2(R(1, 0), R(0, 0));
  nlohmann::json j = {{"kind", hal::ObjectKindName(o.kind)}, {"pose", {t.x(), t.y(), t.z(), roll, pitch, yaw}}};
  if (o.kind == hal::ObjectSpec::Kind::kBox) j["size"] = {o.size.x(), o.size.y(), o.size.z()};
  if (o.kind != hal::ObjectSpec::Kind::kBox && o.kind != hal::ObjectSpec::Kind::kMesh) j["radius"] = o.radius;
  if (o.kind == hal::ObjectSpec::Kind::kCylinder || o.kind == hal::ObjectSpec::Kind::kCapsule) j["length"] = o.length;
  if (o.kind == hal::ObjectSpec::Kind::kMesh) j["mesh"] = o.mesh_path;
  return j;
}

// the deadlock thresholds in force (defaults + this goal's overrides), for plots
nlohmann::json ThresholdsJson(const RunInfo& info) {
  exploration::ExplorationParams p;
  exploration::ApplyParamOverrides(info.params, &p);
  return {{"nu_tcp_min", p.deadlock.nu_tcp_min}, {"nu_rcp_min", p.deadlock.nu_rcp_min},
          {"nu_rcp2_min", p.deadlock.nu_rcp2_min}, {"nu_tcp_max", p.deadlock.nu_tcp_max}};
}

// the attractive sources left at the end (paper Fig. 6, red)
void WriteAttractive(const fs::path& p, const dds::GoalResult& r) {
  std::ofstream out = Open(p);
  out << "x,y,z\n";
  for (const auto& a : r.attractive_points) out << a.x() << ',' << a.y() << ',' << a.z() << '\n';
}

void WriteReport(const fs::path& p, const dds::GoalResult& r, const RunInfo& info) {
  nlohmann::json j;
  j["goal_id"] = dds::ToString(r.id);
  j["backend"] = r.backend.empty() ? info.backend : r.backend;
  j["scene"] = r.scene_name.empty() ? info.scene : r.scene_name;
  j["service"] = info.service;
  j["instance"] = info.instance;
  j["local"] = info.local;
  j["strategy"] = info.strategy;
  if (info.object) j["object"] = ObjectJson(*info.object);
  j["thresholds"] = ThresholdsJson(info);
  if (info.params_in_force) j["params"] = ParamsJson(*info.params_in_force);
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
  j["reconfigurations"] = {{"small", r.reconfigurations_small}, {"large", r.reconfigurations_large}};
  j["cloud_chunks"] = {{"published", r.cloud_chunks}, {"received", info.chunks_received},
                       {"complete", info.chunks_complete}};
  j["loop_step_us"] = {{"mean", r.loop_step_mean_us}, {"max", r.loop_step_max_us}};
  if (r.has_quality) {
    j["coverage_5mm"] = r.coverage_5mm;
    j["mean_error_mm"] = r.mean_error_mm;
    j["max_error_mm"] = r.max_error_mm;
    j["chamfer_mm"] = r.chamfer_mm;
  }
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

std::vector<std::string> WriteOutputs(const std::string& dir, const dds::GoalResult& r, const RunInfo& info) {
  const fs::path d(dir);
  fs::create_directories(d);
  std::vector<std::string> files;
  const fs::path pcd = d / "cloud.pcd", ply = d / "cloud.ply";
  if (!exploration::WriteCloudPcd(pcd.string(), r.cloud)) throw std::runtime_error("cannot write " + pcd.string());
  if (r.cloud.empty()) {
    // PCL refuses empty clouds: a valid empty PLY by hand
    std::ofstream out = Open(ply);
    out << "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  } else if (!exploration::WriteCloudPly(ply.string(), r.cloud)) {
    throw std::runtime_error("cannot write " + ply.string());
  }
  files = {pcd.string(), ply.string()};
  WriteProgress(d / "progress.csv", r);
  WriteEvents(d / "events.csv", r);
  WriteAttractive(d / "attractive_remaining.csv", r);
  WriteReport(d / "report.json", r, info);
  for (const char* f : {"progress.csv", "events.csv", "attractive_remaining.csv", "report.json"}) {
    files.push_back((d / f).string());
  }
  return files;
}

}  // namespace tactex::cli
