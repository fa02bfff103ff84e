#include "dds_participant.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/file.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/flowcontrol/FlowControllerDescriptor.hpp>
#include <fastdds/rtps/common/Token.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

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
    ParticipantId id{};
    for (std::size_t i = 0; i < id.size(); ++i) id[i] = info.info.m_guid.guidPrefix.value[i];
    if (info.status == Info::DISCOVERED_PARTICIPANT) {
      // PKI-DH's identity token names the certificate's subject (dds.cert.sn)
      const std::string* sn = eprosima::fastrtps::rtps::DataHolderHelper::find_property_value(
          info.info.identity_token_, "dds.cert.sn");
      if (sn) {
        std::lock_guard<std::mutex> lock(mutex_);
        subjects_[id] = CommonName(*sn);
      }
      return;
    }
    if (info.status != Info::REMOVED_PARTICIPANT && info.status != Info::DROPPED_PARTICIPANT) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      subjects_.erase(id);
    }
    if (!fn_) return;
    try {
      fn_(id);
    } catch (...) {
    }
  }
  std::string Subject(const ParticipantId& id) const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = subjects_.find(id);
    return it == subjects_.end() ? std::string() : it->second;
  }

 private:
  // "CN=alice,O=tactex" (or "/O=tactex/CN=alice") -> "alice"
  static std::string CommonName(const std::string& sn) {
    auto p = sn.find("CN=");
    if (p == std::string::npos) return {};
    p += 3;
    const auto e = sn.find_first_of(",/", p);
    return sn.substr(p, e == std::string::npos ? std::string::npos : e - p);
  }
  std::function<void(const ParticipantId&)> fn_;
  mutable std::mutex mutex_;
  std::map<ParticipantId, std::string> subjects_;
};

std::string Participant::CommonNameOf(const ParticipantId& p) const {
  return loss_listener_ ? loss_listener_->Subject(p) : std::string();
}

namespace {

// The addressee filter of the goal topics (GoalStatus, Progress, CloudChunk,
// ReconfigurationEvent, Result): a sample passes when its client_id equals
// the reader's parameter. Every one of these types starts with goal_id
// (octet[16]) and client_id (string), so client_id's CDR is at a fixed
// place: after the 4-byte encapsulation and the 16 octets, a 4-byte length
// (including the NUL) then the characters. Stateless, so the writers may
// evaluate it from any thread (Fast DDS 2.9's DDS-SQL filter keeps one
// DynamicData per filter and crashed the service when two threads wrote).
class AddresseeFilter final : public fdds::IContentFilter {
 public:
  explicit AddresseeFilter(std::string value) : value_(std::move(value)) {}
  void Set(std::string value) { value_ = std::move(value); }
  bool evaluate(const SerializedPayload& p, const FilterSampleInfo&, const GUID_t&) const override {
    constexpr std::uint32_t kAt = 4 + 16;
    if (!p.data || p.length < kAt + 4) return false;
    const bool little = p.data[1] & 1;  // CDR_LE / PL_CDR_LE
    const std::uint8_t* l = p.data + kAt;
    const std::uint32_t len = little ? (l[0] | l[1] << 8 | l[2] << 16 | std::uint32_t(l[3]) << 24)
                                     : (std::uint32_t(l[0]) << 24 | l[1] << 16 | l[2] << 8 | l[3]);
    if (len != value_.size() + 1 || p.length < kAt + 4 + len) return false;
    return std::memcmp(l + 4, value_.data(), value_.size()) == 0;
  }

