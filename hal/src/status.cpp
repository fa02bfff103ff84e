#include "tactex/hal/status.hpp"

namespace tactex::hal {

const char* CodeName(Status::Code code) {
  switch (code) {
    case Status::Code::kOk: return "ok";
    case Status::Code::kInvalidArgument: return "invalid_argument";
    case Status::Code::kWrongState: return "wrong_state";
    case Status::Code::kUnsupported: return "unsupported";
    case Status::Code::kFault: return "fault";
  }
  return "unknown";
}

std::string Status::ToString() const {
  if (ok()) return "ok";
  return std::string(CodeName(code_)) + ": " + message_;
}

}  // namespace tactex::hal
