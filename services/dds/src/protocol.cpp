#include "tactex/dds/protocol.hpp"

#include <cstdio>
#include <random>

namespace tactex::dds {

GoalId NewGoalId() {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  GoalId id;
  for (int i = 0; i < 16; i += 8) {
    const std::uint64_t r = rng();
    for (int b = 0; b < 8; ++b) id[i + b] = static_cast<std::uint8_t>(r >> (8 * b));
  }
  id[6] = (id[6] & 0x0f) | 0x40;  // version 4
  id[8] = (id[8] & 0x3f) | 0x80;  // RFC 4122 variant
  return id;
}

std::string ToString(const GoalId& id) {
  std::string s;
  char buf[3];
  for (int i = 0; i < 16; ++i) {
    if (i == 4 || i == 6 || i == 8 || i == 10) s += '-';
    std::snprintf(buf, sizeof buf, "%02x", id[i]);
    s += buf;
  }
  return s;
}

bool ParseGoalId(const std::string& s, GoalId* out) {
  std::string hex;
  for (char c : s)
    if (c != '-') hex += c;
  if (hex.size() != 32) return false;
  for (int i = 0; i < 16; ++i) {
    unsigned v = 0;
    if (std::sscanf(hex.substr(2 * i, 2).c_str(), "%2x", &v) != 1) return false;
    (*out)[i] = static_cast<std::uint8_t>(v);
  }
  return true;
}

const char* GoalStateName(GoalState s) {
  switch (s) {
    case GoalState::kAccepted: return "ACCEPTED";
    case GoalState::kExecuting: return "EXECUTING";
    case GoalState::kCanceling: return "CANCELING";
    case GoalState::kSucceeded: return "SUCCEEDED";
    case GoalState::kCanceled: return "CANCELED";
    case GoalState::kAborted: return "ABORTED";
    case GoalState::kRejected: return "REJECTED";
  }
  return "UNKNOWN";
}

bool IsTerminal(GoalState s) {
  return s == GoalState::kSucceeded || s == GoalState::kCanceled || s == GoalState::kAborted ||
         s == GoalState::kRejected;
}

const char* ReasonCodeName(ReasonCode c) {
  switch (c) {
    case ReasonCode::kNone: return "none";
    case ReasonCode::kInvalidField: return "invalid_field";
    case ReasonCode::kUnsupported: return "unsupported";
    case ReasonCode::kQueueFull: return "queue_full";
    case ReasonCode::kDuplicateGoalId: return "duplicate_goal_id";
    case ReasonCode::kShutdown: return "shutdown";
    case ReasonCode::kBackendFault: return "backend_fault";
    case ReasonCode::kBackendCrash: return "backend_crash";
    case ReasonCode::kBackendTimeout: return "backend_timeout";
    case ReasonCode::kServiceLost: return "service_lost";
    case ReasonCode::kUnknownGoal: return "unknown_goal";
    case ReasonCode::kServiceRestart: return "service_restart";
    case ReasonCode::kNotOwner: return "not_owner";
    case ReasonCode::kQuota: return "quota";
    case ReasonCode::kNoContact: return "no_contact";
  }
  return "unknown";
}

}  // namespace tactex::dds
