#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tactex/dds/protocol.hpp"

namespace tactex::dds {

struct ClientConfig {
  int domain_id = 0;
  std::string service_name = "tactex";  ///< the service addressed
  std::string client_id;                ///< empty: a fresh UUID
  std::string qos_profile_file;         ///< empty: the shipped profile
  /// The service announces itself at least once a second; silent this long
  /// [ms] (or disposed: it shut down) while a goal of ours has not ended,
  /// WaitForEnd answers ABORTED service_lost. 500..600000.
  int service_lost_after_ms = 3000;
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

/// A client of one named service. Thread-safe.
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
  /// True once the service announced itself and its goal reader matched ours.
  bool WaitForService(Duration timeout);
  /// Publishes the goal (id assigned if zero) and returns its id. The answer
  /// (ACCEPTED or REJECTED) arrives as status. Throws std::invalid_argument
  /// for strings longer than the wire carries (scene_name, parameter names:
  /// 63; mesh_path: 255) or more than 64 parameter overrides.
  GoalId SendGoal(GoalSpec goal);
  /// Cancels one goal / every goal of this client.
  void Cancel(const GoalId& id);
  void CancelAll();
  /// Latest status seen for the goal (waits up to timeout for a first one).
  /// A client that joins after the goal ran receives the status topic's kept
  /// history of the goal (its last states, oldest first), so its first answer
  /// can be an earlier state; WaitForEnd gives the final one.
  std::optional<GoalStatusInfo> GetStatus(const GoalId& id, Duration timeout);
  /// Waits for a terminal status (REJECTED included). When the service is
  /// lost (ClientConfig::service_lost_after_ms) before a goal this client sent
  /// has ended, answers ABORTED with ReasonCode::kServiceLost (made here, not
  /// by the service; later calls give the same answer).
  std::optional<GoalStatusInfo> WaitForEnd(const GoalId& id, Duration timeout);
  /// True when the service went silent or shut down (see WaitForEnd).
  bool ServiceLost() const;
  /// Names of every service that announced itself on the domain so far.
  std::vector<std::string> SeenServices() const;
  /// Waits for the result sample (not for REJECTED goals).
  std::optional<GoalResult> WaitForResult(const GoalId& id, Duration timeout);
  /// Samples the wrapped deserializers dropped.
  std::uint64_t malformed_samples() const;

  /// Services announced on a domain (waits `listen` for announcements).
  static std::vector<ServiceDescription> ListServices(int domain_id, Duration listen,
                                                      const std::string& qos_profile_file = {});

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tactex::dds
