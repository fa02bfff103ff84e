// What docs/PROTOCOL.md says of a peer that writes XCDR2: Fast DDS 2.9.1
// matches its writer anyway (it checks no data representation), and every
// sample it writes is dropped by the service's reader and counted.
#include "dds_participant.hpp"
#include "dds_test_util.hpp"
#include "peer_writer.hpp"
#include "tactex_msgsPubSubTypes.h"

namespace tactex::dds::test {
namespace {

namespace fdds = eprosima::fastdds::dds;

// GoalRequest as an XCDR2 writer frames it: encapsulation PLAIN_CDR2 LE (0x0007)
class Xcdr2GoalType final : public msg::GoalRequestPubSubType {
 public:
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    if (!msg::GoalRequestPubSubType::serialize(data, payload)) return false;
    payload->data[1] = 0x07;
    return true;
  }
};

TEST(DataRepresentation, AnXcdr2WriterMatchesAndEverySampleIsDroppedCountedAndLogged) {
  ServiceConfig cfg = MakeConfig("stub");
  std::mutex log_mutex;
  std::vector<std::string> log;
  ExplorationService service(cfg, [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(log_mutex);
    log.push_back(line);
  });
  service.Start();
  detail::Participant peer(cfg.domain_id, DefaultQosProfileFile(), "xcdr2-peer");
  fdds::DataWriter* w = PeerWriter(peer, new Xcdr2GoalType(), detail::TopicName(cfg.service_name, "goal"),
                                   "goal_writer", [](fdds::DataWriterQos& q) {
                                     q.representation().m_value = {fdds::XCDR2_DATA_REPRESENTATION};
                                   });
  ASSERT_NE(w, nullptr);
  ASSERT_TRUE(Eventually([&] { return detail::MatchedReaders(w) > 0; }))
      << "Fast DDS 2.9.1 matched an XCDR2 writer with the service's XCDR1 reader before; "
         "if it no longer does, docs/PROTOCOL.md's data representation section is out of date";

  msg::GoalRequest m;
  GoalId id = NewGoalId();
  m.goal_id(id);
  m.service(cfg.service_name);
  m.client_id("xcdr2-client");
  ASSERT_TRUE(w->write(&m));
  EXPECT_TRUE(Eventually([&] { return service.stats().malformed_samples >= 1; }));
  EXPECT_EQ(service.stats().goals_received, 0u) << "an XCDR2 sample reached the service";
  // the reason, for the peer's developer
  EXPECT_TRUE(Eventually([&] {
    std::lock_guard<std::mutex> lock(log_mutex);
    for (const auto& l : log)
      if (l.find("written in XCDR2") != std::string::npos && l.find("XCDR1") != std::string::npos) return true;
    return false;
  })) << "no log line names the XCDR2 representation as the reason";
}

}  // namespace
}  // namespace tactex::dds::test
