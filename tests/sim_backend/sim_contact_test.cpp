// A fingertip pushed onto each kind of object: contacts on the true surface,
// a static object, silent pads elsewhere, deterministic results.
#include <gtest/gtest.h>

#include "object_model.hpp"
#include "sim_test_util.hpp"

namespace tactex::sim {
namespace {

using Kind = hal::ObjectSpec::Kind;
using test::At;

constexpr double kGap = 0.006;  // free travel before the pad meets the object [m]

struct Case {
  const char* name;
  hal::ObjectSpec object;
  double top;  // height of the object's top above its centre [m]
};

Eigen::Matrix3d Rot(double angle, const Eigen::Vector3d& axis) { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); }

// an object of the kind with its top kGap below the index pad
Case Place(const char* name, hal::ObjectSpec o, double top, const Eigen::Matrix3d& R) {
  const auto& hand = *test::Hand();
  SimBackend probe;
  EXPECT_TRUE(test::Configure(probe, test::Config(std::nullopt)).ok());
  const int pad = hand.rcps()[hand.FindRcp("index_tip")].pad;
  const Eigen::Vector3d tip = probe.world()->RcpPosition(hand.FindRcp("index_tip"));
  const double r_pad = hand.pads()[pad].shape.radius;
  o.X_WO = At(tip - Eigen::Vector3d(0, 0, r_pad + kGap + top), R);
  return {name, o, top};
}

std::vector<Case> Cases() {
  std::vector<Case> c;
  hal::ObjectSpec s;
  s.kind = Kind::kSphere;
  s.radius = 0.03;
  c.push_back(Place("sphere", s, 0.03, Eigen::Matrix3d::Identity()));
  s.kind = Kind::kCylinder;
  s.length = 0.09;
  c.push_back(Place("cylinder", s, 0.03, Rot(M_PI / 2, Eigen::Vector3d::UnitX())));
  s.kind = Kind::kBox;
  s.size = {0.06, 0.06, 0.04};
  c.push_back(Place("box", s, 0.02, Rot(0.3, Eigen::Vector3d::UnitZ())));
  s.kind = Kind::kCapsule;
  s.radius = 0.02;
  s.length = 0.06;
  c.push_back(Place("capsule", s, 0.02, Rot(M_PI / 2, Eigen::Vector3d::UnitY())));
  s.kind = Kind::kMesh;
  s.mesh_path = test::SourcePath("models/objects/telephone_receiver.obj");
  c.push_back(Place("receiver_mesh", s, 0.025, Rot(M_PI / 2, Eigen::Vector3d::UnitZ())));
  return c;
}

struct Trace {
  std::vector<std::vector<hal::PadReading>> pads;  // per period
  bool ok = true;
};

Trace PushIndex(const hal::ObjectSpec& o, int periods, const std::string& options = "") {
  Trace t;
  auto b = test::Make(test::Config(o, options));
  if (!b) return {{}, false};
  const int rcp = test::Hand()->FindRcp("index_tip");
  EXPECT_TRUE(b->WriteCartesian(test::Push(rcp, {0, 0, -0.02}, 2.0)).ok());
  for (int k = 0; k < periods; ++k) {
    hal::Status s = b->Advance();
    EXPECT_TRUE(s.ok()) << s.ToString();
    if (!s.ok()) return {t.pads, false};
    std::vector<hal::PadReading> r;
    EXPECT_TRUE(b->ReadPads(&r).ok());
    t.pads.push_back(r);
  }
  // a static geom: the object has not moved
  const Eigen::Isometry3d X = b->world()->ObjectPose();
  EXPECT_LT((X.matrix() - o.X_WO.matrix()).norm(), 1e-12);
  return t;
}

class FingertipPush : public ::testing::TestWithParam<int> {};

TEST_P(FingertipPush, ContactsLieOnTheTrueSurfaceAndOtherPadsStaySilent) {
  const Case c = Cases()[GetParam()];
  SCOPED_TRACE(c.name);
  SimBackend gt_backend;
  ASSERT_TRUE(test::Configure(gt_backend, test::Config(c.object)).ok());
  const hal::GroundTruthInterface& gt = *gt_backend.ground_truth();
  const auto& hand = *test::Hand();
  const int index_pad = hand.FindPad("index_pad");
  Trace t = PushIndex(c.object, 40);
  ASSERT_TRUE(t.ok);
  int first = -1, index_contacts = 0;
  double worst = 0.0;
  for (size_t k = 0; k < t.pads.size(); ++k) {
    for (size_t p = 0; p < t.pads[k].size(); ++p) {
      const auto& r = t.pads[k][p];
      if (!r.in_contact) continue;
      worst = std::max(worst, gt.DistanceToSurface(r.p_W));
      EXPECT_FALSE(hand.pads()[p].is_palm) << hand.pads()[p].name;
      EXPECT_NE(hand.pads()[p].name, "thumb_pad");
    }
    if (t.pads[k][index_pad].in_contact) {
      ++index_contacts;
      if (first < 0) first = static_cast<int>(k);
    }
  }
  EXPECT_LT(worst, 1e-3) << "a contact was reported " << worst * 1e3 << " mm from the surface";
  ASSERT_GE(first, 0) << "the index pad never touched the " << c.name;
  EXPECT_GE(first, 3) << "contact before the free travel of " << kGap << " m was covered";
  // keeps touching while it keeps pushing
  EXPECT_GE(index_contacts, static_cast<int>(t.pads.size()) - first - 2);
}

INSTANTIATE_TEST_SUITE_P(Objects, FingertipPush, ::testing::Range(0, 5),
                         [](const ::testing::TestParamInfo<int>& i) { return std::string(Cases()[i.param].name); });

TEST(FingertipPush, SameSceneAndCommandsGiveTheSameContactsTwice) {
  const Case c = Cases()[4];  // the mesh: the most involved collider
  Trace a = PushIndex(c.object, 30), b = PushIndex(c.object, 30);
  ASSERT_EQ(a.pads.size(), b.pads.size());
  int contacts = 0;
  for (size_t k = 0; k < a.pads.size(); ++k)
    for (size_t p = 0; p < a.pads[k].size(); ++p) {
      ASSERT_EQ(a.pads[k][p].in_contact, b.pads[k][p].in_contact);
      ASSERT_EQ(a.pads[k][p].p_W, b.pads[k][p].p_W);  // bitwise
      contacts += a.pads[k][p].in_contact;
    }
  EXPECT_GT(contacts, 10);
}

TEST(FingertipPush, MeshContactsAtTheSameTouchPointBecomeOneJoint) {
  // adjacent triangles of the receiver report the same point; one joint is enough
  const Case c = Cases()[4];
  auto joints = [&](const std::string& options, int* touching) {
    auto b = test::Make(test::Config(c.object, options));
    const int rcp = test::Hand()->FindRcp("index_tip");
    const int pad = test::Hand()->FindPad("index_pad");
    EXPECT_TRUE(b->WriteCartesian(test::Push(rcp, {0, 0, -0.02}, 2.0)).ok());
    int sum = 0;
    *touching = 0;
    for (int k = 0; k < 40; ++k) {
      EXPECT_TRUE(b->Advance().ok());
      sum += b->world()->num_contacts();
      std::vector<hal::PadReading> r;
      EXPECT_TRUE(b->ReadPads(&r).ok());
      *touching += r[pad].in_contact;
    }
    return sum;
  };
  // the merge alone (the collider scanning every triangle on both sides)
  int touching_all = 0, touching_merged = 0, touching_first = 0;
  const int all = joints("{mesh_contact_merge: 0, mesh_first_contacts: false}", &touching_all);
  const int merged = joints("mesh_first_contacts: false", &touching_merged);
  EXPECT_LT(merged, all);
  EXPECT_GT(merged, 0);
  EXPECT_GE(touching_merged, touching_all - 2);  // the pad still senses the object as before
  // the collider's early stop on top (the default)
  const int first = joints("", &touching_first);
  EXPECT_GT(first, 0);
  EXPECT_LE(first, merged);
  EXPECT_GE(touching_first, touching_merged - 2);
}

// one control period of every RCP moving toward the object's origin at 5 cm/s
hal::Status PressStep(SimBackend& b, const hal::ObjectSpec& o) {
  hal::CartesianCommand c;
  for (int i = 0; i < static_cast<int>(test::Hand()->rcps().size()); ++i) {
    const Eigen::Vector3d d = o.X_WO.translation() - b.world()->RcpPosition(i);
    c.rcps.push_back({i, 0.05 * d.normalized(), 0.0});
  }
  const hal::Status s = b.WriteCartesian(c);
  return s.ok() ? b.Advance() : s;
}

// The whole hand pressed onto the receiver mesh (the palm's boxes and the
// finger capsules on it, as in the receiver benchmark): the collider's early
// stop at the first contacts (mesh_first_contacts, the default) makes fewer
// contact joints than scanning every touched triangle, and the pads feel the
// object either way. (How much they feel depends on where the press takes the
// hand, which the two settings send elsewhere; the receiver's coverage floor
// in tests/exploration is the end-to-end check.)
TEST(HandPress, MeshFirstContactsMakeFewerJointsAndThePadsStillFeelTheObject) {
  hal::ObjectSpec o;
  o.kind = Kind::kMesh;
  o.mesh_path = test::SourcePath("models/objects/telephone_receiver.obj");
  o.X_WO = At(Eigen::Vector3d(0.38, 0.0, 0.27), Rot(M_PI / 2, Eigen::Vector3d::UnitZ()));
  auto press = [&](const std::string& options, int* joints, int* pads) {
    auto b = test::Make(test::Config(o, options));
    *joints = *pads = 0;
    for (int k = 0; k < 200; ++k) {
      EXPECT_TRUE(PressStep(*b, o).ok());
      if (k < 150) continue;  // closing onto it
      *joints += b->world()->num_contacts();
      std::vector<hal::PadReading> r;
      EXPECT_TRUE(b->ReadPads(&r).ok());
      for (const auto& p : r) *pads += p.in_contact;
    }
  };
  int joints_first = 0, pads_first = 0, joints_scan = 0, pads_scan = 0;
  press("", &joints_first, &pads_first);
  press("mesh_first_contacts: false", &joints_scan, &pads_scan);
  EXPECT_LT(joints_first, joints_scan);
  EXPECT_GT(pads_first, 0);
  EXPECT_GT(pads_scan, 0);
}

// The same press with the finger links' capsules collided by tactex's own
// CapsuleMeshCollider (capsule_mesh_collider: tactex): the press runs, the
// pads feel the object, and the readings lie closer to the mesh, since that
// collider's contacts lie on it. Measured: at most 1.23 mm off (the rest
// comes from ODE's sphere and box contacts, inside their geoms); ODE's
// capsule contacts (the default) 2.35 mm in this press, 5.7 mm in a whole
// receiver episode.
TEST(HandPress, OwnCapsuleColliderRunsAndKeepsPadReadingsOnTheMesh) {
  hal::ObjectSpec o;
  o.kind = Kind::kMesh;
  o.mesh_path = test::SourcePath("models/objects/telephone_receiver.obj");
  o.X_WO = At(Eigen::Vector3d(0.38, 0.0, 0.27), Rot(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const ObjectModel truth(o);
  auto b = test::Make(test::Config(o, "capsule_mesh_collider: tactex"));
  int pads = 0, joints = 0;
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    ASSERT_TRUE(PressStep(*b, o).ok());
    joints += b->world()->num_contacts();
    std::vector<hal::PadReading> r;
    ASSERT_TRUE(b->ReadPads(&r).ok());
    for (const auto& p : r) {
      if (!p.in_contact) continue;
      ++pads;
      worst = std::max(worst, truth.DistanceToSurface(p.p_W));
    }
  }
  EXPECT_GT(joints, 0);
  EXPECT_GT(pads, 50);
  EXPECT_LT(worst, 1.5e-3) << worst;
}

TEST(FingertipPush, SensorModelQuantisesAndDropsAsConfigured) {
  const Case c = Cases()[0];
  const int index_pad = test::Hand()->FindPad("index_pad");
  Trace q = PushIndex(c.object, 30, "pads: {resolution: 0.004}");
  int seen = 0;
  for (const auto& r : q.pads) {
    if (!r[index_pad].in_contact) continue;
    ++seen;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::remainder(r[index_pad].p_S[k], 0.004), 0.0, 1e-12);
  }
  EXPECT_GT(seen, 5);
  Trace d = PushIndex(c.object, 30, "pads: {overrides: {index_pad: {dropout: 1.0}}}");
  for (const auto& r : d.pads) EXPECT_FALSE(r[index_pad].in_contact);
  Trace n1 = PushIndex(c.object, 30, "pads: {noise_std: 0.002}\nseed: 3");
  Trace n2 = PushIndex(c.object, 30, "pads: {noise_std: 0.002}\nseed: 3");
  Trace clean = PushIndex(c.object, 30);
  EXPECT_EQ(n1.pads.back()[index_pad].p_W, n2.pads.back()[index_pad].p_W);  // seeded
  EXPECT_GT((n1.pads.back()[index_pad].p_W - clean.pads.back()[index_pad].p_W).norm(), 1e-5);
}

TEST(FingertipPush, TheGroundIsNotSensed) {
  // lower the whole hand onto the floor: fingers touch it, no pad reports
  auto b = test::Make(test::Config(std::nullopt));
  ASSERT_TRUE(b);
  const auto& hand = *test::Hand();
  ASSERT_TRUE(b->WriteCartesian(test::Push(hand.tcp_rcp(), {0, 0, -0.15})).ok());
  double lowest = 1.0;
  for (int k = 0; k < 120; ++k) {
    ASSERT_TRUE(b->Advance().ok());
    std::vector<hal::PadReading> r;
    b->ReadPads(&r);
    for (const auto& p : r) EXPECT_FALSE(p.in_contact);
    for (size_t i = 0; i < hand.rcps().size(); ++i)
      if (hand.rcps()[i].pad >= 0) lowest = std::min(lowest, b->world()->RcpPosition(i).z() - hand.pads()[hand.rcps()[i].pad].shape.radius);
  }
  EXPECT_LT(lowest, 0.002) << "no fingertip reached the ground";
}

}  // namespace
}  // namespace tactex::sim
