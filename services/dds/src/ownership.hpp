#pragma once
// Private: goal ownership without trusting a self-declared client id. A
// client draws a random 16-byte secret; each goal's cancel token is
// SHA-256(secret || goal id) cut to 16 bytes, and the goal request carries
// only SHA-256(token). A cancel proves ownership with the token, a cancel-all
// with the secret; neither appears on a topic before it is used.
#include <array>
#include <cstdint>
#include <string>

#include "tactex/dds/protocol.hpp"

namespace tactex::dds::detail {

using Secret = std::array<std::uint8_t, 16>;
using Digest = std::array<std::uint8_t, 32>;

Secret RandomSecret();
Secret CancelToken(const Secret& client_secret, const GoalId& goal);
Digest TokenDigest(const Secret& token);
/// The CN of the subject of a PEM certificate file; throws
/// std::invalid_argument naming the file when it cannot be read.
std::string CertificateCommonName(const std::string& pem_path);
/// Hex of a token (32 digits) and back; false if malformed.
std::string ToHex(const Secret& s);
bool ParseToken(const std::string& hex, Secret* out);

}  // namespace tactex::dds::detail
