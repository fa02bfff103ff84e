#include "ros2_face_impl.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <regex>
#include <set>

#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/rtps/common/WriteParams.h>

#include "idl_conversion.hpp"
#include "tactex/scenes/scene.hpp"
#include "tactex_ros2_ddsPubSubTypes.h"

namespace tactex::dds::detail {


namespace {

// action_msgs/GoalStatus
constexpr std::int8_t kStatusUnknown = 0, kStatusAccepted = 1, kStatusExecuting = 2, kStatusCanceling = 3,
                      kStatusSucceeded = 4, kStatusCanceled = 5, kStatusAborted = 6;
// action_msgs/CancelGoal response codes
constexpr std::int8_t kCancelNone = 0, kCancelRejected = 1, kCancelUnknownGoal = 2, kCancelTerminated = 3;
// a reply waits this long for its client's reply reader to match
constexpr auto kReplyMatchWait = std::chrono::seconds(5);

builtin_interfaces::msg::dds_::Time_ WallTime() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch()).count();
  builtin_interfaces::msg::dds_::Time_ t;
  t.sec(static_cast<std::int32_t>(ns / 1000000000));
  t.nanosec(static_cast<std::uint32_t>(ns % 1000000000));
  return t;
}

bool IsZero(const GoalId& id) {
  for (auto b : id) if (b) return false;
  return true;
}

std::string Hex(const std::uint8_t* b, std::size_t n) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    s += d[b[i] >> 4];
    s += d[b[i] & 15];
  }
  return s;
}

}  // namespace

std::int8_t RosStatus(GoalState s) {
  switch (s) {
    case GoalState::kAccepted: return kStatusAccepted;
    case GoalState::kExecuting: return kStatusExecuting;
    case GoalState::kCanceling: return kStatusCanceling;
    case GoalState::kSucceeded: return kStatusSucceeded;
    case GoalState::kCanceled: return kStatusCanceled;
    case GoalState::kAborted: return kStatusAborted;
    case GoalState::kRejected: return kStatusUnknown;
  }
  return kStatusUnknown;
}

builtin_interfaces::msg::dds_::Time_ RosTime(double t_s) {
  builtin_interfaces::msg::dds_::Time_ t;
  if (!std::isfinite(t_s) || t_s < 0.0) t_s = 0.0;
  const double sec = std::floor(t_s);
  t.sec(static_cast<std::int32_t>(std::min(sec, 2147483647.0)));
  t.nanosec(static_cast<std::uint32_t>(std::min(999999999.0, std::round((t_s - sec) * 1e9))));
  return t;
}

bool IsRos2NameToken(const std::string& s) {
  static const std::regex kToken("[A-Za-z_][A-Za-z0-9_]*");
  return std::regex_match(s, kToken);
}

Ros2Names::Ros2Names(const std::string& s) {
  const std::string base = "tactex/" + s;
  const std::string act = base + "/explore/_action/";
  contacts = "rt/" + base + "/contacts";
  attractive = "rt/" + base + "/attractive";
  joint_states = "rt/joint_states";
  reconfigurations = "rt/" + base + "/reconfigurations";
  send_goal_request = "rq/" + act + "send_goalRequest";
  send_goal_reply = "rr/" + act + "send_goalReply";
  get_result_request = "rq/" + act + "get_resultRequest";
  get_result_reply = "rr/" + act + "get_resultReply";
  cancel_request = "rq/" + act + "cancel_goalRequest";
  cancel_reply = "rr/" + act + "cancel_goalReply";
  feedback = "rt/" + act + "feedback";
  status = "rt/" + act + "status";
}

