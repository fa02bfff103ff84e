#include "tactex/scenes/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "tactex/hal/resources.hpp"

namespace tactex::scenes {
namespace {

namespace fs = std::filesystem;
using hal::ObjectSpec;

[[noreturn]] void Fail(const std::string& origin, const std::string& field, const std::string& what) {
  throw std::invalid_argument("scene " + origin + ": '" + field + "' " + what);
}

void RefuseUnknown(const YAML::Node& n, const std::set<std::string>& keys, const std::string& origin,
                   const std::string& prefix) {
  if (!n.IsMap()) Fail(origin, prefix.empty() ? "<root>" : prefix, "must be a map");
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    if (!keys.count(k)) Fail(origin, prefix + k, "is not a known field");
  }
}

template <class T>
T Get(const YAML::Node& n, const std::string& key, const std::string& origin, const std::string& field) {
  if (!n[key]) Fail(origin, field, "is required");
  try {
    return n[key].as<T>();
  } catch (const YAML::Exception&) {
    Fail(origin, field, "has the wrong type");
  }
}

double GetRange(const YAML::Node& n, const std::string& key, double lo, double hi, const std::string& origin,
                const std::string& field) {
  double v = Get<double>(n, key, origin, field);
  if (!(std::isfinite(v) && v >= lo && v <= hi)) {
    std::ostringstream s;
    s << "= " << v << " is out of range [" << lo << ", " << hi << "]";
    Fail(origin, field, s.str());
  }
  return v;
}

Eigen::Vector3d GetVec3(const YAML::Node& n, const std::string& key, double lo, double hi, const std::string& origin,
                        const std::string& field) {
  if (!n[key] || !n[key].IsSequence() || n[key].size() != 3) Fail(origin, field, "must be a list of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    YAML::Node e = n[key][i];
    YAML::Node wrap;
    wrap["v"] = e;
    v[i] = GetRange(wrap, "v", lo, hi, origin, field + "[" + std::to_string(i) + "]");
  }
  return v;
}

Eigen::Isometry3d ParsePose(const YAML::Node& o, const std::string& origin) {
  Eigen::Vector3d xyz = GetVec3(o, "position", -10.0, 10.0, origin, "object.position");
  if (o["rpy"] && o["rpy_deg"]) Fail(origin, "object.rpy", "and 'object.rpy_deg' are exclusive");
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  if (o["rpy_deg"]) rpy = GetVec3(o, "rpy_deg", -360.0, 360.0, origin, "object.rpy_deg") * (M_PI / 180.0);
  if (o["rpy"]) rpy = GetVec3(o, "rpy", -2 * M_PI, 2 * M_PI, origin, "object.rpy");
  return hal::PoseFromXyzRpy(xyz, rpy);
}

ObjectSpec ParseObject(const YAML::Node& o, const std::string& base_dir, const std::string& origin) {
  RefuseUnknown(o, {"kind", "radius", "length", "size", "mesh", "mesh_scale", "position", "rpy", "rpy_deg"}, origin,
                "object.");
  ObjectSpec s;
  const std::string kind = Get<std::string>(o, "kind", origin, "object.kind");
  try {
    s.kind = hal::ParseObjectKind(kind);
  } catch (const std::exception&) {
    Fail(origin, "object.kind", "= '" + kind + "' is not one of sphere, cylinder, box, capsule, mesh");
  }
  constexpr double kMin = 0.002, kMax = 2.0;
  if (s.kind != ObjectSpec::Kind::kBox && s.kind != ObjectSpec::Kind::kMesh)
    s.radius = GetRange(o, "radius", kMin, kMax, origin, "object.radius");
  if (s.kind == ObjectSpec::Kind::kCylinder) s.length = GetRange(o, "length", kMin, kMax, origin, "object.length");
  if (s.kind == ObjectSpec::Kind::kCapsule) s.length = GetRange(o, "length", 0.0, kMax, origin, "object.length");
  if (s.kind == ObjectSpec::Kind::kBox) s.size = GetVec3(o, "size", kMin, kMax, origin, "object.size");
  if (s.kind == ObjectSpec::Kind::kMesh) {
    fs::path p = Get<std::string>(o, "mesh", origin, "object.mesh");
    if (p.is_relative()) p = fs::path(base_dir) / p;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) Fail(origin, "object.mesh", "file '" + p.string() + "' does not exist");
    s.mesh_path = fs::weakly_canonical(p, ec).string();
    if (o["mesh_scale"]) s.mesh_scale = GetRange(o, "mesh_scale", 1e-4, 1e4, origin, "object.mesh_scale");
  }
  s.X_WO = ParsePose(o, origin);
  try {
    s.Validate();
  } catch (const std::exception& e) {
    throw std::invalid_argument("scene " + origin + ": " + e.what());
  }
  return s;
}

}  // namespace