 private:
  std::string value_;
};

class AddresseeFilterFactory final : public fdds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char*, const char* type_name, const fdds::TopicDataType*,
                                     const char* expression, const ParameterSeq& params,
                                     fdds::IContentFilter*& filter) override {
    static const std::set<std::string> kTypes{"tactex::msg::GoalStatus", "tactex::msg::Progress",
                                              "tactex::msg::CloudChunk", "tactex::msg::ReconfigurationEvent",
                                              "tactex::msg::Result"};
    if (!kTypes.count(type_name) || params.length() != 1) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    // an update of the parameter alone comes with a null expression: keep the filter, new value
    if (expression && std::string(expression) != kAddresseeExpression) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    const std::string value = params[0] ? params[0] : "";
    if (filter) static_cast<AddresseeFilter*>(filter)->Set(value);  // an update (never made by tactex itself)
    else filter = new AddresseeFilter(value);
    return ReturnCode_t::RETCODE_OK;
  }
  ReturnCode_t delete_content_filter(const char*, fdds::IContentFilter* filter) override {
    delete static_cast<AddresseeFilter*>(filter);  // IContentFilter has no virtual destructor
    return ReturnCode_t::RETCODE_OK;
  }
};

AddresseeFilterFactory& AddresseeFactory() {
  static AddresseeFilterFactory* f = new AddresseeFilterFactory();  // outlives every participant
  return *f;
}

// TACTEX_DDS_TRANSPORT=private (`tactex explore --local`): the participants
// of this process find each other and nobody else. UDP on 127.0.0.1 only, no
// multicast, no shared memory; each participant listens for discovery on a
// port of a set this process reserved (free ephemeral ports) and announces
// itself to the others of the set only, never to the domain's well-known
// ports; data between them goes intra-process.
constexpr int kPrivateSlots = 8;
std::vector<std::uint32_t> PrivatePorts() {
  static std::vector<std::uint32_t> ports = [] {
    std::vector<int> fds;
    std::vector<std::uint32_t> out;
    for (int i = 0; i < 2 * kPrivateSlots; ++i) {
      const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      socklen_t len = sizeof a;
      if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
          ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0)
        throw std::runtime_error("private DDS transport: cannot reserve a UDP port on 127.0.0.1");
      fds.push_back(fd);
      out.push_back(ntohs(a.sin_port));
    }
    for (int fd : fds) ::close(fd);
    return out;
  }();
  return ports;
}

eprosima::fastrtps::rtps::Locator_t Loopback(std::uint32_t port) {
  eprosima::fastrtps::rtps::Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(l, 127, 0, 0, 1);
  l.port = port;
  return l;
}

}  // namespace

void Participant::MakePrivate(fdds::DomainParticipantQos& qos) {
  static std::atomic<int> next{0};
  const std::vector<std::uint32_t> ports = PrivatePorts();
  const int k = next.fetch_add(1) % kPrivateSlots;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports = {udp};
  auto& b = qos.wire_protocol().builtin;
  b.metatrafficMulticastLocatorList.clear();
  b.metatrafficUnicastLocatorList.clear();
  b.metatrafficUnicastLocatorList.push_back(Loopback(ports[k]));
  b.initialPeersList.clear();
  for (int i = 0; i < kPrivateSlots; ++i)
    if (i != k) b.initialPeersList.push_back(Loopback(ports[i]));
  qos.wire_protocol().default_multicast_locator_list.clear();
  qos.wire_protocol().default_unicast_locator_list.clear();
  qos.wire_protocol().default_unicast_locator_list.push_back(Loopback(ports[kPrivateSlots + k]));
}

