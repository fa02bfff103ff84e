#include "idl_conversion.hpp"

#include <algorithm>

namespace tactex::dds::detail {
namespace {

msg::Vec3 V(const Eigen::Vector3d& v) {
  msg::Vec3 m;
  m.x(v.x()); m.y(v.y()); m.z(v.z());
  return m;
}
Eigen::Vector3d V(const msg::Vec3& m) { return {m.x(), m.y(), m.z()}; }

}  // namespace

msg::GoalRequest ToIdl(const GoalSpec& goal, const std::string& service, const std::string& client_id) {
  msg::GoalRequest m;
  m.goal_id(goal.id);
  m.service(service);
  m.client_id(client_id);
  m.has_estimate(goal.estimate.has_value());
  if (goal.estimate) m.estimate(ToIdl(*goal.estimate));
  m.has_scene(goal.object.has_value());
  if (goal.object) m.scene(ToIdl(*goal.object));
  m.scene_name(goal.scene_name);
  for (const auto& [name, value] : goal.params) {
    msg::ParamOverride p;
    p.name(name);
    p.value(value);
    m.params().push_back(p);
  }
  m.max_steps(goal.max_steps);
  return m;
}

GoalSpec FromIdl(const msg::GoalRequest& m) {
  GoalSpec g;
  g.id = m.goal_id();
  if (m.has_estimate()) g.estimate = FromIdl(m.estimate());
  if (m.has_scene()) g.object = FromIdl(m.scene());
  g.scene_name = m.scene_name().to_string();
  for (const auto& p : m.params()) g.params.emplace_back(p.name().to_string(), p.value());
  g.max_steps = m.max_steps();
  return g;
}

msg::SceneObject ToIdl(const hal::ObjectSpec& o) {
  msg::SceneObject m;
  m.kind(static_cast<std::uint8_t>(o.kind));
  m.radius(o.radius);
  m.length(o.length);
  m.size(V(o.size));
  m.position(V(o.X_WO.translation()));
  m.rpy(V(hal::RpyFromRotation(o.X_WO.rotation())));  // R = Rz(yaw) Ry(pitch) Rx(roll)
  m.mesh_path(o.mesh_path);
  m.mesh_scale(o.mesh_scale);
  return m;
}

hal::ObjectSpec FromIdl(const msg::SceneObject& m) {
  hal::ObjectSpec o;
  o.kind = static_cast<hal::ObjectSpec::Kind>(m.kind());
  o.radius = m.radius();
  o.length = m.length();
  o.size = V(m.size());
  o.X_WO = hal::PoseFromXyzRpy(V(m.position()), V(m.rpy()));
  o.mesh_path = m.mesh_path().to_string();
  o.mesh_scale = m.mesh_scale();
  return o;
}

msg::ObjectEstimate ToIdl(const exploration::ObjectEstimate& e) {
  msg::ObjectEstimate m;
  m.center(V(e.center_W));
  msg::Quat q;
  q.w(e.orientation_W.w()); q.x(e.orientation_W.x()); q.y(e.orientation_W.y()); q.z(e.orientation_W.z());
  m.orientation(q);
  m.extents(V(e.extents));
  return m;
}

exploration::ObjectEstimate FromIdl(const msg::ObjectEstimate& m) {
  exploration::ObjectEstimate e;
  e.center_W = V(m.center());
  const auto& q = m.orientation();
  e.orientation_W = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized();
  e.extents = V(m.extents());
  return e;
}

msg::GoalStatus ToIdl(const GoalStatusInfo& s) {
  msg::GoalStatus m;
  m.goal_id(s.id);
  m.client_id(s.client_id);
  m.owner(s.owner);
  m.instance(s.instance);
  m.reply(s.reply);
  m.request_id(s.request_id);
  m.state(static_cast<std::uint8_t>(s.state));
  m.code(static_cast<std::uint8_t>(s.code));
  m.message(s.message.substr(0, 255));
  m.revision(s.revision);
  m.queue_position(s.queue_position);
  m.backend(s.backend);
  return m;
}

GoalStatusInfo FromIdl(const msg::GoalStatus& m) {
  GoalStatusInfo s;
  s.id = m.goal_id();
  s.client_id = m.client_id().to_string();
  s.owner = m.owner().to_string();
  s.instance = m.instance().to_string();
  s.reply = m.reply();
  s.request_id = m.request_id();
  s.state = static_cast<GoalState>(m.state());
  s.code = static_cast<ReasonCode>(m.code());
  s.message = m.message().to_string();
  s.revision = m.revision();
  s.queue_position = m.queue_position();
  s.backend = m.backend().to_string();
  return s;
}

msg::Progress ToIdl(const GoalId& id, const std::string& client_id, const exploration::ProgressSample& p,
                   std::uint64_t stamp_ns) {
  msg::Progress m;
  m.goal_id(id);
  m.client_id(client_id);
  m.step(p.step);
  m.time_s(p.time_s);
  m.contacts(p.contacts);
  m.attractive_remaining(p.attractive_remaining);
  m.attractive_initial(p.attractive_initial);
  m.repulsive_clusters(p.repulsive_clusters);
  m.nu_tcp(p.nu_tcp);
  m.nu_rcp(p.nu_rcp);
  m.control_state(static_cast<std::uint8_t>(p.state));
  std::array<std::uint8_t, 5> f{};
  for (size_t i = 0; i < std::min<size_t>(5, p.fingers.size()); ++i) f[i] = static_cast<std::uint8_t>(p.fingers[i]);
  m.fingers(f);
  m.stamp_ns(stamp_ns);
  return m;
}

exploration::ProgressSample FromIdl(const msg::Progress& m) {
  exploration::ProgressSample p;
  p.step = m.step();
  p.time_s = m.time_s();
  p.contacts = m.contacts();
  p.attractive_remaining = m.attractive_remaining();
  p.attractive_initial = m.attractive_initial();
  p.repulsive_clusters = m.repulsive_clusters();
  p.nu_tcp = m.nu_tcp();
  p.nu_rcp = m.nu_rcp();
  p.state = static_cast<exploration::ControlState>(m.control_state());
  for (std::uint8_t f : m.fingers()) p.fingers.push_back(static_cast<exploration::FingerState>(f));
  return p;
}

msg::CloudPoint ToIdl(const exploration::ContactPoint& c) {
  msg::CloudPoint m;
  m.x(static_cast<float>(c.p_W.x())); m.y(static_cast<float>(c.p_W.y())); m.z(static_cast<float>(c.p_W.z()));
  m.has_normal(c.has_normal);
  m.nx(static_cast<float>(c.n_W.x())); m.ny(static_cast<float>(c.n_W.y())); m.nz(static_cast<float>(c.n_W.z()));
  m.pad(static_cast<std::int16_t>(c.pad));
  m.step(c.step);
  return m;
}

exploration::ContactPoint FromIdl(const msg::CloudPoint& m) {
  exploration::ContactPoint c;
  c.p_W = Eigen::Vector3d(m.x(), m.y(), m.z());
  c.has_normal = m.has_normal();
  c.n_W = Eigen::Vector3d(m.nx(), m.ny(), m.nz());
  c.pad = m.pad();
  c.step = m.step();
  return c;
}

// resize and assign in place: a reused sample keeps its (warm) capacity
void ToIdl(const std::vector<exploration::ContactPoint>& cloud, msg::CloudArrays* out) {
  const std::size_t n = cloud.size();
  out->xyz().resize(3 * n);
  out->normals().resize(3 * n);
  out->has_normal().resize(n);
  out->pad().resize(n);
  out->step().resize(n);
  float* xyz = out->xyz().data();
  float* nrm = out->normals().data();
  for (std::size_t i = 0; i < n; ++i) {
    const exploration::ContactPoint& c = cloud[i];
    for (int k = 0; k < 3; ++k) {
      xyz[3 * i + k] = static_cast<float>(c.p_W[k]);
      nrm[3 * i + k] = static_cast<float>(c.n_W[k]);
    }
    out->has_normal()[i] = c.has_normal ? 1 : 0;
    out->pad()[i] = static_cast<std::int16_t>(c.pad);
    out->step()[i] = c.step;
  }
}

bool ConsistentCloud(const msg::CloudArrays& m) {
  const std::size_t n = m.step().size();
  if (m.xyz().size() != 3 * n || m.normals().size() != 3 * n || m.has_normal().size() != n || m.pad().size() != n)
    return false;
  return std::all_of(m.has_normal().begin(), m.has_normal().end(), [](std::uint8_t b) { return b <= 1; });
}

std::vector<exploration::ContactPoint> FromIdl(const msg::CloudArrays& m) {
  std::vector<exploration::ContactPoint> cloud;
  if (!ConsistentCloud(m)) return cloud;
  const std::size_t n = m.step().size();
  cloud.resize(n);
  const float* xyz = m.xyz().data();
  const float* nrm = m.normals().data();
  for (std::size_t i = 0; i < n; ++i) {
    exploration::ContactPoint& c = cloud[i];
    c.p_W = Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    c.n_W = Eigen::Vector3d(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]);
    c.has_normal = m.has_normal()[i] != 0;
    c.pad = m.pad()[i];
    c.step = m.step()[i];
  }
  return cloud;
}

