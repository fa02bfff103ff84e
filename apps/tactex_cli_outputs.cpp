#include <filesystem>
#include <fstream>
#include <iomanip>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "tactex/exploration/cloud_io.hpp"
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

void WriteReport(const fs::path& p, const dds::GoalResult& r, const RunInfo& info) {
  nlohmann::json j;
  j["goal_id"] = dds::ToString(r.id);
  j["backend"] = r.backend.empty() ? info.backend : r.backend;
  j["scene"] = r.scene_name.empty() ? info.scene : r.scene_name;
  j["service"] = info.service;
  j["local"] = info.local;
  j["final_state"] = dds::GoalStateName(r.state);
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
  WriteReport(d / "report.json", r, info);
  for (const char* f : {"progress.csv", "events.csv", "report.json"}) files.push_back((d / f).string());
  return files;
}

}  // namespace tactex::cli
