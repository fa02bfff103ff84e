// The parameter descriptions (ExplorationParams::Visit): overrides, validation
// and listing all follow the one list.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "tactex/exploration/param_overrides.hpp"
#include "tactex/exploration/params.hpp"

namespace tactex::exploration {
namespace {

using hal::ParamInfo;
using hal::ParamKind;

std::string ErrorOf(const ExplorationParams& p) {
  try {
    p.Validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string OverrideErrorOf(const std::string& name, double value) {
  ExplorationParams p;
  try {
    ApplyParamOverrides({{name, value}}, &p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// a value of the row's kind other than its default
double OtherValue(const ParamInfo& r) {
  switch (r.kind) {
    case ParamKind::kReal: return r.value + 0.125;
    case ParamKind::kInt: return r.value + 1;
    case ParamKind::kBool: return 1.0 - r.value;
    case ParamKind::kEnum: return r.value == 0.0 ? 1.0 : 0.0;
  }
  return 0.0;
}

TEST(ParamDescriptions, EveryFieldRoundTripsThroughItsOverride) {
  const std::vector<ParamInfo> defaults = hal::ListParams(ExplorationParams{});
  ASSERT_GT(defaults.size(), 70u);
  for (const ParamInfo& r : defaults) {
    ExplorationParams p;
    const double v = OtherValue(r);
    ASSERT_NO_THROW(ApplyParamOverrides({{r.name, v}}, &p)) << r.name;
    const std::vector<ParamInfo> after = hal::ListParams(p);
    ASSERT_EQ(after.size(), defaults.size());
    for (std::size_t i = 0; i < after.size(); ++i) {
      if (after[i].name == r.name) EXPECT_EQ(after[i].value, v) << r.name;
      else EXPECT_EQ(after[i].value, defaults[i].value) << r.name << " changed " << after[i].name;
    }
  }
}

TEST(ParamDescriptions, NamesAreUniqueAndEveryFieldIsDescribed) {
  std::set<std::string> names;
  for (const ParamInfo& r : hal::ListParams(ExplorationParams{})) {
    EXPECT_TRUE(names.insert(r.name).second) << r.name << " listed twice";
    EXPECT_FALSE(r.meaning.empty()) << r.name;
    EXPECT_FALSE(r.allowed.empty()) << r.name;
    EXPECT_FALSE(r.value_text.empty()) << r.name;
  }
  for (const char* n : {"control_period", "strategy", "naive.seed", "field.refine_cell_subdivision",
                        "velocity.finger_weights[4]", "coupling.k[0]", "termination.stop_when_exhausted"})
    EXPECT_EQ(names.count(n), 1u) << n;
}

TEST(ParamDescriptions, RangeErrorsNameTheFieldTheRangeAndTheUnit) {
  ExplorationParams p;
  p.field.grid_spacing = 1.0;
  EXPECT_EQ(ErrorOf(p), "field.grid_spacing = 1 must be in [0.005, 0.5] m");
  p = ExplorationParams{};
  p.velocity.window_n = 4;
  EXPECT_EQ(ErrorOf(p), "velocity.window_n = 4 must be odd and in [3, 15]");
  p = ExplorationParams{};
  p.coupling.k[2] = -0.5;
  EXPECT_EQ(ErrorOf(p), "coupling.k[2] = -0.5 must be in [0, 1]");
  FieldParams f;
  f.k_P = 1.0;
  try {
    f.Validate();
    FAIL() << "k_P = 1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "field.k_P = 1 must be in (0, 1)");
  }
}

TEST(ParamDescriptions, RelationsBetweenFieldsAreChecked) {
  ExplorationParams p;
  p.field.refine_near_min = p.field.refine_near_max;
  EXPECT_NE(ErrorOf(p).find("field.refine_near_min"), std::string::npos);
  p = ExplorationParams{};
  p.deadlock.nu_tcp_max = p.deadlock.nu_tcp_min;
  EXPECT_NE(ErrorOf(p).find("deadlock.nu_tcp_max"), std::string::npos);
  p = ExplorationParams{};
  p.deadlock.min_small_steps = p.deadlock.max_small_steps + 1;
  EXPECT_NE(ErrorOf(p).find("deadlock.min_small_steps"), std::string::npos);
  p = ExplorationParams{};
  p.velocity.finger_weights.fill(0.0);
  EXPECT_NE(ErrorOf(p).find("velocity.finger_weights"), std::string::npos);
  p = ExplorationParams{};
  p.strategy = static_cast<Strategy>(2);
  EXPECT_EQ(ErrorOf(p), "strategy = 2 must be field or naive");
  // the ends of the ranges: closed ends accepted, open ones refused
  p = ExplorationParams{};
  p.field.grid_spacing = 0.005;
  p.control_period = 1.0;
  p.field.refine_d_min = -1.0;
  p.velocity.rcp_max_force = -5.0;
  EXPECT_EQ(ErrorOf(p), "");
  p.control_period = 0.0;
  EXPECT_EQ(ErrorOf(p), "control_period = 0 must be in (0, 1] s");
}

TEST(ParamDescriptions, OverrideErrorsNameTheFieldAndWhatItTakes) {
  EXPECT_EQ(OverrideErrorOf("velocity.window_n", 2.5),
            "params.velocity.window_n = 2.5: must be odd integer in [3, 15] (|value| <= 1e9)");
  EXPECT_EQ(OverrideErrorOf("palm.enabled", 2), "params.palm.enabled = 2: must be false (0) or true (1)");
  EXPECT_EQ(OverrideErrorOf("strategy", 3), "params.strategy = 3: must be 0 (field), 1 (naive)");
  EXPECT_EQ(OverrideErrorOf("field.warp", 1), "params.field.warp: unknown parameter");
  EXPECT_EQ(OverrideErrorOf("field.d_min", std::nan("")), "params.field.d_min: value is not finite");
  EXPECT_NE(OverrideErrorOf("naive.seed", -1).find("params.naive.seed"), std::string::npos);
  // ranges are Validate's: an override may leave a value out of range
  EXPECT_EQ(OverrideErrorOf("termination.max_steps", 0), "");
  ExplorationParams p;
  ApplyParamOverrides({{"strategy", 1}}, &p);
  EXPECT_EQ(p.strategy, Strategy::kNaive);
}

}  // namespace
}  // namespace tactex::exploration
