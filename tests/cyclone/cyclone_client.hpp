#pragma once
// The Cyclone DDS test client's shared pieces: options, the domain and its
// endpoints, the native protocol's readers and writers, the checks and the
// helpers its modes share (tactex_cyclone_client.cpp: native and xcdr2 and
// main; cyclone_ros2.cpp: the ROS 2 face).
#include <dds/dds.h>
#include <openssl/sha.h>
#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "tactex_msgs.h"
#ifdef TACTEX_CYCLONE_WITH_ROS2
#include "tactex_ros2_dds.h"
#endif

namespace tactex_cyclone {


using Clock = std::chrono::steady_clock;

inline void Log(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  std::fputs("[cyclone] ", stdout);
  std::vfprintf(stdout, fmt, ap);
  std::fputc('\n', stdout);
  std::fflush(stdout);
  va_end(ap);
}

inline int failures = 0;  // checks failed so far
inline bool Check(bool ok, const char* fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (ok) {
    Log("ok: %s", buf);
  } else {
    ++failures;
    std::fprintf(stderr, "[cyclone] FAIL: %s\n", buf);
    std::fprintf(stdout, "[cyclone] FAIL: %s\n", buf);
    std::fflush(stdout);
  }
  return ok;
}

[[noreturn]] inline void Die(const char* what, dds_return_t rc) {
  std::fprintf(stderr, "[cyclone] DDS error: %s: %s\n", what, dds_strretcode(rc));
  std::exit(2);
}
inline dds_entity_t Ok(dds_entity_t e, const char* what) {
  if (e < 0) Die(what, e);
  return e;
}

struct Options {
  std::string mode;
  int domain = -1;
  std::string service;
  std::string client_id;
  int steps = 300;
  pid_t server_pid = 0;
  std::string dump_cloud;  ///< ros2: the last PointCloud2's points, one "x y z pad step" line each
  double timeout_s = 60;
  std::string expect_dispose = "any";
  std::string trace;  // Cyclone trace file (empty: none)
  bool unregister = true;  // unregister the goal instance once it ended (PROTOCOL.md, step 8)
};

// --- Cyclone configuration: this host only, unicast discovery over 127.0.0.1
// Fast DDS (tactex_participant_localhost: UDPv4 on 127.0.0.1 + shared memory)
// listens for SPDP on 127.0.0.1 at the well-known unicast ports of its
// participant index; Cyclone sends its SPDP there (Peer 127.0.0.1 = the ports
// of participant indices 0..MaxAutoParticipantIndex) and Fast DDS answers on
// the unicast locators Cyclone announces. Fast DDS's shared-memory locators
// are of a kind Cyclone does not know and ignores.
inline std::string CycloneConfig(const Options& o) {
  std::string xml =
      "<CycloneDDS><Domain id=\"any\">"
      "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
      "<AllowMulticast>false</AllowMulticast></General>"
      "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
      "<MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>"
      "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>";
  if (!o.trace.empty())
    xml += "<Tracing><Verbosity>finest</Verbosity><OutputFile>" + o.trace + "</OutputFile></Tracing>";
  xml += "</Domain></CycloneDDS>";
  return xml;
}

inline dds_qos_t* Qos(bool reliable, bool transient_local, int depth, dds_data_representation_id_t rep,
               dds_duration_t lifespan = DDS_INFINITY) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_MSECS(100));
  dds_qset_durability(q, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  if (lifespan != DDS_INFINITY) dds_qset_lifespan(q, lifespan);
  dds_qset_data_representation(q, 1, &rep);
  return q;
}

