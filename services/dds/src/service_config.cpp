#include "tactex/dds/service_config.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "tactex/hal/resources.hpp"

namespace tactex::dds {
namespace {

void Range(bool ok, const std::string& field, const std::string& allowed) {
  if (!ok) throw std::invalid_argument("service config '" + field + "' must be " + allowed);
}

bool ValidName(const std::string& s) {
  if (s.empty() || s.size() > 63) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

}  // namespace

void ServiceConfig::Validate() const {
  Range(ValidName(service_name), "service_name", "1..63 characters of [A-Za-z0-9_.-]");
  Range(domain_id >= 0 && domain_id <= 232, "domain_id", "in [0, 232]");
  Range(ValidName(backend), "backend", "a plugin name of [A-Za-z0-9_.-]");
  Range(max_concurrent_goals >= 1 && max_concurrent_goals <= 64, "max_concurrent_goals", "in [1, 64]");
  Range(max_queued_goals >= 0 && max_queued_goals <= 1024, "max_queued_goals", "in [0, 1024]");
  Range(max_steps >= 1 && max_steps <= 10000000, "max_steps", "in [1, 1e7]");
  Range(default_steps >= 1 && default_steps <= max_steps, "default_steps", "in [1, max_steps]");
  Range(std::isfinite(result_retention_s) && result_retention_s >= 1.0 && result_retention_s <= 30 * 86400.0,
        "result_retention_s", "in [1, 2592000] s");
  Range(max_retained_goals >= 1 && max_retained_goals <= 100000, "max_retained_goals", "in [1, 100000]");
  Range(max_attractive_sources >= 1 && max_attractive_sources <= 1000000, "max_attractive_sources", "in [1, 1e6]");
  Range(std::isfinite(max_object_extent) && max_object_extent > 0.0 && max_object_extent <= 10.0,
        "max_object_extent", "in (0, 10] m");
  Range(std::isfinite(control_period_s) && control_period_s >= 1e-4 && control_period_s <= 1.0,
        "control_period_s", "in [1e-4, 1] s");
  Range(std::isfinite(progress_min_interval_ms) && progress_min_interval_ms >= 0.0 &&
            progress_min_interval_ms <= 1000.0,
        "progress_min_interval_ms", "in [0, 1000] ms");
  Range(std::isfinite(ros2_joint_states_min_interval_ms) && ros2_joint_states_min_interval_ms >= 0.0 &&
            ros2_joint_states_min_interval_ms <= 1000.0,
        "ros2_joint_states_min_interval_ms", "in [0, 1000] ms");
  Range(result_warm_reserve_mb >= 0 && result_warm_reserve_mb <= 1024, "result_warm_reserve_mb", "in [0, 1024] MiB");
  Range(goal_isolation == "process" || goal_isolation == "thread", "goal_isolation", "'process' or 'thread'");
  Range(client_lost_policy == "cancel" || client_lost_policy == "keep", "client_lost_policy", "'cancel' or 'keep'");
  Range(std::isfinite(backend_step_timeout_s) && backend_step_timeout_s >= 0.1 && backend_step_timeout_s <= 3600.0,
        "backend_step_timeout_s", "in [0.1, 3600] s");
  Range(max_running_goals_per_client >= 0 && max_running_goals_per_client <= 64, "max_running_goals_per_client",
        "in [0, 64] (0: no limit)");
  Range(max_queued_goals_per_client >= 0 && max_queued_goals_per_client <= 1024, "max_queued_goals_per_client",
        "in [0, 1024] (0: no limit)");
  Range(std::isfinite(backend_start_timeout_s) && backend_start_timeout_s >= 1.0 && backend_start_timeout_s <= 3600.0,
        "backend_start_timeout_s", "in [1, 3600] s");
  ValidateTransport(transport, "service config: ");
}

ServiceConfig ParseServiceConfig(const std::string& yaml_text, ServiceConfig c) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("service config is not valid YAML: ") + e.what());
  }
  if (root.IsNull()) return c;
  if (!root.IsMap()) throw std::invalid_argument("service config must be a YAML mapping");
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    try {
      if (key == "service_name") c.service_name = v.as<std::string>();
      else if (key == "domain_id") c.domain_id = v.as<int>();
      else if (key == "backend") c.backend = v.as<std::string>();
      else if (key == "backend_options") {
        YAML::Emitter out;
        out << v;
        c.backend_options_yaml = v.IsNull() ? "" : out.c_str();
      } else if (key == "plugin_paths") c.plugin_paths = v.as<std::vector<std::string>>();
      else if (key == "urdf_path") c.urdf_path = v.as<std::string>();
      else if (key == "qos_profile_file") c.qos_profile_file = v.as<std::string>();
      else if (key == "mesh_dirs") c.mesh_dirs = v.as<std::vector<std::string>>();
      else if (key == "max_concurrent_goals") c.max_concurrent_goals = v.as<int>();
      else if (key == "max_queued_goals") c.max_queued_goals = v.as<int>();
      else if (key == "default_steps") c.default_steps = v.as<int>();
      else if (key == "max_steps") c.max_steps = v.as<int>();
      else if (key == "result_retention_s") c.result_retention_s = v.as<double>();
      else if (key == "max_retained_goals") c.max_retained_goals = v.as<int>();
      else if (key == "max_attractive_sources") c.max_attractive_sources = v.as<int>();
      else if (key == "max_object_extent") c.max_object_extent = v.as<double>();
      else if (key == "control_period_s") c.control_period_s = v.as<double>();
      else if (key == "evaluate_quality") c.evaluate_quality = v.as<bool>();
      else if (key == "ros2_face") c.ros2_face = v.as<bool>();
      else if (key == "ros2_joint_states_min_interval_ms") c.ros2_joint_states_min_interval_ms = v.as<double>();
      else if (key == "result_warm_reserve_mb") c.result_warm_reserve_mb = v.as<int>();
      else if (key == "progress_min_interval_ms") c.progress_min_interval_ms = v.as<double>();
      else if (key == "goal_isolation") c.goal_isolation = v.as<std::string>();
      else if (key == "backend_step_timeout_s") c.backend_step_timeout_s = v.as<double>();
      else if (key == "backend_start_timeout_s") c.backend_start_timeout_s = v.as<double>();
      else if (key == "worker_executable") c.worker_executable = v.as<std::string>();
      else if (key == "client_lost_policy") c.client_lost_policy = v.as<std::string>();
      else if (key == "state_dir") c.state_dir = v.as<std::string>();
      else if (key == "max_running_goals_per_client") c.max_running_goals_per_client = v.as<int>();
      else if (key == "max_queued_goals_per_client") c.max_queued_goals_per_client = v.as<int>();
      else if (key == "security") c.security_dir = v.as<std::string>();
      else if (key == "dds_transport") c.transport.kind = v.as<std::string>();
      else if (key == "discovery_server") c.transport.discovery_server = v.as<std::string>();
      else throw std::invalid_argument("service config: unknown key '" + key + "'");
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument("service config '" + key + "': wrong value type (" + e.what() + ")");
    }
  }
  return c;
}

