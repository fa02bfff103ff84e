#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "tactex/hal/hand_description.hpp"

namespace tactex::hal {
namespace {

// a two-link "hand": base -> finger (revolute), with TCP, one RCP and a pad
const char* kMiniUrdf = R"(<?xml version="1.0"?>
<robot name="mini">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="finger">
    <inertial><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <collision name="capsule_phalanx"><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.008" length="0.04"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="finger"/>
    <origin xyz="0 0 0.05"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="1.5" velocity="3" effort="2"/>
    <dynamics damping="0.01" friction="0.02"/>
  </joint>
  <tactex>
    <arm joints=""/>
    <home joint="j1" position="0.2"/>
    <rcp name="tcp" link="base" xyz="0 0 0.05"/>
    <rcp name="tip" link="finger" xyz="0 0 0.06" finger="index" plane_joint="j1" pad="tip_pad"/>
    <pad name="tip_pad" link="finger"><origin xyz="0 0 0.06"/><geometry><sphere radius="0.008"/></geometry></pad>
  </tactex>
</robot>)";

std::string Replace(const std::string& from, const std::string& to) {
  std::string s = kMiniUrdf;
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

void ExpectRejected(const std::string& xml, const std::string& must_mention) {
  try {
    HandDescription::FromUrdfString(xml);
    FAIL() << "accepted a model that should mention '" << must_mention << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(must_mention), std::string::npos) << e.what();
  }
}

TEST(Urdf, MiniModelIsRead) {
  auto d = HandDescription::FromUrdfString(kMiniUrdf);
  ASSERT_EQ(d->links().size(), 2u);
  ASSERT_EQ(d->num_dofs(), 1);
  const JointInfo& j = d->joints()[0];
  EXPECT_EQ(j.name, "j1");
  EXPECT_DOUBLE_EQ(j.lower, -0.5);
  EXPECT_DOUBLE_EQ(j.upper, 1.5);
  EXPECT_DOUBLE_EQ(j.max_velocity, 3.0);
  EXPECT_DOUBLE_EQ(j.friction, 0.02);
  EXPECT_EQ(d->links()[1].collisions[0].kind, Shape::Kind::kCapsule);
  EXPECT_DOUBLE_EQ(d->home_q()[0], 0.2);
  EXPECT_EQ(d->rcps()[d->tcp_rcp()].name, "tcp");
  const RcpInfo& tip = d->rcps()[d->FindRcp("tip")];
  EXPECT_EQ(tip.finger, Finger::kIndex);
  EXPECT_EQ(d->pads()[tip.pad].name, "tip_pad");
  EXPECT_EQ(d->pads()[tip.pad].rcp, d->FindRcp("tip"));
  EXPECT_EQ(d->finger_dofs().size(), 1u);
}

TEST(Urdf, ShippedModelHasTheArmAndNineDofHand) {
  auto d = HandDescription::FromUrdfFile(std::string(TACTEX_SOURCE_DIR) + "/models/tactex_hand.urdf");
  EXPECT_EQ(d->num_dofs(), 15);
  EXPECT_EQ(d->arm_dofs().size(), 6u);
  EXPECT_EQ(d->finger_dofs().size(), 8u);
  EXPECT_GE(d->palm_dof(), 0);
  EXPECT_EQ(d->rcps().size(), 6u);
  int palm_pads = 0;
  for (const auto& p : d->pads()) palm_pads += p.is_palm;
  EXPECT_EQ(palm_pads, 2);
  for (const char* f : {"thumb_tip", "index_tip", "middle_tip", "ring_tip", "little_tip"}) {
    const int r = d->FindRcp(f);
    ASSERT_GE(r, 0) << f;
    EXPECT_GE(d->rcps()[r].pad, 0) << f;
  }
  for (const auto& l : d->links()) EXPECT_GT(l.inertial.mass, 0.0) << l.name;
}

TEST(Urdf, MalformedModelsAreRefusedNamingTheElement) {
  ExpectRejected("<robot name='x'><link name='a'/>", "well-formed");
  ExpectRejected(Replace("<child link=\"finger\"/>", "<child link=\"fingr\"/>"), "joint 'j1'");
  ExpectRejected(Replace("lower=\"-0.5\" upper=\"1.5\"", "lower=\"1.5\" upper=\"-0.5\""), "joint 'j1' <limit>");
  ExpectRejected(Replace("velocity=\"3\"", "velocity=\"nan\""), "velocity");
  ExpectRejected(Replace("<pad name=\"tip_pad\" link=\"finger\">", "<pad name=\"tip_pad\" link=\"nail\">"),
                 "<tactex><pad name='tip_pad'>");
  ExpectRejected(Replace("<rcp name=\"tcp\" link=\"base\"", "<rcp name=\"tcp\" link=\"wrist\""), "<tactex><rcp name='tcp'>");
  ExpectRejected(Replace("pad=\"tip_pad\"", "pad=\"toe_pad\""), "toe_pad");
  ExpectRejected(Replace("<mass value=\"0.1\"/>", "<mass value=\"-0.1\"/>"), "link 'finger' inertial");
  ExpectRejected(Replace("<home joint=\"j1\" position=\"0.2\"/>", "<home joint=\"j1\" position=\"2.2\"/>"), "<tactex><home");
  ExpectRejected(Replace("<tactex>", "<notactex>").replace(Replace("<tactex>", "<notactex>").find("</tactex>"), 9, "</notactex>"),
                 "<tactex>");
  ExpectRejected(Replace("<sphere radius=\"0.008\"/></geometry></pad>", "<sphere radius=\"-1\"/></geometry></pad>"), "radius");
}

TEST(Urdf, MissingFileIsNamed) {
  try {
    HandDescription::FromUrdfFile("/nonexistent/hand.urdf");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/hand.urdf"), std::string::npos);
  }
}

}  // namespace
}  // namespace tactex::hal
