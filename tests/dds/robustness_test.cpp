// Invalid goals, duplicates, full queues, malformed samples and a stalled
// reader: the service answers explicitly and keeps serving.
#include <cmath>
#include <iostream>
#include <limits>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "dds_participant.hpp"
#include "dds_test_util.hpp"
#include "peer_writer.hpp"

namespace tactex::dds::test {
namespace {

namespace fdds = eprosima::fastdds::dds;

GoalStatusInfo Answer(ExplorationClient& c, const GoalSpec& g) {
  const GoalId id = c.SendGoal(g);
  auto st = c.WaitForEnd(id, kWait);
  EXPECT_TRUE(st.has_value());
  return st.value_or(GoalStatusInfo{});
}

TEST(Robustness, InvalidGoalsAreRejectedWithTheRightCodeAndServiceStillServes) {
  ServiceConfig cfg = MakeConfig("stub");
  ExplorationService service(cfg);
  service.Start();
  ExplorationClient client(ClientFor(cfg));
  ASSERT_TRUE(client.WaitForService(kWait));

  GoalSpec nan_center = SphereGoal(100);
  exploration::ObjectEstimate e;
  e.center_W.x() = std::numeric_limits<double>::quiet_NaN();
  nan_center.estimate = e;
  GoalSpec neg_radius = SphereGoal(100);
  neg_radius.object->radius = -0.01;
  GoalSpec inf_pose = SphereGoal(100);
  inf_pose.object->X_WO.translation().z() = std::numeric_limits<double>::infinity();
  GoalSpec mesh = SphereGoal(100);
  mesh.object->kind = hal::ObjectSpec::Kind::kMesh;
  mesh.object->mesh_path = "objects/telephone_receiver.obj";
  mesh.estimate = exploration::ObjectEstimate{};
  GoalSpec unknown_param = SphereGoal(100);
  unknown_param.params = {{"field.no_such_thing", 1.0}};
  GoalSpec bad_range = SphereGoal(100);
  bad_range.params = {{"field.k_P", 3.0}};
  GoalSpec huge_grid = SphereGoal(100);
  huge_grid.params = {{"field.grid_spacing", 0.001}};
  GoalSpec too_many_steps = SphereGoal(cfg.max_steps + 1);
  GoalSpec nothing;

  struct Case {
    const GoalSpec* goal;
    ReasonCode code;
    const char* field;
  } cases[] = {
      {&nan_center, ReasonCode::kInvalidField, "estimate.center"},
      {&neg_radius, ReasonCode::kInvalidField, "scene.radius"},
      {&inf_pose, ReasonCode::kInvalidField, "scene.position"},
      {&mesh, ReasonCode::kUnsupported, "scene.kind"},
      {&unknown_param, ReasonCode::kInvalidField, "params.field.no_such_thing"},
      {&bad_range, ReasonCode::kInvalidField, "k_P"},
      {&huge_grid, ReasonCode::kInvalidField, "grid_spacing"},
      {&too_many_steps, ReasonCode::kInvalidField, "max_steps"},
      {&nothing, ReasonCode::kInvalidField, "estimate"},
  };
  for (const Case& c : cases) {
    const GoalStatusInfo st = Answer(client, *c.goal);
    EXPECT_EQ(st.state, GoalState::kRejected) << c.field;
    EXPECT_EQ(st.code, c.code) << c.field << ": " << st.message;
    EXPECT_NE(st.message.find(c.field), std::string::npos) << st.message;
  }
  const GoalStatusInfo ok = Answer(client, SphereGoal(100));
  EXPECT_EQ(ok.state, GoalState::kSucceeded) << ok.message;
}

TEST(Robustness, DuplicateGoalIdFromAnotherClientIsRejected) {
  ServiceConfig cfg = MakeConfig("stub");
  ExplorationService service(cfg);
  service.Start();
  ExplorationClient a(ClientFor(cfg)), b(ClientFor(cfg));
  ASSERT_TRUE(a.WaitForService(kWait) && b.WaitForService(kWait));
  GoalSpec g = SphereGoal(100);
  g.id = NewGoalId();
  const GoalStatusInfo first = Answer(a, g);
  EXPECT_EQ(first.state, GoalState::kSucceeded);
  const GoalStatusInfo dup = Answer(b, g);
  EXPECT_EQ(dup.state, GoalState::kRejected);
  EXPECT_EQ(dup.code, ReasonCode::kDuplicateGoalId);
  // the original's status is untouched
  auto again = a.GetStatus(g.id, kWait);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->state, GoalState::kSucceeded);
}

TEST(Robustness, FullQueueRejectsExplicitly) {
  ServiceConfig cfg = MakeConfig("stub", 1, 1);
  cfg.backend_options_yaml = "time_scale: 0.5";
  ExplorationService service(cfg, [](const std::string& s) { std::cerr << s << "\n"; });
  service.Start();
  ExplorationClient client(ClientFor(cfg));
  ASSERT_TRUE(client.WaitForService(kWait));
  // goals are distinct instances: the service may take them in any order
  const std::vector<GoalId> ids = {client.SendGoal(SphereGoal(3000)), client.SendGoal(SphereGoal(3000)),
                                   client.SendGoal(SphereGoal(3000))};
  int rejected = -1;
  ASSERT_TRUE(Eventually([&] {
    int n = 0;
    for (int i = 0; i < 3; ++i) {
      auto st = client.GetStatus(ids[i], 1ms);
      if (st && st->state == GoalState::kRejected) {
        EXPECT_EQ(st->code, ReasonCode::kQueueFull) << st->message;
        rejected = i;
        ++n;
      }
    }
    return n == 1;
  }));
  client.CancelAll();
  for (int i = 0; i < 3; ++i) {
    if (i == rejected) continue;
    auto st = client.WaitForEnd(ids[i], kWait);
    ASSERT_TRUE(st);
    EXPECT_EQ(st->state, GoalState::kCanceled);
  }
}

// writes arbitrary bytes under the GoalRequest type name
class RawGoalType final : public fdds::TopicDataType {
 public:
  RawGoalType() {
    setName("tactex::msg::GoalRequest");
    m_typeSize = 4096;
    m_isGetKeyDefined = true;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto* bytes = static_cast<std::vector<std::uint8_t>*>(data);
    std::memcpy(payload->data, bytes->data(), bytes->size());
    payload->length = static_cast<std::uint32_t>(bytes->size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<std::vector<std::uint8_t>*>(data)->size()); };
  }
  void* createData() override { return new std::vector<std::uint8_t>(); }
  void deleteData(void* d) override { delete static_cast<std::vector<std::uint8_t>*>(d); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* h, bool) override {
    const auto* bytes = static_cast<std::vector<std::uint8_t>*>(data);
    for (int i = 0; i < 16; ++i) h->value[i] = (*bytes)[4 + i];
    return true;
  }
};

