// `tactex params`: every parameter with its default, unit, range and meaning,
// and the parameters of a run in report.json, from the structs' Visit lists.
#include <algorithm>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "tactex/exploration/params.hpp"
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

std::vector<hal::ParamInfo> Rows(const std::string& backend) {
  if (backend.empty()) return hal::ListParams(exploration::ExplorationParams{});
#ifdef TACTEX_HAVE_SIM_PARAMS
  if (backend == "sim") return hal::ListParams(sim::SimParams{});
#endif
  throw std::invalid_argument("--backend-params: no parameter list for backend '" + backend + "'");
}

}  // namespace

nlohmann::json ParamsJson(const exploration::ExplorationParams& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const hal::ParamInfo& r : hal::ListParams(p)) j[r.name] = Value(r);
  return j;
}

std::string ParamsListing(bool json, const std::string& backend) {
  const std::vector<hal::ParamInfo> rows = Rows(backend);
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
