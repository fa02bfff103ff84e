// tactex-server: the DDS exploration service over one HAL backend.
//   tactex-server --backend NAME --domain N [--config FILE] [--name NAME]
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <mutex>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include "tactex_version.hpp"
#include "tactex/dds/exploration_service.hpp"
#include "tactex/dds/transport.hpp"

namespace {

// one line per event on stderr: local time, level, text (spdlog, thread-safe)
std::shared_ptr<spdlog::logger> Logger() {
  static std::shared_ptr<spdlog::logger> l = [] {
    auto logger = spdlog::stderr_logger_mt("tactex-server");
    logger->set_pattern("%Y-%m-%d %H:%M:%S %l %v");
    logger->flush_on(spdlog::level::trace);
    return logger;
  }();
  return l;
}

void Log(const std::string& line) { Logger()->info(line); }

spdlog::level::level_enum SpdLevel(tactex::dds::LogLevel l) {
  switch (l) {
    case tactex::dds::LogLevel::kDebug: return spdlog::level::debug;
    case tactex::dds::LogLevel::kInfo: return spdlog::level::info;
    case tactex::dds::LogLevel::kWarn: return spdlog::level::warn;
    case tactex::dds::LogLevel::kError: return spdlog::level::err;
  }
  return spdlog::level::info;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tactex exploration service (Fast DDS)"};
  app.set_version_flag("--version", tactex::VersionLine("tactex-server"));
  std::string config_file, backend, name, backend_options, isolation, state_dir, security, transport,
      discovery_server;
  int domain = -1, max_goals = 0;
  double step_timeout = 0.0;
  bool no_ros2 = false;
  std::string log_level = "info";
  app.add_option("--config", config_file, "service YAML config file")->check(CLI::ExistingFile);
  app.add_option("--backend", backend, "backend plugin: sim (default) or stub");
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--name", name, "service name clients address (default tactex)");
  app.add_option("--max-goals", max_goals, "goals running at once")->check(CLI::Range(1, 64));
  app.add_option("--backend-options", backend_options, "backend options as YAML, e.g. '{time_scale: 0}'");
  app.add_option("--isolation", isolation,
                 "where each goal's backend runs: process (default: its own worker process, crashes and hangs "
                 "end only that goal) or thread")
      ->check(CLI::IsMember({"process", "thread"}));
  app.add_option("--step-timeout", step_timeout,
                 "watchdog [s]: a control period taking longer aborts the goal as backend_timeout (default 5)")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--state-dir", state_dir,
                 "where goal ids, final states and results survive a restart (SQLite); 'none': nowhere "
                 "(default: the config's state_dir, else $XDG_STATE_HOME/tactex or ~/.local/state/tactex)");
  app.add_option("--security", security,
                 "DDS Security: this service's directory from scripts/make_security.sh (authentication, access "
                 "control, encryption); without it anyone on the domain can join")
      ->check(CLI::ExistingDirectory);
  app.add_option("--log-level", log_level,
                 "the least important lines shown: debug, info (what the service does; default), warn (what to "
                 "act on: dropped samples, refused requests), error, off")
      ->check(CLI::IsMember({"debug", "info", "warn", "error", "off"}));
  app.add_option("--transport", transport,
                 "auto (shared memory to this host's clients + UDPv4; default), udp (UDPv4 only: clients on other "
                 "hosts, the multi-host profile), localhost (nothing leaves this host); config key dds_transport")
      ->check(CLI::IsMember({"auto", "udp", "localhost"}));
  app.add_option("--discovery-server", discovery_server,
                 "Fast DDS Discovery Server(s) HOST:PORT[;HOST:PORT] (started by fastdds discovery -i ID -l HOST "
                 "-p PORT; the ID is the position): no multicast; config key discovery_server");
  app.add_flag("--no-ros2", no_ros2,
               "no ROS 2 face (the Explore action, PointCloud2 contacts, /joint_states: docs/PROTOCOL.md); "
               "config key ros2_face");
  CLI11_PARSE(app, argc, argv);
  Logger()->set_level(log_level == "error" ? spdlog::level::err : spdlog::level::from_str(log_level));

  // SIGINT/SIGTERM are taken by sigwait below, never by a handler in some thread
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  try {
    tactex::dds::ServiceConfig cfg;
    if (!config_file.empty()) cfg = tactex::dds::LoadServiceConfig(config_file);
    if (!backend.empty()) cfg.backend = backend;
    if (domain >= 0) cfg.domain_id = domain;
    if (!name.empty()) cfg.service_name = name;
    if (max_goals > 0) cfg.max_concurrent_goals = max_goals;
    if (!backend_options.empty()) cfg.backend_options_yaml = backend_options;
    if (!isolation.empty()) cfg.goal_isolation = isolation;
    if (step_timeout > 0.0) cfg.backend_step_timeout_s = step_timeout;
    if (!security.empty()) cfg.security_dir = security;
    if (no_ros2) cfg.ros2_face = false;
    if (!transport.empty()) cfg.transport.kind = transport;
    if (!discovery_server.empty()) {
      tactex::dds::ParseDiscoveryServers(discovery_server, "--discovery-server");  // named as given
      cfg.transport.discovery_server = discovery_server;
    }
    if (!state_dir.empty()) cfg.state_dir = state_dir == "none" ? "" : state_dir;
    else if (cfg.state_dir.empty()) {
      const char* xdg = std::getenv("XDG_STATE_HOME");
      const char* home = std::getenv("HOME");
      if (xdg && *xdg) cfg.state_dir = std::string(xdg) + "/tactex";
      else if (home && *home) cfg.state_dir = std::string(home) + "/.local/state/tactex";
    }
    tactex::dds::ExplorationService service(
        cfg, tactex::dds::ExplorationService::LeveledLogFn(
                 [](tactex::dds::LogLevel l, const std::string& s) { Logger()->log(SpdLevel(l), s); }));
    service.Start();
    Log("DDS transport " + cfg.transport.kind +
        (cfg.transport.discovery_server.empty() ? std::string(", multicast discovery")
                                                : ", discovery server(s) " + cfg.transport.discovery_server));
    if (service.config().ros2_face)  // as in force: the service may have switched it off
      Log("ROS 2 face: action /tactex/" + cfg.service_name + "/explore, PointCloud2 /tactex/" + cfg.service_name +
          "/contacts, /joint_states (--no-ros2 turns it off)");
    if (cfg.security_dir.empty())
      Logger()->warn("DDS Security is off: any participant on domain " + std::to_string(cfg.domain_id) +
          " can read every topic of this service (--security DIR turns it on)");
    int sig = 0;
    sigwait(&signals, &sig);
    Log(std::string("received ") + (sig == SIGINT ? "SIGINT" : "SIGTERM") + ", shutting down");
    service.Stop();
    const auto st = service.stats();
    Log("goals: " + std::to_string(st.goals_received) + " received, " + std::to_string(st.goals_accepted) +
        " accepted, " + std::to_string(st.goals_rejected) + " rejected, " + std::to_string(st.goals_succeeded) +
        " succeeded, " + std::to_string(st.goals_canceled) + " canceled, " + std::to_string(st.goals_aborted) +
        " aborted; malformed samples dropped: " + std::to_string(st.malformed_samples));
  } catch (const std::exception& e) {
    Log(std::string("error: ") + e.what());
    return 1;
  }
  return 0;
}