struct Dds {
  dds_entity_t participant = 0;
  explicit Dds(const Options& o) {
    const std::string cfg = CycloneConfig(o);
    Ok(dds_create_domain(static_cast<dds_domainid_t>(o.domain), cfg.c_str()), "dds_create_domain");
    participant = Ok(dds_create_participant(static_cast<dds_domainid_t>(o.domain), nullptr, nullptr),
                     "dds_create_participant");
  }
  ~Dds() { dds_delete(DDS_CYCLONEDDS_HANDLE); }
  dds_entity_t Topic(const dds_topic_descriptor_t* d, const std::string& name) {
    return Ok(dds_create_topic(participant, d, name.c_str(), nullptr, nullptr), name.c_str());
  }
  dds_entity_t Reader(dds_entity_t topic, dds_qos_t* q) {
    dds_entity_t r = Ok(dds_create_reader(participant, topic, q, nullptr), "dds_create_reader");
    dds_delete_qos(q);
    return r;
  }
  dds_entity_t Writer(dds_entity_t topic, dds_qos_t* q) {
    dds_entity_t w = Ok(dds_create_writer(participant, topic, q, nullptr), "dds_create_writer");
    dds_delete_qos(q);
    return w;
  }
};

// takes every sample (any state), loaned from the reader
template <class T, class F>
inline int TakeAll(dds_entity_t rd, F&& f) {
  int total = 0;
  for (;;) {
    void* buf[64] = {nullptr};
    dds_sample_info_t si[64];
    const dds_return_t n = dds_take(rd, buf, si, 64, 64);
    if (n < 0) Die("dds_take", n);
    for (int i = 0; i < n; ++i) f(*static_cast<const T*>(buf[i]), si[i]);
    if (n > 0) dds_return_loan(rd, buf, n);
    total += n;
    if (n < 64) return total;
  }
}

inline uint32_t Matched(dds_entity_t e, bool writer) {
  if (writer) {
    dds_publication_matched_status_t s;
    if (dds_get_publication_matched_status(e, &s) < 0) return 0;
    return s.current_count;
  }
  dds_subscription_matched_status_t s;
  if (dds_get_subscription_matched_status(e, &s) < 0) return 0;
  return s.current_count;
}

inline bool Eventually(double seconds, const std::function<bool()>& pred, int poll_ms = 5) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(poll_ms));
  }
  return pred();
}

inline std::string Hex(const uint8_t* p, size_t n) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < n; ++i) {
    s += d[p[i] >> 4];
    s += d[p[i] & 15];
  }
  return s;
}

inline void RandomBytes(uint8_t* p, size_t n) {
  std::ifstream f("/dev/urandom", std::ios::binary);
  f.read(reinterpret_cast<char*>(p), static_cast<std::streamsize>(n));
  if (!f) Die("reading /dev/urandom", DDS_RETCODE_ERROR);
}

// UUID v4
inline void NewGoalId(uint8_t id[16]) {
  RandomBytes(id, 16);
  id[6] = static_cast<uint8_t>((id[6] & 0x0f) | 0x40);
  id[8] = static_cast<uint8_t>((id[8] & 0x3f) | 0x80);
}

inline void CopyStr(char* dst, size_t cap, const std::string& s) {
  std::snprintf(dst, cap, "%s", s.c_str());
}

inline const char* StateName(int s) {
  static const char* n[] = {"ACCEPTED", "EXECUTING", "CANCELING", "SUCCEEDED", "CANCELED", "ABORTED", "REJECTED"};
  return s >= 0 && s <= 6 ? n[s] : "?";
}
inline const char* InstanceStateName(dds_instance_state_t s) {
  switch (s) {
    case DDS_IST_ALIVE: return "ALIVE";
    case DDS_IST_NOT_ALIVE_DISPOSED: return "NOT_ALIVE_DISPOSED";
    case DDS_IST_NOT_ALIVE_NO_WRITERS: return "NOT_ALIVE_NO_WRITERS";
  }
  return "?";
}

inline std::string TopicName(const Options& o, const char* suffix) { return "tactex/" + o.service + "/" + suffix; }

