#include "goal_validation.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "idl_conversion.hpp"
#include "tactex/hal/mesh_file.hpp"
#include "tactex/exploration/param_overrides.hpp"
#include "tactex/exploration/object_estimate.hpp"

namespace tactex::dds::detail {
namespace {

namespace fs = std::filesystem;
constexpr double kMaxDistance = 10.0;  // any position further away is absurd [m]

bool Finite(const msg::Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }
bool Within(const msg::Vec3& v, double r) {
  return Finite(v) && std::fabs(v.x()) <= r && std::fabs(v.y()) <= r && std::fabs(v.z()) <= r;
}
Rejection Invalid(const std::string& field, const std::string& why) {
  return {ReasonCode::kInvalidField, field + ": " + why};
}

std::optional<Rejection> CheckEstimate(const msg::ObjectEstimate& e, double max_extent) {
  if (!Within(e.center(), kMaxDistance)) return Invalid("estimate.center", "must be finite, |x|,|y|,|z| <= 10 m");
  const auto& q = e.orientation();
  const double n = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
  if (!std::isfinite(n) || n < 0.5 || n > 2.0)
    return Invalid("estimate.orientation", "must be a finite quaternion of norm near 1");
  const auto& x = e.extents();
  if (!Finite(x) || x.x() <= 0 || x.y() <= 0 || x.z() <= 0 || x.x() > max_extent || x.y() > max_extent ||
      x.z() > max_extent)
    return Invalid("estimate.extents", "must be finite, in (0, " + std::to_string(max_extent) + "] m");
  return std::nullopt;
}

std::optional<Rejection> CheckMesh(const msg::SceneObject& s, const GoalLimits& limits, std::string* resolved) {
  const std::string& p = s.mesh_path().to_string();
  if (p.empty()) return Invalid("scene.mesh_path", "required for kind mesh");
  if (!PrintableId(p, false) || p.find("..") != std::string::npos)
    return Invalid("scene.mesh_path", "must be printable and must not contain '..'");
  if (!hal::IsMeshFile(p)) return Invalid("scene.mesh_path", "must be a mesh file: " + hal::MeshFileExtensionList());
  for (const std::string& dir : limits.mesh_dirs) {
    std::error_code ec;
    const fs::path candidate = fs::path(p).is_absolute() ? fs::path(p) : fs::path(dir) / p;
    const fs::path canon = fs::weakly_canonical(candidate, ec);
    if (ec || !fs::is_regular_file(canon, ec)) continue;
    const std::string c = canon.string();
    if (c.compare(0, dir.size(), dir) == 0 && (c.size() == dir.size() || c[dir.size()] == '/')) {
      if (fs::file_size(canon, ec) > 256u * 1024 * 1024) return Invalid("scene.mesh_path", "file larger than 256 MiB");
      *resolved = c;
      return std::nullopt;
    }
  }
  std::string dirs;
  for (const std::string& dir : limits.mesh_dirs) dirs += (dirs.empty() ? "" : ", ") + dir;
  return Invalid("scene.mesh_path", "'" + p + "' is not a readable file under the service's mesh directories (" +
                                        (dirs.empty() ? std::string("none") : dirs) +
                                        "; service config key mesh_dirs, or tactex explore --local)");
}

std::optional<Rejection> CheckScene(const msg::SceneObject& s, const GoalLimits& limits, std::string* mesh) {
  const double max_e = limits.config->max_object_extent;
  if (s.kind() > 4) return Invalid("scene.kind", "must be 0..4 (sphere, cylinder, box, capsule, mesh)");
  const auto kind = static_cast<hal::ObjectSpec::Kind>(s.kind());
  bool supported = false;
  for (auto k : limits.supported_kinds) supported |= (k == kind);
  if (!supported)
    return Rejection{ReasonCode::kUnsupported, std::string("scene.kind: backend '") + limits.config->backend +
                                                   "' cannot build a " + hal::ObjectKindName(kind)};
  if (!Within(s.position(), kMaxDistance)) return Invalid("scene.position", "must be finite, |x|,|y|,|z| <= 10 m");
  if (!Within(s.rpy(), 100.0)) return Invalid("scene.rpy", "must be finite angles [rad]");
  const bool round = kind == hal::ObjectSpec::Kind::kSphere || kind == hal::ObjectSpec::Kind::kCylinder ||
                     kind == hal::ObjectSpec::Kind::kCapsule;
  if (round && !(std::isfinite(s.radius()) && s.radius() > 0 && 2 * s.radius() <= max_e))
    return Invalid("scene.radius", "must be finite, in (0, max_object_extent / 2] m");
  if ((kind == hal::ObjectSpec::Kind::kCylinder || kind == hal::ObjectSpec::Kind::kCapsule) &&
      !(std::isfinite(s.length()) && s.length() > 0 && s.length() <= max_e))
    return Invalid("scene.length", "must be finite, in (0, max_object_extent] m");
  if (kind == hal::ObjectSpec::Kind::kBox) {
    const auto& z = s.size();
    if (!Finite(z) || z.x() <= 0 || z.y() <= 0 || z.z() <= 0 || z.x() > max_e || z.y() > max_e || z.z() > max_e)
      return Invalid("scene.size", "must be finite, in (0, max_object_extent] m");
  }
  if (kind == hal::ObjectSpec::Kind::kMesh) {
    if (!(std::isfinite(s.mesh_scale()) && s.mesh_scale() > 0 && s.mesh_scale() <= 100))
      return Invalid("scene.mesh_scale", "must be finite, in (0, 100]");
    return CheckMesh(s, limits, mesh);
  }
  return std::nullopt;
}

std::optional<Rejection> CheckParams(const msg::GoalRequest& m, const GoalLimits& limits, ValidGoal* out) {
  const ServiceConfig& cfg = *limits.config;
  out->params = exploration::ExplorationParams{};
  out->params.control_period = cfg.control_period_s;
  out->params.termination.max_steps = cfg.default_steps;
  try {
    for (const auto& p : m.params())
      if (!PrintableId(p.name().to_string(), false)) return Invalid("params", "parameter names must be printable");
    exploration::ApplyParamOverrides(out->spec.params, &out->params);
    if (m.max_steps() < 0 || m.max_steps() > cfg.max_steps)
      return Invalid("max_steps", "must be in [0, " + std::to_string(cfg.max_steps) + "] (0: default)");
    if (m.max_steps() > 0) out->params.termination.max_steps = m.max_steps();
    if (out->params.termination.max_steps > cfg.max_steps)
      return Invalid("params.termination.max_steps", "must be <= " + std::to_string(cfg.max_steps));
    out->params.Validate();
  } catch (const std::invalid_argument& e) {
    return Rejection{ReasonCode::kInvalidField, e.what()};
  }
  // the N^3 window is evaluated per RCP and step: cap the CPU a goal may take
  if (out->params.velocity.window_n > 9) return Invalid("params.velocity.window_n", "must be <= 9");
  if (out->params.contact.max_hull_points > 256)
    return Invalid("params.contact.max_hull_points", "must be <= 256");
  return std::nullopt;
}

}  // namespace

bool PrintableId(const std::string& s, bool allow_empty) {
  if (s.empty()) return allow_empty;
  for (unsigned char c : s)
    if (c < 0x20 || c > 0x7e) return false;
  return true;
}

double GridSourceCount(const Eigen::Vector3d& extents, double spacing) {
  double n = 1.0;
  for (int i = 0; i < 3; ++i) n *= std::round(extents[i] / spacing) + 1.0;
  return n;
}

std::optional<Rejection> ValidateGoal(const msg::GoalRequest& m, const GoalLimits& limits, ValidGoal* out) {
  const ServiceConfig& cfg = *limits.config;
  bool any = false;
  for (auto b : m.goal_id()) any |= (b != 0);
  if (!any) return Invalid("goal_id", "must not be all zero");
  if (!PrintableId(m.client_id().to_string(), false)) return Invalid("client_id", "must be printable and non-empty");
  if (!PrintableId(m.scene_name().to_string(), true)) return Invalid("scene_name", "must be printable");
  if (!m.has_estimate() && !m.has_scene()) return Invalid("estimate", "required when no scene object is given");
  if (m.has_estimate())
    if (auto r = CheckEstimate(m.estimate(), cfg.max_object_extent)) return r;
  std::string mesh;
  if (m.has_scene())
    if (auto r = CheckScene(m.scene(), limits, &mesh)) return r;
  if (m.has_scene() && m.scene().kind() == 4 && !m.has_estimate())
    return Invalid("estimate", "required for mesh objects (their extents are unknown to the service)");

  out->spec = FromIdl(m);
  out->client_id = m.client_id().to_string();
  if (out->spec.object && !mesh.empty()) out->spec.object->mesh_path = mesh;
  if (auto r = CheckParams(m, limits, out)) return r;
  try {
    out->estimate = out->spec.estimate ? *out->spec.estimate : exploration::EstimateFromObject(*out->spec.object);
    out->estimate.Validate();
  } catch (const std::invalid_argument& e) {
    return Rejection{ReasonCode::kInvalidField, e.what()};
  }
  // the attractive grid would exhaust memory / CPU
  const double n = GridSourceCount(out->estimate.extents, out->params.field.grid_spacing);
  if (n > cfg.max_attractive_sources)
    return Invalid("params.field.grid_spacing", "the estimate would need " + std::to_string(static_cast<long>(n)) +
                                                    " attractive sources (limit " +
                                                    std::to_string(cfg.max_attractive_sources) + ")");
  return std::nullopt;
}

bool ValidCommand(const msg::GoalCommand& m) {
  if (!PrintableId(m.client_id().to_string(), false)) return false;
  if (m.kind() > static_cast<std::uint8_t>(CommandKind::kStatus)) return false;
  if (m.kind() == static_cast<std::uint8_t>(CommandKind::kCancelAll)) return true;
  bool any = false;
  for (auto b : m.goal_id()) any |= (b != 0);
  return any;
}

}  // namespace tactex::dds::detail
