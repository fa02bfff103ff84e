#include "worker_pipe.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <sys/socket.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

namespace tactex::dds::detail {
namespace {

void PutU32(std::uint32_t v, std::string* out) {
  char b[4];
  for (int i = 0; i < 4; ++i) b[i] = static_cast<char>((v >> (8 * i)) & 0xff);
  out->append(b, 4);
}

std::uint32_t GetU32(const char* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}

template <class T>
std::string Encode(const T& m) {
  std::string buf(T::getCdrSerializedSize(m) + 8, '\0');
  eprosima::fastcdr::FastBuffer fb(buf.data(), buf.size());
  eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS);
  m.serialize(cdr);
  buf.resize(cdr.getSerializedDataLength());
  return buf;
}

template <class T>
bool DecodeAs(const char* data, std::size_t n, T* m) {
  eprosima::fastcdr::FastBuffer fb(const_cast<char*>(data), n);
  eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS);
  try {
    m->deserialize(cdr);
  } catch (...) {
    return false;
  }
  return true;
}

}  // namespace

void AppendFrame(FrameType type, const std::string& payload, std::string* out) {
  PutU32(static_cast<std::uint32_t>(payload.size() + 1), out);
  out->push_back(static_cast<char>(type));
  out->append(payload);
}

std::optional<Frame> FrameParser::Next() {
  if (buf_.size() - pos_ < 4) return std::nullopt;
  const std::uint32_t len = GetU32(buf_.data() + pos_);
  if (len < 1 || len > kMaxFrameBytes) throw std::runtime_error("worker frame of length " + std::to_string(len));
  if (buf_.size() - pos_ - 4 < len) return std::nullopt;
  Frame f;
  f.type = static_cast<FrameType>(static_cast<unsigned char>(buf_[pos_ + 4]));
  f.payload.assign(buf_, pos_ + 5, len - 1);
  pos_ += 4 + len;
  // compact once the consumed prefix dominates
  if (pos_ > (1u << 16) && pos_ * 2 > buf_.size()) {
    buf_.erase(0, pos_);
    pos_ = 0;
  }
  return f;
}

bool SendAll(int fd, const std::string& data) {
  std::size_t off = 0;
  while (off < data.size()) {
    const ssize_t n = ::send(fd, data.data() + off, data.size() - off, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    off += static_cast<std::size_t>(n);
  }
  return true;
}

std::string EncodeJoints(const hal::JointState& js) {
  const double stamp = js.stamp_s;
  const std::uint32_t n = static_cast<std::uint32_t>(js.position.size());
  std::string out(reinterpret_cast<const char*>(&stamp), sizeof stamp);
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out.append(reinterpret_cast<const char*>(js.position.data()), n * sizeof(double));
  Eigen::VectorXd v = js.velocity.size() == js.position.size() ? js.velocity : Eigen::VectorXd::Zero(n);
  out.append(reinterpret_cast<const char*>(v.data()), n * sizeof(double));
  return out;
}

bool DecodeJoints(const std::string& p, hal::JointState* js) {
  constexpr std::size_t kHead = sizeof(double) + sizeof(std::uint32_t);
  if (p.size() < kHead) return false;
  std::uint32_t n = 0;
  std::memcpy(&js->stamp_s, p.data(), sizeof(double));
  std::memcpy(&n, p.data() + sizeof(double), sizeof n);
  if (n > 4096 || p.size() != kHead + 2 * n * sizeof(double)) return false;
  js->position.resize(n);
  js->velocity.resize(n);
  std::memcpy(js->position.data(), p.data() + kHead, n * sizeof(double));
  std::memcpy(js->velocity.data(), p.data() + kHead + n * sizeof(double), n * sizeof(double));
  return true;
}

std::string EncodeProgress(const msg::Progress& m) { return Encode(m); }
std::string EncodeCloudChunk(const msg::CloudChunk& m) { return Encode(m); }
std::string EncodeEvent(const msg::ReconfigurationEvent& m) { return Encode(m); }
std::string EncodeResult(const msg::Result& m) { return Encode(m); }
std::string EncodeGoalRequest(const msg::GoalRequest& m) { return Encode(m); }
bool Decode(const std::string& p, msg::Progress* m) { return DecodeAs(p.data(), p.size(), m); }
bool Decode(const std::string& p, msg::CloudChunk* m) { return DecodeAs(p.data(), p.size(), m); }
bool Decode(const std::string& p, msg::ReconfigurationEvent* m) { return DecodeAs(p.data(), p.size(), m); }
bool Decode(const std::string& p, msg::Result* m) { return DecodeAs(p.data(), p.size(), m); }
bool Decode(const std::string& p, msg::GoalRequest* m) { return DecodeAs(p.data(), p.size(), m); }

std::string EncodeJob(const std::string& config_yaml, const msg::GoalRequest& goal) {
  std::string out;
  PutU32(static_cast<std::uint32_t>(config_yaml.size()), &out);
  out += config_yaml;
  out += Encode(goal);
  return out;
}

bool DecodeJob(const std::string& payload, std::string* config_yaml, msg::GoalRequest* goal) {
  if (payload.size() < 4) return false;
  const std::uint32_t n = GetU32(payload.data());
  if (payload.size() - 4 < n) return false;
  config_yaml->assign(payload, 4, n);
  return DecodeAs(payload.data() + 4 + n, payload.size() - 4 - n, goal);
}

std::string EncodeAbort(ReasonCode code, const std::string& why) {
  std::string out(1, static_cast<char>(code));
  return out + why;
}

bool DecodeAbort(const std::string& payload, ReasonCode* code, std::string* why) {
  if (payload.empty()) return false;
  *code = static_cast<ReasonCode>(static_cast<unsigned char>(payload[0]));
  why->assign(payload, 1, std::string::npos);
  return true;
}

}  // namespace tactex::dds::detail
