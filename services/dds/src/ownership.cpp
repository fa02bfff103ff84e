#include "ownership.hpp"

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/rand.h>
#include <openssl/x509.h>

#include <cstdio>

#include <stdexcept>

namespace tactex::dds::detail {
namespace {

Digest Sha256(const std::uint8_t* a, std::size_t na, const std::uint8_t* b, std::size_t nb) {
  Digest d{};
  unsigned int n = 0;
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  const bool ok = ctx && EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) == 1 && EVP_DigestUpdate(ctx, a, na) == 1 &&
                  (nb == 0 || EVP_DigestUpdate(ctx, b, nb) == 1) && EVP_DigestFinal_ex(ctx, d.data(), &n) == 1;
  EVP_MD_CTX_free(ctx);
  if (!ok || n != d.size()) throw std::runtime_error("SHA-256 failed (OpenSSL)");
  return d;
}

}  // namespace

Secret RandomSecret() {
  Secret s{};
  if (RAND_bytes(s.data(), static_cast<int>(s.size())) != 1) throw std::runtime_error("no random bytes (OpenSSL)");
  return s;
}

Secret CancelToken(const Secret& client_secret, const GoalId& goal) {
  const Digest d = Sha256(client_secret.data(), client_secret.size(), goal.data(), goal.size());
  Secret t{};
  std::copy(d.begin(), d.begin() + t.size(), t.begin());
  return t;
}

Digest TokenDigest(const Secret& token) { return Sha256(token.data(), token.size(), nullptr, 0); }

std::string CertificateCommonName(const std::string& pem_path) {
  FILE* f = std::fopen(pem_path.c_str(), "r");
  if (!f) throw std::invalid_argument("cannot read the certificate '" + pem_path + "'");
  X509* cert = PEM_read_X509(f, nullptr, nullptr, nullptr);
  std::fclose(f);
  if (!cert) throw std::invalid_argument("'" + pem_path + "' is not a PEM certificate");
  char cn[256] = {0};
  const int n = X509_NAME_get_text_by_NID(X509_get_subject_name(cert), NID_commonName, cn, sizeof cn);
  X509_free(cert);
  if (n <= 0) throw std::invalid_argument("the certificate '" + pem_path + "' has no CN in its subject");
  return cn;
}

std::string ToHex(const Secret& s) {
  static const char* kHex = "0123456789abcdef";
  std::string out;
  for (auto b : s) {
    out += kHex[b >> 4];
    out += kHex[b & 15];
  }
  return out;
}

bool ParseToken(const std::string& hex, Secret* out) {
  if (hex.size() != 2 * out->size()) return false;
  auto nib = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::size_t i = 0; i < out->size(); ++i) {
    const int hi = nib(hex[2 * i]), lo = nib(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    (*out)[i] = static_cast<std::uint8_t>(hi << 4 | lo);
  }
  return true;
}

}  // namespace tactex::dds::detail
