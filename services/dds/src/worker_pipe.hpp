#pragma once
// Private: the framing between the service and one tactex-goal-worker process,
// over a connected AF_UNIX stream socket (fd 3 in the worker).
//
// A frame is a little-endian u32 length L (1 <= L <= kMaxFrameBytes), then L
// bytes: one FrameType byte and the payload. Payloads of wire types are the
// IDL types' CDR (the same encoding as on DDS), so the worker's outputs reach
// clients exactly as an in-process run's would.
#include <cstdint>
#include <optional>
#include <string>

#include "tactex/dds/protocol.hpp"
#include "tactex/hal/interfaces.hpp"
#include "tactex_msgs.h"

namespace tactex::dds::detail {

enum class FrameType : std::uint8_t {
  // service -> worker
  kJob = 1,     ///< u32 n, n bytes of ServiceConfig YAML, then GoalRequest CDR
  kCancel = 2,  ///< empty: end CANCELED
  kAbort = 3,   ///< u8 ReasonCode, then the reason text: end ABORTED
  // worker -> service
  kHeartbeat = 10,  ///< i64: backend Advance calls since activation
  kProgress = 11,   ///< msg::Progress
  kContacts = 12,   ///< msg::CloudChunk (seq and first_index unused)
  kEvent = 13,      ///< msg::ReconfigurationEvent
  kExecuting = 14,  ///< empty: the backend is active, the loop starts
  kLoopEnded = 15,  ///< empty: the control loop ended, evaluation follows
  kResult = 16,     ///< msg::Result: the goal's end (last frame)
  kJoints = 17,     ///< f64 stamp [s], u32 n, n f64 positions, n f64 velocities (ros2_face only)
};

inline constexpr std::uint32_t kMaxFrameBytes = 512u << 20;

struct Frame {
  FrameType type = FrameType::kHeartbeat;
  std::string payload;
};

/// Appends one frame to `out`.
void AppendFrame(FrameType type, const std::string& payload, std::string* out);

/// Takes complete frames off the front of a receive buffer.
class FrameParser {
 public:
  void Feed(const char* data, std::size_t n) { buf_.append(data, n); }
  /// Next complete frame, or nothing (more bytes needed). Throws
  /// std::runtime_error on a length outside [1, kMaxFrameBytes].
  std::optional<Frame> Next();

 private:
  std::string buf_;
  std::size_t pos_ = 0;
};

/// Writes all of `data` to a socket (MSG_NOSIGNAL: a dead peer is an error,
/// never SIGPIPE); false on error.
bool SendAll(int fd, const std::string& data);

/// A joint state as a kJoints payload, and back (false on a malformed one).
std::string EncodeJoints(const hal::JointState& js);
bool DecodeJoints(const std::string& payload, hal::JointState* js);

/// CDR of an IDL sample, and back (false on a malformed payload).
std::string EncodeProgress(const msg::Progress& m);
std::string EncodeCloudChunk(const msg::CloudChunk& m);
std::string EncodeEvent(const msg::ReconfigurationEvent& m);
std::string EncodeResult(const msg::Result& m);
std::string EncodeGoalRequest(const msg::GoalRequest& m);
bool Decode(const std::string& payload, msg::Progress* m);
bool Decode(const std::string& payload, msg::CloudChunk* m);
bool Decode(const std::string& payload, msg::ReconfigurationEvent* m);
bool Decode(const std::string& payload, msg::Result* m);
bool Decode(const std::string& payload, msg::GoalRequest* m);

/// kJob and kAbort payloads.
std::string EncodeJob(const std::string& config_yaml, const msg::GoalRequest& goal);
bool DecodeJob(const std::string& payload, std::string* config_yaml, msg::GoalRequest* goal);
std::string EncodeAbort(ReasonCode code, const std::string& why);
bool DecodeAbort(const std::string& payload, ReasonCode* code, std::string* why);

}  // namespace tactex::dds::detail
