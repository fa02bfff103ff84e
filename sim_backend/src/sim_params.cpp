#include "sim_params.hpp"

#include <optional>
#include <set>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace tactex::sim {
namespace {

std::string Option(const std::string& name) { return "sim backend option '" + name + "'"; }

// Range errors (hal::CheckParam's "<name> = <value> must be in <range>") as the backend's.
template <class F>
void AsOptionError(F check) {
  try {
    check();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("sim backend option ") + e.what());
  }
}

// Reads every visited field from a YAML map, at its dotted name ("pads.dropout":
// pads: {dropout: ...}); enums by name. Keys that no visited name uses are refused.
class YamlReader {
 public:
  // prefix: where root lies in the options, for messages ("pads.overrides.thumb_pad.")
  YamlReader(const YAML::Node& root, std::string prefix) : root_(root), prefix_(std::move(prefix)) {
    if (!root_.IsNull() && !root_.IsMap())
      throw std::invalid_argument(prefix_.empty() ? "sim backend options must be a YAML map"
                                                  : Option(prefix_.substr(0, prefix_.size() - 1)) + " must be a map");
  }

  template <class T>
  void operator()(const std::string& name, T& field, const hal::ParamMeta& m) {
    names_.insert(name);
    const std::optional<YAML::Node> n = Find(root_, name, "");
    if (!n) return;
    try {
      if constexpr (hal::KindOf<T>() == hal::ParamKind::kEnum) {
        const std::string s = n->as<std::string>();
        const int i = hal::EnumIndex(m, s);
        if (i < 0)
          throw std::invalid_argument(Option(prefix_ + name) + " = '" + s + "' must be " + hal::EnumNamesText(m, true));
        field = static_cast<T>(i);
      } else {
        field = n->as<T>();
      }
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument(Option(prefix_ + name) + " has the wrong type: " + e.what());
    }
  }

  /// Throws for a key of the map that no visited name (nor `handled`) uses.
  void RefuseUnknown(const std::set<std::string>& handled = {}) const { Refuse(root_, "", handled); }

 private:
  // the node at dotted path below n (path so far: at), none if absent
  std::optional<YAML::Node> Find(const YAML::Node& n, const std::string& path, const std::string& at) const {
    if (!n.IsMap()) return std::nullopt;
    const std::size_t dot = path.find('.');
    const YAML::Node child = n[path.substr(0, dot)];
    if (!child) return std::nullopt;
    if (dot == std::string::npos) return child;
    const std::string group = at + path.substr(0, dot);
    if (!child.IsMap()) throw std::invalid_argument(Option(prefix_ + group) + " must be a map");
    return Find(child, path.substr(dot + 1), group + ".");
  }

  void Refuse(const YAML::Node& n, const std::string& at, const std::set<std::string>& handled) const {
    if (!n.IsMap()) return;
    for (const auto& kv : n) {
      const std::string key = at + kv.first.as<std::string>();
      if (names_.count(key) || handled.count(key)) continue;
      const auto group = names_.lower_bound(key + ".");
      if (group == names_.end() || group->compare(0, key.size() + 1, key + ".") != 0)
        throw std::invalid_argument("unknown " + Option(prefix_ + key));
      Refuse(kv.second, key + ".", handled);
    }
  }

  const YAML::Node& root_;
  std::string prefix_;
  std::set<std::string> names_;
};

}  // namespace

void PadSensorParams::Validate(const std::string& prefix) const {
  AsOptionError([&] { hal::CheckParams(*this, prefix); });
}

void SimParams::Validate() const {
  AsOptionError([&] { hal::CheckParams(*this, ""); });
  for (const auto& [name, p] : pad_overrides) p.Validate("pads.overrides." + name + ".");
}

SimParams SimParams::FromYaml(const std::string& text) {
  SimParams p;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("sim backend options are not valid YAML: ") + e.what());
  }
  if (root.IsNull()) return p;
  YamlReader r(root, "");
  p.Visit(r);
  // each pad's own model: the keys of pads, starting from the model for every pad
  const YAML::Node& top = root;
  const YAML::Node pads = top.IsMap() ? top["pads"] : YAML::Node();
  const YAML::Node overrides = pads && pads.IsMap() ? pads["overrides"] : YAML::Node();
  if (overrides && !overrides.IsNull()) {
    if (!overrides.IsMap()) throw std::invalid_argument(Option("pads.overrides") + " must be a map");
    for (const auto& kv : overrides) {
      const std::string name = kv.first.as<std::string>();
      PadSensorParams pad = p.pads;
      YamlReader pr(kv.second, "pads.overrides." + name + ".");
      pad.Visit(pr);
      pr.RefuseUnknown();
      p.pad_overrides[name] = pad;
    }
  }
  r.RefuseUnknown({"pads.overrides"});
  p.Validate();
  return p;
}

}  // namespace tactex::sim
