#include "tactex/dds/transport.hpp"

#include <cctype>
#include <stdexcept>

namespace tactex::dds {
namespace {

// a DNS name or dotted IPv4 address: letters, digits, '-', '.', 1..253 characters
bool ValidHost(const std::string& h) {
  if (h.empty() || h.size() > 253) return false;
  for (char c : h)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.')) return false;
  return true;
}

}  // namespace

std::vector<std::pair<std::string, int>> ParseDiscoveryServers(const std::string& list, const std::string& field) {
  std::vector<std::pair<std::string, int>> out;
  if (list.empty()) return out;
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t end = std::min(list.find(';', begin), list.size());
    const std::string entry = list.substr(begin, end - begin);
    const std::size_t colon = entry.rfind(':');
    const std::string host = colon == std::string::npos ? entry : entry.substr(0, colon);
    const std::string port_text = colon == std::string::npos ? "" : entry.substr(colon + 1);
    int port = 0;
    bool ok = ValidHost(host) && !port_text.empty() && port_text.size() <= 5;
    for (char c : port_text) ok = ok && std::isdigit(static_cast<unsigned char>(c));
    if (ok) port = std::stoi(port_text);
    if (!ok || port < 1 || port > 65535)
      throw std::invalid_argument(field + " entry '" + entry + "' (server id " + std::to_string(out.size()) +
                                  ") must be HOST:PORT with PORT in [1, 65535], entries separated by ';' "
                                  "(e.g. 198.18.0.1:11811)");
    out.emplace_back(host, port);
    if (out.size() > 256) throw std::invalid_argument(field + " lists more than 256 servers");
    begin = end + 1;
  }
  return out;
}

void ValidateTransport(const TransportConfig& t, const std::string& field_prefix) {
  if (t.kind != "auto" && t.kind != "udp" && t.kind != "localhost")
    throw std::invalid_argument(field_prefix + "dds_transport '" + t.kind +
                                "' must be one of auto (shared memory + UDPv4), udp (UDPv4 only: between hosts), "
                                "localhost (nothing leaves this host)");
  ParseDiscoveryServers(t.discovery_server, field_prefix + "discovery_server");
}

}  // namespace tactex::dds