Ros2Face::Ros2Face(Participant& part, const ServiceConfig& config, std::string instance,
                   const hal::HandDescription& hand, std::function<void()> on_request,
                   std::function<void(const std::string&)> log)
    : part_(part),
      config_(config),
      instance_(std::move(instance)),
      names_(config.service_name),
      log_(std::move(log)),
      secret_(RandomSecret()) {
  for (int j : hand.dof_joints()) joint_names_.push_back(hand.joints()[j].name);
  contacts_ = part_.Writer<sm::PointCloud2_PubSubType>(names_.contacts, "ros2_topic_writer");
  attractive_ = part_.Writer<sm::PointCloud2_PubSubType>(names_.attractive, "ros2_topic_writer");
  joints_ = part_.Writer<sm::JointState_PubSubType>(names_.joint_states, "ros2_topic_writer");
  events_ = part_.Writer<tm::ReconfigurationEvent_PubSubType>(names_.reconfigurations, "ros2_topic_writer");
  feedback_ = part_.Writer<ta::Explore_FeedbackMessage_PubSubType>(names_.feedback, "ros2_topic_writer");
  status_ = part_.Writer<am::GoalStatusArray_PubSubType>(names_.status, "ros2_status_writer");
  send_goal_reply_.Attach(
      part_.Writer<ta::Explore_SendGoal_Response_PubSubType>(names_.send_goal_reply, "ros2_topic_writer"));
  get_result_reply_.Attach(
      part_.Writer<ta::Explore_GetResult_Response_PubSubType>(names_.get_result_reply, "ros2_topic_writer"));
  cancel_reply_.Attach(part_.Writer<as::CancelGoal_Response_PubSubType>(names_.cancel_reply, "ros2_topic_writer"));
  listener_ = std::make_unique<NotifyListener>([cb = std::move(on_request)](fdds::DataReader*) { cb(); });
  send_goal_ = part_.Reader<ta::Explore_SendGoal_Request_PubSubType>(names_.send_goal_request, "ros2_request_reader",
                                                                     listener_.get());
  get_result_ = part_.Reader<ta::Explore_GetResult_Request_PubSubType>(names_.get_result_request,
                                                                       "ros2_request_reader", listener_.get());
  cancel_ = part_.Reader<as::CancelGoal_Request_PubSubType>(names_.cancel_request, "ros2_request_reader",
                                                            listener_.get());
  std::lock_guard<std::mutex> lock(mu_);
  PublishStatusArray();  // an empty list for late joiners
}

Ros2Face::~Ros2Face() = default;

ReplyWriter::~ReplyWriter() {
  if (writer) writer->set_listener(nullptr);
}

void ReplyWriter::Attach(fdds::DataWriter* w) {
  writer = w;
  w->set_listener(this, fdds::StatusMask::publication_matched());
}

void ReplyWriter::on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) {
  const rtps::GUID_t g = rtps::iHandle2GUID(s.last_subscription_handle);
  std::lock_guard<std::mutex> lock(mu_);
  if (s.current_count_change > 0) readers_.insert(g);
  else if (s.current_count_change < 0) readers_.erase(g);
}

bool ReplyWriter::Matched(const rtps::GUID_t& g) const {
  // a reader's entity kind: 0x04 (no key) or 0x07 (keyed), in the low nibble
  const bool reader = (g.entityId.value[3] & 0x0f) == 0x04 || (g.entityId.value[3] & 0x0f) == 0x07;
  std::lock_guard<std::mutex> lock(mu_);
  if (reader) return readers_.count(g) > 0;
  for (const auto& r : readers_)
    if (r.guidPrefix == g.guidPrefix) return true;
  return false;
}

Ros2Face::Goal* Ros2Face::Find(const GoalId& id) {
  auto it = goals_.find(id);
  return it == goals_.end() ? nullptr : it->second.get();
}

namespace {
// rmw_fastrtps: the reply is related to the request's sample identity; a
// request that names its client's reply reader (related_sample_identity)
// has that reader's GUID in place of the request writer's
rtps::SampleIdentity ReplyIdentity(const fdds::SampleInfo& info) {
  rtps::SampleIdentity id = info.sample_identity;
  if (info.related_sample_identity.writer_guid() != rtps::GUID_t::unknown())
    id.writer_guid(info.related_sample_identity.writer_guid());
  return id;
}

template <class T>
bool WriteReply(fdds::DataWriter* w, T* m, const rtps::SampleIdentity& to) {
  rtps::WriteParams wp;
  wp.related_sample_identity(to);
  return w->write(m, wp);
}
}  // namespace

