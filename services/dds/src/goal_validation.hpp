#pragma once
// Private: checks every field of a received goal after take(), before
// anything is allocated for it.
#include <optional>
#include <string>
#include <vector>

#include "tactex/dds/protocol.hpp"
#include "tactex/dds/service_config.hpp"
#include "tactex/exploration/params.hpp"
#include "tactex_msgs.h"

namespace tactex::dds::detail {

struct Rejection {
  ReasonCode code = ReasonCode::kNone;
  std::string message;
};

struct GoalLimits {
  const ServiceConfig* config = nullptr;
  std::vector<hal::ObjectSpec::Kind> supported_kinds;  ///< what the backend builds
  std::vector<std::string> mesh_dirs;                  ///< canonical directories
};

/// A goal that passed validation, converted to core types.
struct ValidGoal {
  GoalSpec spec;
  std::string client_id;
  exploration::ExplorationParams params;
  exploration::ObjectEstimate estimate;
};

/// Fills `out` and returns nothing, or returns why the goal is rejected.
std::optional<Rejection> ValidateGoal(const msg::GoalRequest& m, const GoalLimits& limits, ValidGoal* out);
/// Commands: a known kind, client id and (unless cancel-all) goal id present.
bool ValidCommand(const msg::GoalCommand& m);
/// Printable ASCII, no control characters, non-empty when required.
bool PrintableId(const std::string& s, bool allow_empty);
/// Attractive grid size for an estimate (paper IV.A, per axis round(e/s)+1).
double GridSourceCount(const Eigen::Vector3d& extents, double spacing);

}  // namespace tactex::dds::detail
