#pragma once

#include <string>
#include <vector>

namespace tactex::hal {

/// What tactex looks up at run time: each kind has its own search path.
enum class ResourceKind {
  kPlugin,      ///< backend plugins, libtactex_backend_<name>.so
  kScene,       ///< scene files, <name>.yaml
  kModel,       ///< robot model (tactex_hand.urdf) and object meshes (objects/)
  kConfig,      ///< service YAML and the Fast DDS QoS profile XML
  kGoalWorker,  ///< the tactex-goal-worker executable
};

inline constexpr ResourceKind kResourceKinds[] = {ResourceKind::kPlugin, ResourceKind::kScene, ResourceKind::kModel,
                                                  ResourceKind::kConfig, ResourceKind::kGoalWorker};

/// "plugin", "scene", "model", "config" or "goal-worker".
const char* ResourceKindName(ResourceKind kind);
/// The kind's variable of extra directories (colon separated, searched first):
/// TACTEX_PLUGIN_PATH, TACTEX_SCENE_PATH, TACTEX_MODEL_PATH, TACTEX_CONFIG_PATH,
/// TACTEX_WORKER_PATH.
const char* ResourceEnvVar(ResourceKind kind);

/// Where the running tactex_hal library lies, worked out from its own file.
struct ResourceOrigin {
  std::string library;      ///< libtactex_hal's file (canonical), empty if unknown
  bool build_tree = false;  ///< true when it is the build tree's copy
  std::string prefix;       ///< install prefix (library dir minus the lib dir); empty in the build tree
};
const ResourceOrigin& ThisLibraryOrigin();

/// Directories searched for a kind, in order: $TACTEX_<KIND>_PATH, then each
/// prefix of $TACTEX_PREFIX (colon separated, install layout), then either the
/// build and source trees (only when this library is the build tree's) or the
/// install prefix this library lies in (<prefix>/lib/tactex for plugins,
/// <prefix>/libexec/tactex for the worker, <prefix>/share/tactex/{models,
/// models/scenes,config}).
std::vector<std::string> ResourceSearchPath(ResourceKind kind);

/// The first <dir>/<name> on the kind's search path that exists. Throws
/// std::runtime_error naming the kind, the file, every path tried and the
/// variable that adds a directory.
std::string FindResource(ResourceKind kind, const std::string& name);

}  // namespace tactex::hal
