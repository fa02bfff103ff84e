#pragma once
// A writer of the tests' own making on a tactex topic, as a program that is
// not tactex would create it: its own type support (raw bytes, another
// framing), one of the shipped XML profiles, adjusted by `tune`.
#include <functional>
#include <string>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>

#include "dds_participant.hpp"

namespace tactex::dds::test {

/// nullptr if any entity could not be made. `type` is owned by the participant's registration.
inline eprosima::fastdds::dds::DataWriter* PeerWriter(
    detail::Participant& part, eprosima::fastdds::dds::TopicDataType* type, const std::string& topic,
    const std::string& profile, const std::function<void(eprosima::fastdds::dds::DataWriterQos&)>& tune = {}) {
  namespace fdds = eprosima::fastdds::dds;
  fdds::TypeSupport ts(type);
  if (ts.register_type(part.get()) != detail::ReturnCode_t::RETCODE_OK) return nullptr;
  fdds::Topic* t = part.get()->create_topic(topic, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Publisher* pub = part.get()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::DataWriterQos qos;
  if (!t || !pub || pub->get_datawriter_qos_from_profile(profile, qos) != detail::ReturnCode_t::RETCODE_OK)
    return nullptr;
  if (tune) tune(qos);
  return pub->create_datawriter(t, qos);
}

}  // namespace tactex::dds::test