namespace {

// Fast DDS's shared-memory transport leaves its files in /dev/shm when a
// process dies without closing them (kill -9, a crash): a 32 MiB segment per
// participant (the profile's segment_size) and its ports, held in RAM by the
// tmpfs until removed. Each segment fastrtps_<16 hex> and port
// fastrtps_port<N> has a lock file (_el, or _sl for a port) that its owner
// holds locked while it lives; a lock file nobody holds marks a zombie.
// Files younger than 10 s are left alone (an owner may be creating them).
void RemoveZombieShm() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir("/dev/shm");
  const auto now = fs::file_time_type::clock::now();
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind("fastrtps_", 0) != 0 || name.size() < 4) continue;
    const std::string suffix = name.substr(name.size() - 3);
    if (suffix != "_el" && suffix != "_sl") continue;
    const std::string base = name.substr(0, name.size() - 3);
    const bool port = base.rfind("fastrtps_port", 0) == 0;
    if (!port && base.size() != std::string("fastrtps_").size() + 16) continue;
    std::error_code tec;
    const auto t = fs::last_write_time(it->path(), tec);
    if (tec || now - t < std::chrono::seconds(10)) continue;
    const int fd = ::open(it->path().c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) continue;
    const bool zombie = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
    if (zombie) {
      fs::remove(dir / base, tec);
      if (port) fs::remove(dir / ("sem." + base + "_mutex"), tec);
      fs::remove(it->path(), tec);
    }
    ::close(fd);
  }
}

// DDS Security's builtin plugins, configured from a make_security.sh directory
void AddSecurity(const std::string& dir, fdds::DomainParticipantQos& qos) {
  auto file = [&](const char* f) {
    const std::string path = (std::filesystem::path(dir) / f).string();
    if (!std::filesystem::is_regular_file(path))
      throw std::invalid_argument("security directory '" + dir + "' lacks " + f +
                                  " (make one with scripts/make_security.sh)");
    return "file://" + std::filesystem::absolute(path).string();
  };
  auto& p = qos.properties().properties();
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file("identity_ca.pem"));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file("cert.pem"));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file("key.pem"));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file("permissions_ca.pem"));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file("governance.p7s"));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file("permissions.p7s"));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// A discovery CLIENT of the servers listed (ids by position, as
// `fastdds discovery -i ID` names them): it announces itself to them alone and
// learns from them the participants it shares a topic with.
// `list` passed ValidateTransport.
void UseDiscoveryServers(const std::string& list, fdds::DomainParticipantQos& qos) {
  eprosima::fastdds::rtps::RemoteServerList_t servers;
  if (!eprosima::fastdds::rtps::load_environment_server_info(list, servers) || servers.empty())
    throw std::invalid_argument("discovery_server '" + list + "': Fast DDS cannot resolve it (HOST:PORT[;HOST:PORT])");
  auto& d = qos.wire_protocol().builtin.discovery_config;
  d.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
  d.m_DiscoveryServers = servers;
}

// Over UDP alone, a writer with several content-filtered readers cuts a large
// sample into DATA_FRAGs of the full datagram (65500 bytes less the RTPS
// headers) and then adds each reader's filter result as inline QoS, which the
// fragment size does not leave room for: Fast DDS 2.9 logs "Cannot add RTPS
// submesage to the CDRMessage. Buffer too small" and the sample never arrives
// (a result or cloud chunk over 64 KB, two clients at once). The fragment size
// is the smaller of the datagram and a flow controller's bytes per period, so
// the udp profile's asynchronous writers go through one of 60000 bytes per
// 1 ms (60 MB/s for the participant's asynchronous writers together, about
// half a gigabit link), which leaves 5.5 KB for the filter information. Shared memory (4 MiB messages) has the room already.
constexpr const char* kFragmentFlow = "tactex_udp_fragments";

void AddFragmentFlow(fdds::DomainParticipantQos& qos) {
  auto fc = std::make_shared<eprosima::fastdds::rtps::FlowControllerDescriptor>();
  fc->name = kFragmentFlow;
  fc->scheduler = eprosima::fastdds::rtps::FlowControllerSchedulerPolicy::FIFO;
  fc->max_bytes_per_period = 60000;
  fc->period_ms = 1;
  qos.flow_controllers().push_back(fc);
}

