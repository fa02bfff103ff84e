// `tactex params`: every parameter with its default, unit, range and meaning,
// and the parameters of a run in report.json, from the structs' Visit lists.
#include <algorithm>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "tactex/exploration/param_overrides.hpp"
#include "tactex/exploration/params.hpp"
#include "tactex/hal/resources.hpp"
#include "tactex_cli.hpp"
#ifdef TACTEX_HAVE_SIM_PARAMS
#include "sim_params.hpp"
#endif

namespace tactex::cli {
namespace {

nlohmann::json Value(const hal::ParamInfo& r) {
  switch (r.kind) {
    case hal::ParamKind::kBool: return r.value != 0.0;
    case hal::ParamKind::kEnum: return r.value_text;
    case hal::ParamKind::kInt: return static_cast<long long>(r.value);
    case hal::ParamKind::kReal: break;
  }
  return r.value;
}

std::vector<hal::ParamInfo> Rows(const std::string& backend, const std::string& preset) {
  if (!preset.empty() && !backend.empty()) throw std::invalid_argument("--preset lists exploration parameters only");
  if (backend.empty()) {
    exploration::ExplorationParams p;
    if (!preset.empty()) exploration::ApplyParamOverrides(ReadParamsFile(PresetFile(preset)), &p);
    return hal::ListParams(p);
  }
#ifdef TACTEX_HAVE_SIM_PARAMS
  if (backend == "sim") return hal::ListParams(sim::SimParams{});
#endif
  throw std::invalid_argument("--backend-params: no parameter list for backend '" + backend + "'");
}

// the scalars of a YAML tree by dotted name: maps nest ("field: {d_min: 0.01}"),
// sequences are arrays ("coupling: {k: [0.3, 0.4, 0.4, 1, 1]}")
void Flatten(const YAML::Node& n, const std::string& name, std::vector<std::pair<std::string, std::string>>* out) {
  if (n.IsMap()) {
    for (const auto& kv : n) Flatten(kv.second, (name.empty() ? "" : name + ".") + kv.first.as<std::string>(), out);
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) Flatten(n[i], name + "[" + std::to_string(i) + "]", out);
  } else if (n.IsScalar()) {
    out->emplace_back(name, n.Scalar());
  } else if (!n.IsNull()) {
    throw std::invalid_argument("params file: '" + name + "' has no value");
  }
}

// the override value of the parameter called name written as text: a number,
// a bool as true / false, an enum by name
struct TextValue {
  const std::string& name;
  const std::string& text;
  bool found = false;
  std::optional<double> value;
  std::string allowed;

  template <class T>
  void operator()(const std::string& field_name, T&, const hal::ParamMeta& m) {
    if (field_name != name) return;
    found = true;
    constexpr hal::ParamKind kind = hal::KindOf<T>();
    allowed = hal::AllowedText(kind, m);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() && *end == '\0') value = v;
    else if (kind == hal::ParamKind::kBool && (text == "true" || text == "false")) value = text == "true";
    else if (kind == hal::ParamKind::kEnum && hal::EnumIndex(m, text) >= 0) value = hal::EnumIndex(m, text);
  }
};

}  // namespace

std::vector<std::pair<std::string, double>> ReadParamsFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("params file '" + path + "': " + e.what());
  }
  std::vector<std::pair<std::string, std::string>> scalars;
  Flatten(root, "", &scalars);
  exploration::ExplorationParams defaults;
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [name, text] : scalars) {
    TextValue t{name, text, false, std::nullopt, ""};
    defaults.Visit(t);
    if (!t.found) throw std::invalid_argument("params file '" + path + "': unknown parameter " + name);
    if (!t.value)
      throw std::invalid_argument("params file '" + path + "': " + name + " = '" + text + "' must be " + t.allowed);
    out.emplace_back(name, *t.value);
  }
  return out;
}

std::pair<std::string, double> ParseParamArg(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--param wants NAME=VALUE, got '" + arg + "'");
  const std::string name = arg.substr(0, eq), text = arg.substr(eq + 1);
  exploration::ExplorationParams defaults;
  TextValue t{name, text, false, std::nullopt, ""};
  defaults.Visit(t);
  if (!t.found) throw std::invalid_argument("--param: unknown parameter " + name + " (`tactex params` lists them)");
  if (!t.value) throw std::invalid_argument("--param " + name + " = '" + text + "' must be " + t.allowed);
  return {name, *t.value};
}

nlohmann::json ParamsJson(const exploration::ExplorationParams& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const hal::ParamInfo& r : hal::ListParams(p)) j[r.name] = Value(r);
  return j;
}

std::string PresetFile(const std::string& name) {
  const bool word = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  if (!word) throw std::invalid_argument("--preset '" + name + "' is not a preset name (paper, tactex)");
  return hal::FindResource(hal::ResourceKind::kConfig, "presets/" + name + ".yaml");
}

std::string ParamsListing(bool json, const std::string& backend, const std::string& preset) {
  const std::vector<hal::ParamInfo> rows = Rows(backend, preset);
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    for (const hal::ParamInfo& r : rows)
      list.push_back({{"name", r.name}, {"kind", hal::ParamKindName(r.kind)}, {"default", Value(r)},
                      {"unit", r.unit}, {"range", r.allowed}, {"meaning", r.meaning}});
    return list.dump(2) + "\n";
  }
  // one line a parameter, in aligned columns
  const std::vector<std::string> head = {"NAME", "DEFAULT", "UNIT", "RANGE"};
  std::vector<std::vector<std::string>> cells = {head};
  for (const hal::ParamInfo& r : rows) cells.push_back({r.name, r.value_text, r.unit, r.allowed});
  std::vector<std::size_t> width(head.size(), 0);
  for (const auto& c : cells)
    for (std::size_t i = 0; i < c.size(); ++i) width[i] = std::max(width[i], c[i].size());
  std::ostringstream out;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    for (std::size_t i = 0; i < head.size(); ++i) out << cells[k][i] << std::string(width[i] - cells[k][i].size() + 2, ' ');
    out << (k == 0 ? "MEANING" : rows[k - 1].meaning) << "\n";
  }
  return out.str();
}

}  // namespace tactex::cli