msg::ReconfigurationEvent ToIdl(const GoalId& id, const std::string& client_id, std::uint32_t seq,
                                const exploration::ReconfigurationEvent& e) {
  msg::ReconfigurationEvent m;
  m.goal_id(id);
  m.client_id(client_id);
  m.seq(seq);
  m.kind(static_cast<std::uint8_t>(e.kind));
  m.step(e.step);
  m.time_s(e.time_s);
  m.nu_tcp(e.nu_tcp);
  m.nu_rcp(e.nu_rcp);
  return m;
}

exploration::ReconfigurationEvent FromIdl(const msg::ReconfigurationEvent& m) {
  exploration::ReconfigurationEvent e;
  e.kind = static_cast<exploration::ReconfigurationEvent::Kind>(std::min<int>(m.kind(), 3));
  e.step = m.step();
  e.time_s = m.time_s();
  e.nu_tcp = m.nu_tcp();
  e.nu_rcp = m.nu_rcp();
  return e;
}

void ToIdl(const GoalResult& r, const std::string& client_id, msg::Result* out) {
  msg::Result& m = *out;
  m.goal_id(r.id);
  m.client_id(client_id);
  m.state(static_cast<std::uint8_t>(r.state));
  m.code(static_cast<std::uint8_t>(r.code));
  m.message(r.message.substr(0, 255));
  m.termination(static_cast<std::uint8_t>(r.termination));
  m.backend(r.backend);
  m.scene_name(r.scene_name);
  m.steps(r.steps);
  m.sim_time_s(r.sim_time_s);
  m.wall_time_s(r.wall_time_s);
  m.contacts(r.contacts);
  m.attractive_initial(r.attractive_initial);
  m.attractive_remaining(r.attractive_remaining);
  m.attractive_refined(r.attractive_refined);
  m.reconfigurations_small(r.reconfigurations_small);
  m.reconfigurations_large(r.reconfigurations_large);
  m.cloud_chunks(r.cloud_chunks);
  m.has_quality(r.has_quality);
  m.coverage_5mm(r.coverage_5mm);
  m.mean_error_mm(r.mean_error_mm);
  m.max_error_mm(r.max_error_mm);
  m.chamfer_mm(r.chamfer_mm);
  m.loop_step_mean_us(r.loop_step_mean_us);
  m.loop_step_max_us(r.loop_step_max_us);
  m.dropped_samples(r.dropped_samples);
  ToIdl(r.cloud, &m.cloud());
  m.history().clear();
  m.history().reserve(r.history.size());
  for (const auto& p : r.history) {
    msg::ProgressRow row;
    row.step(p.step);
    row.time_s(static_cast<float>(p.time_s));
    row.contacts(p.contacts);
    row.attractive_remaining(p.attractive_remaining);
    row.nu_tcp(static_cast<float>(p.nu_tcp));
    row.nu_rcp(static_cast<float>(p.nu_rcp));
    row.control_state(static_cast<std::uint8_t>(p.state));
    m.history().push_back(row);
  }
  m.events().clear();
  std::uint32_t seq = 0;
  for (const auto& e : r.events) m.events().push_back(ToIdl(r.id, std::string(), seq++, e));
  m.attractive_points().clear();
  for (const auto& p : r.attractive_points) m.attractive_points().push_back(V(p));
  m.joint_names().assign(r.joint_names.begin(), r.joint_names.end());
  m.joint_times_s() = r.joint_times_s;
  m.joint_positions() = r.joint_positions;
}

