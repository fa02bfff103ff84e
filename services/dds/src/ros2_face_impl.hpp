#pragma once
// Private to the ROS 2 face's two files (ros2_face.cpp: the action server;
// ros2_face_topics.cpp: the topics): what the face keeps per goal, and the
// wire conversions both use.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "ros2_face.hpp"
#include "tactex_ros2_ddsPubSubTypes.h"

namespace tactex::dds::detail {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
namespace am = action_msgs::msg::dds_;
namespace as = action_msgs::srv::dds_;
namespace sm = sensor_msgs::msg::dds_;
namespace ta = tactex_msgs::action::dds_;
namespace tm = tactex_msgs::msg::dds_;

/// action_msgs/GoalStatus STATUS_* of a goal state (REJECTED: STATUS_UNKNOWN)
std::int8_t RosStatus(GoalState s);
/// builtin_interfaces/Time of a time [s] (negative or non-finite: 0)
builtin_interfaces::msg::dds_::Time_ RosTime(double t_s);

struct Ros2Face::Goal {
  GoalId id{};
  bool ros = false;  ///< sent through the face (an action goal)
  Secret token{};    ///< its cancel token (ros)
  std::string client_id;
  builtin_interfaces::msg::dds_::Time_ accepted_at;
  std::optional<PendingReply> send_goal;  ///< not answered yet
  std::vector<PendingReply> get_results;  ///< waiting for the end
  GoalStatusInfo status;
  bool seen_status = false, ended = false, listed = false;
  Clock::time_point ended_at{};
  std::optional<ta::Explore_Result_> result;
  // live
  std::vector<exploration::ContactPoint> cloud;
  double time_s = 0.0;
  int small = 0, large = 0;
  Clock::time_point last_cloud{}, last_feedback{};
  std::optional<exploration::ProgressSample> held_feedback;  ///< the last one the interval held back
  bool cloud_dirty = false;
};

}  // namespace tactex::dds::detail
