// The joint chains stay together under exploration-like loads: every
// fingertip RCP pushed into a sphere by its 10 N linear motor while the TCP
// keeps moving. Measures (a) the largest hinge anchor separation and (b) the
// largest distance between each RCP by forward kinematics from the reported
// joint positions and the RCP on its ODE body.
//   TACTEX_SIM_OPTIONS="<yaml>" runs the direct-solver scenarios with other
//   backend options (diagnostics; their assertions are for the direct solver).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "sim_test_util.hpp"
#include "tactex/hal/kinematics.hpp"

namespace tactex::sim {
namespace {

struct ChainStats {
  double max_separation = 0.0;  ///< hinge anchor1 - anchor2 [m]
  double max_fk_error = 0.0;    ///< |FK(q) RCP - body RCP| [m], fingertips
  double max_tcp_fk_error = 0.0;
  int steps_fk_over_2mm = 0;    ///< periods with a fingertip FK error > 2 mm
  int max_pads_in_contact = 0;
  bool ok = true;
};

std::string Options(const std::string& base) {
  const char* env = std::getenv("TACTEX_SIM_OPTIONS");
  return env ? std::string(env) : base;
}

// the exploration's command pattern: fingertips toward the object's centre
// at v_max_rcp with the fingertip force, the TCP on a slow circle
ChainStats Explore(const std::string& options, int periods, double rcp_force = 10.0) {
  ChainStats st;
  const Eigen::Vector3d centre(0.44, 0.0, 0.36);  // under the fingers of the home pose
  auto b = test::Make(test::Config(test::Sphere(centre, 0.05), options));
  if (!b) return {0, 0, 0, 0, 0, false};
  const auto& hand = *test::Hand();
  const hal::Kinematics kin(test::Hand());
  const int tcp = hand.tcp_rcp();
  for (int k = 0; k < periods; ++k) {
    const double t = 0.04 * k, w = 2 * M_PI / 6.0;
    hal::CartesianCommand c;
    for (int r = 0; r < static_cast<int>(hand.rcps().size()); ++r) {
      if (r == tcp) {
        c.rcps.push_back({r, Eigen::Vector3d(0.03 * std::cos(w * t), 0.03 * std::sin(w * t), -0.01 * std::cos(0.5 * w * t)), 0.0});
        continue;
      }
      const Eigen::Vector3d d = centre - b->world()->RcpPosition(r);
      c.rcps.push_back({r, 0.06 * d.normalized(), rcp_force});
    }
    if (!b->WriteCartesian(c).ok()) return {0, 0, 0, 0, 0, false};
    hal::Status s = b->Advance();
    if (!s.ok()) {
      ADD_FAILURE() << s.ToString();
      st.ok = false;
      return st;
    }
    st.max_separation = std::max(st.max_separation, b->world()->MaxJointSeparation());
    hal::JointState js;
    EXPECT_TRUE(b->ReadJoints(&js).ok());
    const auto ks = kin.Forward(js.position);
    double worst = 0.0;
    for (int r = 0; r < static_cast<int>(hand.rcps().size()); ++r) {
      const double e = (kin.RcpPosition(ks, r) - b->world()->RcpPosition(r)).norm();
      if (r == tcp) st.max_tcp_fk_error = std::max(st.max_tcp_fk_error, e);
      else worst = std::max(worst, e);
    }
    st.max_fk_error = std::max(st.max_fk_error, worst);
    st.steps_fk_over_2mm += worst > 0.002;
    std::vector<hal::PadReading> pads;
    EXPECT_TRUE(b->ReadPads(&pads).ok());
    int n = 0;
    for (const auto& p : pads) n += p.in_contact;
    st.max_pads_in_contact = std::max(st.max_pads_in_contact, n);
  }
  return st;
}

// the opt-in direct solver with the joint projection (not the default: at one
// 40 ms step it faults in full explorations, see sim_backend/README.md)
constexpr const char* kDirect = "{solver: direct, substeps: 1}";

void Print(const char* what, const ChainStats& s) {
  std::printf("%s: max hinge separation %.3f mm, max fingertip FK error %.3f mm (TCP %.3f mm), "
              "periods > 2 mm %d, max pads in contact %d\n",
              what, 1e3 * s.max_separation, 1e3 * s.max_fk_error, 1e3 * s.max_tcp_fk_error,
              s.steps_fk_over_2mm, s.max_pads_in_contact);
}

TEST(JointChains, StayTogetherWhileFingertipsPushIntoASphereAt10N) {
  const ChainStats s = Explore(Options(kDirect), 300);
  ASSERT_TRUE(s.ok);
  Print("10 N", s);
  EXPECT_GE(s.max_pads_in_contact, 3) << "the scenario must press fingertips onto the sphere";
  EXPECT_LT(s.max_separation, 0.002);
  EXPECT_LT(s.max_fk_error, 0.002);
  EXPECT_LT(s.max_tcp_fk_error, 0.002);
}

TEST(JointChains, StayTogetherAtTheActuatorLimitOf50N) {
  const ChainStats s = Explore(Options(kDirect), 150, 50.0);
  ASSERT_TRUE(s.ok);
  Print("50 N", s);
  EXPECT_LT(s.max_separation, 0.005);
  EXPECT_LT(s.max_fk_error, 0.005);
}

}  // namespace
}  // namespace tactex::sim

namespace tactex::sim {
namespace {

// the stiff setting (quickstep 10 x 30, sor 1.6, erp 0.8, 0.1 kg / 1e-4 kg m^2
// floors): geometrically honest chains at ~1.4x the cost; not the default
// because the exploration defaults were tuned on the default (see README)
constexpr const char* kStiff =
    "{solver_iterations: 30, sor: 1.6, erp: 0.8, min_link_mass: 0.1, min_link_inertia: 1.0e-4}";

TEST(JointChains, StiffQuickstepKeepsTheFingertipFkErrorBelow2mmAt10N) {
  // measured 1.2 mm separation, 1.7 mm FK error
  const ChainStats s = Explore(kStiff, 300);
  ASSERT_TRUE(s.ok);
  Print("stiff quickstep 10 x 30, 10 N", s);
  EXPECT_GE(s.max_pads_in_contact, 3) << "the scenario must press fingertips onto the sphere";
  EXPECT_LT(s.max_separation, 0.002);
  EXPECT_LT(s.max_fk_error, 0.002);
  EXPECT_LT(s.max_tcp_fk_error, 0.002);
}

TEST(JointChains, TheDefaultQuickstepKeepsTheChainsWithinTheirMeasuredStretch) {
  // ceilings from what the default 10 x 16, sor 1.3, erp 0.7, 0.01 kg / 1e-5
  // floors reach at 10 N: 4.9 mm fingertip FK error, 2.1 mm hinge separation
  // (a known limit: README; the stretch is not asserted, only bounded)
  const ChainStats s = Explore("", 300);
  ASSERT_TRUE(s.ok);
  Print("default quickstep 10 x 16, 10 N", s);
  EXPECT_LT(s.max_fk_error, 0.0055);
  EXPECT_LT(s.max_separation, 0.0025);
}

TEST(JointChains, StiffQuickstepAtTheActuatorLimitOf50N) {
  // at 50 N even the stiff setting stretches (measured 2.1 / 6.3 mm)
  const ChainStats s = Explore(kStiff, 150, 50.0);
  ASSERT_TRUE(s.ok);
  Print("stiff quickstep 10 x 30, 50 N", s);
  EXPECT_LT(s.max_separation, 0.005);
  EXPECT_LT(s.max_fk_error, 0.010);
}

}  // namespace
}  // namespace tactex::sim
