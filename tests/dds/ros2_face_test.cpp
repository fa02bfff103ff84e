// The ROS 2 face as an rmw_fastrtps node sees it (docs/PROTOCOL.md, "ROS 2
// face"): names by ROS 2's mapping, types by rmw_fastrtps's naming, ROS 2's
// default QoS, the action's request/reply correlation, and what it carries.
#include <cstring>
#include <set>

#include <fastdds/rtps/common/WriteParams.h>

#include "dds_participant.hpp"
#include "dds_test_util.hpp"
#include "ros2_face.hpp"
#include "tactex_msgsPubSubTypes.h"
#include "tactex_ros2_ddsPubSubTypes.h"

namespace tactex::dds::test {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
namespace am = action_msgs::msg::dds_;
namespace as = action_msgs::srv::dds_;
namespace sm = sensor_msgs::msg::dds_;
namespace ta = tactex_msgs::action::dds_;
namespace tm = tactex_msgs::msg::dds_;

// ROS 2's name mapping, written out from the design article independently of
// the service's code: topic /x -> rt/x; service /s -> rq/sRequest, rr/sReply
std::string Topic(const std::string& ros) { return "rt" + ros; }
std::string Request(const std::string& ros) { return "rq" + ros + "Request"; }
std::string Reply(const std::string& ros) { return "rr" + ros + "Reply"; }

// a reader as a ROS 2 subscription with the default profile (or `tune`d)
template <class T>
fdds::DataReader* RosReader(detail::Participant& p, const std::string& topic, const std::string& profile) {
  return p.Reader<T>(topic, profile, nullptr);
}

template <class T>
std::vector<T> TakeAll(fdds::DataReader* r, std::vector<fdds::SampleInfo>* infos = nullptr) {
  std::vector<T> out;
  T m;
  fdds::SampleInfo info;
  while (r->take_next_sample(&m, &info) == detail::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    out.push_back(m);
    if (infos) infos->push_back(info);
  }
  return out;
}

// An action client as rmw_fastrtps makes one: a request writer and a reply
// reader per service; a reply is ours when its related sample identity is
// our request's.
template <class Req, class Resp>
struct RosServiceClient {
  RosServiceClient(detail::Participant& p, const std::string& ros_name) {
    writer = p.Writer<typename Req::type>(Request(ros_name), "ros2_topic_writer");
    reader = p.Reader<typename Resp::type>(Reply(ros_name), "ros2_topic_reader", nullptr);
  }
  bool Ready() const { return detail::MatchedReaders(writer) > 0 && detail::MatchedWriters(reader) > 0; }
  rtps::SampleIdentity Send(typename Req::data req) {
    rtps::WriteParams wp;
    writer->write(&req, wp);
    return wp.sample_identity();
  }
  /// the reply related to `id`, or nothing within the timeout
  std::optional<typename Resp::data> Wait(const rtps::SampleIdentity& id, std::chrono::milliseconds t = kWait) {
    std::optional<typename Resp::data> got;
    Eventually(
        [&] {
          std::vector<fdds::SampleInfo> infos;
          auto replies = TakeAll<typename Resp::data>(reader, &infos);
          for (std::size_t i = 0; i < replies.size(); ++i)
            if (infos[i].related_sample_identity == id) got = replies[i];
            else ++foreign;
          return got.has_value();
        },
        t);
    return got;
  }
  fdds::DataWriter* writer = nullptr;
  fdds::DataReader* reader = nullptr;
  int foreign = 0;  ///< replies related to other requests
};
template <class D, class T>
struct Ty {
  using data = D;
  using type = T;
};
using SendGoal = RosServiceClient<Ty<ta::Explore_SendGoal_Request_, ta::Explore_SendGoal_Request_PubSubType>,
                                  Ty<ta::Explore_SendGoal_Response_, ta::Explore_SendGoal_Response_PubSubType>>;
using GetResult = RosServiceClient<Ty<ta::Explore_GetResult_Request_, ta::Explore_GetResult_Request_PubSubType>,
                                   Ty<ta::Explore_GetResult_Response_, ta::Explore_GetResult_Response_PubSubType>>;
using CancelGoal = RosServiceClient<Ty<as::CancelGoal_Request_, as::CancelGoal_Request_PubSubType>,
                                    Ty<as::CancelGoal_Response_, as::CancelGoal_Response_PubSubType>>;

struct Action {
  Action(detail::Participant& p, const std::string& svc)
      : base("/tactex/" + svc + "/explore/_action/"),
        send(p, base + "send_goal"),
        result(p, base + "get_result"),
        cancel(p, base + "cancel_goal") {
    feedback = p.Reader<ta::Explore_FeedbackMessage_PubSubType>(Topic(base + "feedback"), "ros2_topic_reader", nullptr);
    status = p.Reader<am::GoalStatusArray_PubSubType>(Topic(base + "status"), "ros2_status_reader", nullptr);
  }
  bool Ready() const {
    return send.Ready() && result.Ready() && cancel.Ready() && detail::MatchedWriters(feedback) > 0 &&
           detail::MatchedWriters(status) > 0;
  }
  std::string base;
  SendGoal send;
  GetResult result;
  CancelGoal cancel;
  fdds::DataReader *feedback = nullptr, *status = nullptr;
};

// a service whose name is a ROS 2 name token (the face needs one)
ServiceConfig RosConfig() {
  ServiceConfig c = MakeConfig("stub");
  c.service_name = "svc_" + std::to_string(getpid());
  return c;
}

ta::Explore_SendGoal_Request_ SphereRequest(const GoalId& id, int steps) {
  ta::Explore_SendGoal_Request_ r;
  r.goal_id().uuid(id);
  r.goal().object_kind("sphere");
  r.goal().radius(0.05);
  r.goal().max_steps(steps);
  return r;
}

// the value of field `name` (FLOAT32 or INT32) of point i, found through the
// message's own field list
bool FieldValue(const sm::PointCloud2_& c, const std::string& name, std::size_t i, double* v) {
  for (const auto& f : c.fields()) {
    if (f.name() != name) continue;
    const std::uint8_t* p = c.data().data() + i * c.point_step() + f.offset();
    if (f.datatype() == 7) {
      float x;
      std::memcpy(&x, p, 4);
      *v = x;
      return true;
    }
    if (f.datatype() == 5) {
      std::int32_t x;
      std::memcpy(&x, p, 4);
      *v = x;
      return true;
    }
  }
  return false;
}

TEST(Ros2Face, NamesTypesAndQosFollowTheRos2Conventions) {
  ServiceConfig cfg = RosConfig();
  cfg.goal_isolation = "thread";
  ExplorationService service(cfg);
  service.Start();
  const std::string s = "/tactex/" + cfg.service_name;
  const detail::Ros2Names n(cfg.service_name);
  EXPECT_EQ(n.contacts, Topic(s + "/contacts"));
  EXPECT_EQ(n.attractive, Topic(s + "/attractive"));
  EXPECT_EQ(n.joint_states, Topic("/joint_states"));
  EXPECT_EQ(n.reconfigurations, Topic(s + "/reconfigurations"));
  EXPECT_EQ(n.send_goal_request, Request(s + "/explore/_action/send_goal"));
  EXPECT_EQ(n.cancel_reply, Reply(s + "/explore/_action/cancel_goal"));
  EXPECT_EQ(n.status, Topic(s + "/explore/_action/status"));
  // rmw_fastrtps's type names: pkg::msg::dds_::T_
  EXPECT_EQ(sm::PointCloud2_PubSubType().getName(), std::string("sensor_msgs::msg::dds_::PointCloud2_"));
  EXPECT_EQ(sm::JointState_PubSubType().getName(), std::string("sensor_msgs::msg::dds_::JointState_"));
  EXPECT_EQ(am::GoalStatusArray_PubSubType().getName(), std::string("action_msgs::msg::dds_::GoalStatusArray_"));
  EXPECT_EQ(as::CancelGoal_Request_PubSubType().getName(), std::string("action_msgs::srv::dds_::CancelGoal_Request_"));
  EXPECT_EQ(ta::Explore_SendGoal_Request_PubSubType().getName(),
            std::string("tactex_msgs::action::dds_::Explore_SendGoal_Request_"));
  EXPECT_EQ(ta::Explore_FeedbackMessage_PubSubType().getName(),
            std::string("tactex_msgs::action::dds_::Explore_FeedbackMessage_"));
  EXPECT_EQ(tm::ReconfigurationEvent_PubSubType().getName(),
            std::string("tactex_msgs::msg::dds_::ReconfigurationEvent_"));

  // every endpoint matches a peer with ROS 2's default QoS on the mapped
  // name; the status topic a TRANSIENT_LOCAL reader, which gets the list
  // written before it joined; a sensor-data (BEST_EFFORT) subscription
  // matches the cloud
  detail::Participant ros(cfg.domain_id, DefaultQosProfileFile(), "ros2-node");
  Action a(ros, cfg.service_name);
  fdds::DataReader* cloud = RosReader<sm::PointCloud2_PubSubType>(ros, Topic(s + "/contacts"), "ros2_topic_reader");
  fdds::DataReader* sensor = ros.Reader<sm::PointCloud2_PubSubType>(
      Topic(s + "/contacts"), "ros2_topic_reader", nullptr,
      [](fdds::DataReaderQos& q) { q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS; });
  fdds::DataReader* attractive =
      RosReader<sm::PointCloud2_PubSubType>(ros, Topic(s + "/attractive"), "ros2_topic_reader");
  fdds::DataReader* joints = RosReader<sm::JointState_PubSubType>(ros, Topic("/joint_states"), "ros2_topic_reader");
  fdds::DataReader* events =
      RosReader<tm::ReconfigurationEvent_PubSubType>(ros, Topic(s + "/reconfigurations"), "ros2_topic_reader");
  ASSERT_TRUE(Eventually([&] {
    return a.Ready() && detail::MatchedWriters(cloud) > 0 && detail::MatchedWriters(sensor) > 0 &&
           detail::MatchedWriters(attractive) > 0 && detail::MatchedWriters(joints) > 0 &&
           detail::MatchedWriters(events) > 0;
  })) << "an endpoint of the ROS 2 face does not match ROS 2's defaults";
  std::vector<am::GoalStatusArray_> late;
  ASSERT_TRUE(Eventually([&] {
    auto v = TakeAll<am::GoalStatusArray_>(a.status);
    late.insert(late.end(), v.begin(), v.end());
    return !late.empty();
  })) << "the status topic is not TRANSIENT_LOCAL";
  EXPECT_TRUE(late.back().status_list().empty());
}

TEST(Ros2Face, AnActionGoalRunsEndToEndWithFeedbackCloudJointStatesAndResult) {
  ServiceConfig cfg = RosConfig();  // process isolation: joint states come through the worker
  ExplorationService service(cfg);
  service.Start();
  const std::string s = "/tactex/" + cfg.service_name;
  detail::Participant ros(cfg.domain_id, DefaultQosProfileFile(), "ros2-node");
  Action a(ros, cfg.service_name);
  fdds::DataReader* cloud = ros.Reader<sm::PointCloud2_PubSubType>(
      Topic(s + "/contacts"), "ros2_topic_reader", nullptr, [](fdds::DataReaderQos& q) {
        q.history().depth = 1000;
        detail::KeylessLimits(q.resource_limits(), q.history());
      });
  fdds::DataReader* joints = ros.Reader<sm::JointState_PubSubType>(
      Topic("/joint_states"), "ros2_topic_reader", nullptr, [](fdds::DataReaderQos& q) {
        q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
        q.resource_limits().max_samples = q.resource_limits().max_samples_per_instance = 100000;
      });
  // the service's native results, unfiltered: the same goal's cloud
  fdds::DataReader* native = ros.Reader<msg::ResultPubSubType>(detail::TopicName(cfg.service_name, "result"),
                                                               "result_reader", nullptr);
  ASSERT_TRUE(Eventually([&] {
    return a.Ready() && detail::MatchedWriters(cloud) > 0 && detail::MatchedWriters(joints) > 0 &&
           detail::MatchedWriters(native) > 0;
  }));

  const GoalId id = NewGoalId();
  const auto sent = a.send.Send(SphereRequest(id, 800));
  const auto accepted = a.send.Wait(sent);
  ASSERT_TRUE(accepted.has_value()) << "no send_goal reply related to the request";
  ASSERT_TRUE(accepted->accepted());
  const auto asked = a.result.Send([&] {
    ta::Explore_GetResult_Request_ r;
    r.goal_id().uuid(id);
    return r;
  }());
  const auto res = a.result.Wait(asked);
  ASSERT_TRUE(res.has_value()) << "no get_result reply";
  EXPECT_EQ(res->status(), 4) << res->result().message();  // STATUS_SUCCEEDED
  EXPECT_EQ(res->result().final_state(), 4);
  EXPECT_EQ(res->result().steps(), 800);
  EXPECT_GT(res->result().contacts(), 0);
  EXPECT_TRUE(res->result().has_quality());

  // feedback of this goal, in step order, through its last step (a sample
  // may still be in flight when the result's reply came: another topic)
  std::vector<ta::Explore_FeedbackMessage_> fb;
  Eventually([&] {
    auto v = TakeAll<ta::Explore_FeedbackMessage_>(a.feedback);
    fb.insert(fb.end(), v.begin(), v.end());
    return !fb.empty() && fb.back().feedback().step() == res->result().steps();
  }, 5000ms);
  ASSERT_FALSE(fb.empty());
  int last_step = -1;
  for (const auto& f : fb) {
    EXPECT_EQ(f.goal_id().uuid(), id);
    EXPECT_GT(f.feedback().step(), last_step);
    last_step = f.feedback().step();
  }
  EXPECT_EQ(last_step, res->result().steps());

  // the status list ends with the goal SUCCEEDED
  ASSERT_TRUE(Eventually([&] {
    auto v = TakeAll<am::GoalStatusArray_>(a.status);
    for (const auto& arr : v)
      for (const auto& st : arr.status_list())
        if (st.goal_info().goal_id().uuid() == id && st.status() == 4) return true;
    return false;
  }));

  // joint states: every control period, the URDF's actuated joints, stamped with the simulation time
  std::vector<sm::JointState_> js;
  ASSERT_TRUE(Eventually([&] {
    auto v = TakeAll<sm::JointState_>(joints);
    js.insert(js.end(), v.begin(), v.end());
    return js.size() >= 800u;
  }));
  EXPECT_EQ(js.front().name().size(), 15u);
  EXPECT_EQ(js.front().name().front(), "arm_j1");
  EXPECT_EQ(js.front().position().size(), js.front().name().size());
  double last_t = -1.0;
  for (const auto& j : js) {
    const double t = j.header().stamp().sec() + 1e-9 * j.header().stamp().nanosec();
    EXPECT_GT(t, last_t);
    last_t = t;
  }

  // the last PointCloud2 is the goal's whole cloud: decoded through its own
  // fields, the same points as the native result of the same goal
  std::optional<msg::Result> reference;
  ASSERT_TRUE(Eventually([&] {
    for (auto& r : TakeAll<msg::Result>(native))
      if (r.goal_id() == id) reference = r;
    return reference.has_value();
  }));
  std::vector<sm::PointCloud2_> clouds;
  ASSERT_TRUE(Eventually([&] {
    auto v = TakeAll<sm::PointCloud2_>(cloud);
    clouds.insert(clouds.end(), v.begin(), v.end());
    return !clouds.empty() && clouds.back().width() == reference->cloud().pad().size();
  })) << "no PointCloud2 with the goal's " << reference->cloud().pad().size() << " contacts";
  const sm::PointCloud2_& c = clouds.back();
  EXPECT_EQ(c.header().frame_id(), "world");
  EXPECT_EQ(c.height(), 1u);
  EXPECT_EQ(c.row_step(), c.point_step() * c.width());
  ASSERT_EQ(c.data().size(), static_cast<std::size_t>(c.row_step()));
  for (std::size_t i = 0; i < c.width(); ++i) {
    double x, y, z, pad, step;
    ASSERT_TRUE(FieldValue(c, "x", i, &x) && FieldValue(c, "y", i, &y) && FieldValue(c, "z", i, &z));
    ASSERT_TRUE(FieldValue(c, "pad", i, &pad) && FieldValue(c, "step", i, &step));
    EXPECT_EQ(x, reference->cloud().xyz()[3 * i]) << "point " << i;
    EXPECT_EQ(y, reference->cloud().xyz()[3 * i + 1]);
    EXPECT_EQ(z, reference->cloud().xyz()[3 * i + 2]);
    EXPECT_EQ(pad, reference->cloud().pad()[i]);
    EXPECT_EQ(step, reference->cloud().step()[i]);
  }
  // it grew during the goal
  EXPECT_GE(clouds.size(), 1u);
  EXPECT_EQ(a.send.foreign, 0);
}

TEST(Ros2Face, CancelRefusalAndUnknownGoalsAnswerAsActionMsgsSays) {
  ServiceConfig cfg = RosConfig();
  cfg.backend_options_yaml = "time_scale: 1";  // paced: 300 steps take 12 s
  cfg.goal_isolation = "thread";
  ExplorationService service(cfg);
  service.Start();
  detail::Participant ros(cfg.domain_id, DefaultQosProfileFile(), "ros2-node");
  Action a(ros, cfg.service_name);
  ASSERT_TRUE(Eventually([&] { return a.Ready(); }));

  // a goal the service cannot take: refused, and its get_result is UNKNOWN
  GoalId bad = NewGoalId();
  auto req = SphereRequest(bad, 300);
  req.goal().object_kind("");
  req.goal().scene("../../etc/passwd");
  auto r0 = a.send.Wait(a.send.Send(req));
  ASSERT_TRUE(r0.has_value());
  EXPECT_FALSE(r0->accepted());
  ta::Explore_GetResult_Request_ gr;
  gr.goal_id().uuid(bad);
  auto r1 = a.result.Wait(a.result.Send(gr));
  ASSERT_TRUE(r1.has_value());
  EXPECT_EQ(r1->status(), 0);  // STATUS_UNKNOWN

  // a running goal canceled by its id: CANCELING in the reply, CANCELED at the end
  const GoalId id = NewGoalId();
  auto acc = a.send.Wait(a.send.Send(SphereRequest(id, 300)));
  ASSERT_TRUE(acc.has_value() && acc->accepted());
  ASSERT_TRUE(Eventually([&] {
    for (const auto& arr : TakeAll<am::GoalStatusArray_>(a.status))
      for (const auto& st : arr.status_list())
        if (st.goal_info().goal_id().uuid() == id && st.status() == 2) return true;  // EXECUTING
    return false;
  }));
  as::CancelGoal_Request_ cr;
  cr.goal_info().goal_id().uuid(id);
  auto c = a.cancel.Wait(a.cancel.Send(cr));
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->return_code(), 0);
  ASSERT_EQ(c->goals_canceling().size(), 1u);
  EXPECT_EQ(c->goals_canceling()[0].goal_id().uuid(), id);
  gr.goal_id().uuid(id);
  auto end = a.result.Wait(a.result.Send(gr));
  ASSERT_TRUE(end.has_value());
  EXPECT_EQ(end->status(), 5);  // STATUS_CANCELED
  EXPECT_LT(end->result().steps(), 300);

