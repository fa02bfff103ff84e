#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tactex/dds/protocol.hpp"
#include "tactex/dds/transport.hpp"

namespace tactex::dds {

struct ClientConfig {
  int domain_id = 0;
  std::string service_name = "tactex";  ///< the service addressed
  std::string client_id;                ///< empty: a fresh UUID
  /// The instance of the service goals go to (ServiceDescription::instance);
  /// empty: for each goal the least loaded instance seen.
  std::string instance;
  std::string qos_profile_file;         ///< empty: the shipped profile
  /// The service announces itself at least once a second; silent this long
  /// [ms] (or disposed: it shut down) while a goal of ours has not ended,
  /// WaitForEnd answers ABORTED service_lost. 500..600000.
  int service_lost_after_ms = 3000;
  /// DDS Security: this participant's directory from scripts/make_security.sh
  /// (the service's config names its own); empty: off. With it, client_id
  /// defaults to the certificate's CN, the only id the service accepts.
  std::string security_dir;
  /// The transport profile and the discovery servers (see TransportConfig);
  /// a client reaches a service only over a transport both have.
  TransportConfig transport;
};

/// Callbacks run on DDS listener threads; keep them short. Exceptions are
/// caught and dropped at the boundary.
struct ClientCallbacks {
  std::function<void(const GoalStatusInfo&)> on_status;
  std::function<void(const GoalId&, const exploration::ProgressSample&, std::uint64_t stamp_ns)> on_progress;
  /// seq counts 0, 1, 2 ... per goal; a gap means a chunk was missed.
  std::function<void(const GoalId&, std::uint32_t seq, const std::vector<exploration::ContactPoint>&)> on_cloud;
  std::function<void(const GoalId&, const exploration::ReconfigurationEvent&)> on_event;
};

/// A client of one named service (one instance of it, or a pool of instances
/// under that name: each goal is addressed to one). It receives only the
/// samples addressed to its client id: its own goals' statuses, progress,
/// contacts, events and results, and the replies to its commands. Thread-safe.
class ExplorationClient {
 public:
  using Duration = std::chrono::milliseconds;
  /// Throws std::runtime_error when the participant cannot be created,
  /// std::invalid_argument for a client id or service name over 63 characters.
  explicit ExplorationClient(ClientConfig config, ClientCallbacks callbacks = {});
  ~ExplorationClient();
  ExplorationClient(const ExplorationClient&) = delete;
  ExplorationClient& operator=(const ExplorationClient&) = delete;

  const std::string& client_id() const;
  /// True once an instance of the service (the configured one, if any)
  /// announced itself and the goal endpoints matched ours.
  bool WaitForService(Duration timeout);
  /// The live instances of the service seen so far.
  std::vector<ServiceDescription> Instances() const;
  /// The instance a goal of this client went to (empty: not sent by us).
  std::string InstanceOf(const GoalId& id) const;
  /// Publishes the goal (id assigned if zero) to one instance (the
  /// configured one, else the least loaded) and returns its id. The answer
  /// (ACCEPTED or REJECTED) arrives as status. Throws std::invalid_argument
  /// for strings longer than the wire carries (scene_name, parameter names:
  /// 63; mesh_path: 255) or more than 64 parameter overrides, and
  /// std::runtime_error when no instance was seen (or not the configured one).
  GoalId SendGoal(GoalSpec goal);
  /// Cancels one goal of this client (at its instance) / every goal of this
  /// client. Fire and forget: Command() waits for the answer. A goal another
  /// client sent is not canceled without its token (Command()).
  void Cancel(const GoalId& id);
  void CancelAll();
  /// Sends a command about any goal (this client's or another's) to every
  /// live instance and waits up to `timeout` for their replies: the reply of
  /// the instance that knows the goal (its state there; after kCancel, the
  /// state the cancel left), or REJECTED unknown_goal when every instance
  /// answered that it does not know it; nullopt when none answered. kFetch
  /// also makes the goal's result (final, or the partial cloud of a goal cut
  /// by a service restart) come to this client: WaitForResult then has it.
  /// A kCancel proves ownership with the goal's cancel token: this client's
  /// own for its goals, or `cancel_token` (CancelToken() of the client that
  /// sent it, 32 hex digits; std::invalid_argument if malformed); without it
  /// the answer is REJECTED not_owner.
  std::optional<GoalStatusInfo> Command(const GoalId& id, CommandKind kind, Duration timeout,
                                        const std::string& cancel_token = {});
  /// The token that lets another process cancel a goal this client sent
  /// (only the sender can make it; it appears on no topic before it is used).
  std::string CancelToken(const GoalId& id) const;
  /// A finished goal's result from whichever instance keeps it (Command
  /// kFetch, then the result); nullopt when unknown, unfinished or not kept.
  std::optional<GoalResult> Fetch(const GoalId& id, Duration timeout);
  /// Latest status of a goal this client sent (waits up to timeout for a first one).
  std::optional<GoalStatusInfo> GetStatus(const GoalId& id, Duration timeout);
  /// Waits for a terminal status (REJECTED included). When the service is
  /// lost (ClientConfig::service_lost_after_ms) before a goal this client sent
  /// has ended, answers ABORTED with ReasonCode::kServiceLost (made here, not
  /// by the service; later calls give the same answer).
  std::optional<GoalStatusInfo> WaitForEnd(const GoalId& id, Duration timeout);
  /// True when an instance serving a goal of ours went silent or shut down
  /// (see WaitForEnd), or, before any goal, every instance seen did.
  bool ServiceLost() const;
  /// Names of every service that announced itself on the domain so far.
  std::vector<std::string> SeenServices() const;
  /// Waits for the result sample (not for REJECTED goals).
  std::optional<GoalResult> WaitForResult(const GoalId& id, Duration timeout);
  /// Samples the wrapped deserializers dropped.
  std::uint64_t malformed_samples() const;

  /// Service instances announced on a domain (waits `listen` for
  /// announcements), by name then instance.
  static std::vector<ServiceDescription> ListServices(int domain_id, Duration listen,
                                                      const std::string& qos_profile_file = {},
                                                      const std::string& security_dir = {},
                                                      const TransportConfig& transport = {});

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tactex::dds
