// IDL <-> core conversion, goal validation and the wrapped deserializer,
// without a network.
#include <sys/resource.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "dds_participant.hpp"
#include "goal_validation.hpp"
#include "idl_conversion.hpp"
#include "tactex/exploration/param_overrides.hpp"
#include "tactex/dds/service_config.hpp"
#include "warm_heap_reserve.hpp"

namespace tactex::dds::detail {
namespace {

GoalSpec Sphere() {
  GoalSpec g;
  hal::ObjectSpec o;
  o.radius = 0.05;
  o.X_WO = hal::PoseFromXyzRpy({0.38, 0.0, 0.27}, {0.1, -0.2, 0.3});
  g.object = o;
  g.id = NewGoalId();
  g.max_steps = 300;
  g.params = {{"field.d_min", 0.02}};
  return g;
}

TEST(Conversion, GoalRoundTrip) {
  const GoalSpec g = Sphere();
  const GoalSpec back = FromIdl(ToIdl(g, "svc", "client"));
  EXPECT_EQ(back.id, g.id);
  ASSERT_TRUE(back.object);
  EXPECT_TRUE(back.object->X_WO.isApprox(g.object->X_WO, 1e-9));
  EXPECT_EQ(back.params, g.params);
  EXPECT_EQ(back.max_steps, 300);
}

TEST(Conversion, GoalIdText) {
  const GoalId id = NewGoalId();
  GoalId back{};
  ASSERT_TRUE(ParseGoalId(ToString(id), &back));
  EXPECT_EQ(back, id);
  EXPECT_FALSE(ParseGoalId("nonsense", &back));
}

TEST(Conversion, ParamOverridesNameTheField) {
  exploration::ExplorationParams p;
  exploration::ApplyParamOverrides({{"velocity.window_n", 5}, {"palm.enabled", 0}}, &p);
  EXPECT_EQ(p.velocity.window_n, 5);
  EXPECT_FALSE(p.palm.enabled);
  EXPECT_THROW(exploration::ApplyParamOverrides({{"velocity.window_n", 2.5}}, &p), std::invalid_argument);
  EXPECT_THROW(exploration::ApplyParamOverrides({{"nope", 1}}, &p), std::invalid_argument);
  // the naive baseline's own parameters, the per-finger arrays by element and this
  // stop's deadlock options are settable too
  exploration::ApplyParamOverrides({{"naive.seed", 7},
                                    {"naive.gain", 3.0},
                                    {"deadlock.large_open_fingers", 0},
                                    {"deadlock.min_small_steps", 20},
                                    {"velocity.finger_weights[4]", 0.7},
                                    {"coupling.k[0]", 0.5}},
                                   &p);
  EXPECT_EQ(p.velocity.finger_weights[4], 0.7);
  EXPECT_EQ(p.coupling.k[0], 0.5);
  EXPECT_THROW(exploration::ApplyParamOverrides({{"coupling.k[5]", 0.5}}, &p), std::invalid_argument);
  EXPECT_EQ(p.naive.seed, 7u);
  EXPECT_EQ(p.naive.gain, 3.0);
  EXPECT_FALSE(p.deadlock.large_open_fingers);
  EXPECT_EQ(p.deadlock.min_small_steps, 20);
  try {
    exploration::ApplyParamOverrides({{"naive.seed", -1}}, &p);
    ADD_FAILURE() << "a negative seed was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("naive.seed"), std::string::npos) << e.what();
  }
}

class Validation : public ::testing::Test {
 protected:
  void SetUp() override {
    cfg_.backend = "sim";
    limits_.config = &cfg_;
    limits_.supported_kinds = {hal::ObjectSpec::Kind::kSphere, hal::ObjectSpec::Kind::kMesh};
    limits_.mesh_dirs = {std::string(TACTEX_SOURCE_DIR) + "/models"};
  }
  std::optional<Rejection> Check(const GoalSpec& g) {
    ValidGoal out;
    return ValidateGoal(ToIdl(g, "svc", "client"), limits_, &out);
  }
  ServiceConfig cfg_;
  GoalLimits limits_;
};

TEST_F(Validation, AcceptsAGoodGoal) { EXPECT_FALSE(Check(Sphere())); }

TEST_F(Validation, RejectsNaNAndNamesTheField) {
  GoalSpec g = Sphere();
  g.object->radius = std::numeric_limits<double>::quiet_NaN();
  auto r = Check(g);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code, ReasonCode::kInvalidField);
  EXPECT_NE(r->message.find("scene.radius"), std::string::npos);
}

TEST_F(Validation, MeshPathsMustBeKnownFiles) {
  GoalSpec g = Sphere();
  g.object->kind = hal::ObjectSpec::Kind::kMesh;
  g.estimate = exploration::ObjectEstimate{};
  g.object->mesh_path = "objects/telephone_receiver.obj";
  EXPECT_FALSE(Check(g)) << Check(g)->message;
  for (const char* bad : {"objects/missing.obj", "../../../etc/passwd.obj", "/etc/hostname", ""}) {
    g.object->mesh_path = bad;
    auto r = Check(g);
    ASSERT_TRUE(r) << bad;
    EXPECT_NE(r->message.find("scene.mesh_path"), std::string::npos) << r->message;
  }
}

TEST_F(Validation, GridThatWouldExhaustMemory) {
  GoalSpec g = Sphere();
  exploration::ObjectEstimate e;
  e.extents = Eigen::Vector3d::Constant(1.9);
  g.estimate = e;
  g.params = {{"field.grid_spacing", 0.002}};
  auto r = Check(g);
  ASSERT_TRUE(r);
  EXPECT_NE(r->message.find("grid_spacing"), std::string::npos);
}

TEST(SafeDeserializer, MalformedPayloadIsDroppedAndCounted) {
  GoalSpec g = Sphere();
  msg::GoalRequest m = ToIdl(g, "svc", "client");
  msg::GoalRequestPubSubType plain;
  eprosima::fastrtps::rtps::SerializedPayload_t a(plain.m_typeSize), b(plain.m_typeSize);
  m.has_estimate(false);
  ASSERT_TRUE(plain.serialize(&m, &a));
  m.has_estimate(true);
  ASSERT_TRUE(plain.serialize(&m, &b));
  // the byte of has_estimate differs between the two; make it an invalid bool
  std::uint32_t pos = 0;
  while (pos < a.length && a.data[pos] == b.data[pos]) ++pos;
  ASSERT_LT(pos, a.length);
  a.data[pos] = 2;
  std::atomic<std::uint64_t> dropped{0}, xcdr2{0};
  SafePubSubType<msg::GoalRequestPubSubType> safe(&dropped, &xcdr2);
  msg::GoalRequest out;
  EXPECT_FALSE(safe.deserialize(&a, &out));
  EXPECT_EQ(dropped.load(), 1u);
  EXPECT_TRUE(safe.deserialize(&b, &out));
  EXPECT_EQ(dropped.load(), 1u);
  // an XCDR2 encapsulation (PLAIN_CDR2 LE, 0x0007) is told apart
  b.data[1] = 0x07;
  EXPECT_FALSE(safe.deserialize(&b, &out));
  EXPECT_EQ(dropped.load(), 1u);
  EXPECT_EQ(xcdr2.load(), 1u);
}

TEST(Conversion, ResultCloudRoundTripsThroughTheWire) {
  GoalResult r;
  r.id = NewGoalId();
  r.state = GoalState::kSucceeded;
  for (int i = 0; i < 5; ++i) {
    exploration::ContactPoint c;
    c.p_W = Eigen::Vector3d(0.1 * i, -0.2, 0.3 + i);
    c.pad = i - 1;
    c.step = 10 * i;
    c.has_normal = i % 2 == 0;
    c.n_W = Eigen::Vector3d(0.0, 0.6, 0.8);
    r.cloud.push_back(c);
  }
  msg::Result m;
  ToIdl(r, "client", &m);
  msg::ResultPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  ASSERT_TRUE(type.serialize(&m, &payload));
  msg::Result in;
  ASSERT_TRUE(type.deserialize(&payload, &in));
  ASSERT_TRUE(ConsistentCloud(in.cloud()));
  const GoalResult back = FromIdl(in);
  ASSERT_EQ(back.cloud.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_TRUE(back.cloud[i].p_W.isApprox(r.cloud[i].p_W, 1e-6)) << i;
    EXPECT_EQ(back.cloud[i].pad, r.cloud[i].pad);
    EXPECT_EQ(back.cloud[i].step, r.cloud[i].step);
    EXPECT_EQ(back.cloud[i].has_normal, r.cloud[i].has_normal);
    EXPECT_TRUE(back.cloud[i].n_W.isApprox(r.cloud[i].n_W, 1e-6));
  }
  // a reused sample shrinks to the next, smaller cloud
  r.cloud.resize(2);
  ToIdl(r, "client", &m);
  EXPECT_EQ(FromIdl(m).cloud.size(), 2u);
}

TEST(Conversion, InconsistentResultCloudIsRefused) {
  std::vector<exploration::ContactPoint> cloud(3);
  msg::CloudArrays m;
  ToIdl(cloud, &m);
  EXPECT_TRUE(ConsistentCloud(m));
  m.xyz().pop_back();  // 8 coordinates for 3 points
  EXPECT_FALSE(ConsistentCloud(m));
  EXPECT_TRUE(FromIdl(m).empty());
  ToIdl(cloud, &m);
  m.has_normal()[1] = 2;  // not a flag
  EXPECT_FALSE(ConsistentCloud(m));
}

long MinorFaults() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return u.ru_minflt;
}

