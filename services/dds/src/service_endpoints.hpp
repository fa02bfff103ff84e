#pragma once
// Private: the goal server's DDS endpoints: its participant, the goal and
// command readers, the goal topics' writers and the services announcement.
#include <functional>
#include <memory>
#include <string>

#include "dds_participant.hpp"
#include "tactex_msgs.h"
#include "tactex/dds/service_config.hpp"

namespace tactex::dds::detail {

struct ServiceEndpoints {
  /// on_lost: a remote participant left the domain; on_sample: a goal or a
  /// command arrived (both on Fast DDS threads)
  ServiceEndpoints(const ServiceConfig& config, std::function<void(const ParticipantId&)> on_lost,
                   std::function<void()> on_sample);
  ServiceEndpoints(const ServiceEndpoints&) = delete;
  ServiceEndpoints& operator=(const ServiceEndpoints&) = delete;
  /// gives reliable readers up to 3 s for the last statuses and results, then
  /// announces `last` (serving false: what every vendor's reader decodes) and
  /// disposes its instance
  void Close(const msg::ServiceInfo& last);

  std::unique_ptr<Participant> part;
  eprosima::fastdds::dds::DataWriter *status = nullptr, *progress = nullptr, *cloud = nullptr, *events = nullptr,
                                     *result = nullptr, *service = nullptr;
  eprosima::fastdds::dds::DataReader *goal = nullptr, *command = nullptr;
  std::unique_ptr<NotifyListener> listener;
};

}  // namespace tactex::dds::detail
