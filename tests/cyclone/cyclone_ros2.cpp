// The Cyclone DDS client's ros2 mode: the ROS 2 face as an rmw_fastrtps node
// uses it (docs/PROTOCOL.md, "ROS 2 face").
#include "cyclone_client.hpp"

namespace tactex_cyclone {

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

}  // namespace tactex_cyclone