GoalResult FromIdl(const msg::Result& m) {
  GoalResult r;
  r.id = m.goal_id();
  r.state = static_cast<GoalState>(m.state());
  r.code = static_cast<ReasonCode>(m.code());
  r.message = m.message().to_string();
  r.termination = static_cast<exploration::TerminationReason>(m.termination());
  r.backend = m.backend().to_string();
  r.scene_name = m.scene_name().to_string();
  r.steps = m.steps();
  r.sim_time_s = m.sim_time_s();
  r.wall_time_s = m.wall_time_s();
  r.contacts = m.contacts();
  r.attractive_initial = m.attractive_initial();
  r.attractive_remaining = m.attractive_remaining();
  r.attractive_refined = m.attractive_refined();
  r.reconfigurations_small = m.reconfigurations_small();
  r.reconfigurations_large = m.reconfigurations_large();
  r.cloud_chunks = m.cloud_chunks();
  r.has_quality = m.has_quality();
  r.coverage_5mm = m.coverage_5mm();
  r.mean_error_mm = m.mean_error_mm();
  r.max_error_mm = m.max_error_mm();
  r.chamfer_mm = m.chamfer_mm();
  r.loop_step_mean_us = m.loop_step_mean_us();
  r.loop_step_max_us = m.loop_step_max_us();
  r.dropped_samples = m.dropped_samples();
  r.cloud = FromIdl(m.cloud());
  for (const auto& row : m.history()) {
    exploration::ProgressSample p;
    p.step = row.step();
    p.time_s = row.time_s();
    p.contacts = row.contacts();
    p.attractive_remaining = row.attractive_remaining();
    p.attractive_initial = r.attractive_initial;
    p.nu_tcp = row.nu_tcp();
    p.nu_rcp = row.nu_rcp();
    p.state = static_cast<exploration::ControlState>(row.control_state());
    r.history.push_back(p);
  }
  for (const auto& e : m.events()) r.events.push_back(FromIdl(e));
  for (const auto& p : m.attractive_points()) r.attractive_points.push_back(V(p));
  for (const auto& n : m.joint_names()) r.joint_names.push_back(n.to_string());
  // a trajectory whose arrays disagree is dropped, not misread
  if (!r.joint_names.empty() && m.joint_positions().size() == m.joint_times_s().size() * r.joint_names.size()) {
    r.joint_times_s = m.joint_times_s();
    r.joint_positions = m.joint_positions();
  }
  return r;
}

msg::ServiceInfo ToIdl(const ServiceDescription& d) {
  msg::ServiceInfo m;
  m.name(d.name);
  m.instance(d.instance);
  m.backend(d.backend);
  m.host(d.host);
  m.pid(d.pid);
  m.max_concurrent_goals(d.max_concurrent_goals);
  m.max_queued_goals(d.max_queued_goals);
  m.running(d.running);
  m.queued(d.queued);
  m.serving(d.serving);
  return m;
}

ServiceDescription FromIdl(const msg::ServiceInfo& m) {
  ServiceDescription d;
  d.name = m.name().to_string();
  d.instance = m.instance().to_string();
  d.backend = m.backend().to_string();
  d.host = m.host().to_string();
  d.pid = m.pid();
  d.max_concurrent_goals = m.max_concurrent_goals();
  d.max_queued_goals = m.max_queued_goals();
  d.running = m.running();
  d.queued = m.queued();
  d.serving = m.serving();
  return d;
}

}  // namespace tactex::dds::detail
