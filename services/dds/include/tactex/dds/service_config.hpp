#pragma once

#include <string>
#include <vector>

#include "tactex/dds/transport.hpp"

namespace tactex::dds {

/// Configuration of one ExplorationService, from YAML and the command line.
struct ServiceConfig {
  std::string service_name = "tactex";  ///< clients address the service by it
  int domain_id = 0;                    ///< DDS domain, 0..232
  std::string backend = "sim";          ///< plugin name
  std::string backend_options_yaml;     ///< passed to the backend verbatim
  std::vector<std::string> plugin_paths;  ///< extra plugin search paths
  std::string urdf_path;                ///< hand model; empty: the shipped model
  std::string qos_profile_file;         ///< Fast DDS XML; empty: the shipped profile
  std::vector<std::string> mesh_dirs;   ///< meshes must lie here; empty: models/
  int max_concurrent_goals = 2;         ///< goals running at once, 1..64
  int max_queued_goals = 8;             ///< waiting goals beyond those, 0..1024
  int default_steps = 2500;             ///< step budget when a goal names none
  int max_steps = 100000;               ///< largest step budget accepted
  double result_retention_s = 3600.0;   ///< results kept after a goal ends [s], >= 1
  int max_retained_goals = 256;         ///< ended goals kept for late joiners
  int max_attractive_sources = 20000;   ///< grid size limit (memory)
  double max_object_extent = 2.0;       ///< largest estimate/scene extent [m]
  double control_period_s = 0.04;       ///< T [s]
  bool evaluate_quality = true;         ///< compute coverage etc. when ground truth exists
  /// the ROS 2 face (docs/PROTOCOL.md "ROS 2 face"): the Explore action, the
  /// contact cloud as PointCloud2, /joint_states, reconfiguration events; off
  /// with DDS Security (ROS 2 nodes have no tactex certificates)
  bool ros2_face = true;
  /// /joint_states at most once per interval [ms] of wall time (0: every
  /// control period); for simulations far faster than real time
  double ros2_joint_states_min_interval_ms = 0.0;
  /// Live progress of a goal goes on the wire at most once per this interval
  /// [ms], 0..1000, 0 = every step; the first and the last step always go,
  /// and the result keeps every step's row. At the paper's 40 ms period every
  /// step goes; a simulation running faster than real time is decimated, so
  /// each progress reader (live or stalled) costs the control loop one send
  /// per interval instead of one per step (docs/BENCHMARKS.md).
  double progress_min_interval_ms = 2.0;
  /// Resident free heap the publisher keeps for the next result's payload
  /// [MiB], 0..1024 (grows to 1.25x the last result); 0 off. Nonzero sets
  /// glibc's mmap threshold (32 MiB) and trim threshold (128 MiB) process-wide.
  int result_warm_reserve_mb = 8;
  /// Where a running goal's backend lives: "process" (default) runs each goal
  /// in its own worker process (tactex-goal-worker), so a backend that
  /// crashes, aborts or hangs ends only its goal (ABORTED backend_crash /
  /// backend_timeout) and no mutable state (ODE's globals among it) is shared
  /// between goals; "thread" runs it on a thread of the service process
  /// (no start-up cost, no containment: docs/ARCHITECTURE.md).
  std::string goal_isolation = "process";
  /// Watchdog: a control period (one backend Advance) that takes longer
  /// aborts the goal as backend_timeout [s], in [0.1, 3600]. process mode only.
  double backend_step_timeout_s = 5.0;
  /// Deadline for a goal's start (worker start, backend configure and
  /// activate) and for its end (quality evaluation, result) [s], in [1, 3600].
  double backend_start_timeout_s = 60.0;
  /// The worker program; empty: the one built or installed with this library.
  std::string worker_executable;
  /// What happens to a client's unfinished goals when its DDS participant
  /// leaves the domain (shut down, or its 3 s lease ran out: killed or cut
  /// off): "cancel" (default: queued ones end CANCELED, running ones are
  /// canceled) or "keep" (they run to the end: fire and forget).
  std::string client_lost_policy = "cancel";
  /// Durable memory of goals (an SQLite file <state_dir>/<service_name>.sqlite):
  /// every accepted goal id and each goal's final state and result, bounded
  /// like the retention (max_retained_goals, result_retention_s). A restarted
  /// service never runs a goal it accepted before; one that was alive when it
  /// stopped ends ABORTED service_restart. Empty: off (tactex-server defaults
  /// to $XDG_STATE_HOME/tactex, else ~/.local/state/tactex).
  std::string state_dir;
  /// Quotas per client id: goals of one client running at once, 0..64, and
  /// waiting, 0..1024; 0 = no limit beyond the service's. A goal over a quota
  /// is REJECTED quota, the limit named; a client at its running quota waits
  /// in the queue while others' goals start.
  int max_running_goals_per_client = 0;
  int max_queued_goals_per_client = 0;
  /// DDS Security: a directory made by scripts/make_security.sh for this
  /// participant (identity_ca.pem, permissions_ca.pem, cert.pem, key.pem,
  /// governance.p7s, permissions.p7s): authentication (builtin.PKI-DH),
  /// access control (builtin.Access-Permissions), encryption
  /// (builtin.AES-GCM-GMAC), and each goal's client id must be its sender's
  /// certificate CN. Empty: off, and anyone on the domain can join.
  std::string security_dir;
  /// How the service's participant reaches clients: keys `dds_transport`
  /// (auto | udp | localhost) and `discovery_server` (HOST:PORT[;...]);
  /// see TransportConfig. Between hosts: udp, with a discovery server where
  /// the network has no multicast or many participants.
  TransportConfig transport;
  /// Throws std::invalid_argument naming the field and the allowed range.
  void Validate() const;
};

/// Parses a YAML service config (keys as the fields above); unknown keys
/// throw std::invalid_argument. Fields missing from the file keep `base`.
ServiceConfig LoadServiceConfig(const std::string& path, ServiceConfig base = {});
ServiceConfig ParseServiceConfig(const std::string& yaml_text, ServiceConfig base = {});
/// Every field as YAML that ParseServiceConfig reads back to the same config.
std::string ToYaml(const ServiceConfig& config);

/// The shipped files, found by hal::FindResource (tactex/hal/resources.hpp;
/// the source and build trees for a build-tree library, the install prefix
/// otherwise); each throws std::runtime_error naming the paths tried.
/// The QoS profile: $TACTEX_QOS_PROFILE (a file), else config/tactex_qos.xml.
std::string DefaultQosProfileFile();
/// models/tactex_hand.urdf.
std::string DefaultUrdfFile();
/// The directory of DefaultUrdfFile() (meshes lie under it).
std::string DefaultModelDir();
/// tactex-goal-worker: $TACTEX_GOAL_WORKER (a file), else the worker directory's.
std::string DefaultWorkerExecutable();

}  // namespace tactex::dds
