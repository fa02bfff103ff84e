// IDL <-> core conversion, goal validation and the wrapped deserializer,
// without a network.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "dds_participant.hpp"
#include "goal_validation.hpp"
#include "idl_conversion.hpp"
#include "tactex/dds/param_overrides.hpp"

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
  ApplyParamOverrides({{"velocity.window_n", 5}, {"palm.enabled", 0}}, &p);
  EXPECT_EQ(p.velocity.window_n, 5);
  EXPECT_FALSE(p.palm.enabled);
  EXPECT_THROW(ApplyParamOverrides({{"velocity.window_n", 2.5}}, &p), std::invalid_argument);
  EXPECT_THROW(ApplyParamOverrides({{"nope", 1}}, &p), std::invalid_argument);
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
  std::atomic<std::uint64_t> dropped{0};
  SafePubSubType<msg::GoalRequestPubSubType> safe(&dropped);
  msg::GoalRequest out;
  EXPECT_FALSE(safe.deserialize(&a, &out));
  EXPECT_EQ(dropped.load(), 1u);
  EXPECT_TRUE(safe.deserialize(&b, &out));
  EXPECT_EQ(dropped.load(), 1u);
}

}  // namespace
}  // namespace tactex::dds::detail
