#include "dds_participant.hpp"

#include <cstdlib>
#include <set>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace tactex::dds::detail {

std::string TopicName(const std::string& service, const char* leaf) {
  return "tactex/" + service + "/" + leaf;
}

void LoadQosProfiles(const std::string& path) {
  static std::mutex m;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(m);
  if (loaded.count(path)) return;
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("cannot load the Fast DDS QoS profile file '" + path + "'");
  loaded.insert(path);
}

ReturnCode_t Participant::ReturnOk() { return ReturnCode_t::RETCODE_OK; }

ParticipantId WriterParticipant(const fdds::SampleInfo& info) {
  ParticipantId id{};
  for (std::size_t i = 0; i < id.size(); ++i) id[i] = info.publication_handle.value[i];
  return id;
}

class Participant::LossListener final : public fdds::DomainParticipantListener {
 public:
  explicit LossListener(std::function<void(const ParticipantId&)> fn) : fn_(std::move(fn)) {}
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    if (info.status != Info::REMOVED_PARTICIPANT && info.status != Info::DROPPED_PARTICIPANT) return;
    ParticipantId id{};
    for (std::size_t i = 0; i < id.size(); ++i) id[i] = info.info.m_guid.guidPrefix.value[i];
    try {
      fn_(id);
    } catch (...) {
    }
  }

 private:
  std::function<void(const ParticipantId&)> fn_;
};

Participant::Participant(int domain_id, const std::string& qos_file, const std::string& name,
                         std::function<void(const ParticipantId&)> on_lost) {
  LoadQosProfiles(qos_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  // TACTEX_DDS_LOCALHOST=1: UDP bound to 127.0.0.1 (and shared memory), so
  // nothing this participant sends leaves the host (tests, --local runs)
  const char* lh = std::getenv("TACTEX_DDS_LOCALHOST");
  const std::string profile = lh && std::string(lh) == "1" ? "tactex_participant_localhost" : "tactex_participant";
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("QoS profile file '" + qos_file + "' lacks participant profile '" + profile + "'");
  qos.name(name);
  if (on_lost) loss_listener_ = std::make_unique<LossListener>(std::move(on_lost));
  // only discovery reaches this listener: every other status stays with its entity
  participant_ = factory->create_participant(domain_id, qos, loss_listener_.get(), fdds::StatusMask::none());
  if (!participant_) throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(domain_id));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    factory->delete_participant(participant_);
    throw std::runtime_error("cannot create DDS publisher/subscriber");
  }
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::MakeTopic(const std::string& topic, const std::string& type) {
  auto it = topics_.find(topic);
  if (it != topics_.end()) return it->second;
  fdds::Topic* t = participant_->create_topic(topic, type, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("cannot create topic '" + topic + "'");
  topics_[topic] = t;
  return t;
}

fdds::DataWriter* Participant::MakeWriter(fdds::Topic* t, const std::string& profile,
                                          const std::function<void(fdds::DataWriterQos&)>& tune) {
  fdds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("QoS profile '" + profile + "' (data_writer) not found");
  if (tune) tune(qos);
  fdds::DataWriter* w = publisher_->create_datawriter(t, qos);
  if (!w) throw std::runtime_error("cannot create a writer on '" + t->get_name() + "' with profile " + profile);
  return w;
}

fdds::DataReader* Participant::MakeReader(fdds::Topic* t, const std::string& profile, fdds::DataReaderListener* l,
                                          const std::function<void(fdds::DataReaderQos&)>& tune) {
  fdds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("QoS profile '" + profile + "' (data_reader) not found");
  if (tune) tune(qos);
  fdds::DataReader* r = subscriber_->create_datareader(t, qos, l, fdds::StatusMask::data_available());
  if (!r) throw std::runtime_error("cannot create a reader on '" + t->get_name() + "' with profile " + profile);
  return r;
}

int MatchedReaders(fdds::DataWriter* w) {
  fdds::PublicationMatchedStatus s;
  w->get_publication_matched_status(s);
  return s.current_count;
}

int MatchedWriters(fdds::DataReader* r) {
  fdds::SubscriptionMatchedStatus s;
  r->get_subscription_matched_status(s);
  return s.current_count;
}

}  // namespace tactex::dds::detail
