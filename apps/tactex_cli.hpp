#pragma once
// Pieces of the tactex client CLI shared by its translation units.
#include <optional>
#include <chrono>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "tactex/dds/protocol.hpp"
#include "tactex/exploration/params.hpp"

namespace tactex::cli {

/// What `explore` was told about the object.
struct ObjectArgs {
  std::string scene;   ///< a shipped scene name or a scene file
  std::string kind;    ///< sphere|cylinder|box|capsule|mesh
  double radius = 0.05, length = 0.1;
  std::vector<double> size;  ///< X,Y,Z [m]
  std::string mesh;
  double mesh_scale = 1.0;   ///< the mesh file's unit in metres (0.001: a file in mm)
  std::vector<double> pose;  ///< X,Y,Z,ROLL,PITCH,YAW [m, rad; degrees with rpy_deg]
  bool rpy_deg = false;      ///< the pose's angles are in degrees
  std::string label;         ///< the goal's scene label instead of the default (a replay's)
};

/// What `tactex explore --replay report.json` takes from a report: the goal
/// (object, label, step budget, overrides) and where it ran.
struct Replay {
  ObjectArgs object;
  int steps = 0;
  std::vector<std::string> params;  ///< NAME=VALUE, every override of the run
  bool local = false;
  std::string backend, backend_options;
};
/// Reads a report.json; throws std::invalid_argument naming the file and the key.
Replay ReadReplay(const std::string& report_path);

/// Builds the goal (object, estimate, label); throws std::invalid_argument.
dds::GoalSpec MakeGoal(const ObjectArgs& args);

/// The live line of `tactex explore` on stderr (a terminal only): a bar, the
/// step, contacts, rate and ETA, attractive sources and reconfigurations,
/// fitted to the terminal's width and redrawn in place at most 10 times a
/// second. Thread-safe.
class ProgressBar {
 public:
  ProgressBar(int steps, bool enabled);
  void Update(const exploration::ProgressSample& p);
  void Event(const exploration::ReconfigurationEvent& e);
  /// the last line, then a newline
  void Done();

 private:
  void Draw(bool force);
  std::mutex m_;
  int steps_;
  bool enabled_;
  exploration::ProgressSample last_;
  int small_ = 0, large_ = 0;
  std::chrono::steady_clock::time_point drawn_{};
  bool started_ = false;
  std::chrono::steady_clock::time_point t0_{};
  int step0_ = 0;
};

/// The counters of a run, for report.json.
struct RunInfo {
  std::string backend, scene, service;
  std::string instance;  ///< the service instance that ran (or kept) the goal
  std::string instance_host;  ///< the host that instance announced (empty: not known)
  std::string strategy = "field";
  bool local = false;
  std::optional<hal::ObjectSpec> object;  ///< the scene object, for plots
  std::vector<std::pair<std::string, double>> params;  ///< overrides sent with the goal
  /// The exploration parameters of the goal (defaults, the service's control
  /// period and step budget when known, the overrides), for report.json; none for a fetch.
  std::optional<exploration::ExplorationParams> params_in_force;
  int attractive_initial = 0;
  std::uint32_t chunks_received = 0;
  bool chunks_complete = false;
  /// No result came (service lost, timeout, interrupt): the outputs hold what
  /// was streamed: the cloud chunks, the live (decimated) progress, the events.
  bool partial = false;
  /// the --local service's backend options (YAML); empty for a remote service (not known here)
  std::string backend_options;
  bool backend_options_known = false;
};

/// `tactex list`: one line per instance (name, instance, host, pid, backend,
/// running/capacity, queued/queue), or a JSON array; only `service`'s
/// instances when it is not empty.
std::string ServiceListing(const std::vector<dds::ServiceDescription>& services, const std::string& service, bool json);

/// One --param NAME=VALUE: a number, a bool as true / false, an enum by
/// name; throws std::invalid_argument naming the parameter and what it allows.
std::pair<std::string, double> ParseParamArg(const std::string& arg);

/// `tactex mesh RUN_DIR`: a Poisson surface from RUN_DIR/cloud.pcd into
/// RUN_DIR/mesh.ply, its distance to the true surface (analytic objects) into
/// report.json's "surface". Returns the exit status.
int MakeMesh(const std::string& run_dir, int depth);

/// The file names WriteOutputs writes and tactex_plot.py adds: what --force clears.
const std::vector<std::string>& OutputFileNames();

/// Checks an output folder before a goal is sent: it is created if missing
/// and must be writable; a folder that holds anything is refused unless
/// `force`, which removes the outputs of an earlier run there (OutputFileNames)
/// and refuses if anything else is left. Throws std::invalid_argument naming
/// the folder and what to do.
void PrepareOutputDir(const std::string& dir, bool force);

/// Writes cloud.pcd, cloud.ply, progress.csv, events.csv, attractive_remaining.csv, report.json into
/// dir (created). Returns the list of files written; throws on failure.
/// The shipped scenes as a JSON list (name, description, paper values).
std::string ScenesJson();

std::vector<std::string> WriteOutputs(const std::string& dir, const dds::GoalResult& r, const RunInfo& info);

/// Every parameter of p by dotted name (ExplorationParams::Visit): numbers, bools, enum names.
nlohmann::json ParamsJson(const exploration::ExplorationParams& p);
/// The overrides in a YAML file of ExplorationParams' names, nested
/// ("field: {d_min: 0.01}") or dotted, arrays as sequences, bools as true /
/// false, enums by name ("strategy: naive"). Throws std::invalid_argument
/// naming an unknown parameter or a value of the wrong kind.
std::vector<std::pair<std::string, double>> ReadParamsFile(const std::string& path);
/// The shipped parameter file of a named preset ("paper", "tactex"):
/// presets/<name>.yaml on the config resource path (hal::FindResource).
/// Throws std::invalid_argument for a name that is not a word, and
/// std::runtime_error naming every path tried when there is no such file.
std::string PresetFile(const std::string& name);
/// `tactex params`: one line a parameter (name, default, unit, range, meaning)
/// or, json, a JSON array of objects; backend "sim": the sim backend's options;
/// preset non-empty: the preset's values in place of the defaults.
std::string ParamsListing(bool json, const std::string& backend, const std::string& preset = "");

}  // namespace tactex::cli
