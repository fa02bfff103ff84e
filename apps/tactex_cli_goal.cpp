#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "tactex/exploration/object_estimate.hpp"
#include "tactex/scenes/scene.hpp"
#include "tactex_cli.hpp"

namespace tactex::cli {

Replay ReadReplay(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("--replay '" + path + "': cannot be read");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::invalid_argument("--replay '" + path + "': not JSON (" + e.what() + ")");
  }
  auto need = [&](const nlohmann::json& node, const char* key) -> const nlohmann::json& {
    if (!node.is_object() || !node.contains(key))
      throw std::invalid_argument("--replay '" + path + "': no '" + key + "' (a report.json of tactex explore is needed)");
    return node.at(key);
  };
  try {
    if (j.value("schema_version", 0) != 1)
      throw std::invalid_argument("--replay '" + path + "': schema_version " + j.value("schema_version", nlohmann::json(nullptr)).dump() +
                                  ", this tactex reads 1");
    Replay r;
    const nlohmann::json& o = need(j, "object");
    r.object.kind = need(o, "kind").get<std::string>();
    if (o.contains("radius")) r.object.radius = o.at("radius").get<double>();
    if (o.contains("length")) r.object.length = o.at("length").get<double>();
    if (o.contains("size")) r.object.size = o.at("size").get<std::vector<double>>();
    if (o.contains("mesh")) r.object.mesh = o.at("mesh").get<std::string>();
    if (o.contains("mesh_scale")) r.object.mesh_scale = o.at("mesh_scale").get<double>();
    r.object.pose = need(o, "pose").get<std::vector<double>>();
    r.object.label = j.value("scene", std::string());
    const nlohmann::json& params = need(j, "params");
    r.steps = need(params, "termination.max_steps").get<int>();
    for (const auto& [name, value] : need(j, "overrides").items()) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.17g", value.get<double>());
      r.params.push_back(name + "=" + buf);
    }
    r.local = j.value("local", false);
    r.backend = j.value("backend", std::string());
    if (j.contains("backend_options") && j.at("backend_options").is_string())
      r.backend_options = j.at("backend_options").get<std::string>();
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("--replay '" + path + "': " + e.what());
  }
}

dds::GoalSpec MakeGoal(const ObjectArgs& a) {
  dds::GoalSpec g;
  hal::ObjectSpec o;
  if (!a.scene.empty()) {
    const scenes::Scene s = scenes::LoadScene(a.scene);
    o = s.object;
    g.scene_name = s.name;
  } else {
    if (a.kind.empty()) throw std::invalid_argument("give --scene NAME or --object KIND");
    o.kind = hal::ParseObjectKind(a.kind);
    o.radius = a.radius;
    o.length = a.length;
    if (!a.size.empty()) {
      if (a.size.size() != 3) throw std::invalid_argument("--size needs X,Y,Z");
      o.size = Eigen::Vector3d(a.size[0], a.size[1], a.size[2]);
    }
    o.mesh_path = a.mesh.empty() ? a.mesh : std::filesystem::absolute(a.mesh).lexically_normal().string();
    o.mesh_scale = a.mesh_scale;
    if (!a.pose.empty()) {
      if (a.pose.size() != 6) throw std::invalid_argument("--pose needs X,Y,Z,ROLL,PITCH,YAW");
      const double k = a.rpy_deg ? M_PI / 180.0 : 1.0;
      o.X_WO = hal::PoseFromXyzRpy({a.pose[0], a.pose[1], a.pose[2]}, {k * a.pose[3], k * a.pose[4], k * a.pose[5]});
    } else {
      // in front of the hand's home pose (the paper's "close placement")
      o.X_WO.translation() = hal::DefaultObjectPosition();
    }
    g.scene_name = "object:" + a.kind;
  }
  if (!a.label.empty()) g.scene_name = a.label;
  o.Validate();
  if (o.kind == hal::ObjectSpec::Kind::kMesh) g.estimate = exploration::EstimateFromMeshFile(o);
  g.object = o;
  return g;
}

}  // namespace tactex::cli