// --- the native protocol's endpoints (docs/PROTOCOL.md, topic and QoS tables)
struct Native {
  Dds& dds;
  const Options& o;
  dds_entity_t services_rd, goal_wr, command_wr, status_rd, progress_rd, cloud_rd, result_rd;
  Native(Dds& d, const Options& opt, dds_data_representation_id_t goal_rep) : dds(d), o(opt) {
    const auto x1 = DDS_DATA_REPRESENTATION_XCDR1;
    services_rd = dds.Reader(dds.Topic(&tactex_msg_ServiceInfo_desc, "tactex/services"), Qos(true, true, 1, x1));
    goal_wr = dds.Writer(dds.Topic(&tactex_msg_GoalRequest_desc, TopicName(o, "goal")),
                         Qos(true, true, 1, goal_rep, DDS_SECS(60)));
    command_wr = dds.Writer(dds.Topic(&tactex_msg_GoalCommand_desc, TopicName(o, "command")),
                            Qos(true, true, 64, x1, DDS_SECS(30)));
    status_rd = dds.Reader(dds.Topic(&tactex_msg_GoalStatus_desc, TopicName(o, "status")), Qos(true, true, 1024, x1));
    progress_rd =
        dds.Reader(dds.Topic(&tactex_msg_Progress_desc, TopicName(o, "progress")), Qos(false, false, 16, x1));
    cloud_rd = dds.Reader(dds.Topic(&tactex_msg_CloudChunk_desc, TopicName(o, "cloud")), Qos(true, true, 2048, x1));
    result_rd = dds.Reader(dds.Topic(&tactex_msg_Result_desc, TopicName(o, "result")), Qos(true, true, 32, x1));
  }

  struct Instance {
    std::string name, instance;
    int pid = 0;
    dds_instance_handle_t handle = 0;
  };
  std::map<dds_instance_handle_t, Instance> instances;
  std::map<dds_instance_handle_t, std::vector<std::string>> state_log;  // instance states seen, in order
  int invalid_samples = 0;
  std::map<dds_instance_handle_t, Clock::time_point> stopping;  // when its serving=false sample came

  void PollServices() {
    TakeAll<tactex_msg_ServiceInfo>(services_rd, [&](const tactex_msg_ServiceInfo& s, const dds_sample_info_t& si) {
      auto& log = state_log[si.instance_handle];
      const std::string st = InstanceStateName(si.instance_state);
      if (log.empty() || log.back() != st) {
        log.push_back(st);
        Log("ServiceInfo instance %llx: %s (valid_data %d)", static_cast<unsigned long long>(si.instance_handle),
            st.c_str(), si.valid_data ? 1 : 0);
      }
      if (!si.valid_data) {
        ++invalid_samples;
        return;
      }
      if (!s.serving && !stopping.count(si.instance_handle)) {
        stopping[si.instance_handle] = Clock::now();
        Log("ServiceInfo instance %llx: serving false (its last announcement)",
            static_cast<unsigned long long>(si.instance_handle));
      }
      Instance& i = instances[si.instance_handle];
      if (i.instance.empty())
        Log("ServiceInfo name=%s instance=%s backend=%s max_concurrent=%d pid=%d host=%s", s.name, s.instance,
            s.backend, s.max_concurrent_goals, s.pid, s.host);
      i = Instance{s.name, s.instance, s.pid, si.instance_handle};
    });
  }
  const Instance* Find() const {
    for (auto& [h, i] : instances)
      if (i.name == o.service && (o.server_pid == 0 || i.pid == o.server_pid)) return &i;
    return nullptr;
  }