std::string ToYaml(const ServiceConfig& c) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "service_name" << YAML::Value << c.service_name;
  out << YAML::Key << "domain_id" << YAML::Value << c.domain_id;
  out << YAML::Key << "backend" << YAML::Value << c.backend;
  out << YAML::Key << "backend_options" << YAML::Value
      << (c.backend_options_yaml.empty() ? YAML::Node(YAML::NodeType::Map) : YAML::Load(c.backend_options_yaml));
  out << YAML::Key << "plugin_paths" << YAML::Value << c.plugin_paths;
  out << YAML::Key << "urdf_path" << YAML::Value << c.urdf_path;
  out << YAML::Key << "qos_profile_file" << YAML::Value << c.qos_profile_file;
  out << YAML::Key << "mesh_dirs" << YAML::Value << c.mesh_dirs;
  out << YAML::Key << "max_concurrent_goals" << YAML::Value << c.max_concurrent_goals;
  out << YAML::Key << "max_queued_goals" << YAML::Value << c.max_queued_goals;
  out << YAML::Key << "default_steps" << YAML::Value << c.default_steps;
  out << YAML::Key << "max_steps" << YAML::Value << c.max_steps;
  out << YAML::Key << "result_retention_s" << YAML::Value << c.result_retention_s;
  out << YAML::Key << "max_retained_goals" << YAML::Value << c.max_retained_goals;
  out << YAML::Key << "max_attractive_sources" << YAML::Value << c.max_attractive_sources;
  out << YAML::Key << "max_object_extent" << YAML::Value << c.max_object_extent;
  out << YAML::Key << "control_period_s" << YAML::Value << c.control_period_s;
  out << YAML::Key << "evaluate_quality" << YAML::Value << c.evaluate_quality;
  out << YAML::Key << "ros2_face" << YAML::Value << c.ros2_face;
  out << YAML::Key << "ros2_joint_states_min_interval_ms" << YAML::Value << c.ros2_joint_states_min_interval_ms;
  out << YAML::Key << "result_warm_reserve_mb" << YAML::Value << c.result_warm_reserve_mb;
  out << YAML::Key << "progress_min_interval_ms" << YAML::Value << c.progress_min_interval_ms;
  out << YAML::Key << "goal_isolation" << YAML::Value << c.goal_isolation;
  out << YAML::Key << "backend_step_timeout_s" << YAML::Value << c.backend_step_timeout_s;
  out << YAML::Key << "backend_start_timeout_s" << YAML::Value << c.backend_start_timeout_s;
  out << YAML::Key << "worker_executable" << YAML::Value << c.worker_executable;
  out << YAML::Key << "client_lost_policy" << YAML::Value << c.client_lost_policy;
  out << YAML::Key << "state_dir" << YAML::Value << c.state_dir;
  out << YAML::Key << "max_running_goals_per_client" << YAML::Value << c.max_running_goals_per_client;
  out << YAML::Key << "max_queued_goals_per_client" << YAML::Value << c.max_queued_goals_per_client;
  out << YAML::Key << "security" << YAML::Value << c.security_dir;
  out << YAML::Key << "dds_transport" << YAML::Value << c.transport.kind;
  out << YAML::Key << "discovery_server" << YAML::Value << c.transport.discovery_server;
  out << YAML::EndMap;
  return out.c_str();
}

ServiceConfig LoadServiceConfig(const std::string& path, ServiceConfig base) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read service config file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseServiceConfig(ss.str(), std::move(base));
}

std::string DefaultQosProfileFile() {
  if (const char* env = std::getenv("TACTEX_QOS_PROFILE")) return env;
  return hal::FindResource(hal::ResourceKind::kConfig, "tactex_qos.xml");
}

std::string DefaultUrdfFile() { return hal::FindResource(hal::ResourceKind::kModel, "tactex_hand.urdf"); }

std::string DefaultWorkerExecutable() {
  if (const char* env = std::getenv("TACTEX_GOAL_WORKER")) return env;
  return hal::FindResource(hal::ResourceKind::kGoalWorker, "tactex-goal-worker");
}

std::string DefaultModelDir() { return std::filesystem::path(DefaultUrdfFile()).parent_path().string(); }

}  // namespace tactex::dds
