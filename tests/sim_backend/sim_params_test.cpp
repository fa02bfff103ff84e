#include <gtest/gtest.h>

#include "sim_params.hpp"

namespace tactex::sim {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    SimParams::FromYaml(yaml);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SimParams, DefaultsAreValidAndSensorEffectsOff) {
  SimParams p = SimParams::FromYaml("");
  EXPECT_NO_THROW(p.Validate());
  EXPECT_EQ(p.pads.resolution_m, 0.0);
  EXPECT_EQ(p.pads.noise_std_m, 0.0);
  EXPECT_EQ(p.pads.dropout, 0.0);
  EXPECT_GT(p.contact_max_correcting_vel, 0.0);
  EXPECT_LT(p.contact_max_correcting_vel, 1.0);  // never ODE's infinite default
}

TEST(SimParams, ParsesFieldsAndPadOverrides) {
  SimParams p = SimParams::FromYaml(
      "substeps: 10\nerp: 0.5\nself_collision: false\n"
      "pads: {resolution: 0.001, overrides: {thumb_pad: {dropout: 0.5}}}\n");
  EXPECT_EQ(p.substeps, 10);
  EXPECT_DOUBLE_EQ(p.erp, 0.5);
  EXPECT_FALSE(p.self_collision);
  EXPECT_DOUBLE_EQ(p.pads.resolution_m, 0.001);
  ASSERT_EQ(p.pad_overrides.count("thumb_pad"), 1u);
  EXPECT_DOUBLE_EQ(p.pad_overrides["thumb_pad"].dropout, 0.5);
  EXPECT_DOUBLE_EQ(p.pad_overrides["thumb_pad"].resolution_m, 0.001);  // inherits the default
}

TEST(SimParams, ErrorsNameTheFieldAndRange) {
  EXPECT_NE(ErrorOf("substeps: 0").find("substeps"), std::string::npos);
  EXPECT_NE(ErrorOf("substeps: 0").find("[1, 10000]"), std::string::npos);
  EXPECT_NE(ErrorOf("erp: 1.5").find("erp"), std::string::npos);
  EXPECT_NE(ErrorOf("max_linear_speed: .nan").find("max_linear_speed"), std::string::npos);
  EXPECT_NE(ErrorOf("pads: {dropout: 2}").find("pads.dropout"), std::string::npos);
  EXPECT_NE(ErrorOf("pads: {overrides: {index_pad: {noise_std: -1}}}").find("pads.overrides.index_pad.noise_std"),
            std::string::npos);
  EXPECT_NE(ErrorOf("substep: 3").find("unknown sim backend option 'substep'"), std::string::npos);
  EXPECT_NE(ErrorOf("pads: {resolutio: 3}").find("pads.resolutio"), std::string::npos);
  EXPECT_NE(ErrorOf("substeps: many").find("substeps"), std::string::npos);
  EXPECT_NE(ErrorOf("[1, 2").find("YAML"), std::string::npos);
  EXPECT_NE(ErrorOf("capsule_mesh_collider: bullet").find("'capsule_mesh_collider' = 'bullet' must be 'ode' or 'tactex'"),
            std::string::npos);
  EXPECT_EQ(SimParams::FromYaml("capsule_mesh_collider: tactex").capsule_mesh_collider, CapsuleCollider::kTactex);
}

TEST(SimParams, EnumsTakeTheirNamesAndRefuseOthersListingTheAllowed) {
  EXPECT_EQ(SimParams{}.solver, Solver::kQuickstep);
  EXPECT_EQ(SimParams::FromYaml("solver: direct").solver, Solver::kDirect);
  EXPECT_EQ(SimParams::FromYaml("solver: quickstep").solver, Solver::kQuickstep);
  EXPECT_EQ(ErrorOf("solver: pgs"), "sim backend option 'solver' = 'pgs' must be 'direct' or 'quickstep'");
  EXPECT_NE(ErrorOf("solver: [direct]").find("'solver' has the wrong type"), std::string::npos);
}

TEST(SimParams, RangeErrorsNameTheOptionTheRangeAndTheUnit) {
  EXPECT_EQ(ErrorOf("substeps: 0"), "sim backend option substeps = 0 must be in [1, 10000]");
  EXPECT_EQ(ErrorOf("contact_surface_layer: 0.1"),
            "sim backend option contact_surface_layer = 0.1 must be in [0, 0.01] m");
  EXPECT_EQ(ErrorOf("sor: 0"), "sim backend option sor = 0 must be in (0, 2]");
  EXPECT_NE(ErrorOf("pads: 3").find("'pads' must be a map"), std::string::npos);
  EXPECT_NE(ErrorOf("pads: {overrides: [1]}").find("'pads.overrides' must be a map"), std::string::npos);
}

// every described option reads back from YAML under its listed name
TEST(SimParams, EveryDescribedOptionRoundTripsThroughYaml) {
  const std::vector<hal::ParamInfo> defaults = hal::ListParams(SimParams{});
  ASSERT_GT(defaults.size(), 30u);
  for (const hal::ParamInfo& r : defaults) {
    std::string other;
    switch (r.kind) {
      case hal::ParamKind::kReal: other = hal::FormatNumber(r.value == 0.0 ? 0.001 : r.value * 0.5); break;
      case hal::ParamKind::kInt: other = std::to_string(static_cast<int>(r.value) + 1); break;
      case hal::ParamKind::kBool: other = r.value != 0.0 ? "false" : "true"; break;
      case hal::ParamKind::kEnum: other = r.value == 0.0 ? kSolverNames[1] : kSolverNames[0]; break;
    }
    if (r.name == "capsule_mesh_collider") other = "tactex";
    const std::size_t dot = r.name.find('.');
    const std::string yaml = dot == std::string::npos
                                 ? r.name + ": " + other
                                 : r.name.substr(0, dot) + ": {" + r.name.substr(dot + 1) + ": " + other + "}";
    SimParams p;
    ASSERT_NO_THROW(p = SimParams::FromYaml(yaml)) << yaml;
    for (const hal::ParamInfo& a : hal::ListParams(p)) {
      if (a.name == r.name) {
        EXPECT_NE(a.value, r.value) << yaml;
      }
    }
  }
}

}  // namespace
}  // namespace tactex::sim
