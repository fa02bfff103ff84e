// A second-vendor client of tactex-server: Cyclone DDS 0.10 (C API, types
// from idlc), without any tactex or Fast DDS code. It speaks the native
// protocol of docs/PROTOCOL.md and, when built with the ROS 2 face's IDL,
// the ROS 2 face (rmw_fastrtps naming: rq/ rr/ rt/ topics, dds_ types).
//
//   tactex_cyclone_client native --domain D --service S [--steps N]
//       [--server-pid P] [--expect-dispose disposed|no_writers|any]
//   tactex_cyclone_client xcdr2 --domain D --service S [--server-pid P]
//   tactex_cyclone_client ros2 --domain D --service S [--steps N] [--server-pid P]
//
// Exit 0: every check passed; 1: a check failed ("FAIL: ..." on stderr);
// 2: bad usage or a DDS call failed. Every line it prints starts with
// "[cyclone]"; results are "RESULT key=value" lines the test driver reads.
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

namespace {

using Clock = std::chrono::steady_clock;

void Log(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  std::fputs("[cyclone] ", stdout);
  std::vfprintf(stdout, fmt, ap);
  std::fputc('\n', stdout);
  std::fflush(stdout);
  va_end(ap);
}

int failures = 0;
bool Check(bool ok, const char* fmt, ...) {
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

[[noreturn]] void Die(const char* what, dds_return_t rc) {
  std::fprintf(stderr, "[cyclone] DDS error: %s: %s\n", what, dds_strretcode(rc));
  std::exit(2);
}
dds_entity_t Ok(dds_entity_t e, const char* what) {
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
std::string CycloneConfig(const Options& o) {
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

dds_qos_t* Qos(bool reliable, bool transient_local, int depth, dds_data_representation_id_t rep,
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
int TakeAll(dds_entity_t rd, F&& f) {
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

uint32_t Matched(dds_entity_t e, bool writer) {
  if (writer) {
    dds_publication_matched_status_t s;
    if (dds_get_publication_matched_status(e, &s) < 0) return 0;
    return s.current_count;
  }
  dds_subscription_matched_status_t s;
  if (dds_get_subscription_matched_status(e, &s) < 0) return 0;
  return s.current_count;
}

bool Eventually(double seconds, const std::function<bool()>& pred, int poll_ms = 5) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(poll_ms));
  }
  return pred();
}

std::string Hex(const uint8_t* p, size_t n) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < n; ++i) {
    s += d[p[i] >> 4];
    s += d[p[i] & 15];
  }
  return s;
}

void RandomBytes(uint8_t* p, size_t n) {
  std::ifstream f("/dev/urandom", std::ios::binary);
  f.read(reinterpret_cast<char*>(p), static_cast<std::streamsize>(n));
  if (!f) Die("reading /dev/urandom", DDS_RETCODE_ERROR);
}

// UUID v4
void NewGoalId(uint8_t id[16]) {
  RandomBytes(id, 16);
  id[6] = static_cast<uint8_t>((id[6] & 0x0f) | 0x40);
  id[8] = static_cast<uint8_t>((id[8] & 0x3f) | 0x80);
}

void CopyStr(char* dst, size_t cap, const std::string& s) {
  std::snprintf(dst, cap, "%s", s.c_str());
}

const char* StateName(int s) {
  static const char* n[] = {"ACCEPTED", "EXECUTING", "CANCELING", "SUCCEEDED", "CANCELED", "ABORTED", "REJECTED"};
  return s >= 0 && s <= 6 ? n[s] : "?";
}
const char* InstanceStateName(dds_instance_state_t s) {
  switch (s) {
    case DDS_IST_ALIVE: return "ALIVE";
    case DDS_IST_NOT_ALIVE_DISPOSED: return "NOT_ALIVE_DISPOSED";
    case DDS_IST_NOT_ALIVE_NO_WRITERS: return "NOT_ALIVE_NO_WRITERS";
  }
  return "?";
}

std::string TopicName(const Options& o, const char* suffix) { return "tactex/" + o.service + "/" + suffix; }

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

ResultCopy CopyResult(const tactex_msg_Result& r) {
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

bool SameId(const uint8_t* a, const uint8_t* b) { return std::memcmp(a, b, 16) == 0; }

// waits for the service's ServiceInfo (its instance id) and the matches the
// client needs before it writes a goal
const Native::Instance* Discover(Native& n, double timeout_s) {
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
int WatchDisposal(Native& n, const Native::Instance& inst, const Options& o) {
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

int RunNative(const Options& o) {
  Dds dds(o);
  Native n(dds, o, DDS_DATA_REPRESENTATION_XCDR1);
  const Native::Instance* inst = Discover(n, 20);
  if (!inst) return 1;
  const Native::Instance service = *inst;
  if (!Check(Eventually(20, [&] {
               return Matched(n.goal_wr, true) > 0 && Matched(n.status_rd, false) > 0 &&
                      Matched(n.cloud_rd, false) > 0 && Matched(n.result_rd, false) > 0 &&
                      Matched(n.progress_rd, false) > 0;
             }),
             "goal writer and status/progress/cloud/result readers matched the service's endpoints"))
    return 1;

  uint8_t id[16], secret[16];
  NewGoalId(id);
  RandomBytes(secret, 16);
  tactex_msg_GoalRequest g = n.Goal(id, service.instance, secret);
  Log("writing GoalRequest %s to instance %s (client_id %s, %d steps, XCDR1)", Hex(id, 16).c_str(),
      service.instance.c_str(), o.client_id.c_str(), o.steps);
  const auto t0 = Clock::now();
  if (dds_return_t rc = dds_write(n.goal_wr, &g); rc < 0) Die("dds_write GoalRequest", rc);

  std::vector<std::pair<int, uint32_t>> states;  // (state, revision), state changes only
  int progress = 0, last_step = -1, foreign = 0;
  std::map<uint32_t, std::vector<Point>> chunks;
  std::map<uint32_t, uint32_t> first_index;
  ResultCopy result;
  bool ended = false, result_before_end = false;
  auto mine = [&](const uint8_t* gid, const char* cid) {
    const bool m = SameId(gid, id) && o.client_id == cid;  // the client filters on client_id itself
    if (!m) ++foreign;
    return m;
  };
  auto poll = [&] {
    TakeAll<tactex_msg_Result>(n.result_rd, [&](const tactex_msg_Result& r, const dds_sample_info_t& si) {
      if (!si.valid_data || !mine(r.goal_id, r.client_id)) return;
      result = CopyResult(r);
      Log("Result state %s message '%s' steps %d contacts %d cloud_chunks %u cloud %zu points", StateName(r.state),
          r.message, r.steps, r.contacts, r.cloud_chunks, result.cloud.size());
    });
    TakeAll<tactex_msg_Progress>(n.progress_rd, [&](const tactex_msg_Progress& p, const dds_sample_info_t& si) {
      if (!si.valid_data || !mine(p.goal_id, p.client_id)) return;
      ++progress;
      last_step = std::max(last_step, static_cast<int>(p.step));
    });
    TakeAll<tactex_msg_CloudChunk>(n.cloud_rd, [&](const tactex_msg_CloudChunk& c, const dds_sample_info_t& si) {
      if (!si.valid_data || !mine(c.goal_id, c.client_id)) return;
      auto& v = chunks[c.seq];
      first_index[c.seq] = c.first_index;
      for (uint32_t i = 0; i < c.points._length; ++i) {
        const auto& p = c.points._buffer[i];
        v.push_back(Point{p.x, p.y, p.z, p.nx, p.ny, p.nz, p.has_normal, p.pad, p.step});
      }
    });
    TakeAll<tactex_msg_GoalStatus>(n.status_rd, [&](const tactex_msg_GoalStatus& s, const dds_sample_info_t& si) {
      if (!si.valid_data || !mine(s.goal_id, s.client_id) || s.reply) return;
      Log("GoalStatus %s revision %u code %u message '%s'", StateName(s.state), s.revision, s.code, s.message);
      states.emplace_back(s.state, s.revision);
      if (s.state >= 3) {
        ended = true;
        result_before_end = result.got;
      }
    });
  };
  // the Result is written before the end state; after the end state wait a
  // little for a Result that might still be in flight, then stop
  Eventually(o.timeout_s, [&] {
    poll();
    return ended && result.got;
  }, 2);
  if (ended && !result.got) Eventually(3, [&] { poll(); return result.got; });
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  Log("RESULT goal_wall_s=%.3f", wall);
  Log("RESULT progress_samples=%d last_progress_step=%d", progress, last_step);
  Log("RESULT foreign_samples=%d", foreign);

  // the state machine
  std::string seq;
  for (auto& [s, r] : states) seq += std::string(seq.empty() ? "" : ",") + StateName(s) + "/" + std::to_string(r);
  Log("RESULT states=%s", seq.c_str());
  Check(!states.empty() && states.back().first == 3, "the goal ended SUCCEEDED (states %s)", seq.c_str());
  bool forward = true;
  for (size_t i = 1; i < states.size(); ++i)
    forward &= states[i].second > states[i - 1].second && states[i].first >= states[i - 1].first;
  Check(forward, "revisions grow and states only go forward (%s)", seq.c_str());
  Check(result.got, "the goal's Result arrived");
  // PROTOCOL.md: the Result is *written* before the end state; it goes out
  // through an ASYNCHRONOUS writer, the status through a SYNCHRONOUS one, so
  // its arrival before the end state is not promised: reported, not checked
  Log("RESULT result_before_end_state=%d", result_before_end ? 1 : 0);
  Check(progress > 0, "Progress samples arrived (%d, last step %d)", progress, last_step);
  if (!result.got) return 1;
  Check(result.arrays_error.empty(), "Result cloud arrays have equal lengths %s", result.arrays_error.c_str());
  Check(result.state == 3 && result.code == 0, "Result.state %d (SUCCEEDED) code %d", result.state, result.code);
  Check(result.instance == service.instance, "Result.instance is the addressed instance");
  Check(result.steps == o.steps, "Result.steps %d == the goal's max_steps %d (message '%s')", result.steps, o.steps,
        result.message.c_str());

  // the chunks: seq 0.. without gaps, first_index = points so far
  std::vector<Point> concat;
  bool contiguous = true;
  uint32_t expect_seq = 0;
  for (auto& [s, pts] : chunks) {
    contiguous &= s == expect_seq++ && first_index[s] == concat.size();
    concat.insert(concat.end(), pts.begin(), pts.end());
  }
  Log("RESULT cloud_chunks=%zu chunk_points=%zu result_points=%zu result_contacts=%d", chunks.size(), concat.size(),
      result.cloud.size(), result.contacts);
  Check(contiguous, "CloudChunk seq 0..%zu contiguous, first_index = points before", chunks.size());
  Check(chunks.size() == result.cloud_chunks, "chunks received %zu == Result.cloud_chunks %u", chunks.size(),
        result.cloud_chunks);
  Check(result.contacts == static_cast<int>(result.cloud.size()), "Result.contacts %d == points in Result.cloud %zu",
        result.contacts, result.cloud.size());
  Check(result.contacts > 0, "the stub goal made contacts (%d)", result.contacts);
  bool same = concat.size() == result.cloud.size();
  size_t first_diff = 0;
  for (size_t i = 0; same && i < concat.size(); ++i) {
    const Point& a = concat[i];
    const Point& b = result.cloud[i];
    same = a.x == b.x && a.y == b.y && a.z == b.z && a.has_normal == b.has_normal && a.pad == b.pad &&
           a.step == b.step && (!a.has_normal || (a.nx == b.nx && a.ny == b.ny && a.nz == b.nz));
    if (!same) first_diff = i;
  }
  Check(same, "Result.cloud equals the concatenated CloudChunks point for point (float equality)%s",
        same ? "" : (" (first difference at " + std::to_string(first_diff) + ")").c_str());

  // clean up as the reference client does
  if (o.unregister) {
    const dds_return_t urc = dds_unregister_instance(n.goal_wr, &g);
    Check(urc == 0, "unregistered the goal's GoalRequest instance (%s)", dds_strretcode(urc));
  }
  WatchDisposal(n, service, o);
  return failures ? 1 : 0;
}

// An XCDR2-only goal writer. Fast DDS 2.9.1 would match it and drop its
// samples (PROTOCOL.md); what does Cyclone do against the service's reader?
int RunXcdr2(const Options& o) {
  Dds dds(o);
  Native n(dds, o, DDS_DATA_REPRESENTATION_XCDR2);
  const Native::Instance* inst = Discover(n, 20);
  if (!inst) return 1;
  const Native::Instance service = *inst;
  Check(Eventually(20, [&] { return Matched(n.status_rd, false) > 0; }), "the XCDR1 status reader matched");
  // the goal writer: either it matches (Fast DDS's behaviour towards an
  // XCDR2 writer) or Cyclone itself finds the QoS incompatible
  dds_offered_incompatible_qos_status_t inc{};
  Eventually(8, [&] {
    dds_get_offered_incompatible_qos_status(n.goal_wr, &inc);
    return Matched(n.goal_wr, true) > 0 || inc.total_count > 0;
  });
  // give a late match a moment more, so "incompatible" is not a race
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  dds_get_offered_incompatible_qos_status(n.goal_wr, &inc);
  const uint32_t matched = Matched(n.goal_wr, true);
  Log("RESULT xcdr2_matched=%u", matched);
  Log("RESULT xcdr2_incompatible=%u xcdr2_incompatible_policy=%u", inc.total_count, inc.last_policy_id);
  if (matched == 0 && inc.total_count > 0 && inc.last_policy_id == DDS_DATA_REPRESENTATION_QOS_POLICY_ID)
    Log("refused: Cyclone reports OFFERED_INCOMPATIBLE_QOS (policy DATA_REPRESENTATION): the service's goal reader "
        "announces no data representation, which means XCDR1 only, and this writer offers XCDR2 only; "
        "Cyclone does not match them, so no sample reaches the service");
  else if (matched > 0)
    Log("matched: the XCDR2 writer matched the service's reader; its samples are framed 0x0006/0x0007, which Fast CDR "
        "1.0 rejects (PROTOCOL.md)");
  uint8_t id[16], secret[16];
  NewGoalId(id);
  RandomBytes(secret, 16);
  tactex_msg_GoalRequest g = n.Goal(id, service.instance, secret);
  Log("writing GoalRequest %s (XCDR2 writer)", Hex(id, 16).c_str());
  if (dds_return_t rc = dds_write(n.goal_wr, &g); rc < 0) Die("dds_write GoalRequest", rc);
  int answers = 0;
  Eventually(6, [&] {
    TakeAll<tactex_msg_GoalStatus>(n.status_rd, [&](const tactex_msg_GoalStatus& s, const dds_sample_info_t& si) {
      if (si.valid_data && SameId(s.goal_id, id) && o.client_id == s.client_id) {
        ++answers;
        Log("unexpected GoalStatus %s for the XCDR2 goal", StateName(s.state));
      }
    });
    return answers > 0;
  });
  Log("RESULT xcdr2_answers=%d", answers);
  Check(answers == 0, "the XCDR2 goal was never answered (no GoalStatus in 6 s)");
  const bool refused_by_cyclone =
      matched == 0 && inc.total_count > 0 && inc.last_policy_id == DDS_DATA_REPRESENTATION_QOS_POLICY_ID;
  Check(refused_by_cyclone || matched > 0, "the XCDR2 writer was either refused at matching (data representation) or "
        "matched and dropped");
  // the same client's XCDR1 writer is answered: the refusal is the representation's alone
  {
    Native ok(dds, o, DDS_DATA_REPRESENTATION_XCDR1);
    Eventually(10, [&] { return Matched(ok.goal_wr, true) > 0 && Matched(ok.status_rd, false) > 0; });
    uint8_t id2[16];
    NewGoalId(id2);
    tactex_msg_GoalRequest g2 = ok.Goal(id2, service.instance, secret);
    g2.max_steps = 20;
    if (dds_return_t rc = dds_write(ok.goal_wr, &g2); rc < 0) Die("dds_write GoalRequest", rc);
    bool answered = false;
    Eventually(20, [&] {
      TakeAll<tactex_msg_GoalStatus>(ok.status_rd, [&](const tactex_msg_GoalStatus& s, const dds_sample_info_t& si) {
        // through to its end state, so it does not run on after this client
        answered |= si.valid_data && SameId(s.goal_id, id2) && o.client_id == s.client_id && s.state >= 3;
      });
      return answered;
    });
    Check(answered, "a control goal from an XCDR1 writer of the same participant was answered through to its end state");
    // not unregistered: Cyclone's unregister (a key-only payload) is one
    // malformed sample to the service, and the test reads that counter to
    // show that the XCDR2 sample never reached the service
  }
  dds_unregister_instance(n.goal_wr, &g);
  return failures ? 1 : 0;
}

#ifdef TACTEX_CYCLONE_WITH_ROS2
// --- the ROS 2 face, as an rmw_fastrtps node sees it (docs/PROTOCOL.md, "ROS 2 face")
std::string RosTopic(const Options& o, const char* prefix, const std::string& rest) {
  return std::string(prefix) + "/tactex/" + o.service + "/" + rest;
}

struct CloudField {
  uint32_t offset = 0;
  uint8_t datatype = 0;
  uint32_t count = 0;
  bool present = false;
};

struct DecodedCloud {
  uint32_t width = 0, height = 0, point_step = 0, row_step = 0;
  bool is_bigendian = false, is_dense = false;
  std::string frame_id;
  int32_t sec = 0;
  uint32_t nanosec = 0;
  std::map<std::string, CloudField> fields;
  std::vector<uint8_t> data;
  std::string error;
  float F(uint32_t i, const std::string& name) const {
    float v;
    std::memcpy(&v, data.data() + i * point_step + fields.at(name).offset, 4);
    return v;
  }
  int32_t I(uint32_t i, const std::string& name) const {
    int32_t v;
    std::memcpy(&v, data.data() + i * point_step + fields.at(name).offset, 4);
    return v;
  }
};

DecodedCloud Decode(const sensor_msgs_msg_dds__PointCloud2_& m) {
  DecodedCloud c;
  c.width = m.width;
  c.height = m.height;
  c.point_step = m.point_step;
  c.row_step = m.row_step;
  c.is_bigendian = m.is_bigendian;
  c.is_dense = m.is_dense;
  c.frame_id = m.header.frame_id ? m.header.frame_id : "";
  c.sec = m.header.stamp.sec;
  c.nanosec = m.header.stamp.nanosec;
  for (uint32_t i = 0; i < m.fields._length; ++i) {
    const auto& f = m.fields._buffer[i];
    c.fields[f.name ? f.name : ""] = CloudField{f.offset, f.datatype, f.count, true};
  }
  c.data.assign(m.data._buffer, m.data._buffer + m.data._length);
  // the message must describe itself consistently
  const uint64_t n = static_cast<uint64_t>(c.width) * c.height;
  if (c.data.size() != n * c.point_step) c.error = "data size " + std::to_string(c.data.size()) + " != points*point_step";
  for (auto& [name, f] : c.fields) {
    const uint32_t size = f.datatype == 7 || f.datatype == 5 || f.datatype == 6 ? 4 : f.datatype == 8 ? 8 : 1;
    if (f.offset + size * f.count > c.point_step) c.error = "field " + name + " beyond point_step";
  }
  return c;
}

void Uuid(unique_identifier_msgs_msg_dds__UUID_& u, const uint8_t id[16]) { std::memcpy(u.uuid, id, 16); }

int RunRos2(const Options& o) {
  Dds dds(o);
  const auto x1 = DDS_DATA_REPRESENTATION_XCDR1;
  auto ros = [&] { return Qos(true, false, 10, x1); };  // rmw_qos_profile_default / services_default
  // native endpoints: the instance (for the server's pid) and the reference cloud
  Native n(dds, o, x1);
  const Native::Instance* inst = Discover(n, 20);
  if (!inst) return 1;
  const Native::Instance service = *inst;

  const std::string act = "explore/_action/";
  dds_entity_t send_rq = dds.Writer(dds.Topic(&tactex_msgs_action_dds__Explore_SendGoal_Request__desc,
                                              RosTopic(o, "rq", act + "send_goalRequest")), ros());
  dds_entity_t send_rr = dds.Reader(dds.Topic(&tactex_msgs_action_dds__Explore_SendGoal_Response__desc,
                                              RosTopic(o, "rr", act + "send_goalReply")), ros());
  dds_entity_t result_rq = dds.Writer(dds.Topic(&tactex_msgs_action_dds__Explore_GetResult_Request__desc,
                                                RosTopic(o, "rq", act + "get_resultRequest")), ros());
  dds_entity_t result_rr = dds.Reader(dds.Topic(&tactex_msgs_action_dds__Explore_GetResult_Response__desc,
                                                RosTopic(o, "rr", act + "get_resultReply")), ros());
  dds_entity_t feedback_rd = dds.Reader(dds.Topic(&tactex_msgs_action_dds__Explore_FeedbackMessage__desc,
                                                  RosTopic(o, "rt", act + "feedback")), ros());
  dds_entity_t status_rd = dds.Reader(
      dds.Topic(&action_msgs_msg_dds__GoalStatusArray__desc, RosTopic(o, "rt", act + "status")), Qos(true, true, 1, x1));
  dds_entity_t joints_rd =
      dds.Reader(dds.Topic(&sensor_msgs_msg_dds__JointState__desc, "rt/joint_states"), Qos(true, false, 10, x1));
  // KEEP_LAST 10 like a ROS subscription: each message is the whole cloud so far
  dds_entity_t contacts_rd =
      dds.Reader(dds.Topic(&sensor_msgs_msg_dds__PointCloud2__desc, RosTopic(o, "rt", "contacts")), ros());

  struct E {
    const char* name;
    dds_entity_t e;
    bool writer;
  };
  const std::vector<E> ends = {{"send_goal request writer", send_rq, true},  {"send_goal reply reader", send_rr, false},
                               {"get_result request writer", result_rq, true}, {"get_result reply reader", result_rr, false},
                               {"feedback reader", feedback_rd, false},        {"status reader", status_rd, false},
                               {"joint_states reader", joints_rd, false},      {"contacts reader", contacts_rd, false}};
  const bool all = Eventually(20, [&] {
    for (auto& e : ends)
      if (Matched(e.e, e.writer) == 0) return false;
    return true;
  });
  for (auto& e : ends) Log("%s: %u matched", e.name, Matched(e.e, e.writer));
  if (!Check(all, "every ROS 2 face endpoint matched the service's")) return 1;
  // a RELIABLE VOLATILE request writer: the reply reader on the other side
  // must have matched us back before we write (Cyclone cannot see that; wait a little)
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  uint8_t id[16];
  NewGoalId(id);
  tactex_msgs_action_dds__Explore_SendGoal_Request_ rq;
  std::memset(&rq, 0, sizeof rq);
  Uuid(rq.goal_id, id);
  char empty[] = "", sphere[] = "sphere";
  rq.goal.scene = empty;
  rq.goal.object_kind = sphere;
  rq.goal.radius = 0.05;
  rq.goal.has_pose = false;
  rq.goal.max_steps = o.steps;
  Log("send_goal %s {object_kind sphere, radius 0.05, has_pose false, max_steps %d}", Hex(id, 16).c_str(), o.steps);
  const auto t0 = Clock::now();
  if (dds_return_t rc = dds_write(send_rq, &rq); rc < 0) Die("dds_write send_goal", rc);
  // no related_sample_identity in Cyclone 0.10's dds_sample_info_t: one
  // request outstanding, the next reply is ours
  int accepted = -1;
  Eventually(20, [&] {
    TakeAll<tactex_msgs_action_dds__Explore_SendGoal_Response_>(
        send_rr, [&](const tactex_msgs_action_dds__Explore_SendGoal_Response_& r, const dds_sample_info_t& si) {
          if (si.valid_data && accepted < 0) accepted = r.accepted ? 1 : 0;
        });
    return accepted >= 0;
  });
  if (!Check(accepted == 1, "send_goal answered accepted=true (%d)", accepted)) return 1;

  tactex_msgs_action_dds__Explore_GetResult_Request_ grq;
  Uuid(grq.goal_id, id);
  if (dds_return_t rc = dds_write(result_rq, &grq); rc < 0) Die("dds_write get_result", rc);

  int feedback = 0, feedback_last_step = -1, joints = 0, joint_names = 0, clouds = 0;
  std::vector<int8_t> statuses;  // status of our goal in each GoalStatusArray, changes only
  DecodedCloud last_cloud;
  int result_status = -1, result_contacts = -1, result_steps = -1;
  std::string result_message;
  auto poll = [&] {
    TakeAll<tactex_msgs_action_dds__Explore_FeedbackMessage_>(
        feedback_rd, [&](const tactex_msgs_action_dds__Explore_FeedbackMessage_& f, const dds_sample_info_t& si) {
          if (!si.valid_data || !SameId(f.goal_id.uuid, id)) return;
          ++feedback;
          feedback_last_step = std::max(feedback_last_step, static_cast<int>(f.feedback.step));
        });
    TakeAll<action_msgs_msg_dds__GoalStatusArray_>(
        status_rd, [&](const action_msgs_msg_dds__GoalStatusArray_& a, const dds_sample_info_t& si) {
          if (!si.valid_data) return;
          for (uint32_t i = 0; i < a.status_list._length; ++i) {
            const auto& s = a.status_list._buffer[i];
            if (!SameId(s.goal_info.goal_id.uuid, id)) continue;
            const int8_t st = static_cast<int8_t>(s.status);
            if (statuses.empty() || statuses.back() != st) statuses.push_back(st);
          }
        });
    TakeAll<sensor_msgs_msg_dds__JointState_>(
        joints_rd, [&](const sensor_msgs_msg_dds__JointState_& j, const dds_sample_info_t& si) {
          if (!si.valid_data) return;
          ++joints;
          joint_names = static_cast<int>(j.name._length);
        });
    TakeAll<sensor_msgs_msg_dds__PointCloud2_>(
        contacts_rd, [&](const sensor_msgs_msg_dds__PointCloud2_& m, const dds_sample_info_t& si) {
          if (!si.valid_data) return;
          ++clouds;
          last_cloud = Decode(m);
        });
    TakeAll<tactex_msgs_action_dds__Explore_GetResult_Response_>(
        result_rr, [&](const tactex_msgs_action_dds__Explore_GetResult_Response_& r, const dds_sample_info_t& si) {
          if (!si.valid_data || result_status >= 0) return;
          result_status = static_cast<int8_t>(r.status);
          result_contacts = r.result.contacts;
          result_steps = r.result.steps;
          result_message = r.result.message ? r.result.message : "";
        });
  };
  Eventually(o.timeout_s, [&] { poll(); return result_status >= 0; }, 2);
  // the final cloud goes out when the goal ends: wait for one of the result's size
  Eventually(5, [&] { poll(); return result_contacts >= 0 && last_cloud.width == static_cast<uint32_t>(result_contacts); });
  // and a status array with the end state (TRANSIENT_LOCAL KEEP_LAST 1)
  Eventually(3, [&] { poll(); return !statuses.empty() && statuses.back() == 4; });
  Log("RESULT ros2_goal_wall_s=%.3f", std::chrono::duration<double>(Clock::now() - t0).count());
  std::string st;
  for (int8_t s : statuses) st += (st.empty() ? "" : ",") + std::to_string(s);
  Log("RESULT ros2_feedback=%d last_step=%d joint_states=%d joint_names=%d contacts_msgs=%d statuses=%s", feedback,
      feedback_last_step, joints, joint_names, clouds, st.c_str());
  Log("RESULT ros2_result_status=%d contacts=%d steps=%d message=%s", result_status, result_contacts, result_steps,
      result_message.c_str());
  Check(result_status == 4, "get_result status %d == 4 (SUCCEEDED)", result_status);
  Check(result_contacts > 0, "result.contacts %d > 0", result_contacts);
  Check(result_steps == o.steps, "result.steps %d == max_steps %d", result_steps, o.steps);
  Check(feedback > 0, "feedback for the goal id arrived (%d, last step %d)", feedback, feedback_last_step);
  Check(joints > 0 && joint_names > 0, "rt/joint_states arrived (%d messages, %d joints)", joints, joint_names);
  Check(!statuses.empty() && statuses.back() == 4, "the action status topic shows the goal SUCCEEDED (%s)", st.c_str());
  if (!Check(clouds > 0, "PointCloud2 messages arrived on rt/tactex/%s/contacts (%d)", o.service.c_str(), clouds))
    return 1;

  // the last PointCloud2, decoded by its own fields and point_step
  const DecodedCloud& c = last_cloud;
  std::string fl;
  for (auto& [name, f] : c.fields)
    fl += name + "@" + std::to_string(f.offset) + ":" + std::to_string(f.datatype) + "x" + std::to_string(f.count) + " ";
  Log("RESULT pointcloud2 width=%u height=%u point_step=%u row_step=%u bigendian=%d dense=%d frame=%s stamp=%d.%09u "
      "fields=%s", c.width, c.height, c.point_step, c.row_step, c.is_bigendian, c.is_dense, c.frame_id.c_str(), c.sec,
      c.nanosec, fl.c_str());
  Check(c.error.empty(), "PointCloud2 self-consistent %s", c.error.c_str());
  Check(!c.is_bigendian, "PointCloud2 is little-endian (this host)");
  Check(c.row_step == c.point_step * c.width, "row_step == point_step * width");
  for (const char* f : {"x", "y", "z"})
    Check(c.fields.count(f) && c.fields.at(f).datatype == 7 && c.fields.at(f).count == 1, "field %s FLOAT32 x1", f);
  if (failures) return 1;
  Check(c.width == static_cast<uint32_t>(result_contacts), "last PointCloud2 width %u == result.contacts %d", c.width,
        result_contacts);

  // The reference: the goal's native Result. (1) The one the service wrote
  // for the ROS goal on tactex/S/result (goal_id = the UUID, client_id
  // "ros2/<24 hex of this participant's GUID prefix>"), read by the plain
  // (unfiltered, TRANSIENT_LOCAL) result reader; (2) the same fetched by this
  // client with a GoalCommand kind 2 (no security: anyone may fetch).
  dds_guid_t guid;
  if (dds_return_t rc = dds_get_guid(dds.participant, &guid); rc < 0) Die("dds_get_guid", rc);
  const std::string ros_client = "ros2/" + Hex(guid.v, 12);
  ResultCopy orig, fetched;
  std::string orig_client;
  auto take_results = [&] {
    TakeAll<tactex_msg_Result>(n.result_rd, [&](const tactex_msg_Result& r, const dds_sample_info_t& si) {
      if (!si.valid_data || !SameId(r.goal_id, id)) return;
      if (o.client_id == r.client_id) {
        fetched = CopyResult(r);
      } else {
        orig = CopyResult(r);
        orig_client = r.client_id;
      }
    });
  };
  Eventually(10, [&] { take_results(); return orig.got; });
  Log("RESULT native_result_of_ros_goal=%d client_id=%s (this participant: %s)", orig.got ? 1 : 0,
      orig_client.c_str(), ros_client.c_str());
  Check(orig.got, "the ROS goal's own Result on tactex/%s/result", o.service.c_str());
  Check(orig_client == ros_client, "its client_id '%s' names this participant ('%s')", orig_client.c_str(),
        ros_client.c_str());

  tactex_msg_GoalCommand cmd;
  std::memset(&cmd, 0, sizeof cmd);
  std::memcpy(cmd.goal_id, id, 16);
  CopyStr(cmd.service, sizeof cmd.service, o.service);
  CopyStr(cmd.instance, sizeof cmd.instance, service.instance);
  CopyStr(cmd.client_id, sizeof cmd.client_id, o.client_id);
  cmd.kind = 2;
  uint32_t rid = 0;
  RandomBytes(reinterpret_cast<uint8_t*>(&rid), 4);
  cmd.request_id = rid ? rid : 1;
  Eventually(10, [&] { return Matched(n.command_wr, true) > 0; });
  if (dds_return_t rc = dds_write(n.command_wr, &cmd); rc < 0) Die("dds_write GoalCommand", rc);
  int reply_state = -1, reply_code = -1;
  Eventually(20, [&] {
    take_results();
    TakeAll<tactex_msg_GoalStatus>(n.status_rd, [&](const tactex_msg_GoalStatus& s, const dds_sample_info_t& si) {
      if (si.valid_data && s.reply && s.request_id == cmd.request_id && o.client_id == s.client_id) {
        reply_state = s.state;
        reply_code = s.code;
        Log("fetch reply: %s code %u '%s'", StateName(s.state), s.code, s.message);
      }
    });
    return (fetched.got && reply_state >= 0) || reply_code == 10;
  });
  Log("RESULT native_fetch_result=%d reply_state=%d reply_code=%d points=%zu", fetched.got ? 1 : 0, reply_state,
      reply_code, fetched.cloud.size());
  Check(fetched.got, "the ROS goal's native Result fetched by goal id (fetch reply state %d code %d)", reply_state,
        reply_code);

  const bool has_n = c.fields.count("normal_x") && c.fields.count("normal_y") && c.fields.count("normal_z");
  const bool has_pad = c.fields.count("pad") && c.fields.at("pad").datatype == 5;
  const bool has_step = c.fields.count("step") && c.fields.at("step").datatype == 5;
  auto compare = [&](const ResultCopy& ref, const char* what) {
    if (!ref.got) return;
    Check(ref.arrays_error.empty(), "%s: arrays consistent %s", what, ref.arrays_error.c_str());
    Check(ref.contacts == result_contacts, "%s: contacts %d == get_result's %d", what, ref.contacts, result_contacts);
    Check(ref.cloud.size() == c.width, "%s: %zu points == PointCloud2 width %u", what, ref.cloud.size(), c.width);
    size_t bad = ref.cloud.size() == c.width ? SIZE_MAX : 0;
    std::string why;
    for (uint32_t i = 0; bad == SIZE_MAX && i < c.width; ++i) {
      const Point& p = ref.cloud[i];
      bool ok = c.F(i, "x") == p.x && c.F(i, "y") == p.y && c.F(i, "z") == p.z;
      if (!ok) why = "xyz";
      if (ok && has_n) {
        const float nx = c.F(i, "normal_x"), ny = c.F(i, "normal_y"), nz = c.F(i, "normal_z");
        ok = p.has_normal ? (nx == p.nx && ny == p.ny && nz == p.nz)
                          : (std::isnan(nx) && std::isnan(ny) && std::isnan(nz));
        if (!ok) why = "normal";
      }
      if (ok && has_pad && c.I(i, "pad") != p.pad) ok = false, why = "pad";
      if (ok && has_step && c.I(i, "step") != p.step) ok = false, why = "step";
      if (!ok) bad = i;
    }
    Check(bad == SIZE_MAX, "last PointCloud2 == %s point for point (float32 equality of x y z%s%s%s)%s", what,
          has_n ? ", normals / NaN" : "", has_pad ? ", pad" : "", has_step ? ", step" : "",
          bad == SIZE_MAX ? "" : (", first difference at " + std::to_string(bad) + " in " + why).c_str());
  };
  compare(orig, "the ROS goal's native Result");
  compare(fetched, "the fetched native Result");
  // the decoded cloud for the driver, which compares it with `tactex fetch`'s cloud.pcd
  if (!o.dump_cloud.empty()) {
    std::FILE* f = std::fopen(o.dump_cloud.c_str(), "w");
    if (!f) Die("cannot write --dump-cloud", -1);
    for (uint32_t i = 0; i < c.width; ++i)
      std::fprintf(f, "%.9g %.9g %.9g %d %d\n", c.F(i, "x"), c.F(i, "y"), c.F(i, "z"), has_pad ? c.I(i, "pad") : -1,
                   has_step ? c.I(i, "step") : -1);
    std::fclose(f);
    char uuid[37];
    std::snprintf(uuid, sizeof uuid, "%02x%02x%02x%02x-%02x%02x-%02x%02x-%02x%02x-%02x%02x%02x%02x%02x%02x", id[0], id[1],
                  id[2], id[3], id[4], id[5], id[6], id[7], id[8], id[9], id[10], id[11], id[12], id[13], id[14], id[15]);
    Log("RESULT ros2_goal_id=%s", uuid);
  }
  WatchDisposal(n, service, o);
  return failures ? 1 : 0;
}
#endif

int Usage() {
  std::fprintf(stderr,
               "usage: tactex_cyclone_client native|xcdr2|ros2 --domain D --service S [--client-id ID] [--steps N]\n"
               "       [--server-pid P] [--timeout S] [--expect-dispose disposed|no_writers|any] [--trace FILE]\n"
               "       [--dump-cloud FILE]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return Usage();
  Options o;
  o.mode = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) std::exit(Usage());
      return argv[++i];
    };
    if (a == "--domain") o.domain = std::atoi(val().c_str());
    else if (a == "--service") o.service = val();
    else if (a == "--client-id") o.client_id = val();
    else if (a == "--steps") o.steps = std::atoi(val().c_str());
    else if (a == "--server-pid") o.server_pid = static_cast<pid_t>(std::atoi(val().c_str()));
    else if (a == "--timeout") o.timeout_s = std::atof(val().c_str());
    else if (a == "--expect-dispose") o.expect_dispose = val();
    else if (a == "--trace") o.trace = val();
    else if (a == "--no-unregister") o.unregister = false;
    else if (a == "--dump-cloud") o.dump_cloud = val();
    else return Usage();
  }
  if (o.domain < 0 || o.domain > 232 || o.service.empty()) return Usage();
  if (o.client_id.empty()) o.client_id = "cyclone-" + std::to_string(getpid());
  Log("Cyclone DDS client, mode %s, domain %d, service %s, client_id %s", o.mode.c_str(), o.domain,
      o.service.c_str(), o.client_id.c_str());
  int rc;
  if (o.mode == "native") rc = RunNative(o);
  else if (o.mode == "xcdr2") rc = RunXcdr2(o);
#ifdef TACTEX_CYCLONE_WITH_ROS2
  else if (o.mode == "ros2") rc = RunRos2(o);
#else
  else if (o.mode == "ros2") {
    std::fprintf(stderr, "[cyclone] built without the ROS 2 face's IDL\n");
    return 77;
  }
#endif
  else return Usage();
  Log("%s: %d check(s) failed", rc == 0 ? "PASS" : "FAIL", failures);
  return rc;
}
