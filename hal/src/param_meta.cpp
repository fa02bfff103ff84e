#include "tactex/hal/param_meta.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace tactex::hal {

bool ParamRange::Contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return !odd || (v == std::floor(v) && std::fmod(std::fabs(v), 2.0) == 1.0);
}

std::string ParamRange::Text() const {
  return (lo_open ? "(" : "[") + FormatNumber(lo) + ", " + FormatNumber(hi) + (hi_open ? ")" : "]");
}

const char* ParamKindName(ParamKind k) {
  switch (k) {
    case ParamKind::kReal: return "real";
    case ParamKind::kInt: return "int";
    case ParamKind::kBool: return "bool";
    case ParamKind::kEnum: return "enum";
  }
  return "unknown";
}

std::string FormatNumber(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string EnumText(const ParamMeta& m, int value) {
  return value >= 0 && value < m.name_count ? m.names[value] : "";
}

int EnumIndex(const ParamMeta& m, const std::string& name) {
  for (int i = 0; i < m.name_count; ++i)
    if (name == m.names[i]) return i;
  return -1;
}

std::string EnumNamesText(const ParamMeta& m, bool quoted) {
  const std::string q = quoted ? "'" : "";
  std::string t;
  for (int i = 0; i < m.name_count; ++i) {
    if (i > 0) t += i + 1 == m.name_count ? " or " : ", ";
    t += q + m.names[i] + q;
  }
  return t;
}

std::string AllowedText(ParamKind kind, const ParamMeta& m) {
  switch (kind) {
    case ParamKind::kReal: return m.range.Text();
    case ParamKind::kInt: return (m.range.odd ? "odd integer in " : "integer in ") + m.range.Text();
    case ParamKind::kBool: return "false (0) or true (1)";
    case ParamKind::kEnum: {
      std::string t;
      for (int i = 0; i < m.name_count; ++i)
        t += (i > 0 ? ", " : "") + std::to_string(i) + " (" + m.names[i] + ")";
      return t;
    }
  }
  return "";
}

void CheckParam(const std::string& name, double value, const ParamMeta& m) {
  if (m.range.Contains(value)) return;
  std::string msg =
      name + " = " + FormatNumber(value) + " must be " + (m.range.odd ? "odd and " : "") + "in " + m.range.Text();
  if (*m.unit) msg += std::string(" ") + m.unit;
  throw std::invalid_argument(msg);
}

void ParamChecker::CheckEnum(const std::string& name, int value, const ParamMeta& m) {
  if (value >= 0 && value < m.name_count) return;
  throw std::invalid_argument(name + " = " + std::to_string(value) + " must be " + EnumNamesText(m, false));
}

}  // namespace tactex::hal
