#include "tactex/exploration/types.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tactex::exploration {

void ObjectEstimate::Validate() const {
  if (!center_W.allFinite()) throw std::invalid_argument("ObjectEstimate.center_W must be finite");
  const double qn = orientation_W.coeffs().norm();
  if (!std::isfinite(qn) || std::abs(qn - 1.0) > 1e-3)
    throw std::invalid_argument("ObjectEstimate.orientation_W must be a unit quaternion");
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(extents[i]) || extents[i] <= 0.0 || extents[i] > 2.0)
      throw std::invalid_argument("ObjectEstimate.extents[" + std::to_string(i) +
                                  "] must be in (0, 2] m");
}

const char* ControlStateName(ControlState s) {
  switch (s) {
    case ControlState::kInitialising: return "initialising";
    case ControlState::kExploring: return "exploring";
    case ControlState::kReconfiguring: return "reconfiguring";
    case ControlState::kLargeReconfiguring: return "large_reconfiguring";
    case ControlState::kFinished: return "finished";
  }
  return "unknown";
}

const char* EventKindName(ReconfigurationEvent::Kind k) {
  switch (k) {
    case ReconfigurationEvent::Kind::kSmallStart: return "small_start";
    case ReconfigurationEvent::Kind::kSmallEnd: return "small_end";
    case ReconfigurationEvent::Kind::kLargeStart: return "large_start";
    case ReconfigurationEvent::Kind::kLargeEnd: return "large_end";
  }
  return "unknown";
}

const char* TerminationReasonName(TerminationReason r) {
  switch (r) {
    case TerminationReason::kNone: return "none";
    case TerminationReason::kStepBudget: return "step_budget";
    case TerminationReason::kContactTarget: return "contact_target";
    case TerminationReason::kCoverageTarget: return "coverage_target";
    case TerminationReason::kAttractiveExhausted: return "attractive_exhausted";
    case TerminationReason::kCanceled: return "canceled";
    case TerminationReason::kFault: return "fault";
    case TerminationReason::kNoContact: return "no_contact";
  }
  return "unknown";
}

}  // namespace tactex::exploration
