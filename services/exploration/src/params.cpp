#include "tactex/exploration/params.hpp"

#include <stdexcept>
#include <string>

namespace tactex::exploration {
namespace {

using hal::CheckParams;

// The checks that relate fields; the ranges of single fields are in the Visit lists.
void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

void CheckRelations(const FieldParams& p) {
  Require(p.refine_near_min < p.refine_near_max, "field.refine_near_min = " + hal::FormatNumber(p.refine_near_min) +
                                                     " must be < field.refine_near_max = " +
                                                     hal::FormatNumber(p.refine_near_max));
}

void CheckRelations(const VelocityParams& p) {
  double total = 0.0;
  for (double w : p.finger_weights) total += w;
  Require(total > 0.0, "velocity.finger_weights must not all be 0");
}

void CheckRelations(const DeadlockParams& p) {
  Require(p.nu_rcp2_min < p.nu_rcp_min, "deadlock.nu_rcp2_min = " + hal::FormatNumber(p.nu_rcp2_min) +
                                            " must be < deadlock.nu_rcp_min = " + hal::FormatNumber(p.nu_rcp_min));
  Require(p.nu_tcp_max > p.nu_tcp_min, "deadlock.nu_tcp_max = " + hal::FormatNumber(p.nu_tcp_max) +
                                           " must be > deadlock.nu_tcp_min = " + hal::FormatNumber(p.nu_tcp_min));
  Require(p.max_small_steps == 0 || p.min_small_steps <= p.max_small_steps, "deadlock.min_small_steps = " + std::to_string(p.min_small_steps) +
                                                      " must be <= deadlock.max_small_steps = " +
                                                      std::to_string(p.max_small_steps));
}

}  // namespace

void FieldParams::Validate() const {
  CheckParams(*this, "field.");
  CheckRelations(*this);
}

void VelocityParams::Validate() const {
  CheckParams(*this, "velocity.");
  CheckRelations(*this);
}

void ContactParams::Validate() const { CheckParams(*this, "contact."); }

void DeadlockParams::Validate() const {
  CheckParams(*this, "deadlock.");
  CheckRelations(*this);
}

void PalmParams::Validate() const { CheckParams(*this, "palm."); }
void CouplingParams::Validate() const { CheckParams(*this, "coupling."); }
void InitParams::Validate() const { CheckParams(*this, "init."); }
void TerminationParams::Validate() const { CheckParams(*this, "termination."); }
void NaiveParams::Validate() const { CheckParams(*this, "naive."); }

void ExplorationParams::Validate() const {
  CheckParams(*this, "");
  CheckRelations(field);
  CheckRelations(velocity);
  CheckRelations(deadlock);
}

const char* StrategyName(Strategy s) {
  const int i = static_cast<int>(s);
  return i >= 0 && i < static_cast<int>(std::size(kStrategyNames)) ? kStrategyNames[i] : "unknown";
}

bool ParseStrategy(const std::string& name, Strategy* out) {
  for (std::size_t i = 0; i < std::size(kStrategyNames); ++i) {
    if (name == kStrategyNames[i]) {
      *out = static_cast<Strategy>(i);
      return true;
    }
  }
  return false;
}

}  // namespace tactex::exploration
