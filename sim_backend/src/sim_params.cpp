#include "sim_params.hpp"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace tactex::sim {
namespace {

void Check(bool ok, const std::string& field, const std::string& range, double value) {
  if (ok) return;
  std::ostringstream s;
  s << "sim backend option '" << field << "' = " << value << " is out of range " << range;
  throw std::invalid_argument(s.str());
}

void Range(double v, double lo, double hi, const std::string& f, bool lo_open = false) {
  bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  std::ostringstream r;
  r << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
  Check(ok, f, r.str(), v);
}

// reads key into out if present; refuses unknown keys
class Reader {
 public:
  Reader(const YAML::Node& n, std::string prefix) : node_(n), prefix_(std::move(prefix)) {
    if (node_ && !node_.IsMap()) throw std::invalid_argument("sim backend option '" + prefix_ + "' must be a map");
  }
  template <class T>
  void Get(const std::string& key, T* out) {
    seen_.insert(key);
    if (!node_ || !node_[key]) return;
    try {
      *out = node_[key].as<T>();
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument("sim backend option '" + prefix_ + key + "' has the wrong type: " + e.what());
    }
  }
  YAML::Node Child(const std::string& key) {
    seen_.insert(key);
    return node_ ? node_[key] : YAML::Node();
  }
  void RefuseUnknown() const {
    if (!node_) return;
    for (const auto& kv : node_) {
      std::string k = kv.first.as<std::string>();
      if (!seen_.count(k)) throw std::invalid_argument("unknown sim backend option '" + prefix_ + k + "'");
    }
  }

 private:
  YAML::Node node_;
  std::string prefix_;
  std::set<std::string> seen_;
};

PadSensorParams ParsePad(const YAML::Node& n, const std::string& prefix, PadSensorParams p) {
  Reader r(n, prefix);
  r.Get("resolution", &p.resolution_m);
  r.Get("noise_std", &p.noise_std_m);
  r.Get("dropout", &p.dropout);
  r.RefuseUnknown();
  return p;
}

void ParseTop(Reader& r, SimParams* p) {
  r.Get("substeps", &p->substeps);
  r.Get("solver", &p->solver);
  r.Get("joint_projection", &p->joint_projection);
  r.Get("solver_iterations", &p->solver_iterations);
  r.Get("sor", &p->sor);
  r.Get("erp", &p->erp);
  r.Get("cfm", &p->cfm);
  r.Get("contact_erp", &p->contact_erp);
  r.Get("contact_cfm", &p->contact_cfm);
  r.Get("contact_max_correcting_vel", &p->contact_max_correcting_vel);
  r.Get("contact_surface_layer", &p->contact_surface_layer);
  r.Get("friction", &p->friction);
  r.Get("max_contacts_per_pair", &p->max_contacts_per_pair);
  r.Get("mesh_contact_merge", &p->mesh_contact_merge_m);
  r.Get("mesh_first_contacts", &p->mesh_first_contacts);
  r.Get("capsule_mesh_collider", &p->capsule_mesh_collider);
  r.Get("self_collision", &p->self_collision);
  r.Get("rcp_max_force", &p->rcp_max_force);
  r.Get("tcp_max_force", &p->tcp_max_force);
  r.Get("palm_max_torque", &p->palm_max_torque);
  r.Get("position_gain", &p->position_gain);
  r.Get("min_link_mass", &p->min_link_mass);
  r.Get("min_link_inertia", &p->min_link_inertia);
  r.Get("max_linear_speed", &p->max_linear_speed);
  r.Get("max_angular_speed", &p->max_angular_speed);
  r.Get("fault_on_ode_message", &p->fault_on_ode_message);
  r.Get("pad_region_margin", &p->pad_region_margin);
  r.Get("seed", &p->seed);
}

}  // namespace

void PadSensorParams::Validate(const std::string& prefix) const {
  Range(resolution_m, 0.0, 0.05, prefix + "resolution");
  Range(noise_std_m, 0.0, 0.05, prefix + "noise_std");
  Range(dropout, 0.0, 1.0, prefix + "dropout");
}

void SimParams::Validate() const {
  Range(substeps, 1, 10000, "substeps");
  if (solver != "direct" && solver != "quickstep")
    throw std::invalid_argument("sim backend option 'solver' = '" + solver + "' must be 'direct' or 'quickstep'");
  Range(solver_iterations, 1, 1000, "solver_iterations");
  Range(sor, 0.0, 2.0, "sor", true);
  Range(erp, 0.0, 1.0, "erp");
  Range(cfm, 0.0, 1.0, "cfm");
  Range(contact_erp, 0.0, 1.0, "contact_erp");
  Range(contact_cfm, 0.0, 1.0, "contact_cfm");
  Range(contact_max_correcting_vel, 0.0, 100.0, "contact_max_correcting_vel");
  Range(contact_surface_layer, 0.0, 0.01, "contact_surface_layer");
  Range(friction, 0.0, 100.0, "friction");
  Range(max_contacts_per_pair, 1, 64, "max_contacts_per_pair");
  Range(mesh_contact_merge_m, 0.0, 0.01, "mesh_contact_merge");
  if (capsule_mesh_collider != "tactex" && capsule_mesh_collider != "ode")
    throw std::invalid_argument("sim backend option 'capsule_mesh_collider' = '" + capsule_mesh_collider +
                                "' must be 'tactex' or 'ode'");
  Range(rcp_max_force, 0.0, 1e4, "rcp_max_force", true);
  Range(tcp_max_force, 0.0, 1e4, "tcp_max_force", true);
  Range(palm_max_torque, 0.0, 1e4, "palm_max_torque", true);
  Range(position_gain, 0.0, 1e4, "position_gain", true);
  Range(min_link_mass, 0.0, 100.0, "min_link_mass");
  Range(min_link_inertia, 0.0, 1.0, "min_link_inertia");
  Range(max_linear_speed, 0.0, 1e6, "max_linear_speed", true);
  Range(max_angular_speed, 0.0, 1e6, "max_angular_speed", true);
  Range(pad_region_margin, 0.0, 0.05, "pad_region_margin");
  pads.Validate("pads.");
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
  Reader r(root, "");
  ParseTop(r, &p);
  YAML::Node pads = r.Child("pads");
  if (pads) {
    Reader pr(pads, "pads.");
    YAML::Node overrides = pr.Child("overrides");
    // the pad-level keys are read by ParsePad below, mark them seen
    for (const char* k : {"resolution", "noise_std", "dropout"}) pr.Child(k);
    pr.RefuseUnknown();
    YAML::Node base = YAML::Clone(pads);
    base.remove("overrides");
    p.pads = ParsePad(base, "pads.", p.pads);
    if (overrides && !overrides.IsMap()) throw std::invalid_argument("sim backend option 'pads.overrides' must be a map");
    for (const auto& kv : overrides) {
      std::string name = kv.first.as<std::string>();
      p.pad_overrides[name] = ParsePad(kv.second, "pads.overrides." + name + ".", p.pads);
    }
  }
  r.RefuseUnknown();
  p.Validate();
  return p;
}

}  // namespace tactex::sim
