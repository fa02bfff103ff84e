#include "tactex/hal/resources.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <sstream>
#include <stdexcept>

// Compile definitions (hal/CMakeLists.txt):
//   TACTEX_HAL_BUILD_DIR      directory of the build tree's libtactex_hal, without symbolic links
//   TACTEX_BUILD_TREE_*       the build and source trees' directories of each kind
//   TACTEX_INSTALL_*DIR       GNUInstallDirs directories, relative to the prefix
//   TACTEX_INSTALL_PREFIX     the configured prefix, used only if dladdr fails

namespace tactex::hal {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> SplitPath(const char* text) {
  std::vector<std::string> out;
  if (!text) return out;
  std::stringstream ss(text);
  for (std::string p; std::getline(ss, p, ':');) {
    if (!p.empty()) out.push_back(p);
  }
  return out;
}

fs::path Canonical(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal() : c;
}

// `dir` minus the trailing components of `rel` (e.g. lib/x86_64-linux-gnu),
// or its parent when `dir` does not end in them
fs::path StripRelative(const fs::path& dir, const fs::path& rel) {
  fs::path d = dir;
  std::vector<fs::path> parts(rel.begin(), rel.end());
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    if (d.filename() != *it) return dir.parent_path();
    d = d.parent_path();
  }
  return d;
}

// what each kind is called (in the order of ResourceKind), where it lies in
// the build and source trees and, relative to a prefix, in an install (an
// absolute GNUInstallDirs directory is taken as it is)
struct KindInfo {
  const char* name;
  const char* env;
  const char* build_tree_dir;
  const char* install_dir;  ///< GNUInstallDirs directory
  const char* install_sub;  ///< below it
};

const KindInfo& Info(ResourceKind kind) {
  static const KindInfo kInfo[] = {
      {"plugin", "TACTEX_PLUGIN_PATH", TACTEX_BUILD_TREE_PLUGIN_DIR, TACTEX_INSTALL_LIBDIR, "tactex"},
      {"scene", "TACTEX_SCENE_PATH", TACTEX_BUILD_TREE_SCENE_DIR, TACTEX_INSTALL_DATADIR, "tactex/models/scenes"},
      {"model", "TACTEX_MODEL_PATH", TACTEX_BUILD_TREE_MODEL_DIR, TACTEX_INSTALL_DATADIR, "tactex/models"},
      {"config", "TACTEX_CONFIG_PATH", TACTEX_BUILD_TREE_CONFIG_DIR, TACTEX_INSTALL_DATADIR, "tactex/config"},
      {"goal-worker", "TACTEX_WORKER_PATH", TACTEX_BUILD_TREE_WORKER_DIR, TACTEX_INSTALL_LIBEXECDIR, "tactex"},
  };
  static_assert(std::size(kInfo) == std::size(kResourceKinds));
  return kInfo[static_cast<int>(kind)];
}

fs::path InstallDir(const fs::path& prefix, ResourceKind kind) {
  const fs::path d(Info(kind).install_dir);
  return (d.is_absolute() ? d : prefix / d) / Info(kind).install_sub;
}

ResourceOrigin FindOrigin() {
  ResourceOrigin o;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&ThisLibraryOrigin), &info) == 0 || !info.dli_fname || !*info.dli_fname) {
    o.prefix = TACTEX_INSTALL_PREFIX;
    return o;
  }
  const fs::path lib = Canonical(info.dli_fname);
  o.library = lib.string();
  const fs::path dir = lib.parent_path();
  o.build_tree = dir == fs::path(TACTEX_HAL_BUILD_DIR);
  if (!o.build_tree) {
    const fs::path libdir(TACTEX_INSTALL_LIBDIR);
    o.prefix = (libdir.is_absolute() ? fs::path(TACTEX_INSTALL_PREFIX) : StripRelative(dir, libdir)).string();
  }
  return o;
}

}  // namespace

const char* ResourceKindName(ResourceKind kind) { return Info(kind).name; }

const char* ResourceEnvVar(ResourceKind kind) { return Info(kind).env; }

const ResourceOrigin& ThisLibraryOrigin() {
  static const ResourceOrigin origin = FindOrigin();
  return origin;
}

std::vector<std::string> ResourceSearchPath(ResourceKind kind) {
  std::vector<std::string> dirs = SplitPath(std::getenv(ResourceEnvVar(kind)));
  for (const auto& prefix : SplitPath(std::getenv("TACTEX_PREFIX"))) dirs.push_back(InstallDir(prefix, kind).string());
  const ResourceOrigin& origin = ThisLibraryOrigin();
  if (origin.build_tree) {
    dirs.push_back(Info(kind).build_tree_dir);
  } else {
    dirs.push_back(InstallDir(origin.prefix, kind).string());
  }
  return dirs;
}

std::string FindResource(ResourceKind kind, const std::string& name) {
  std::string tried;
  for (const auto& dir : ResourceSearchPath(kind)) {
    const fs::path path = fs::path(dir) / name;
    std::error_code ec;
    if (fs::exists(path, ec)) return path.string();
    tried += "\n  " + path.string();
  }
  throw std::runtime_error(std::string(ResourceKindName(kind)) + " file '" + name + "' not found; tried:" + tried +
                           "\n(set " + ResourceEnvVar(kind) + " to add a directory, or TACTEX_PREFIX to add an install prefix)");
}

}  // namespace tactex::hal
