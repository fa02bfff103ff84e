#pragma once
// Private: the service's ROS 2 face (docs/PROTOCOL.md, "ROS 2 face"). What a
// ROS 2 system using rmw_fastrtps sees on the service's domain:
//   /tactex/<svc>/explore       action tactex_msgs/action/Explore (send_goal,
//                               get_result, cancel_goal, feedback, status)
//   /tactex/<svc>/contacts      sensor_msgs/PointCloud2, the followed goal's cloud so far
//   /tactex/<svc>/attractive    sensor_msgs/PointCloud2, its attractive sources left at its end
//   /joint_states               sensor_msgs/JointState, the followed goal's every control period
//   /tactex/<svc>/reconfigurations  tactex_msgs/ReconfigurationEvent, every goal's
// The face turns the action's requests into native goal requests and commands
// that the dispatcher handles like any other (same validation, admission,
// quotas, cancel rules), and listens to what the publisher writes. "Followed"
// goal: the running goal that started first, so /joint_states and the cloud
// show one hand at a time.
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "dds_participant.hpp"
#include "goal_publisher.hpp"
#include "ownership.hpp"
#include "tactex/dds/protocol.hpp"
#include "tactex/dds/service_config.hpp"
#include "tactex/hal/hand_description.hpp"
#include "tactex_msgs.h"

namespace tactex::dds::detail {

/// A ROS 2 name token: [A-Za-z_][A-Za-z0-9_]*, what a service name must be
/// for the face (its names are /tactex/<service>/...).
bool IsRos2NameToken(const std::string& s);

/// The DDS names of the face for service `service` (ROS 2 name mapping:
/// topic /x -> rt/x, service /s -> rq/sRequest and rr/sReply).
struct Ros2Names {
  explicit Ros2Names(const std::string& service);
  std::string contacts, attractive, joint_states, reconfigurations;
  std::string send_goal_request, send_goal_reply, get_result_request, get_result_reply, cancel_request,
      cancel_reply, feedback, status;
};

/// One service's reply writer and the readers it has matched: a reply waits
/// until its client's reply reader is among them, as rmw_fastrtps's servers do.
class ReplyWriter final : public eprosima::fastdds::dds::DataWriterListener {
 public:
  ReplyWriter() = default;
  ReplyWriter(const ReplyWriter&) = delete;
  ReplyWriter& operator=(const ReplyWriter&) = delete;
  ~ReplyWriter() override;
  void Attach(eprosima::fastdds::dds::DataWriter* w);
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override;
  /// `g` a reply reader's GUID: that reader matched; a request writer's GUID
  /// (a request that named no reply reader): any reader of its participant
  bool Matched(const eprosima::fastrtps::rtps::GUID_t& g) const;
  eprosima::fastdds::dds::DataWriter* writer = nullptr;

 private:
  mutable std::mutex mu_;
  std::set<eprosima::fastrtps::rtps::GUID_t> readers_;
};

class Ros2Face final : public GoalTap {
 public:
  /// on_request: an action request arrived (a Fast DDS thread); log: one
  /// line about a refused request.
  Ros2Face(Participant& part, const ServiceConfig& config, std::string instance, const hal::HandDescription& hand,
           std::function<void()> on_request, std::function<void(const std::string&)> log);
  ~Ros2Face();
  Ros2Face(const Ros2Face&) = delete;
  Ros2Face& operator=(const Ros2Face&) = delete;

  /// A native sample made from a ROS 2 request, with the participant that sent it.
  struct GoalIn {
    msg::GoalRequest request;
    ParticipantId from;
  };
  struct CommandIn {
    msg::GoalCommand command;
    ParticipantId from;
  };
  /// Dispatcher thread: takes the action's requests that arrived. Answers
  /// what it can itself (malformed goals, results of ended goals, unknown
  /// goals, cancels that reach nothing); the rest comes back as native
  /// samples for the dispatcher. Also retries replies whose client was not
  /// matched yet and forgets ended goals after the retention time.
  void Take(std::vector<GoalIn>* goals, std::vector<CommandIn>* commands);

  // What the publisher writes (publisher or dispatcher thread).
  void OnStatus(const GoalStatusInfo& st) override;
  void OnContacts(const GoalId& id, const std::vector<exploration::ContactPoint>& points) override;
  void OnEvent(const GoalId& id, const exploration::ReconfigurationEvent& e) override;
  void OnResult(const GoalId& id, const GoalResult& r) override;
  // The control loops' threads: never wait for a reader.
  void OnProgress(const GoalId& id, const exploration::ProgressSample& p);
  void OnJoints(const GoalId& id, const hal::JointState& js);

  /// the writers, readers and names (tests and docs)
  const Ros2Names& names() const { return names_; }

 private:
  struct PendingReply {
    eprosima::fastrtps::rtps::SampleIdentity request;
    std::chrono::steady_clock::time_point since;
  };
  struct Goal;  // one goal the face knows (sent through it, or only followed)
  using Clock = std::chrono::steady_clock;

  void TakeSendGoals(std::vector<GoalIn>* goals);
  void TakeGetResults();
  void TakeCancels(std::vector<CommandIn>* commands);
  void ReplySendGoal(const PendingReply& to, bool accepted);
  void ReplyResult(const PendingReply& to, const Goal* g);
  void PublishStatusArray();  // under mu_
  void PublishCloud(Goal& g, bool final);  // under mu_
  void WriteFeedback(Goal& g, const exploration::ProgressSample& p);  // under mu_
  Goal* Find(const GoalId& id);
  void UpdateFollowed();  // under mu_

  Participant& part_;
  const ServiceConfig config_;
  const std::string instance_;
  Ros2Names names_;
  std::vector<std::string> joint_names_;
  std::function<void(const std::string&)> log_;
  std::unique_ptr<NotifyListener> listener_;
  eprosima::fastdds::dds::DataWriter *contacts_ = nullptr, *attractive_ = nullptr, *joints_ = nullptr,
                                     *events_ = nullptr, *feedback_ = nullptr, *status_ = nullptr;
  ReplyWriter send_goal_reply_, get_result_reply_, cancel_reply_;
  eprosima::fastdds::dds::DataReader *send_goal_ = nullptr, *get_result_ = nullptr, *cancel_ = nullptr;

  std::mutex mu_;  // everything below
  std::map<GoalId, std::unique_ptr<Goal>> goals_;
  std::deque<GoalId> running_;  // in start order; front: followed
  std::optional<GoalId> followed_;
  Clock::time_point last_joints_{};  // the last /joint_states written
  Secret secret_;  // the face's own client secret: its goals' cancel tokens
  // replies waiting for their client's reply reader to match our reply
  // writer (rmw_fastrtps servers wait for it too): sent on match, dropped
  // after kReplyMatchWait
  struct Unsent {
    const ReplyWriter* writer;
    eprosima::fastrtps::rtps::SampleIdentity to;
    Clock::time_point since;
    std::function<void()> write;
  };
  std::vector<Unsent> unsent_;
  /// writes `sample` as the reply to `to` now, or when its client matched
  template <class T>
  void Reply(ReplyWriter& w, const eprosima::fastrtps::rtps::SampleIdentity& to, T sample);
};

}  // namespace tactex::dds::detail