// The participant profile of a transport kind; TACTEX_DDS_LOCALHOST=1 makes
// "auto" this host only (the tests' environment), TACTEX_DDS_TRANSPORT=private
// (`tactex explore --local`) overrides every kind.
std::string ProfileOf(const TransportConfig& t, bool priv) {
  const char* lh = std::getenv("TACTEX_DDS_LOCALHOST");
  if (priv || t.kind == "localhost" || (t.kind == "auto" && lh && std::string(lh) == "1"))
    return "tactex_participant_localhost";
  return t.kind == "udp" ? "tactex_participant_udp" : "tactex_participant";
}

}  // namespace

Participant::Participant(int domain_id, const std::string& qos_file, const std::string& name,
                         std::function<void(const ParticipantId&)> on_lost, const std::string& security_dir,
                         const TransportConfig& transport) {
  ValidateTransport(transport);
  LoadQosProfiles(qos_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  const char* tr = std::getenv("TACTEX_DDS_TRANSPORT");
  const bool priv = tr && std::string(tr) == "private";
  const std::string profile = ProfileOf(transport, priv);
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("QoS profile file '" + qos_file + "' lacks participant profile '" + profile + "'");
  if (priv) MakePrivate(qos);
  else if (!transport.discovery_server.empty()) UseDiscoveryServers(transport.discovery_server, qos);
  if (profile == "tactex_participant_udp") {
    AddFragmentFlow(qos);
    fragment_flow_ = true;
  }
  static std::once_flag shm_once;  // shared memory in use: clear what dead processes left
  if (!priv && profile != "tactex_participant_udp") std::call_once(shm_once, RemoveZombieShm);
  if (!security_dir.empty()) {
    AddSecurity(security_dir, qos);
    secure_ = true;
  }
  qos.name(name);
  if (on_lost || secure_) loss_listener_ = std::make_unique<LossListener>(std::move(on_lost));
  // only discovery reaches this listener: every other status stays with its entity
  participant_ = factory->create_participant(domain_id, qos, loss_listener_.get(), fdds::StatusMask::none());
  if (!participant_)
    throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(domain_id) +
                             (secure_ ? " with the security files of '" + security_dir +
                                            "' (a certificate, key or signed document that Fast DDS refused: "
                                            "see its log above)"
                                      : std::string()));
  participant_->register_content_filter_factory(kAddresseeFilterClass, &AddresseeFactory());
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
  if (fragment_flow_ && qos.publish_mode().kind == fdds::ASYNCHRONOUS_PUBLISH_MODE)
    qos.publish_mode().flow_controller_name = kFragmentFlow;
  fdds::DataWriter* w = publisher_->create_datawriter(t, qos);
  if (!w) throw std::runtime_error("cannot create a writer on '" + t->get_name() + "' with profile " + profile);
  return w;
}

fdds::DataReader* Participant::MakeReader(fdds::TopicDescription* t, const std::string& profile,
                                          fdds::DataReaderListener* l,
                                          const std::function<void(fdds::DataReaderQos&)>& tune) {
  fdds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("QoS profile '" + profile + "' (data_reader) not found");
  if (tune) tune(qos);
  fdds::DataReader* r = subscriber_->create_datareader(t, qos, l, fdds::StatusMask::data_available());
  if (!r) throw std::runtime_error("cannot create a reader on '" + t->get_name() + "' with profile " + profile);
  return r;
}

fdds::DataReader* Participant::MakeFilteredReader(fdds::Topic* t, const std::string& profile,
                                                  fdds::DataReaderListener* l, const std::string& field,
                                                  const std::string& value,
                                                  const std::function<void(fdds::DataReaderQos&)>& tune) {
  if (field != "client_id") throw std::invalid_argument("only client_id filters exist, not " + field);
  fdds::ContentFilteredTopic* cft = nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    cft = participant_->create_contentfilteredtopic(t->get_name() + "/" + field + "=" + value, t,
                                                    kAddresseeExpression, {value}, kAddresseeFilterClass);
  }
  if (!cft) throw std::runtime_error("cannot create a content filter on '" + t->get_name() + "' (" + field + ")");
  return MakeReader(cft, profile, l, tune);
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