template <class T>
void Ros2Face::Reply(ReplyWriter& w, const rtps::SampleIdentity& to, T sample) {
  if (w.Matched(to.writer_guid())) {
    WriteReply(w.writer, &sample, to);
    return;
  }
  unsent_.push_back(Unsent{&w, to, Clock::now(),
                           [d = w.writer, to, s = std::move(sample)]() mutable { WriteReply(d, &s, to); }});
}

void Ros2Face::Take(std::vector<GoalIn>* goals, std::vector<CommandIn>* commands) {
  TakeSendGoals(goals);
  TakeGetResults();
  TakeCancels(commands);
  std::lock_guard<std::mutex> lock(mu_);
  const auto now = Clock::now();
  for (auto it = unsent_.begin(); it != unsent_.end();) {
    if (it->writer->Matched(it->to.writer_guid())) {
      it->write();
      it = unsent_.erase(it);
    } else if (now - it->since > kReplyMatchWait) {
      if (log_) log_("ROS 2 reply dropped: the client's reply reader did not match within 5 s");
      it = unsent_.erase(it);
    } else {
      ++it;
    }
  }
  // a goal the dispatcher never answered (no status within kReplyMatchWait
  // of its arrival): refused, so its client does not wait forever
  for (auto it = goals_.begin(); it != goals_.end();) {
    Goal& g = *it->second;
    if (g.ros && g.send_goal && !g.seen_status && now - g.send_goal->since > 2 * kReplyMatchWait) {
      if (log_) log_("ROS 2 goal " + ToString(g.id) + " got no status from the service: refused");
      ReplySendGoal(*g.send_goal, false);
      it = goals_.erase(it);
    } else {
      ++it;
    }
  }
  // ended goals leave after the retention time, or when too many
  bool removed = false;
  std::size_t ended = 0;
  for (const auto& [id, g] : goals_) ended += g->ended ? 1 : 0;
  for (auto it = goals_.begin(); it != goals_.end();) {
    Goal& g = *it->second;
    const bool expired = g.ended && now - g.ended_at > std::chrono::duration<double>(config_.result_retention_s);
    const bool excess = g.ended && ended > static_cast<std::size_t>(std::max(1, config_.max_retained_goals));
    if ((expired || excess) && g.get_results.empty()) {
      --ended;
      removed = removed || g.listed;
      it = goals_.erase(it);
    } else {
      ++it;
    }
  }
  if (removed) PublishStatusArray();
}

