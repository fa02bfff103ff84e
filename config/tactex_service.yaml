# tactex-server configuration (all keys optional; command line wins).
service_name: tactex          # clients address the service by this name
domain_id: 0
backend: sim                  # plugin: sim | stub
backend_options: {}           # backend-specific (stub: {time_scale: 0} runs unpaced)
max_concurrent_goals: 2       # goals running at once, each in its own backend instance
goal_isolation: process       # each running goal in its own worker process (thread: in this process, no containment)
backend_step_timeout_s: 5     # watchdog: a control period taking longer aborts the goal (backend_timeout)
backend_start_timeout_s: 60   # worker start + backend configure, and the goal's end (evaluation), at most
client_lost_policy: cancel    # a client gone (shut down, or silent for 3 s): cancel its goals | keep them running
# state_dir: /var/lib/tactex  # goal ids, final states, results (SQLite); tactex-server: ~/.local/state/tactex
max_queued_goals: 8           # beyond that: REJECTED queue_full
max_running_goals_per_client: 0   # quota per client id (0: none); over it: REJECTED quota
max_queued_goals_per_client: 0
dds_transport: auto           # auto: shared memory on this host + UDPv4 | udp: UDPv4 only (hosts on one network) | localhost
discovery_server: ""          # Fast DDS Discovery Server(s) HOST:PORT[;HOST:PORT] (fastdds discovery); empty: multicast discovery
# security: /etc/tactex/security/service   # DDS Security (scripts/make_security.sh); off: open to the domain
default_steps: 2500           # paper V: 2500 steps of T = 0.04 s
max_steps: 100000
result_retention_s: 3600      # results kept for late joiners, from the goal's end
max_retained_goals: 256
max_attractive_sources: 20000
max_object_extent: 2.0        # [m]
control_period_s: 0.04        # T [s]
ros2_face: true               # ROS 2 face: Explore action, PointCloud2 contacts, /joint_states (docs/PROTOCOL.md)
ros2_joint_states_min_interval_ms: 0   # /joint_states at most once per interval (0: every control period)
evaluate_quality: true        # coverage / error against the simulation's ground truth
result_warm_reserve_mb: 8     # resident heap kept for the next result's payload (0: off); docs/BENCHMARKS.md
progress_min_interval_ms: 2   # live progress at most once per interval (0: every step); the result keeps every row
# qos_profile_file: /usr/share/tactex/config/tactex_qos.xml
# mesh_dirs: [/usr/share/tactex/models]
