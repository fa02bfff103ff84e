#pragma once

#include <string>
#include <vector>

namespace tactex::dds {

/// How a participant (a service or a client) reaches the others of its
/// domain. The same fields are the service config's `dds_transport` and
/// `discovery_server` and the programs' `--transport` / `--discovery-server`.
struct TransportConfig {
  /// "auto": shared memory to participants on this host, UDPv4 to others
  ///   (the shipped profile tactex_participant; TACTEX_DDS_LOCALHOST=1 makes it
  ///   "localhost");
  /// "udp": UDPv4 only, unicast data, multicast discovery unless a discovery
  ///   server is given (profile tactex_participant_udp): the profile for hosts
  ///   on one network, and for network namespaces of one machine, which share
  ///   /dev/shm and would otherwise reach each other through shared memory;
  /// "localhost": UDPv4 on 127.0.0.1 and shared memory: nothing leaves the host.
  std::string kind = "auto";
  /// Fast DDS Discovery Servers as "HOST:PORT[;HOST:PORT...]" (the syntax of
  /// ROS_DISCOVERY_SERVER: the server at position i has id i, as
  /// `fastdds discovery -i i -l HOST -p PORT` starts it). Non-empty: the
  /// participant is a discovery CLIENT of them (no multicast; it finds only
  /// the participants it shares a topic with). Empty: simple multicast discovery
  /// (Fast DDS 2.9 itself makes such a participant a discovery client when
  /// the environment variable ROS_DISCOVERY_SERVER is set). Every position
  /// must name a server: ids 0..n-1 in order.
  std::string discovery_server;
};

/// Throws std::invalid_argument naming `field_prefix` + the field and what it
/// allows ("dds_transport must be one of auto, udp, localhost"; a discovery
/// server entry that is not HOST:PORT with PORT in [1, 65535]).
void ValidateTransport(const TransportConfig& t, const std::string& field_prefix = "");

/// The discovery servers of `list` as (host, port), in order (the server ids).
/// Throws std::invalid_argument as ValidateTransport.
std::vector<std::pair<std::string, int>> ParseDiscoveryServers(const std::string& list,
                                                               const std::string& field = "discovery_server");

}  // namespace tactex::dds