// a result-sized payload allocated (calloc, as Fast DDS does) and written in
// the thread that refilled the reserve lands on resident pages
TEST(WarmHeapReserve, NextLargePayloadFindsResidentPages) {
  constexpr std::size_t kPayload = 3u << 20;  // a 10^5-point result
  WarmHeapReserve reserve(4u << 20);
  reserve.Refill(kPayload);
  const long before = MinorFaults();
  // volatile: the compiler may not elide the allocation and the writes
  char* volatile p = static_cast<char*>(std::calloc(kPayload, 1));
  ASSERT_NE(p, nullptr);
  std::memset(p, 1, kPayload);
  const long faults = MinorFaults() - before;
  std::free(p);
  EXPECT_LT(faults, 50) << "fresh memory would take ~" << kPayload / 4096 << " page faults";
}

TEST(ServiceConfigTest, WarmReserveIsConfigurableAndBounded) {
  EXPECT_EQ(ParseServiceConfig("result_warm_reserve_mb: 0").result_warm_reserve_mb, 0);
  EXPECT_EQ(ServiceConfig{}.result_warm_reserve_mb, 8);
  try {
    ParseServiceConfig("result_warm_reserve_mb: -1").Validate();
    FAIL() << "a negative reserve was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("result_warm_reserve_mb"), std::string::npos);
  }
}

