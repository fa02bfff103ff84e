// tactex: client CLI of the exploration service.
//   tactex explore [--local [--backend NAME] [--backend-options YAML] | --domain N] (--scene NAME | --object KIND ...) [--steps N] [--params-file YAML] --out DIR
//   tactex status GOAL_ID | cancel GOAL_ID --token T | fetch GOAL_ID --out DIR | list | scenes | resources
//   tactex params [--json] [--backend-params sim]
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <map>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <mutex>
#include <filesystem>
#include <set>
#include <thread>

#include <CLI/CLI.hpp>

#include "tactex_version.hpp"
#include "tactex/hal/mesh_file.hpp"
#include "tactex/dds/exploration_client.hpp"
#include "tactex/dds/exploration_service.hpp"
#include "tactex/exploration/param_overrides.hpp"
#include "tactex/exploration/params.hpp"
#include "tactex/hal/resources.hpp"
#include "tactex/scenes/scene.hpp"
#include "tactex_cli.hpp"

namespace {

using namespace tactex;
using namespace std::chrono_literals;
std::atomic<bool> g_interrupted{false};
// the first Ctrl-C cancels and ends within 2 s; a second one ends at once
void OnSignal(int) {
  if (g_interrupted.exchange(true)) std::_Exit(130);
}

struct Common {
  int domain = 0;
  std::string service = "tactex";
  std::string instance;  ///< explore: the instance of the service; empty = the least loaded
  std::string qos;
  std::string security;  ///< DDS Security directory (scripts/make_security.sh); empty: off
  dds::TransportConfig transport;  ///< --transport, --discovery-server
  dds::ClientConfig Client() const {
    dds::ClientConfig cc;
    cc.domain_id = domain;
    cc.service_name = service;
    cc.qos_profile_file = qos;
    cc.security_dir = security;
    cc.transport = transport;
    return cc;
  }
};

// the service `explore --local` runs in this process
struct LocalService {
  bool enabled = false;
  std::string backend = "sim";
  std::string config_file;      ///< service YAML, empty = defaults
  std::string backend_options;  ///< YAML, replaces the config's backend options when given
  bool verbose = false;
  std::string log_level = "warn";  ///< the local service's lines at or above it on stderr (--verbose: info)
};

// the host an instance of the client's service announced ("" if not seen)
std::string HostOf(const dds::ExplorationClient& client, const std::string& instance) {
  for (const auto& d : client.Instances())
    if (d.instance == instance) return d.host;
  return "";
}

int Explore(const Common& c, const cli::ObjectArgs& obj, const LocalService& ls, int steps,
            const std::string& out_dir, const std::vector<std::string>& params, double timeout_s,
            const std::string& strategy, bool quiet, const std::string& params_file, const std::string& preset,
            bool force) {
  const bool local = ls.enabled;
  dds::GoalSpec goal = cli::MakeGoal(obj);
  cli::PrepareOutputDir(out_dir, force);  // before the run: a bad folder must not waste it
  goal.max_steps = steps;
  exploration::Strategy strat = exploration::Strategy::kPotentialField;
  if (!exploration::ParseStrategy(strategy, &strat)) {
    throw std::invalid_argument("--strategy '" + strategy + "' is not one of field, naive");
  }
  if (strat != exploration::Strategy::kPotentialField) goal.params.emplace_back("strategy", static_cast<int>(strat));
  // the preset first, then the file, then each --param: the later wins
  if (!preset.empty())
    for (const auto& p : cli::ReadParamsFile(cli::PresetFile(preset))) goal.params.push_back(p);
  if (!params_file.empty())
    for (const auto& p : cli::ReadParamsFile(params_file)) goal.params.push_back(p);
  for (const std::string& p : params) goal.params.push_back(cli::ParseParamArg(p));
  // from here a Ctrl-C is ours: before the goal is sent it ends the run, after it cancels
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  Common conn = c;
  std::unique_ptr<dds::ExplorationService> service;
  // the service's parameters before the goal's: known for a --local one
  exploration::ExplorationParams service_params;
  if (local) {
    // an in-process service on a transport private to this process: not
    // discoverable from any other (docs/ARCHITECTURE.md)
    setenv("TACTEX_DDS_TRANSPORT", "private", 1);
    dds::ServiceConfig cfg;
    if (!ls.config_file.empty()) cfg = dds::LoadServiceConfig(ls.config_file);
    cfg.backend = ls.backend;
    if (!ls.backend_options.empty()) cfg.backend_options_yaml = ls.backend_options;
    cfg.domain_id = c.domain;
    cfg.service_name = "local-" + std::to_string(getpid());
    cfg.ros2_face = false;  // private to this process: no ROS 2 node could reach it
    // the user's own mesh, wherever it is: a --local service reads what this user can
    if (goal.object && goal.object->kind == hal::ObjectSpec::Kind::kMesh)
      cfg.mesh_dirs.push_back(std::filesystem::path(goal.object->mesh_path).parent_path().string());
    if (!c.qos.empty()) cfg.qos_profile_file = c.qos;
    conn.service = cfg.service_name;
    const std::string level = ls.verbose && ls.log_level == "warn" ? "info" : ls.log_level;
    const int least = level == "debug" ? 0 : level == "info" ? 1 : level == "warn" ? 2 : level == "error" ? 3 : 4;
    service = std::make_unique<dds::ExplorationService>(
        cfg, dds::ExplorationService::LeveledLogFn([least](dds::LogLevel l, const std::string& s) {
          if (static_cast<int>(l) >= least) std::cerr << dds::LogLevelName(l) << " " << s << "\n";
        }));
    service->Start();
    if (steps <= 0) goal.max_steps = cfg.default_steps;
    service_params.control_period = cfg.control_period_s;
    service_params.termination.max_steps = cfg.default_steps;
  }
  const int budget = goal.max_steps > 0 ? goal.max_steps : 2500;
  cli::ProgressBar bar(budget, !quiet);
  // what streamed in while the goal ran: the outputs when no result comes
  std::mutex m;
  std::map<std::uint32_t, std::vector<exploration::ContactPoint>> chunks;
  std::vector<exploration::ProgressSample> rows;
  std::vector<exploration::ReconfigurationEvent> events;
  dds::GoalId id{};
  dds::ClientCallbacks cb;
  cb.on_progress = [&](const dds::GoalId& g, const exploration::ProgressSample& p, std::uint64_t) {
    if (g != id) return;
    bar.Update(p);
    std::lock_guard<std::mutex> lock(m);
    rows.push_back(p);
  };
  cb.on_event = [&](const dds::GoalId& g, const exploration::ReconfigurationEvent& e) {
    if (g != id) return;
    bar.Event(e);
    std::lock_guard<std::mutex> lock(m);
    events.push_back(e);
  };
  cb.on_cloud = [&](const dds::GoalId& g, std::uint32_t seq, const std::vector<exploration::ContactPoint>& p) {
    std::lock_guard<std::mutex> lock(m);
    if (g == id) chunks[seq] = p;
  };
  goal.id = dds::NewGoalId();
  id = goal.id;
  dds::ClientConfig cc = conn.Client();
  if (!local) cc.instance = conn.instance;
  dds::ExplorationClient client(cc, cb);
  // in slices, so a Ctrl-C while the service is looked for ends at once
  bool found = false;
  for (int waited = 0; !found && !g_interrupted && waited < (local ? 20000 : 10000); waited += 200)
    found = client.WaitForService(200ms);
  if (!found && !g_interrupted) {
    const auto seen = client.SeenServices();
    if (!cc.instance.empty() && std::find(seen.begin(), seen.end(), conn.service) != seen.end()) {
      std::cerr << "no instance '" << cc.instance << "' of service '" << conn.service << "' on domain " << conn.domain
                << " (instances seen:";
      for (const auto& d : client.Instances()) std::cerr << " " << d.instance;
      std::cerr << ")\n";
      return 2;
    }
    std::cerr << "no service '" << conn.service << "' on domain " << conn.domain << " (";
    if (seen.empty()) std::cerr << "no service answered at all";
    for (std::size_t i = 0; i < seen.size(); ++i) std::cerr << (i ? ", " : "services seen: ") << seen[i];
    std::cerr << ")\n";
    return 2;
  }
  if (g_interrupted) {  // Ctrl-C while connecting: nothing was sent
    std::cerr << "interrupted before the goal was sent\n";
    return 130;
  }
  client.SendGoal(goal);
  std::cerr << "goal " << dds::ToString(id) << " sent to '" << conn.service << "' instance " << client.InstanceOf(id)
            << " on host " << HostOf(client, client.InstanceOf(id)) << " (client " << client.client_id() << ", cancel token " << client.CancelToken(id) << ")\n";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  // after a Ctrl-C: the cancel's answer and the result within this, else partial outputs
  constexpr auto kCancelWait = 1500ms;
  std::optional<std::chrono::steady_clock::time_point> cancel_deadline;
  std::optional<dds::GoalStatusInfo> st;
  std::string gave_up;  // why the client stopped waiting without a final state
  while (true) {
    st = client.WaitForEnd(id, 100ms);
    if (st && dds::IsTerminal(st->state)) break;
    const auto now = std::chrono::steady_clock::now();
    if (g_interrupted && !cancel_deadline) {
      std::cerr << "\ninterrupted: canceling the goal (Ctrl-C again ends at once)\n";
      client.Cancel(id);
      cancel_deadline = now + kCancelWait;
    }
    if (cancel_deadline && now > *cancel_deadline) {
      gave_up = "interrupted; the service did not confirm the cancel within 1.5 s";
      break;
    }
    if (now > deadline) {
      std::cerr << "\ntimeout waiting for the goal to end; canceling\n";
      client.Cancel(id);
      gave_up = "timeout: no final state within " + std::to_string(timeout_s) + " s (--timeout)";
      break;
    }
  }
  bar.Done();
  if (st && st->state == dds::GoalState::kRejected) {
    std::cout << "final state: REJECTED (" << dds::ReasonCodeName(st->code) << "): " << st->message << "\n";
    return 2;
  }
  std::optional<dds::GoalResult> result;
  if (gave_up.empty() && st->code != dds::ReasonCode::kServiceLost) {
    const auto wait = cancel_deadline ? std::max<std::chrono::milliseconds>(
                                            100ms, std::chrono::duration_cast<std::chrono::milliseconds>(
                                                       *cancel_deadline - std::chrono::steady_clock::now()))
                                      : 30000ms;
    result = client.WaitForResult(id, wait);
  }
  dds::GoalStatusInfo end;
  if (st) end = *st;
  if (!gave_up.empty()) {
    end.state = dds::GoalState::kAborted;
    end.code = dds::ReasonCode::kNone;
    end.message = gave_up;
  }
  std::cout << "final state: " << dds::GoalStateName(end.state);
  if (end.code != dds::ReasonCode::kNone) std::cout << " (" << dds::ReasonCodeName(end.code) << ")";
  std::cout << ": " << end.message << "\n";
  const bool partial = !result;
  if (partial) {
    // the outputs of what streamed in: chunks in order, the live rows, the events
    dds::GoalResult r;
    r.id = id;
    r.state = end.state;
    r.code = end.code;
    r.message = end.message;
    r.backend = end.backend;
    r.scene_name = goal.scene_name;
    r.termination = exploration::TerminationReason::kFault;
    std::lock_guard<std::mutex> lock(m);
    for (const auto& [seq, pts] : chunks) r.cloud.insert(r.cloud.end(), pts.begin(), pts.end());
    r.history = rows;
    r.events = events;
    r.contacts = static_cast<int>(r.cloud.size());
    r.cloud_chunks = chunks.empty() ? 0 : chunks.rbegin()->first + 1;
    if (!rows.empty()) {
      r.steps = rows.back().step;
      r.sim_time_s = rows.back().time_s;
      r.attractive_initial = rows.back().attractive_initial;
      r.attractive_remaining = rows.back().attractive_remaining;
    }
    for (const auto& e : events) {
      r.reconfigurations_small += e.kind == exploration::ReconfigurationEvent::Kind::kSmallStart;
      r.reconfigurations_large += e.kind == exploration::ReconfigurationEvent::Kind::kLargeStart;
    }
    result = std::move(r);
    std::cerr << "no result from the service: writing what arrived (" << result->contacts << " contacts, "
              << rows.size() << " live progress rows)\n";
  }
  cli::RunInfo info;
  info.backend = result->backend;
  info.scene = goal.scene_name;
  info.service = conn.service;
  info.instance = client.InstanceOf(id);
  info.instance_host = HostOf(client, info.instance);
  info.local = local;
  info.object = goal.object;
  info.params = goal.params;
  info.params_in_force = service_params;
  exploration::ApplyParamOverrides(goal.params, &*info.params_in_force);
  if (goal.max_steps > 0) info.params_in_force->termination.max_steps = goal.max_steps;
  info.strategy = exploration::StrategyName(info.params_in_force->strategy);
  info.partial = partial;
  if (local) {
    info.backend_options = ls.backend_options;
    info.backend_options_known = true;
  }
  {
    std::lock_guard<std::mutex> lock(m);
    info.chunks_received = static_cast<std::uint32_t>(chunks.size());
    info.chunks_complete = !partial && chunks.size() == result->cloud_chunks &&
                           (chunks.empty() || chunks.rbegin()->first + 1 == result->cloud_chunks);
  }
  const auto files = cli::WriteOutputs(out_dir, *result, info);
  // the refinement adds sources to the grid's: left can exceed the grid's count
  std::cout << result->steps << " steps, " << result->contacts << " contacts, attractive sources left "
            << result->attractive_remaining << " (grid " << result->attractive_initial << ", refinement "
            << result->attractive_refined << "), "
            << "reconfigurations " << result->reconfigurations_small << " small " << result->reconfigurations_large
            << " large, " << result->wall_time_s << " s\n";
  if (result->has_quality) {
    char line[160];
    std::snprintf(line, sizeof line, "coverage(5 mm) %.4f, mean error %.2f mm, chamfer %.2f mm\n",
                  result->coverage_5mm, result->mean_error_mm, result->chamfer_mm);
    std::cout << line;
  }
  std::cout << "outputs written to " << std::filesystem::absolute(out_dir).string() << "/\n";
  for (const auto& f : files) std::cout << "  " << f << "\n";
  if (service) service->Stop();
  if (!gave_up.empty()) return cancel_deadline ? 130 : 3;
  return end.state == dds::GoalState::kSucceeded ? 0 : (end.state == dds::GoalState::kCanceled ? 4 : 3);
}

// waits for the service; false (said on stderr) when it did not come
bool Connected(dds::ExplorationClient& client, const Common& c, std::chrono::milliseconds wait) {
  if (client.WaitForService(wait)) return true;
  std::cerr << "no service '" << c.service << "' on domain " << c.domain << "\n";
  return false;
}

// a goal's state at the instance that knows it (any client's goal: the
// service replies to the asking client; no other client's payload comes)
int Status(const Common& c, const std::string& goal_id) {
  dds::GoalId id{};
  if (!dds::ParseGoalId(goal_id, &id)) throw std::invalid_argument("not a goal id: " + goal_id);
  dds::ExplorationClient client(c.Client());
  if (!Connected(client, c, 5000ms)) return 2;
  auto st = client.Command(id, dds::CommandKind::kStatus, 5000ms);
  if (!st || st->code == dds::ReasonCode::kUnknownGoal) {
    std::cout << "unknown goal " << goal_id << " (no instance of '" << c.service
              << "' knows it: never sent, or past its retention)\n";
    return 1;
  }
  std::cout << dds::ToString(id) << " " << dds::GoalStateName(st->state);
  if (st->code != dds::ReasonCode::kNone) std::cout << " (" << dds::ReasonCodeName(st->code) << ")";
  std::cout << ": " << st->message << " [backend " << st->backend << ", instance " << st->instance << ", client "
            << st->owner << "]\n";
  return 0;
}

// the outputs of a retained goal (this incarnation's, or kept in the
// service's state store across a restart), from any client
int Fetch(const Common& c, const std::string& goal_id, const std::string& out_dir, bool force) {
  dds::GoalId id{};
  if (!dds::ParseGoalId(goal_id, &id)) throw std::invalid_argument("not a goal id: " + goal_id);
  if (out_dir.empty()) throw std::invalid_argument("--out is required");
  cli::PrepareOutputDir(out_dir, force);
  dds::ExplorationClient client(c.Client());
  if (!Connected(client, c, 10000ms)) return 2;
  auto st = client.Command(id, dds::CommandKind::kFetch, 10000ms);
  if (!st || st->code == dds::ReasonCode::kUnknownGoal) {
    std::cerr << "unknown goal " << goal_id << " (no instance of '" << c.service << "' knows it)\n";
    return 1;
  }
  if (!dds::IsTerminal(st->state) || st->state == dds::GoalState::kRejected) {
    std::cerr << "goal " << goal_id << " is " << dds::GoalStateName(st->state) << ": no result to fetch\n";
    return 1;
  }
  auto result = client.WaitForResult(id, 10000ms);
  if (!result) {
    std::cerr << "no result for goal " << goal_id << " (" << dds::GoalStateName(st->state) << ", no result kept)\n";
    return 1;
  }
  cli::RunInfo info;
  info.backend = result->backend;
  info.scene = result->scene_name;
  info.service = c.service;
  info.instance = st->instance;
  info.chunks_received = result->cloud_chunks;
  info.chunks_complete = true;  // the result carries the whole cloud
  info.partial = st->code == dds::ReasonCode::kServiceRestart;
  const auto files = cli::WriteOutputs(out_dir, *result, info);
  std::cout << goal_id << " " << dds::GoalStateName(result->state);
  if (result->code != dds::ReasonCode::kNone) std::cout << " (" << dds::ReasonCodeName(result->code) << ")";
  std::cout << ": " << result->steps << " steps, " << result->contacts << " contacts\noutputs written to "
            << std::filesystem::absolute(out_dir).string() << "/\n";
  for (const auto& f : files) std::cout << "  " << f << "\n";
  return 0;
}

// only the goal's sender can cancel it: it proves that with the goal's
// cancel token, which `tactex explore` printed
int Cancel(const Common& c, const std::string& goal_id, const std::string& token) {
  dds::GoalId id{};
  if (!dds::ParseGoalId(goal_id, &id)) throw std::invalid_argument("not a goal id: " + goal_id);
  dds::ExplorationClient client(c.Client());
  if (!Connected(client, c, 5000ms)) return 2;
  auto st = client.Command(id, dds::CommandKind::kCancel, 10000ms, token);
  std::cout << goal_id << " " << (st ? dds::GoalStateName(st->state) : "no answer");
  if (st && st->code != dds::ReasonCode::kNone) std::cout << " (" << dds::ReasonCodeName(st->code) << "): " << st->message;
  std::cout << "\n";
  if (!st || st->state == dds::GoalState::kRejected) return 2;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tactex: tactile exploration client"};
  app.set_version_flag("--version", tactex::VersionLine("tactex"));
  app.footer("exit status: 0 done (explore: SUCCEEDED); 1 fetch or status found nothing; 2 a usage error, a bad value, "
             "REJECTED, or no service; 3 ABORTED or the service lost; 4 CANCELED; 130 interrupted");
  app.require_subcommand(1);
  Common c;
  auto add_common = [&](CLI::App* s) {
    s->add_option("--domain", c.domain, "DDS domain id")->check(CLI::Range(0, 232));
    s->add_option("--service", c.service, "service name (default tactex)");
    s->add_option("--qos", c.qos, "Fast DDS XML QoS profile file");
    s->add_option("--security", c.security, "DDS Security: this client's directory from scripts/make_security.sh")
        ->check(CLI::ExistingDirectory);
    s->add_option("--transport", c.transport.kind,
                  "auto (shared memory on this host + UDPv4; default), udp (UDPv4 only: the service on other "
                  "hosts), localhost")
        ->check(CLI::IsMember({"auto", "udp", "localhost"}));
    s->add_option("--discovery-server", c.transport.discovery_server,
                  "Fast DDS Discovery Server(s) HOST:PORT[;HOST:PORT] (fastdds discovery -i ID -l HOST -p PORT; "
                  "the ID is the position); default: multicast discovery");
  };

  auto* explore = app.add_subcommand("explore", "send an exploration goal and write its outputs");
  add_common(explore);
  cli::ObjectArgs obj;
  LocalService ls;
  std::string out_dir;
  int steps = 0;
  double timeout_s = 3600;
  std::vector<std::string> params;
  explore->add_flag("--local", ls.enabled, "run a service in this process (private to it: not on the network)");
  explore->add_option("--instance", c.instance, "the service instance to run on (tactex list); default the least loaded");
  explore->add_option("--backend", ls.backend, "backend of the --local service (sim, stub)");
  explore->add_option("--config", ls.config_file, "service config of the --local service")->check(CLI::ExistingFile);
  explore->add_option("--backend-options", ls.backend_options,
                      "backend options of the --local service as YAML, e.g. '{time_scale: 0}' (stub) or "
                      "'{solver_iterations: 20}' (sim)");
  auto* scene_opt = explore->add_option("--scene", obj.scene, "shipped scene name (tactex scenes) or scene file");
  auto* object_opt = explore->add_option("--object", obj.kind, "object kind")
      ->check(CLI::IsMember({"sphere", "cylinder", "box", "capsule", "mesh"}));
  scene_opt->excludes(object_opt);
  explore->add_option("--radius", obj.radius, "sphere, cylinder, capsule radius [m]")->capture_default_str();
  explore->add_option("--length", obj.length, "cylinder, capsule length [m]")->capture_default_str();
  explore->add_option("--size", obj.size, "box X,Y,Z [m]")->delimiter(',')->expected(3);
  explore->add_option("--mesh", obj.mesh, "mesh file of --object mesh: " + hal::MeshFileExtensionList());
  std::string mesh_units;
  auto* scale_opt = explore->add_option("--mesh-scale", obj.mesh_scale, "the mesh file's unit in metres (0.001: mm)")
                        ->capture_default_str()
                        ->check(CLI::PositiveNumber);
  explore->add_option("--mesh-units", mesh_units, "the mesh file's unit: m, cm or mm (instead of --mesh-scale)")
      ->check(CLI::IsMember({"m", "cm", "mm"}))
      ->excludes(scale_opt);
  explore->add_option("--pose", obj.pose,
                      "X,Y,Z,ROLL,PITCH,YAW [m, rad; degrees with --rpy-deg], R = Rz(yaw) Ry(pitch) Rx(roll); "
                      "default 0.38,0,0.27,0,0,0 (in front of the hand)")
      ->delimiter(',')
      ->expected(6);
  explore->add_flag("--rpy-deg", obj.rpy_deg, "--pose's roll, pitch and yaw are in degrees");
  std::string replay;
  auto* replay_opt = explore->add_option("--replay", replay,
                                         "run the goal of a report.json again: its object, step budget and "
                                         "overrides; --local with its backend and options if it ran --local "
                                         "(--param on top)")
                         ->check(CLI::ExistingFile);
  replay_opt->excludes(scene_opt)->excludes(object_opt);
  explore->add_option("--steps", steps, "step budget (default: the service's)")->check(CLI::Range(1, 10000000));
  explore->add_option("--param", params, "override an exploration parameter, NAME=VALUE (tactex params)");
  std::string params_file;
  explore->add_option("--params-file", params_file,
                      "exploration parameters from YAML (field: {d_min: 0.01}); --param wins")
      ->check(CLI::ExistingFile);
  std::string preset;
  explore->add_option("--preset", preset,
                      "a shipped parameter set: paper (section IV as written) or tactex (the defaults); "
                      "--params-file and --param on top");
  explore->add_option("--timeout", timeout_s, "give up after this many seconds");
  explore->add_option("--out", out_dir, "output folder: new or empty (checked before the goal is sent); required");
  bool force = false;
  explore->add_flag("--force", force, "replace the outputs of an earlier run in --out");
  explore->footer("exit status: 0 SUCCEEDED; 2 a usage error, a bad value or REJECTED; 3 ABORTED, or the service "
                  "lost; 4 CANCELED; 130 interrupted (Ctrl-C)");
  bool quiet = false;
  std::string strategy = "field";
  explore->add_flag("--verbose", ls.verbose, "log the --local service (--log-level info)");
  explore->add_option("--log-level", ls.log_level,
                      "the --local service's lines shown on stderr: debug, info, warn (default), error, off")
      ->check(CLI::IsMember({"debug", "info", "warn", "error", "off"}));
  explore->add_flag("--quiet", quiet, "no live progress bar");
  explore->add_option("--strategy", strategy, "field (the paper's potential field, default) or naive (baseline)")
      ->check(CLI::IsMember({"field", "naive"}));

  auto* status = app.add_subcommand("status", "status (and result summary) of a goal");
  add_common(status);
  std::string goal_id;
  status->add_option("goal_id", goal_id, "goal UUID")->required();

  auto* cancel = app.add_subcommand("cancel", "cancel a goal (with the cancel token its explore printed)");
  add_common(cancel);
  std::string token;
  cancel->add_option("goal_id", goal_id, "goal UUID")->required();
  cancel->add_option("--token", token, "the goal's cancel token (32 hex digits, printed by tactex explore)")
      ->required();

  auto* fetch = app.add_subcommand("fetch", "write the outputs of a retained goal (also after a service restart)");
  add_common(fetch);
  std::string fetch_out;
  fetch->add_option("goal_id", goal_id, "goal UUID")->required();
  fetch->add_option("--out", fetch_out, "output folder: new or empty; required");
  fetch->add_flag("--force", force, "replace the outputs of an earlier run in --out");

  auto* mesh = app.add_subcommand("mesh", "a surface (Poisson) from a run folder's cloud: RUN_DIR/mesh.ply, "
                                          "its distance to the true surface in report.json");
  std::string mesh_dir;
  int mesh_depth = 6;
  mesh->add_option("run_dir", mesh_dir, "the --out folder of tactex explore")->required()->check(CLI::ExistingDirectory);
  mesh->add_option("--depth", mesh_depth, "octree depth (2^depth cells across the cloud)")
      ->capture_default_str()
      ->check(CLI::Range(4, 10));
  auto* list = app.add_subcommand("list", "services on the domain: each instance with its host, backend, load, queue");
  add_common(list);
  bool list_json = false;
  list->add_flag("--json", list_json, "as a JSON array of objects (one per instance)");
  auto* scenes = app.add_subcommand("scenes", "shipped scenes, one a line, name first");
  bool scenes_json = false;
  scenes->add_flag("--json", scenes_json, "as a JSON list with the paper's reference values");
  auto* params_cmd = app.add_subcommand("params", "every exploration parameter (--param NAME=VALUE): name, default, "
                                                  "unit, range, meaning");
  bool params_json = false;
  std::string backend_params;
  params_cmd->add_flag("--json", params_json, "as a JSON array of objects");
  params_cmd->add_option("--backend-params", backend_params, "the backend's options (--backend-options) instead")
      ->check(CLI::IsMember({"sim"}));
  std::string params_preset;
  params_cmd->add_option("--preset", params_preset, "the values of a shipped preset (paper, tactex) as DEFAULT");
  auto* resources = app.add_subcommand("resources", "where shipped files are looked up: kind and directory, in search order");

  CLI11_PARSE(app, argc, argv);
  try {
    dds::ParseDiscoveryServers(c.transport.discovery_server, "--discovery-server");
    if (*explore) {
      if (out_dir.empty()) throw std::invalid_argument("--out DIR is required (the folder for the outputs)");
      if (!replay.empty()) {
        if (!preset.empty() || !params_file.empty() || *explore->get_option("--steps") ||
            *explore->get_option("--strategy"))
          throw std::invalid_argument("--replay takes the run's parameters, steps and strategy: drop --preset, "
                                      "--params-file, --steps and --strategy (--param adds on top)");
        cli::Replay r = cli::ReadReplay(replay);
        obj = r.object;
        steps = r.steps;
        params.insert(params.begin(), r.params.begin(), r.params.end());
        if (r.local && !*explore->get_option("--domain")) {
          ls.enabled = true;
          if (!*explore->get_option("--backend")) ls.backend = r.backend;
          if (!*explore->get_option("--backend-options")) ls.backend_options = r.backend_options;
        }
      }
      if (obj.scene.empty() && obj.kind.empty()) throw std::invalid_argument("give --scene NAME or --object KIND");
      if (!mesh_units.empty()) obj.mesh_scale = mesh_units == "mm" ? 0.001 : mesh_units == "cm" ? 0.01 : 1.0;
      if (ls.enabled && (*explore->get_option("--transport") || *explore->get_option("--discovery-server")))
        throw std::invalid_argument("--transport and --discovery-server reach a remote service: a --local one is "
                                    "private to this process (drop --local, or drop them)");
      if (!ls.enabled && (!ls.backend_options.empty() || !ls.config_file.empty()))
        throw std::invalid_argument("--backend-options and --config configure the --local service: give --local");
      return Explore(c, obj, ls, steps, out_dir, params, timeout_s, strategy, quiet, params_file, preset, force);
    }
    if (*status) return Status(c, goal_id);
    if (*fetch) return Fetch(c, goal_id, fetch_out, force);
    if (*mesh) return cli::MakeMesh(mesh_dir, mesh_depth);
    if (*cancel) return Cancel(c, goal_id, token);
    if (*list) {
      std::cout << cli::ServiceListing(
          dds::ExplorationClient::ListServices(c.domain, 1500ms, c.qos, c.security, c.transport),
          *list->get_option("--service") ? c.service : std::string(), list_json);
      return 0;
    }
    if (*params_cmd) {
      std::cout << cli::ParamsListing(params_json, backend_params, params_preset);
      return 0;
    }
    if (*scenes) {
      if (scenes_json) {
        std::cout << cli::ScenesJson() << "\n";
        return 0;
      }
      for (const auto& name : tactex::scenes::ListScenes()) {
        const auto s = tactex::scenes::LoadScene(name);
        std::cout << s.name << "  " << s.description << "\n";
      }
      return 0;
    }
    if (*resources) {
      for (const auto kind : hal::kResourceKinds)
        for (const auto& dir : hal::ResourceSearchPath(kind)) std::cout << hal::ResourceKindName(kind) << "  " << dir << "\n";
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