void Ros2Face::TakeSendGoals(std::vector<GoalIn>* goals) {
  ta::Explore_SendGoal_Request_ m;
  fdds::SampleInfo info;
  static const std::regex kSceneName("[A-Za-z0-9_-]{1,63}");
  while (send_goal_->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    PendingReply to{ReplyIdentity(info), Clock::now()};
    GoalId id = m.goal_id().uuid();
    const ParticipantId from = WriterParticipant(info);
    const std::string client = "ros2/" + Hex(from.data(), from.size());
    std::string why;
    GoalSpec spec;
    spec.id = id;
    const ta::Explore_Goal_& goal = m.goal();
    try {
      if (IsZero(id)) throw std::invalid_argument("goal_id: all zero (a goal needs a random UUID)");
      if (!goal.scene().empty()) {
        if (!std::regex_match(goal.scene(), kSceneName))
          throw std::invalid_argument("scene: '" + goal.scene() +
                                      "' is not a catalogue name (1..63 of letters, digits, '_', '-')");
        scenes::Scene s = scenes::LoadScene(goal.scene());
        spec.object = s.object;
        spec.scene_name = s.name;
      } else if (!goal.object_kind().empty()) {
        hal::ObjectSpec o;
        o.kind = hal::ParseObjectKind(goal.object_kind());
        if (o.kind == hal::ObjectSpec::Kind::kMesh)
          throw std::invalid_argument("object_kind: mesh objects need a catalogue scene (scene)");
        o.radius = goal.radius();
        o.length = goal.length();
        o.size = Eigen::Vector3d(goal.size()[0], goal.size()[1], goal.size()[2]);
        o.X_WO.translation() = hal::DefaultObjectPosition();
        spec.object = o;
        spec.scene_name = "object:" + goal.object_kind();
      } else {
        throw std::invalid_argument("scene or object_kind: one is required");
      }
      if (goal.has_pose()) {
        const auto& p = goal.pose();
        for (double v : p)
          if (!std::isfinite(v)) throw std::invalid_argument("pose: every value must be finite");
        spec.object->X_WO = hal::PoseFromXyzRpy({p[0], p[1], p[2]}, {p[3], p[4], p[5]});
      }
      spec.object->Validate();
      if (goal.param_names().size() != goal.param_values().size())
        throw std::invalid_argument("param_names and param_values: " + std::to_string(goal.param_names().size()) +
                                    " names but " + std::to_string(goal.param_values().size()) + " values");
      // the native GoalRequest's bounds: 64 overrides, names of at most 63 characters
      if (goal.param_names().size() > 64)
        throw std::invalid_argument("param_names: at most 64 overrides, " + std::to_string(goal.param_names().size()) +
                                    " given");
      for (std::size_t i = 0; i < goal.param_names().size(); ++i) {
        if (goal.param_names()[i].size() > 63)
          throw std::invalid_argument("param_names[" + std::to_string(i) + "]: longer than 63 characters");
        spec.params.emplace_back(goal.param_names()[i], goal.param_values()[i]);
      }
      spec.max_steps = goal.max_steps();
    } catch (const std::exception& e) {
      why = e.what();
    }
    std::lock_guard<std::mutex> lock(mu_);
    if (!why.empty() || Find(id)) {
      if (why.empty()) why = "goal_id: a goal with this UUID exists";
      if (log_) log_("ROS 2 goal " + ToString(id) + " from " + client + " refused: " + why);
      ReplySendGoal(to, false);
      continue;
    }
    auto g = std::make_unique<Goal>();
    g->id = id;
    g->ros = true;
    g->client_id = client;
    g->token = CancelToken(secret_, id);
    g->send_goal = to;
    GoalIn in;
    in.request = ToIdl(spec, config_.service_name, client);
    in.request.instance(instance_);
    in.request.owner_digest(TokenDigest(g->token));
    in.from = from;
    goals_[id] = std::move(g);
    goals->push_back(std::move(in));
  }
}

void Ros2Face::ReplySendGoal(const PendingReply& to, bool accepted) {
  ta::Explore_SendGoal_Response_ r;
  r.accepted(accepted);
  r.stamp(WallTime());
  Reply(send_goal_reply_, to.request, std::move(r));
}

void Ros2Face::ReplyResult(const PendingReply& to, const Goal* g) {
  ta::Explore_GetResult_Response_ r;
  r.status(kStatusUnknown);
  if (g && g->ended) {
    r.status(RosStatus(g->status.state));
    if (g->result) r.result(*g->result);
    r.result().final_state(r.status());
    r.result().reason_code(static_cast<std::uint8_t>(g->status.code));
    r.result().message(g->status.message);
  }
  Reply(get_result_reply_, to.request, std::move(r));
}

void Ros2Face::TakeGetResults() {
  ta::Explore_GetResult_Request_ m;
  fdds::SampleInfo info;
  while (get_result_->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    PendingReply to{ReplyIdentity(info), Clock::now()};
    std::lock_guard<std::mutex> lock(mu_);
    Goal* g = Find(m.goal_id().uuid());
    if (g && g->ros && !g->ended) g->get_results.push_back(to);  // answered at the end
    else ReplyResult(to, g && g->ros ? g : nullptr);
  }
}