// the transport keys: read, written back, and every bad value named with what it allows
TEST(ServiceConfigTest, TransportAndDiscoveryServerAreReadAndValidated) {
  const ServiceConfig c = ParseServiceConfig("dds_transport: udp\ndiscovery_server: 198.18.0.1:11811;host-b:11812");
  EXPECT_EQ(c.transport.kind, "udp");
  EXPECT_NO_THROW(c.Validate());
  EXPECT_EQ(ParseServiceConfig(ToYaml(c)).transport.discovery_server, "198.18.0.1:11811;host-b:11812");
  const auto servers = ParseDiscoveryServers(c.transport.discovery_server);
  ASSERT_EQ(servers.size(), 2u);
  EXPECT_EQ(servers[1].first, "host-b");
  EXPECT_EQ(servers[1].second, 11812);
  auto message = [](const std::string& yaml) {
    try {
      ParseServiceConfig(yaml).Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("dds_transport: tcp").find("dds_transport 'tcp' must be one of auto"), std::string::npos);
  for (const char* bad : {"198.18.0.1", "198.18.0.1:0", "198.18.0.1:70000", ":11811", "a b:1", "h:1;"})
    EXPECT_NE(message(std::string("discovery_server: '") + bad + "'").find("must be HOST:PORT with PORT in [1, 65535]"),
              std::string::npos)
        << bad;
  // a participant refuses it too, before any DDS entity exists
  TransportConfig t;
  t.discovery_server = "nowhere";
  EXPECT_THROW(Participant(230, DefaultQosProfileFile(), "bad", {}, {}, t), std::invalid_argument);
}

}  // namespace
}  // namespace tactex::dds::detail
