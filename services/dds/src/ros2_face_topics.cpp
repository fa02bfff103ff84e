#include <cmath>
#include <cstring>
#include <limits>

#include "ros2_face_impl.hpp"

// The ROS 2 face's topics: the followed goal's cloud and joints, the
// attractive sources left, every goal's events and its feedback.
namespace tactex::dds::detail {
namespace {

// sensor_msgs/PointField datatypes
constexpr std::uint8_t kInt32 = 5, kFloat32 = 7;
// at most one contacts snapshot of the followed goal per interval
constexpr auto kCloudInterval = std::chrono::milliseconds(100);
// at most one feedback message per goal per interval
constexpr auto kFeedbackInterval = std::chrono::milliseconds(20);

sm::PointField_ Field(const char* name, std::uint32_t offset, std::uint8_t type) {
  sm::PointField_ f;
  f.name(name);
  f.offset(offset);
  f.datatype(type);
  f.count(1);
  return f;
}

void PutF32(std::uint8_t* p, double v) {
  const float f = static_cast<float>(v);
  std::memcpy(p, &f, 4);
}
void PutI32(std::uint8_t* p, int v) {
  const std::int32_t i = v;
  std::memcpy(p, &i, 4);
}

}  // namespace

void Ros2Face::OnContacts(const GoalId& id, const std::vector<exploration::ContactPoint>& points) {
  std::lock_guard<std::mutex> lock(mu_);
  Goal* g = Find(id);
  if (!g || g->ended) return;
  g->cloud.insert(g->cloud.end(), points.begin(), points.end());
  g->cloud_dirty = true;
  if (followed_ && *followed_ == id && Clock::now() - g->last_cloud >= kCloudInterval) PublishCloud(*g, false);
}

void Ros2Face::PublishCloud(Goal& g, bool final) {
  if (!g.cloud_dirty && !final) return;
  g.cloud_dirty = false;
  g.last_cloud = Clock::now();
  sm::PointCloud2_ c;
  c.header().stamp(RosTime(g.time_s));
  c.header().frame_id("world");
  c.height(1);
  c.width(static_cast<std::uint32_t>(g.cloud.size()));
  c.fields({Field("x", 0, kFloat32), Field("y", 4, kFloat32), Field("z", 8, kFloat32),
            Field("normal_x", 12, kFloat32), Field("normal_y", 16, kFloat32), Field("normal_z", 20, kFloat32),
            Field("pad", 24, kInt32), Field("step", 28, kInt32)});
  c.is_bigendian(false);
  c.point_step(32);
  c.row_step(32 * c.width());
  c.is_dense(true);
  c.data().resize(static_cast<std::size_t>(c.row_step()));
  std::uint8_t* p = c.data().data();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& q : g.cloud) {
    for (int k = 0; k < 3; ++k) PutF32(p + 4 * k, q.p_W[k]);
    for (int k = 0; k < 3; ++k) PutF32(p + 12 + 4 * k, q.has_normal ? q.n_W[k] : nan);
    PutI32(p + 24, q.pad);
    PutI32(p + 28, q.step);
    p += 32;
  }
  contacts_->write(&c);
}

void Ros2Face::OnEvent(const GoalId& id, const exploration::ReconfigurationEvent& e) {
  tm::ReconfigurationEvent_ m;
  m.header().stamp(RosTime(e.time_s));
  m.header().frame_id("world");
  m.goal_id().uuid(id);
  m.kind(static_cast<std::uint8_t>(e.kind));
  m.step(e.step);
  m.nu_tcp(e.nu_tcp);
  m.nu_rcp(e.nu_rcp);
  events_->write(&m);
  std::lock_guard<std::mutex> lock(mu_);
  if (Goal* g = Find(id)) {
    if (e.kind == exploration::ReconfigurationEvent::Kind::kSmallStart) ++g->small;
    if (e.kind == exploration::ReconfigurationEvent::Kind::kLargeStart) ++g->large;
  }
}