Scene ParseScene(const std::string& text, const std::string& base_dir, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("scene " + origin + ": not valid YAML: " + e.what());
  }
  RefuseUnknown(root, {"name", "description", "paper", "object"}, origin, "");
  Scene sc;
  sc.name = Get<std::string>(root, "name", origin, "name");
  if (sc.name.empty()) Fail(origin, "name", "must not be empty");
  if (root["description"]) sc.description = Get<std::string>(root, "description", origin, "description");
  if (root["paper"]) {
    const YAML::Node p = root["paper"];
    RefuseUnknown(p, {"attractive", "reconfigurations"}, origin, "paper.");
    if (p["attractive"]) sc.paper_attractive = static_cast<int>(GetRange(p, "attractive", 0, 1e6, origin, "paper.attractive"));
    if (p["reconfigurations"])
      sc.paper_reconfigurations = static_cast<int>(GetRange(p, "reconfigurations", 0, 1e6, origin, "paper.reconfigurations"));
  }
  if (!root["object"]) Fail(origin, "object", "is required");
  sc.object = ParseObject(root["object"], base_dir, origin);
  return sc;
}

std::vector<std::string> SceneSearchPath() { return hal::ResourceSearchPath(hal::ResourceKind::kScene); }

std::vector<std::string> ListScenes() {
  std::set<std::string> names;
  for (const auto& d : SceneSearchPath()) {
    std::error_code ec;
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().extension() == ".yaml") names.insert(it->path().stem().string());
  }
  return {names.begin(), names.end()};
}

namespace {

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// " Did you mean a, b?" for the catalogue names nearest to `name` (or those
// it starts), else ""
std::string Suggestions(const std::string& name) {
  std::vector<std::pair<std::size_t, std::string>> near;
  for (const auto& n : ListScenes()) {
    const std::size_t d = n.rfind(name, 0) == 0 ? 0 : EditDistance(name, n);
    if (d <= std::max<std::size_t>(2, name.size() / 3)) near.emplace_back(d, n);
  }
  std::sort(near.begin(), near.end());
  std::string s;
  for (std::size_t i = 0; i < near.size() && i < 3; ++i) s += (i ? ", " : " Did you mean ") + near[i].second;
  return s.empty() ? s : s + "?";
}

}  // namespace

Scene LoadScene(const std::string& name_or_path) {
  fs::path file;
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       (name_or_path.size() > 5 && name_or_path.substr(name_or_path.size() - 5) == ".yaml");
  if (is_path) {
    file = name_or_path;
  } else {
    try {
      file = hal::FindResource(hal::ResourceKind::kScene, name_or_path + ".yaml");
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(std::string(e.what()) + Suggestions(name_or_path) +
                                  " (`tactex scenes` lists the scenes)");
    }
  }
  std::ifstream in(file);
  if (!in) throw std::invalid_argument("scene file '" + file.string() + "' cannot be read");
  std::stringstream buf;
  buf << in.rdbuf();
  return ParseScene(buf.str(), file.parent_path().string(), "'" + file.string() + "'");
}

}  // namespace tactex::scenes
