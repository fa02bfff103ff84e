#pragma once

#include <string>
#include <utility>

namespace tactex::hal {

/// Result of a per-cycle or lifecycle call. Construction and configuration
/// errors throw instead; per-cycle calls return a Status (never throw).
class Status {
 public:
  enum class Code {
    kOk = 0,
    kInvalidArgument,  ///< a command or parameter is out of range
    kWrongState,       ///< called in the wrong lifecycle state
    kUnsupported,      ///< the backend lacks this capability
    kFault,            ///< the hardware or simulation failed; reset needed
  };

  Status() = default;
  static Status Ok() { return Status(); }
  static Status InvalidArgument(std::string m) { return {Code::kInvalidArgument, std::move(m)}; }
  static Status WrongState(std::string m) { return {Code::kWrongState, std::move(m)}; }
  static Status Unsupported(std::string m) { return {Code::kUnsupported, std::move(m)}; }
  static Status Fault(std::string m) { return {Code::kFault, std::move(m)}; }

  bool ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }
  /// "ok" or "<code name>: <message>".
  std::string ToString() const;

 private:
  Status(Code c, std::string m) : code_(c), message_(std::move(m)) {}
  Code code_ = Code::kOk;
  std::string message_;
};

const char* CodeName(Status::Code code);

}  // namespace tactex::hal