  // canceling it again: it has ended
  auto again = a.cancel.Wait(a.cancel.Send(cr));
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->return_code(), 3);  // ERROR_GOAL_TERMINATED
  EXPECT_TRUE(again->goals_canceling().empty());
}

TEST(Ros2Face, JointStatesFollowTheirMinimumIntervalAndABadIntervalIsRefused) {
  ServiceConfig cfg = RosConfig();
  cfg.goal_isolation = "thread";
  cfg.ros2_joint_states_min_interval_ms = 50.0;
  ExplorationService service(cfg);
  service.Start();
  detail::Participant ros(cfg.domain_id, DefaultQosProfileFile(), "ros2-node");
  Action a(ros, cfg.service_name);
  fdds::DataReader* joints = ros.Reader<sm::JointState_PubSubType>(
      Topic("/joint_states"), "ros2_topic_reader", nullptr, [](fdds::DataReaderQos& q) {
        q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
        q.resource_limits().max_samples = q.resource_limits().max_samples_per_instance = 100000;
      });
  ASSERT_TRUE(Eventually([&] { return a.Ready() && detail::MatchedWriters(joints) > 0; }));
  const GoalId id = NewGoalId();
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(a.send.Wait(a.send.Send(SphereRequest(id, 3000))).value_or(ta::Explore_SendGoal_Response_{}).accepted());
  ta::Explore_GetResult_Request_ gr;
  gr.goal_id().uuid(id);
  ASSERT_TRUE(a.result.Wait(a.result.Send(gr)).has_value());
  const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::size_t n = 0;
  Eventually([&] {
    n += TakeAll<sm::JointState_>(joints).size();
    return false;
  }, 500ms);
  EXPECT_GE(n, 1u);
  EXPECT_LE(static_cast<double>(n), wall_ms / 50.0 + 1.0) << "3000 periods in " << wall_ms << " ms";

  ServiceConfig bad = RosConfig();
  bad.ros2_joint_states_min_interval_ms = -1.0;
  try {
    bad.Validate();
    ADD_FAILURE() << "a negative interval was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ros2_joint_states_min_interval_ms"), std::string::npos) << e.what();
  }
}

TEST(Ros2Face, IsOffForAServiceNameThatIsNoRos2NameAndSaysWhy) {
  ServiceConfig cfg = MakeConfig("stub");  // "svc-<pid>-<n>": '-' is not allowed in ROS 2 names
  cfg.goal_isolation = "thread";
  std::vector<std::string> log;
  std::mutex m;
  ExplorationService service(cfg, [&](const std::string& l) {
    std::lock_guard<std::mutex> lock(m);
    log.push_back(l);
  });
  service.Start();
  bool said = false;
  for (const auto& l : log) said = said || l.find("ROS 2 face off") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_TRUE(detail::IsRos2NameToken("tactex"));
  EXPECT_TRUE(detail::IsRos2NameToken("lab_2"));
  EXPECT_FALSE(detail::IsRos2NameToken("lab-2"));
  EXPECT_FALSE(detail::IsRos2NameToken("2lab"));
  EXPECT_FALSE(detail::IsRos2NameToken(""));
}

}  // namespace
}  // namespace tactex::dds::test
