#pragma once
// Parameter structs describe each field once, in a member template
//
//   template <class V> void Visit(V& v) {
//     v("d_min", d_min, {"m", Above(0), "a source is deleted when a fingertip comes this close"});
//   }
//
// and every reader, writer, checker and listing is a visitor over that list:
// v(name, field, meta) with field a double, int, unsigned, bool or an enum
// whose values are 0 .. n-1 (meta.names). Nested structs are visited through
// VisitGroup ("field.d_min"), fixed arrays through VisitArray ("k[0]" .. "k[4]").
// A visitor given a const struct's fields (ParamsOf) must not write them.
#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace tactex::hal {

/// Allowed values of a numeric parameter: an interval whose ends are closed or
/// open (an infinite end is unbounded), for integers optionally odd only.
/// Every numeric parameter must also be finite. Bools and enums ignore it.
struct ParamRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = true, hi_open = true;
  bool odd = false;
  bool Contains(double v) const;  ///< finite, inside, odd if asked
  std::string Text() const;       ///< the interval: "[0.005, 0.5]", "(0, inf)"
};
inline ParamRange Closed(double lo, double hi) { return {lo, hi, false, false}; }      ///< [lo, hi]
inline ParamRange Open(double lo, double hi) { return {lo, hi, true, true}; }          ///< (lo, hi)
inline ParamRange OpenClosed(double lo, double hi) { return {lo, hi, true, false}; }   ///< (lo, hi]
inline ParamRange ClosedOpen(double lo, double hi) { return {lo, hi, false, true}; }   ///< [lo, hi)
inline ParamRange AtLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, true}; }
inline ParamRange Above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, true}; }
inline ParamRange AtMost(double hi) { return {-std::numeric_limits<double>::infinity(), hi, true, false}; }
inline ParamRange AnyFinite() { return {}; }
inline ParamRange Odd(ParamRange r) { r.odd = true; return r; }

/// One parameter's description.
struct ParamMeta {
  const char* unit = "";       ///< SI unit, "" for none
  ParamRange range;            ///< numeric parameters
  const char* meaning = "";    ///< one line
  const char* const* names = nullptr;  ///< enum parameters: names[value]
  int name_count = 0;
};
/// A bool parameter's description.
inline ParamMeta Flag(const char* meaning) { return {"", {}, meaning}; }
/// An enum parameter's description: names[i] names the value i.
template <std::size_t N>
ParamMeta Choice(const char* const (&names)[N], const char* meaning) {
  return {"", {}, meaning, names, static_cast<int>(N)};
}

enum class ParamKind { kReal, kInt, kBool, kEnum };
const char* ParamKindName(ParamKind k);  ///< "real", "int", "bool", "enum"
template <class T>
constexpr ParamKind KindOf() {
  if constexpr (std::is_same_v<T, bool>) return ParamKind::kBool;
  else if constexpr (std::is_enum_v<T>) return ParamKind::kEnum;
  else if constexpr (std::is_integral_v<T>) return ParamKind::kInt;
  else return ParamKind::kReal;
}

/// What a parameter accepts, in words (without the unit): "[0.005, 0.5]", "integer in [1, 100]",
/// "false (0) or true (1)", "field (0), naive (1)".
std::string AllowedText(ParamKind kind, const ParamMeta& m);
/// "name" of an enum, or "" if out of the table.
std::string EnumText(const ParamMeta& m, int value);
/// Index of name in m.names, -1 if none.
int EnumIndex(const ParamMeta& m, const std::string& name);
/// "a, b or c": the enum's names (quoted with ' if asked).
std::string EnumNamesText(const ParamMeta& m, bool quoted);
/// Shortest text that reads back as the same double ("0.02", "1e-07", "inf").
std::string FormatNumber(double v);

/// The one range check: throws std::invalid_argument
/// "<name> = <value> must be in <range> <unit>" unless value is finite and in range.
void CheckParam(const std::string& name, double value, const ParamMeta& m);

/// Prefixes every name ("field." + "d_min") before passing it on.
template <class V>
struct ParamPrefix {
  V& inner;
  std::string prefix;
  template <class T>
  void operator()(const std::string& name, T& field, const ParamMeta& m) {
    inner(prefix + name, field, m);
  }
};
/// Visits a nested struct's fields as "group.name".
template <class V, class S>
void VisitGroup(V& v, const std::string& group, S& s) {
  ParamPrefix<V> p{v, group + "."};
  s.Visit(p);
}
/// Visits a fixed array's elements as "name[0]" .. "name[N-1]", all with m.
template <class V, class T, std::size_t N>
void VisitArray(V& v, const std::string& name, std::array<T, N>& a, const ParamMeta& m) {
  for (std::size_t i = 0; i < N; ++i) v(name + "[" + std::to_string(i) + "]", a[i], m);
}
/// The fields of a const struct, for visitors that only read.
template <class P>
P& ParamsOf(const P& p) {
  return const_cast<P&>(p);
}

/// Checks every numeric field with CheckParam and every enum against its names.
struct ParamChecker {
  template <class T>
  void operator()(const std::string& name, T& field, const ParamMeta& m) {
    if constexpr (KindOf<T>() == ParamKind::kEnum) {
      CheckEnum(name, static_cast<int>(field), m);
    } else if constexpr (KindOf<T>() != ParamKind::kBool) {
      CheckParam(name, static_cast<double>(field), m);
    }
  }
  static void CheckEnum(const std::string& name, int value, const ParamMeta& m);
};
/// Range-checks every field of s, the names prefixed by prefix ("field." or "").
template <class S>
void CheckParams(const S& s, const std::string& prefix) {
  ParamChecker c;
  ParamPrefix<ParamChecker> p{c, prefix};
  ParamsOf(s).Visit(p);
}

/// One parameter as listed: name, kind, value, unit, range and meaning.
struct ParamInfo {
  std::string name;
  ParamKind kind = ParamKind::kReal;
  double value = 0.0;      ///< numeric value; bool 0/1; enum index
  std::string value_text;  ///< "0.02", "true", "quickstep"
  std::string unit, allowed, meaning;
};
/// Collects ParamInfo rows in visiting order.
struct ParamLister {
  std::vector<ParamInfo> rows;
  template <class T>
  void operator()(const std::string& name, T& field, const ParamMeta& m) {
    constexpr ParamKind kind = KindOf<T>();
    double value;
    if constexpr (kind == ParamKind::kEnum) value = static_cast<int>(field);
    else value = static_cast<double>(field);
    ParamInfo r{name, kind, value, "", m.unit, AllowedText(kind, m), m.meaning};
    if constexpr (kind == ParamKind::kBool) r.value_text = field ? "true" : "false";
    else if constexpr (kind == ParamKind::kEnum) r.value_text = EnumText(m, static_cast<int>(field));
    else r.value_text = FormatNumber(r.value);
    rows.push_back(std::move(r));
  }
};
/// Every field of s with its value, in visiting order.
template <class S>
std::vector<ParamInfo> ListParams(const S& s) {
  ParamLister l;
  ParamsOf(s).Visit(l);
  return l.rows;
}

}  // namespace tactex::hal
