#pragma once

#include <string>
#include <vector>

#include "tactex/hal/object_spec.hpp"

namespace tactex::scenes {

/// One exploration scene: the fixed object and its pose, plus the figures the
/// paper reports for it (Fig. 5), for comparison.
struct Scene {
  std::string name;         ///< file stem, e.g. "sphere_r50_close"
  std::string description;  ///< one line for humans
  hal::ObjectSpec object;   ///< mesh_path is absolute (resolved against the scene file)
  int paper_attractive = 0;        ///< |P_a| reported by the paper, 0 if none
  int paper_reconfigurations = 0;  ///< N_r reported by the paper, 0 if none
};

/// Directories searched for scene files, in order:
/// hal::ResourceSearchPath(hal::ResourceKind::kScene) ($TACTEX_SCENE_PATH,
/// then the source tree's models/scenes or the install's
/// share/tactex/models/scenes; tactex/hal/resources.hpp).
std::vector<std::string> SceneSearchPath();

/// Names (file stems) of every *.yaml scene on the search path, sorted, no
/// duplicates (the first directory wins).
std::vector<std::string> ListScenes();

/// Loads a scene by name (looked up on the search path) or by file path (a
/// string containing '/' or ending in .yaml). Throws std::invalid_argument
/// naming the file and the field (with its allowed range) for unknown scenes,
/// unknown keys, missing or out-of-range fields and missing mesh files.
Scene LoadScene(const std::string& name_or_path);

/// Parses scene YAML text; mesh paths are resolved against base_dir and
/// `origin` names the source in messages. Throws like LoadScene.
Scene ParseScene(const std::string& yaml_text, const std::string& base_dir, const std::string& origin);

}  // namespace tactex::scenes
