#pragma once
// Private: the only header that pulls Fast DDS in. Owns one participant, its
// publisher/subscriber, the registered (wrapped) types and topics.
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <algorithm>
#include <array>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "tactex/dds/transport.hpp"
#include "tactex_msgsPubSubTypes.h"

namespace tactex::dds::detail {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

/// fastddsgen 2.3's deserialize lets every exception but NotEnoughMemory
/// escape into take(); this wrapper drops and counts malformed samples, and
/// apart from them samples in an XCDR2 encapsulation (which Fast CDR 1.0
/// cannot read: docs/PROTOCOL.md, data representation).
template <class PubSubType>
class SafePubSubType final : public PubSubType {
 public:
  SafePubSubType(std::atomic<std::uint64_t>* dropped, std::atomic<std::uint64_t>* xcdr2)
      : dropped_(dropped), xcdr2_(xcdr2) {}
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    // encapsulation identifiers 0x0006..0x000b: (D_ / PL_) CDR2, BE or LE
    if (payload->length >= 4 && payload->data[0] == 0 && payload->data[1] >= 0x06 && payload->data[1] <= 0x0b) {
      xcdr2_->fetch_add(1);
      return false;
    }
    try {
      if (PubSubType::deserialize(payload, data)) return true;
    } catch (...) {
    }
    dropped_->fetch_add(1);
    return false;
  }

 private:
  std::atomic<std::uint64_t>* dropped_;
  std::atomic<std::uint64_t>* xcdr2_;
};

/// Calls `fn` whenever data arrives; never throws into Fast DDS.
class NotifyListener final : public fdds::DataReaderListener {
 public:
  explicit NotifyListener(std::function<void(fdds::DataReader*)> fn) : fn_(std::move(fn)) {}
  void on_data_available(fdds::DataReader* r) override {
    try {
      fn_(r);
    } catch (...) {
    }
  }

 private:
  std::function<void(fdds::DataReader*)> fn_;
};

/// The content filter class of the goal topics and its one expression.
inline constexpr const char* kAddresseeFilterClass = "TACTEX_ADDRESSEE";
inline constexpr const char* kAddresseeExpression = "client_id = %0";

/// Topic names: every service has its own set, so several share a domain.
std::string TopicName(const std::string& service, const char* leaf);
inline constexpr const char* kServicesTopic = "tactex/services";

/// Loads the XML profile file once per process (idempotent, thread-safe);
/// throws std::runtime_error if it cannot be parsed.
void LoadQosProfiles(const std::string& path);

/// The 12-byte GUID prefix that names one participant (a process's DDS node).
using ParticipantId = std::array<std::uint8_t, 12>;
/// The participant that wrote a sample (from SampleInfo::publication_handle).
ParticipantId WriterParticipant(const fdds::SampleInfo& info);

