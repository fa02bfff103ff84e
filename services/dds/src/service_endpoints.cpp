#include "service_endpoints.hpp"

#include "tactex_msgsPubSubTypes.h"

namespace tactex::dds::detail {

namespace fdds = eprosima::fastdds::dds;

ServiceEndpoints::ServiceEndpoints(const ServiceConfig& config, std::function<void(const ParticipantId&)> on_lost,
                                   std::function<void()> on_sample) {
  const std::string& s = config.service_name;
  part = std::make_unique<Participant>(config.domain_id, config.qos_profile_file, "tactex-service-" + s,
                                       std::move(on_lost), config.security_dir, config.transport);
  // the goal topics are keyless: one KEEP_LAST history per writer (depths in
  // the QoS file), nothing registered or unregistered per goal
  auto keyless = [](fdds::DataWriterQos& q) { KeylessLimits(q.resource_limits(), q.history()); };
  status = part->Writer<msg::GoalStatusPubSubType>(TopicName(s, "status"), "status_writer", keyless);
  result = part->Writer<msg::ResultPubSubType>(TopicName(s, "result"), "result_writer", keyless);
  progress = part->Writer<msg::ProgressPubSubType>(TopicName(s, "progress"), "progress_writer", keyless);
  cloud = part->Writer<msg::CloudChunkPubSubType>(TopicName(s, "cloud"), "cloud_writer", keyless);
  events = part->Writer<msg::ReconfigurationEventPubSubType>(TopicName(s, "events"), "event_writer", keyless);
  service = part->Writer<msg::ServiceInfoPubSubType>(kServicesTopic, "service_writer");
  listener = std::make_unique<NotifyListener>([cb = std::move(on_sample)](fdds::DataReader*) { cb(); });
  // pending goal requests of all clients
  const int clients = 4 * (config.max_retained_goals + config.max_concurrent_goals + config.max_queued_goals + 64);
  goal = part->Reader<msg::GoalRequestPubSubType>(TopicName(s, "goal"), "goal_reader", listener.get(),
                                                  [clients](fdds::DataReaderQos& q) {
                                                    q.resource_limits().max_instances = clients;
                                                    q.resource_limits().max_samples_per_instance = 1;
                                                    q.resource_limits().max_samples = clients;
                                                  });
  command = part->Reader<msg::GoalCommandPubSubType>(TopicName(s, "command"), "command_reader", listener.get(),
                                                     [](fdds::DataReaderQos& q) {
                                                       KeylessLimits(q.resource_limits(), q.history());
                                                     });
}

void ServiceEndpoints::Close(const msg::ServiceInfo& last) {
  const eprosima::fastrtps::Duration_t flush(3, 0);
  status->wait_for_acknowledgments(flush);
  result->wait_for_acknowledgments(flush);
  msg::ServiceInfo info = last;
  info.serving(false);
  service->write(&info);
  service->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
  service->dispose(&info, fdds::HANDLE_NIL);
  service->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
}

}  // namespace tactex::dds::detail
