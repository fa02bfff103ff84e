#include "tactex/exploration/params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tactex::exploration {
namespace {

// throws "<name> = <value> must be in <range>" unless lo < v < hi (or <= with closed)
void Check(bool ok, const char* name, double v, const char* range) {
  if (ok && std::isfinite(v)) return;
  std::ostringstream os;
  os << name << " = " << v << " must be " << range;
  throw std::invalid_argument(os.str());
}
void Positive(const char* name, double v) { Check(v > 0.0, name, v, "> 0"); }
void NonNegative(const char* name, double v) { Check(v >= 0.0, name, v, ">= 0"); }
void Unit(const char* name, double v) { Check(v >= 0.0 && v <= 1.0, name, v, "in [0, 1]"); }

}  // namespace

void FieldParams::Validate() const {
  Check(grid_spacing >= 0.005 && grid_spacing <= 0.5, "field.grid_spacing", grid_spacing,
        "in [0.005, 0.5] m");
  NonNegative("field.exploration_margin", exploration_margin);
  Positive("field.C_a", C_a);
  Check(k_P > 0.0 && k_P < 1.0, "field.k_P", k_P, "in (0, 1)");
  Positive("field.softening", softening);
  Positive("field.d_min", d_min);
  Check(cluster_cell >= 1e-4 && cluster_cell <= 0.1, "field.cluster_cell", cluster_cell,
        "in [1e-4, 0.1] m");
  Check(refine_after_stall_steps >= 0 && refine_after_stall_steps <= 1000000, "field.refine_after_stall_steps",
        refine_after_stall_steps, "in [0, 1e6] (0 = off)");
  Check(refine_rounds >= 1 && refine_rounds <= 100, "field.refine_rounds", refine_rounds, "in [1, 100]");
  Check(refine_near_min >= 0.0 && refine_near_min < refine_near_max, "field.refine_near_min", refine_near_min,
        "in [0, field.refine_near_max) m");
  Check(std::isfinite(refine_d_min) && refine_d_min <= 0.1, "field.refine_d_min", refine_d_min,
        "<= 0.1 m (<= 0: d_min)");
  Check(refine_outer_cells >= 0 && refine_outer_cells <= 3, "field.refine_outer_cells", refine_outer_cells,
        "in [0, 3]");
  Check(refine_cell_subdivision >= 1 && refine_cell_subdivision <= 4, "field.refine_cell_subdivision",
        refine_cell_subdivision, "in [1, 4]");
  Check(refine_near_max > 0.0 && refine_near_max <= 0.1, "field.refine_near_max", refine_near_max, "in (0, 0.1] m");
}

void VelocityParams::Validate() const {
  Check(window_n >= 3 && window_n <= 15 && window_n % 2 == 1, "velocity.window_n", window_n,
        "odd in [3, 15]");
  Positive("velocity.window_spacing", window_spacing);
  Positive("velocity.k_v", k_v);
  Positive("velocity.v_max_rcp", v_max_rcp);
  Positive("velocity.v_max_tcp", v_max_tcp);
  double total = 0.0;
  for (std::size_t i = 0; i < finger_weights.size(); ++i) {
    NonNegative(("velocity.finger_weights[" + std::to_string(i) + "]").c_str(), finger_weights[i]);
    total += finger_weights[i];
  }
  Positive("velocity.finger_weights (sum)", total);
  NonNegative("velocity.k_cs", k_cs);
  NonNegative("velocity.k_cs_perp", k_cs_perp);
  Check(std::isfinite(rcp_max_force), "velocity.rcp_max_force", rcp_max_force, "finite");
  Check(std::isfinite(tcp_max_force), "velocity.tcp_max_force", tcp_max_force, "finite");
}

void ContactParams::Validate() const {
  Positive("contact.normal_radius", normal_radius);
  Check(max_hull_points >= 5 && max_hull_points <= 256, "contact.max_hull_points",
        max_hull_points, "in [5, 256]");
  NonNegative("contact.normal_reuse_distance", normal_reuse_distance);
  NonNegative("contact.normal_max_age", normal_max_age);
  NonNegative("contact.press_speed", press_speed);
}

