#include "tactex/exploration/param_overrides.hpp"

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

namespace tactex::exploration {
namespace {

enum class Kind { kReal, kInt, kBool, kStrategy };

struct Entry {
  std::string name;
  Kind kind;
  std::function<void(ExplorationParams&, double)> set;
};

#define TX_REAL(path) Entry{#path, Kind::kReal, [](ExplorationParams& p, double v) { p.path = v; }}
#define TX_INT(path) Entry{#path, Kind::kInt, [](ExplorationParams& p, double v) { p.path = static_cast<int>(v); }}
#define TX_BOOL(path) Entry{#path, Kind::kBool, [](ExplorationParams& p, double v) { p.path = v != 0.0; }}

// the per-finger arrays by element: "velocity.finger_weights[0]" (thumb) .. "[4]" (little)
std::vector<Entry> FingerArrays() {
  std::vector<Entry> e;
  for (int i = 0; i < 5; ++i) {
    const std::string k = "[" + std::to_string(i) + "]";
    e.push_back({"velocity.finger_weights" + k, Kind::kReal,
                 [i](ExplorationParams& p, double v) { p.velocity.finger_weights[i] = v; }});
    e.push_back({"coupling.k" + k, Kind::kReal, [i](ExplorationParams& p, double v) { p.coupling.k[i] = v; }});
  }
  return e;
}

std::vector<Entry> BuildTable() {
  std::vector<Entry> t = {
      TX_REAL(control_period),
      TX_REAL(field.grid_spacing), TX_REAL(field.exploration_margin), TX_REAL(field.C_a),
      TX_REAL(field.k_P), TX_REAL(field.softening), TX_REAL(field.d_min), TX_REAL(field.cluster_cell),
      TX_INT(field.refine_after_stall_steps), TX_INT(field.refine_rounds), TX_REAL(field.refine_near_min), TX_REAL(field.refine_near_max),
      TX_REAL(field.refine_d_min), TX_INT(field.refine_outer_cells),
      TX_INT(field.refine_cell_subdivision),
      TX_INT(velocity.window_n), TX_REAL(velocity.window_spacing), TX_BOOL(velocity.analytic_gradient),
      TX_REAL(velocity.k_v), TX_REAL(velocity.v_max_rcp), TX_REAL(velocity.v_max_tcp),
      TX_REAL(velocity.k_cs), TX_REAL(velocity.k_cs_perp), TX_REAL(velocity.rcp_max_force),
      TX_REAL(velocity.tcp_max_force),
      TX_REAL(contact.normal_radius), TX_INT(contact.max_hull_points),
      TX_REAL(contact.normal_reuse_distance), TX_INT(contact.normal_max_age), TX_REAL(contact.press_speed),
      TX_BOOL(contact.keep_speed),
      TX_REAL(deadlock.filter_tau), TX_INT(deadlock.speed_window_steps),
      TX_REAL(deadlock.nu_tcp_min), TX_REAL(deadlock.nu_rcp_min),
      TX_REAL(deadlock.nu_rcp2_min), TX_REAL(deadlock.nu_tcp_max), TX_INT(deadlock.warmup_steps),
      TX_INT(deadlock.refractory_steps), TX_INT(deadlock.max_small_steps), TX_INT(deadlock.min_small_steps), TX_INT(deadlock.stall_steps), TX_INT(deadlock.stall_min_clusters), TX_INT(deadlock.large_steps), TX_BOOL(deadlock.large_open_fingers),
      TX_BOOL(deadlock.tcp_goal_around_object), TX_BOOL(deadlock.tcp_goal_novelty_weighted),
      TX_BOOL(palm.enabled), TX_REAL(palm.d_m), TX_REAL(palm.gain), TX_REAL(palm.max_torque),
      TX_BOOL(palm.yield_in_contact),
      TX_BOOL(coupling.enabled), TX_REAL(coupling.omega_max), TX_REAL(coupling.gamma_max),
      TX_REAL(coupling.F0), TX_REAL(coupling.exponent),
      TX_REAL(init.standoff), TX_INT(init.move_steps), TX_INT(init.settle_steps), TX_INT(init.ik_iterations),
      TX_INT(termination.max_steps), TX_INT(termination.contact_target),
      TX_REAL(termination.coverage_target), TX_BOOL(termination.stop_when_exhausted),
      TX_REAL(naive.gain), TX_INT(naive.retarget_steps),
      Entry{"naive.seed", Kind::kInt,
            [](ExplorationParams& p, double v) {
              if (v < 0.0) throw std::invalid_argument("params.naive.seed: must be an integer in [0, 1e9]");
              p.naive.seed = static_cast<unsigned>(v);
            }},
      // 0 = the paper's potential field, 1 = the naive baseline
      Entry{"strategy", Kind::kStrategy,
            [](ExplorationParams& p, double v) { p.strategy = static_cast<Strategy>(static_cast<int>(v)); }},
  };
  for (Entry& e : FingerArrays()) t.push_back(std::move(e));
  return t;
}

const std::vector<Entry>& Table() {
  static const std::vector<Entry> kTable = BuildTable();
  return kTable;
}

}  // namespace

void ApplyParamOverrides(const std::vector<std::pair<std::string, double>>& overrides, ExplorationParams* params) {
  for (const auto& [name, value] : overrides) {
    const Entry* found = nullptr;
    for (const Entry& e : Table())
      if (name == e.name) found = &e;
    if (!found) throw std::invalid_argument("params." + name + ": unknown parameter");
    if (!std::isfinite(value)) throw std::invalid_argument("params." + name + ": value is not finite");
    if (found->kind == Kind::kInt && (value != std::floor(value) || std::fabs(value) > 1e9))
      throw std::invalid_argument("params." + name + ": must be an integer in [-1e9, 1e9]");
    if (found->kind == Kind::kBool && value != 0.0 && value != 1.0)
      throw std::invalid_argument("params." + name + ": must be 0 or 1");
    if (found->kind == Kind::kStrategy && value != 0.0 && value != 1.0)
      throw std::invalid_argument("params." + name + ": must be 0 (field) or 1 (naive)");
    found->set(*params, value);
  }
}

}  // namespace tactex::exploration