class Participant {
 public:
  /// Throws std::runtime_error on failure. `on_lost` (optional) is called on
  /// a Fast DDS thread when another participant leaves the domain: removed
  /// (it shut down) or dropped (its lease ran out: killed, or cut off).
  /// `security_dir` (optional): DDS Security with the files of a directory
  /// made by scripts/make_security.sh (std::invalid_argument naming a
  /// missing file). `transport`: the profile (auto, udp, localhost) and the
  /// discovery servers, if any (std::invalid_argument when not valid).
  Participant(int domain_id, const std::string& qos_file, const std::string& name,
              std::function<void(const ParticipantId&)> on_lost = {}, const std::string& security_dir = {},
              const TransportConfig& transport = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  fdds::DomainParticipant* get() const { return participant_; }
  /// Creates a writer/reader on the named topic of type T with an XML profile;
  /// `tune` may adjust the QoS (resource limits from the config). Throws.
  template <class PubSubType>
  fdds::DataWriter* Writer(const std::string& topic, const std::string& profile,
                           const std::function<void(fdds::DataWriterQos&)>& tune = {}) {
    return MakeWriter(TopicFor<PubSubType>(topic), profile, tune);
  }
  template <class PubSubType>
  fdds::DataReader* Reader(const std::string& topic, const std::string& profile,
                           fdds::DataReaderListener* listener,
                           const std::function<void(fdds::DataReaderQos&)>& tune = {}) {
    return MakeReader(TopicFor<PubSubType>(topic), profile, listener, tune);
  }
  /// A reader on a content-filtered view of a goal topic: only samples whose
  /// client_id (`field`) equals `value` (filter class kAddresseeFilterClass,
  /// registered on every participant of ours, so the service's writers
  /// filter before sending; another vendor's writer sends all and the reader
  /// filters).
  template <class PubSubType>
  fdds::DataReader* FilteredReader(const std::string& topic, const std::string& profile,
                                   fdds::DataReaderListener* listener, const std::string& field,
                                   const std::string& value,
                                   const std::function<void(fdds::DataReaderQos&)>& tune = {}) {
    fdds::Topic* t = TopicFor<PubSubType>(topic);
    return MakeFilteredReader(t, profile, listener, field, value, tune);
  }
  /// samples dropped: malformed (including XCDR2), and of those in XCDR2
  std::uint64_t malformed() const { return malformed_.load() + xcdr2_.load(); }
  std::uint64_t xcdr2() const { return xcdr2_.load(); }
  bool secure() const { return secure_; }
  /// With security: the CN of the certificate a remote participant
  /// authenticated with (from its PKI-DH identity token); empty if unknown.
  std::string CommonNameOf(const ParticipantId& p) const;
  /// A sample that deserialized but is inconsistent (dropped by the caller).
  void CountMalformed() { malformed_.fetch_add(1); }

 private:
  template <class PubSubType>
  fdds::Topic* TopicFor(const std::string& topic) {
    std::lock_guard<std::mutex> lock(mutex_);
    fdds::TypeSupport ts(new SafePubSubType<PubSubType>(&malformed_, &xcdr2_));
    const std::string type = ts.get_type_name();
    if (!types_.count(type)) {
      if (ts.register_type(participant_) != ReturnOk()) throw std::runtime_error("register_type " + type);
      types_[type] = ts;
    }
    return MakeTopic(topic, type);
  }
  static ReturnCode_t ReturnOk();
  static void MakePrivate(fdds::DomainParticipantQos& qos);
  fdds::Topic* MakeTopic(const std::string& topic, const std::string& type);
  fdds::DataWriter* MakeWriter(fdds::Topic* t, const std::string& profile,
                               const std::function<void(fdds::DataWriterQos&)>& tune);
  fdds::DataReader* MakeReader(fdds::TopicDescription* t, const std::string& profile, fdds::DataReaderListener* l,
                               const std::function<void(fdds::DataReaderQos&)>& tune);
  fdds::DataReader* MakeFilteredReader(fdds::Topic* t, const std::string& profile, fdds::DataReaderListener* l,
                                       const std::string& field, const std::string& value,
                                       const std::function<void(fdds::DataReaderQos&)>& tune);

  class LossListener;
  std::unique_ptr<LossListener> loss_listener_;
  bool secure_ = false;
  /// the udp profile: asynchronous writers go through kFragmentFlow (see dds_participant.cpp)
  bool fragment_flow_ = false;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fdds::TypeSupport> types_;
  std::map<std::string, fdds::Topic*> topics_;
  std::atomic<std::uint64_t> malformed_{0};
  std::atomic<std::uint64_t> xcdr2_{0};
};

/// Resource limits of an endpoint on a keyless topic: one instance whose
/// history holds the profile's KEEP_LAST depth (Fast DDS's default of 400
/// samples per instance would refuse a deeper history).
inline void KeylessLimits(fdds::ResourceLimitsQosPolicy& rl, const fdds::HistoryQosPolicy& h) {
  const int depth = h.kind == fdds::KEEP_LAST_HISTORY_QOS ? std::max(1, h.depth) : 5000;
  rl.max_instances = 1;
  rl.max_samples_per_instance = depth;
  rl.max_samples = depth;
}

/// Matched counts, for waits.
int MatchedReaders(fdds::DataWriter* w);
int MatchedWriters(fdds::DataReader* r);

}  // namespace tactex::dds::detail
