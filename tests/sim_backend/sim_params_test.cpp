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
  EXPECT_NE(ErrorOf("capsule_mesh_collider: bullet").find("'capsule_mesh_collider' = 'bullet' must be 'tactex' or 'ode'"),
            std::string::npos);
  EXPECT_EQ(SimParams::FromYaml("capsule_mesh_collider: tactex").capsule_mesh_collider, "tactex");
}

}  // namespace
}  // namespace tactex::sim