void Ros2Face::TakeCancels(std::vector<CommandIn>* commands) {
  as::CancelGoal_Request_ m;
  fdds::SampleInfo info;
  while (cancel_->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    const rtps::SampleIdentity to = ReplyIdentity(info);
    const GoalId id = m.goal_info().goal_id().uuid();
    const auto& st = m.goal_info().stamp();
    const bool any_id = IsZero(id);
    const bool by_time = st.sec() != 0 || st.nanosec() != 0;
    as::CancelGoal_Response_ r;
    std::lock_guard<std::mutex> lock(mu_);
    bool known_terminal = false;
    for (auto& [gid, g] : goals_) {
      if (!g->ros) continue;
      const auto& a = g->accepted_at;
      const bool before = by_time && (a.sec() < st.sec() || (a.sec() == st.sec() && a.nanosec() <= st.nanosec()));
      // action_msgs/CancelGoal: the goal named, and every goal accepted at or
      // before a non-zero stamp; no id and no stamp: every goal
      const bool reached = (!any_id && gid == id) || before || (any_id && !by_time);
      if (!reached) continue;
      if (g->ended) {
        known_terminal = known_terminal || gid == id;
        continue;
      }
      am::GoalInfo_ info_out;
      info_out.goal_id().uuid(gid);
      info_out.stamp(g->accepted_at);
      r.goals_canceling().push_back(info_out);
      CommandIn c;
      c.command.goal_id(gid);
      c.command.service(config_.service_name);
      c.command.instance(instance_);
      c.command.client_id(g->client_id);
      c.command.kind(0);
      c.command.secret(g->token);
      c.from = WriterParticipant(info);
      commands->push_back(std::move(c));
    }
    if (r.goals_canceling().empty())
      r.return_code(known_terminal ? kCancelTerminated : (any_id ? kCancelRejected : kCancelUnknownGoal));
    else
      r.return_code(kCancelNone);
    Reply(cancel_reply_, to, std::move(r));
  }
}

void Ros2Face::OnStatus(const GoalStatusInfo& st) {
  if (st.reply) return;
  std::lock_guard<std::mutex> lock(mu_);
  Goal* g = Find(st.id);
  if (!g) {
    if (st.state != GoalState::kExecuting) return;  // only running goals can be followed
    auto ng = std::make_unique<Goal>();
    ng->id = st.id;
    g = ng.get();
    goals_[st.id] = std::move(ng);
  }
  g->status = st;
  g->seen_status = true;
  if (g->ros && g->send_goal) {
    const bool accepted = st.state != GoalState::kRejected;
    if (!accepted && log_) log_("ROS 2 goal " + ToString(st.id) + " rejected: " + st.message);
    g->accepted_at = WallTime();
    ReplySendGoal(*g->send_goal, accepted);
    g->send_goal.reset();
  }
  if (st.state == GoalState::kExecuting && std::find(running_.begin(), running_.end(), st.id) == running_.end())
    running_.push_back(st.id);
  if (IsTerminal(st.state)) {
    g->ended = true;
    g->ended_at = Clock::now();
    if (followed_ && *followed_ == st.id) PublishCloud(*g, true);
    running_.erase(std::remove(running_.begin(), running_.end(), st.id), running_.end());
    for (const PendingReply& p : g->get_results) ReplyResult(p, g);
    g->get_results.clear();
    g->cloud.clear();
    g->cloud.shrink_to_fit();
    if (!g->ros) goals_.erase(st.id);  // only followed: nothing more to answer
  }
  UpdateFollowed();
  if (goals_.count(st.id) && goals_[st.id]->ros && st.state != GoalState::kRejected) {
    goals_[st.id]->listed = true;
    PublishStatusArray();
  } else if (st.state == GoalState::kRejected && goals_.count(st.id)) {
    goals_.erase(st.id);  // a rejected action goal is not listed (ROS 2 semantics)
  }
}

void Ros2Face::UpdateFollowed() {
  followed_.reset();
  if (!running_.empty()) followed_ = running_.front();
}

void Ros2Face::PublishStatusArray() {
  am::GoalStatusArray_ a;
  for (const auto& [id, g] : goals_) {
    if (!g->ros || !g->listed) continue;
    am::GoalStatus_ s;
    s.goal_info().goal_id().uuid(id);
    s.goal_info().stamp(g->accepted_at);
    s.status(RosStatus(g->status.state));
    a.status_list().push_back(s);
  }
  status_->write(&a);
}

}  // namespace tactex::dds::detail