TEST(Robustness, MalformedSampleIsDroppedAndCountedReaderSurvives) {
  ServiceConfig cfg = MakeConfig("stub");
  ExplorationService service(cfg);
  service.Start();
  detail::Participant raw(cfg.domain_id, DefaultQosProfileFile(), "raw");
  fdds::DataWriter* w = PeerWriter(raw, new RawGoalType(), detail::TopicName(cfg.service_name, "goal"), "goal_writer");
  ASSERT_NE(w, nullptr);
  ASSERT_TRUE(Eventually([&] { return detail::MatchedReaders(w) > 0; }));
  // CDR LE: goal id, service string, client string, then has_estimate = 2
  std::vector<std::uint8_t> bad = {0x00, 0x01, 0x00, 0x00};
  for (int i = 0; i < 16; ++i) bad.push_back(static_cast<std::uint8_t>(i + 1));
  auto put_string = [&](const std::string& s) {
    while (bad.size() % 4) bad.push_back(0);
    const std::uint32_t n = static_cast<std::uint32_t>(s.size() + 1);
    for (int i = 0; i < 4; ++i) bad.push_back(static_cast<std::uint8_t>(n >> (8 * i)));
    bad.insert(bad.end(), s.begin(), s.end());
    bad.push_back(0);
  };
  put_string(cfg.service_name);
  put_string("raw-client");
  bad.push_back(2);  // a bool of 2 makes fastcdr throw BadParamException
  for (int i = 0; i < 64; ++i) bad.push_back(0);
  ASSERT_TRUE(w->write(&bad));
  std::vector<std::uint8_t> truncated(bad.begin(), bad.begin() + 10);
  truncated.resize(24, 0);
  truncated[4] = 0x55;  // another key
  ASSERT_TRUE(w->write(&truncated));
  EXPECT_TRUE(Eventually([&] { return service.stats().malformed_samples >= 1; }));

  ExplorationClient client(ClientFor(cfg));
  ASSERT_TRUE(client.WaitForService(kWait));
  const GoalStatusInfo ok = Answer(client, SphereGoal(100));
  EXPECT_EQ(ok.state, GoalState::kSucceeded) << "the goal reader must survive a malformed sample";
}