void Ros2Face::OnResult(const GoalId& id, const GoalResult& r) {
  std::lock_guard<std::mutex> lock(mu_);
  Goal* g = Find(id);
  if (!g) return;
  if (followed_ && *followed_ == id) {
    // the final cloud is the result's (the live one may have missed a tail)
    g->cloud = r.cloud;
    g->time_s = r.sim_time_s;
    g->cloud_dirty = true;
    sm::PointCloud2_ a;
    a.header().stamp(RosTime(r.sim_time_s));
    a.header().frame_id("world");
    a.height(1);
    a.width(static_cast<std::uint32_t>(r.attractive_points.size()));
    a.fields({Field("x", 0, kFloat32), Field("y", 4, kFloat32), Field("z", 8, kFloat32)});
    a.point_step(12);
    a.row_step(12 * a.width());
    a.is_dense(true);
    a.data().resize(a.row_step());
    for (std::size_t i = 0; i < r.attractive_points.size(); ++i)
      for (int k = 0; k < 3; ++k) PutF32(a.data().data() + 12 * i + 4 * k, r.attractive_points[i][k]);
    attractive_->write(&a);
  }
  if (!g->ros) return;
  if (g->held_feedback) WriteFeedback(*g, *g->held_feedback);  // the goal's last step, before its result
  ta::Explore_Result_ m;
  m.final_state(RosStatus(r.state));
  m.reason_code(static_cast<std::uint8_t>(r.code));
  m.message(r.message);
  m.steps(r.steps);
  m.sim_time_s(r.sim_time_s);
  m.contacts(r.contacts);
  m.attractive_initial(r.attractive_initial);
  m.attractive_remaining(r.attractive_remaining);
  m.reconfigurations_small(r.reconfigurations_small);
  m.reconfigurations_large(r.reconfigurations_large);
  m.has_quality(r.has_quality);
  m.coverage_5mm(r.coverage_5mm);
  m.mean_error_mm(r.mean_error_mm);
  m.max_error_mm(r.max_error_mm);
  g->result = m;
}

void Ros2Face::OnProgress(const GoalId& id, const exploration::ProgressSample& p) {
  std::lock_guard<std::mutex> lock(mu_);
  Goal* g = Find(id);
  if (!g) return;
  g->time_s = p.time_s;
  if (!g->ros) return;
  const auto now = Clock::now();
  if (now - g->last_feedback < kFeedbackInterval && p.state != exploration::ControlState::kFinished) {
    g->held_feedback = p;  // written at the end if nothing newer goes out (the last step always does)
    return;
  }
  g->last_feedback = now;
  WriteFeedback(*g, p);
}

void Ros2Face::WriteFeedback(Goal& g, const exploration::ProgressSample& p) {
  g.held_feedback.reset();
  const GoalId& id = g.id;
  ta::Explore_FeedbackMessage_ f;
  f.goal_id().uuid(id);
  f.feedback().step(p.step);
  f.feedback().sim_time_s(p.time_s);
  f.feedback().contacts(p.contacts);
  f.feedback().attractive_initial(p.attractive_initial);
  f.feedback().attractive_remaining(p.attractive_remaining);
  f.feedback().state(exploration::ControlStateName(p.state));
  f.feedback().reconfigurations_small(g.small);
  f.feedback().reconfigurations_large(g.large);
  feedback_->write(&f);
}

void Ros2Face::OnJoints(const GoalId& id, const hal::JointState& js) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!followed_ || *followed_ != id) return;
    const auto now = Clock::now();
    if (config_.ros2_joint_states_min_interval_ms > 0.0 &&
        now - last_joints_ < std::chrono::duration<double, std::milli>(config_.ros2_joint_states_min_interval_ms))
      return;
    last_joints_ = now;
  }
  if (js.position.size() != static_cast<long>(joint_names_.size())) return;
  sm::JointState_ m;
  m.header().stamp(RosTime(js.stamp_s));
  m.name(joint_names_);
  m.position(std::vector<double>(js.position.data(), js.position.data() + js.position.size()));
  if (js.velocity.size() == js.position.size())
    m.velocity(std::vector<double>(js.velocity.data(), js.velocity.data() + js.velocity.size()));
  joints_->write(&m);
}

}  // namespace tactex::dds::detail