  tactex_msg_GoalRequest Goal(const uint8_t id[16], const std::string& instance, const uint8_t secret[16]) const {
    tactex_msg_GoalRequest g;
    std::memset(&g, 0, sizeof g);
    std::memcpy(g.goal_id, id, 16);
    CopyStr(g.service, sizeof g.service, o.service);
    CopyStr(g.instance, sizeof g.instance, instance);
    CopyStr(g.client_id, sizeof g.client_id, o.client_id);
    // cancel token T = SHA-256(S || G)[0..16], owner_digest = SHA-256(T)
    uint8_t sg[32], h[32];
    std::memcpy(sg, secret, 16);
    std::memcpy(sg + 16, id, 16);
    SHA256(sg, 32, h);
    SHA256(h, 16, g.owner_digest);
    g.has_estimate = false;
    g.has_scene = true;
    g.scene.kind = 0;  // sphere
    g.scene.radius = 0.05;
    g.scene.position = {0.38, 0.0, 0.27};
    g.scene.mesh_scale = 1.0;
    CopyStr(g.scene_name, sizeof g.scene_name, "sphere_r50_close");
    g.params._length = 0;
    g.params._maximum = 0;
    g.params._buffer = nullptr;
    g.params._release = false;
    g.max_steps = o.steps;
    return g;
  }
};

struct Point {
  float x, y, z, nx, ny, nz;
  bool has_normal;
  int16_t pad;
  int32_t step;
};

// the goal's Result, copied out of the loan
struct ResultCopy {
  bool got = false;
  int state = -1, code = -1, contacts = -1, steps = -1;
  uint32_t cloud_chunks = 0;
  std::string message, instance;
  std::vector<Point> cloud;
  std::string arrays_error;
};

inline ResultCopy CopyResult(const tactex_msg_Result& r) {
  ResultCopy c;
  c.got = true;
  c.state = r.state;
  c.code = r.code;
  c.contacts = r.contacts;
  c.steps = r.steps;
  c.cloud_chunks = r.cloud_chunks;
  c.message = r.message;
  c.instance = r.instance;
  const auto& a = r.cloud;
  const uint32_t n = a.has_normal._length;
  if (a.xyz._length != 3 * n || a.normals._length != 3 * n || a.pad._length != n || a.step._length != n) {
    c.arrays_error = "cloud arrays of unequal lengths: xyz " + std::to_string(a.xyz._length) + " normals " +
                     std::to_string(a.normals._length) + " has_normal " + std::to_string(n) + " pad " +
                     std::to_string(a.pad._length) + " step " + std::to_string(a.step._length);
    return c;
  }
  for (uint32_t i = 0; i < n; ++i)
    c.cloud.push_back(Point{a.xyz._buffer[3 * i], a.xyz._buffer[3 * i + 1], a.xyz._buffer[3 * i + 2],
                            a.normals._buffer[3 * i], a.normals._buffer[3 * i + 1], a.normals._buffer[3 * i + 2],
                            a.has_normal._buffer[i] != 0, a.pad._buffer[i], a.step._buffer[i]});
  return c;
}

inline bool SameId(const uint8_t* a, const uint8_t* b) { return std::memcmp(a, b, 16) == 0; }

// waits for the service's ServiceInfo (its instance id) and the matches the
// client needs before it writes a goal
inline const Native::Instance* Discover(Native& n, double timeout_s) {
  const Native::Instance* inst = nullptr;
  const auto t0 = Clock::now();
  const bool found = Eventually(timeout_s, [&] {
    n.PollServices();
    return (inst = n.Find()) != nullptr;
  });
  if (!Check(found, "discovered ServiceInfo of service '%s'%s within %.0f s", n.o.service.c_str(),
             n.o.server_pid ? (" pid " + std::to_string(n.o.server_pid)).c_str() : "", timeout_s))
    return nullptr;
  Log("RESULT discovery_s=%.3f", std::chrono::duration<double>(Clock::now() - t0).count());
  Log("RESULT instance=%s", inst->instance.c_str());
  return inst;
}

