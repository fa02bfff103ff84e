#include "tactex/exploration/param_overrides.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tactex::exploration {
namespace {

using hal::KindOf;
using hal::ParamKind;
using hal::ParamMeta;

constexpr double kMaxInteger = 1e9;  // |value| of an integer override

// Sets the field called `name` to `value` (bools 0/1, enums by index); throws
// naming the field and what it accepts if the value is not of its kind.
// Ranges are left to Validate().
struct Setter {
  const std::string& name;
  double value;
  bool found = false;

  template <class T>
  void operator()(const std::string& field_name, T& field, const ParamMeta& m) {
    if (found || field_name != name) return;
    found = true;
    constexpr ParamKind kind = KindOf<T>();
    if constexpr (kind == ParamKind::kReal) {
      field = value;
    } else if constexpr (kind == ParamKind::kBool) {
      Require(value == 0.0 || value == 1.0, m, kind);
      field = value != 0.0;
    } else if constexpr (kind == ParamKind::kEnum) {
      Require(value == std::floor(value) && value >= 0.0 && value < m.name_count, m, kind);
      field = static_cast<T>(static_cast<int>(value));
    } else {
      const double lo = std::is_unsigned_v<T> ? 0.0 : -kMaxInteger;
      Require(value == std::floor(value) && value >= lo && value <= kMaxInteger, m, kind);
      field = static_cast<T>(value);
    }
  }

  void Require(bool ok, const ParamMeta& m, ParamKind kind) const {
    if (ok) return;
    std::string what = hal::AllowedText(kind, m);
    if (kind == ParamKind::kInt) what += " (|value| <= 1e9)";
    throw std::invalid_argument("params." + name + " = " + hal::FormatNumber(value) + ": must be " + what);
  }
};

}  // namespace

void ApplyParamOverrides(const std::vector<std::pair<std::string, double>>& overrides, ExplorationParams* params) {
  for (const auto& [name, value] : overrides) {
    if (!std::isfinite(value)) throw std::invalid_argument("params." + name + ": value is not finite");
    Setter set{name, value};
    params->Visit(set);
    if (!set.found) throw std::invalid_argument("params." + name + ": unknown parameter");
  }
}

}  // namespace tactex::exploration