// no request goes unanswered, no string is cut silently
TEST(Robustness, EveryRequestIsAnsweredAndNothingIsTruncated) {
  ServiceConfig cfg = MakeConfig("stub");
  ExplorationService service(cfg);
  service.Start();
  ExplorationClient client(ClientFor(cfg));
  ASSERT_TRUE(client.WaitForService(kWait));

  // a cancel of a goal id the service never saw
  const GoalId unknown = NewGoalId();
  auto st = client.Command(unknown, CommandKind::kCancel, 10s);
  ASSERT_TRUE(st.has_value()) << "the cancel got no answer";
  EXPECT_EQ(st->state, GoalState::kRejected);
  EXPECT_EQ(st->code, ReasonCode::kUnknownGoal) << st->message;

  // an invalid client id: the rejection is addressed to it as sent
  ClientConfig bad = ClientFor(cfg);
  bad.client_id = "tab\there";
  ExplorationClient bad_client(bad);
  ASSERT_TRUE(bad_client.WaitForService(kWait));
  const GoalStatusInfo rej = Answer(bad_client, SphereGoal(50));
  EXPECT_EQ(rej.state, GoalState::kRejected);
  EXPECT_EQ(rej.code, ReasonCode::kInvalidField);
  EXPECT_NE(rej.message.find("client_id"), std::string::npos) << rej.message;

  // longer than the wire carries: refused at the sender, naming the field
  GoalSpec long_name = SphereGoal(50);
  long_name.scene_name = std::string(68, 's');
  try {
    client.SendGoal(long_name);
    ADD_FAILURE() << "a 68-character scene_name was sent";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scene_name is 68 characters long; at most 63"), std::string::npos) << e.what();
  }
  ClientConfig long_id = ClientFor(cfg);
  long_id.client_id = std::string(68, 'c');
  EXPECT_THROW(ExplorationClient{long_id}, std::invalid_argument);

  // and the service still serves
  EXPECT_EQ(Answer(client, SphereGoal(50)).state, GoalState::kSucceeded);
}

// one KEEP_ALL reader that never takes, on every topic the loop feeds
TEST(Robustness, StalledReaderDoesNotSlowTheControlLoop) {
  ServiceConfig cfg = MakeConfig("stub");
  ExplorationService service(cfg);
  service.Start();
  ExplorationClient client(ClientFor(cfg));
  ASSERT_TRUE(client.WaitForService(kWait));
  auto run = [&] {
    const GoalId id = client.SendGoal(SphereGoal(300));
    auto r = client.WaitForResult(id, kWait);
    EXPECT_TRUE(r.has_value());
    EXPECT_EQ(r->state, GoalState::kSucceeded);
    return r.value_or(GoalResult{});
  };
  const GoalResult free_run = run();

  detail::Participant stalled(cfg.domain_id, DefaultQosProfileFile(), "stalled");
  auto stall = [](fdds::DataReaderQos& q) {
    q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    q.resource_limits().max_samples = 1;
    q.resource_limits().max_instances = 1;
    q.resource_limits().max_samples_per_instance = 1;
  };
  const std::string& s = cfg.service_name;
  const std::vector<fdds::DataReader*> readers{
      stalled.Reader<msg::CloudChunkPubSubType>(detail::TopicName(s, "cloud"), "cloud_reader", nullptr, stall),
      stalled.Reader<msg::ProgressPubSubType>(detail::TopicName(s, "progress"), "progress_reader", nullptr, stall),
      stalled.Reader<msg::ReconfigurationEventPubSubType>(detail::TopicName(s, "events"), "event_reader", nullptr,
                                                          stall),
      stalled.Reader<msg::GoalStatusPubSubType>(detail::TopicName(s, "status"), "status_reader", nullptr, stall),
      stalled.Reader<msg::ResultPubSubType>(detail::TopicName(s, "result"), "result_reader", nullptr, stall)};
  ASSERT_TRUE(Eventually([&] {  // every stalled reader matched the service's writer
    for (auto* r : readers)
      if (detail::MatchedWriters(r) == 0) return false;
    return true;
  }));
  const GoalResult stalled_run = run();

  // the loop's own time per step must not grow by a 100 ms blocking write
  EXPECT_LT(stalled_run.loop_step_mean_us, 2.0 * free_run.loop_step_mean_us + 2000.0)
      << "free " << free_run.loop_step_mean_us << " us, stalled " << stalled_run.loop_step_mean_us << " us";
  EXPECT_EQ(stalled_run.cloud.size(), free_run.cloud.size()) << "same goal, same deterministic backend";
}

}  // namespace
}  // namespace tactex::dds::test