// SIGINT to the server, then what this reader sees of its ServiceInfo instance
inline int WatchDisposal(Native& n, const Native::Instance& inst, const Options& o) {
  const pid_t pid = o.server_pid ? o.server_pid : inst.pid;
  Check(inst.pid == pid, "ServiceInfo.pid %d is the server's pid %d", inst.pid, pid);
  n.PollServices();
  Log("stopping the server cleanly: SIGINT to pid %d", pid);
  if (kill(pid, SIGINT) != 0) {
    Check(false, "kill(%d, SIGINT) failed", pid);
    return 1;
  }
  const auto t_int = Clock::now();
  double not_alive_s = -1;
  const dds_instance_handle_t h = inst.handle;
  std::string final_state;
  Eventually(15, [&] {
    n.PollServices();
    const auto& log = n.state_log[h];
    if (!log.empty() && log.back() != "ALIVE") {
      final_state = log.back();
      if (not_alive_s < 0) not_alive_s = std::chrono::duration<double>(Clock::now() - t_int).count();
    }
    // the dispose comes before the writer's end: once the instance is not
    // alive, all the service's writer sent has been processed
    return !final_state.empty();
  }, 20);
  // (1 s more for a state change still in the reader's queue)
  if (final_state != "NOT_ALIVE_DISPOSED")
    Eventually(1, [&] {
      n.PollServices();
      const auto& log = n.state_log[h];
      if (!log.empty()) final_state = log.back();
      return final_state == "NOT_ALIVE_DISPOSED";
    }, 20);
  std::string seq;
  for (auto& s : n.state_log[h]) seq += (seq.empty() ? "" : ",") + s;
  bool saw_disposed = false;
  for (auto& s : n.state_log[h]) saw_disposed |= s == "NOT_ALIVE_DISPOSED";
  Log("RESULT serviceinfo_states=%s", seq.c_str());
  Log("RESULT serviceinfo_disposed=%d", saw_disposed ? 1 : 0);
  Log("RESULT serviceinfo_final=%s", final_state.empty() ? "ALIVE" : final_state.c_str());
  Log("RESULT serviceinfo_instances=%zu", n.state_log.size());
  Log("RESULT serviceinfo_not_alive_after_s=%.3f", not_alive_s);
  // what every vendor decodes: the last announcement says serving false
  const bool stopped = n.stopping.count(h) > 0;
  const double stopped_s = stopped ? std::chrono::duration<double>(n.stopping[h] - t_int).count() : -1.0;
  Log("RESULT serviceinfo_serving_false=%d after_s=%.3f", stopped ? 1 : 0, stopped_s);
  Check(stopped, "the service's last ServiceInfo (serving false) arrived after SIGINT");
  Check(!stopped || not_alive_s < 0 || stopped_s <= not_alive_s,
        "it came before the instance went not alive (%.3f s against %.3f s)", stopped_s, not_alive_s);
  if (o.expect_dispose == "disposed")
    Check(saw_disposed, "Cyclone saw the ServiceInfo instance NOT_ALIVE_DISPOSED after SIGINT (states: %s)", seq.c_str());
  else if (o.expect_dispose == "no_writers")
    Check(!saw_disposed && final_state == "NOT_ALIVE_NO_WRITERS",
          "Cyclone saw the ServiceInfo instance go NOT_ALIVE_NO_WRITERS, not DISPOSED, after SIGINT (states: %s)",
          seq.c_str());
  else
    Check(!final_state.empty() && final_state != "ALIVE", "the ServiceInfo instance went not alive (states: %s)",
          seq.c_str());
  // no instance other than the service's own appeared (a dispose decoded
  // from a wrong key would make a new instance)
  Check(n.state_log.size() == 1, "one ServiceInfo instance in the reader (%zu)", n.state_log.size());
  return 0;
}

// the modes, each returning the exit status (0: every check passed)
int RunNative(const Options& o);
int RunXcdr2(const Options& o);
#ifdef TACTEX_CYCLONE_WITH_ROS2
int RunRos2(const Options& o);
#endif

}  // namespace tactex_cyclone