const char* StrategyName(Strategy s) {
  switch (s) {
    case Strategy::kPotentialField: return "field";
    case Strategy::kNaive: return "naive";
  }
  return "unknown";
}

bool ParseStrategy(const std::string& name, Strategy* out) {
  if (name == "field") {
    *out = Strategy::kPotentialField;
  } else if (name == "naive") {
    *out = Strategy::kNaive;
  } else {
    return false;
  }
  return true;
}

void NaiveParams::Validate() const {
  Positive("naive.gain", gain);
  Check(retarget_steps >= 1, "naive.retarget_steps", retarget_steps, ">= 1");
}

void DeadlockParams::Validate() const {
  Positive("deadlock.filter_tau", filter_tau);
  Check(speed_window_steps >= 1 && speed_window_steps <= 1000, "deadlock.speed_window_steps",
        speed_window_steps, "in [1, 1000]");
  Positive("deadlock.nu_tcp_min", nu_tcp_min);
  Positive("deadlock.nu_rcp_min", nu_rcp_min);
  Check(nu_rcp2_min > 0.0 && nu_rcp2_min < nu_rcp_min, "deadlock.nu_rcp2_min", nu_rcp2_min,
        "in (0, nu_rcp_min)");
  Check(nu_tcp_max > nu_tcp_min, "deadlock.nu_tcp_max", nu_tcp_max, "> nu_tcp_min");
  NonNegative("deadlock.warmup_steps", warmup_steps);
  NonNegative("deadlock.refractory_steps", refractory_steps);
  Check(max_small_steps >= 1, "deadlock.max_small_steps", max_small_steps, ">= 1");
  const std::string small_range = "in [0, deadlock.max_small_steps = " + std::to_string(max_small_steps) + "]";
  Check(stall_steps >= 0 && stall_steps <= 100000, "deadlock.stall_steps", stall_steps, "in [0, 100000] (0 = off)");
  Check(stall_min_clusters >= 1 && stall_min_clusters <= 100000, "deadlock.stall_min_clusters", stall_min_clusters,
        "in [1, 100000]");
  Check(min_small_steps >= 0 && min_small_steps <= max_small_steps, "deadlock.min_small_steps", min_small_steps,
        small_range.c_str());
  Check(large_steps >= 1, "deadlock.large_steps", large_steps, ">= 1");
}

void PalmParams::Validate() const {
  Positive("palm.d_m", d_m);
  NonNegative("palm.gain", gain);
  Check(std::isfinite(max_torque), "palm.max_torque", max_torque, "finite");
}

void CouplingParams::Validate() const {
  Positive("coupling.omega_max", omega_max);
  Positive("coupling.gamma_max", gamma_max);
  Positive("coupling.F0", F0);
  Check(exponent > 0.0 && exponent <= 10.0, "coupling.exponent", exponent, "in (0, 10]");
  for (std::size_t i = 0; i < k.size(); ++i) Unit(("coupling.k[" + std::to_string(i) + "]").c_str(), k[i]);
}

void InitParams::Validate() const {
  NonNegative("init.standoff", standoff);
  Check(move_steps >= 1, "init.move_steps", move_steps, ">= 1");
  NonNegative("init.settle_steps", settle_steps);
  Check(ik_iterations >= 1, "init.ik_iterations", ik_iterations, ">= 1");
}

void TerminationParams::Validate() const {
  Check(max_steps >= 1, "termination.max_steps", max_steps, ">= 1");
  NonNegative("termination.contact_target", contact_target);
  Unit("termination.coverage_target", coverage_target);
}

void ExplorationParams::Validate() const {
  Check(control_period > 0.0 && control_period <= 1.0, "control_period", control_period,
        "in (0, 1] s");
  Check(strategy == Strategy::kPotentialField || strategy == Strategy::kNaive, "strategy",
        static_cast<double>(static_cast<int>(strategy)), "field or naive");
  naive.Validate();
  field.Validate();
  velocity.Validate();
  contact.Validate();
  deadlock.Validate();
  palm.Validate();
  coupling.Validate();
  init.Validate();
  termination.Validate();
}

}  // namespace tactex::exploration
