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
#include "cyclone_client.hpp"

namespace tactex_cyclone {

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


int Usage() {
  std::fprintf(stderr,
               "usage: tactex_cyclone_client native|xcdr2|ros2 --domain D --service S [--client-id ID] [--steps N]\n"
               "       [--server-pid P] [--timeout S] [--expect-dispose disposed|no_writers|any] [--trace FILE]\n"
               "       [--dump-cloud FILE]\n");
  return 2;
}

}  // namespace tactex_cyclone

using namespace tactex_cyclone;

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
