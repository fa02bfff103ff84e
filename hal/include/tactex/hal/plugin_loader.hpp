#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tactex/hal/backend.hpp"

namespace tactex::hal {

/// A backend instance together with the library that holds its code; the
/// library stays loaded while any instance lives.
struct LoadedBackend {
  std::shared_ptr<void> library;  ///< dlopen handle
  std::unique_ptr<Backend, void (*)(Backend*)> backend{nullptr, nullptr};
  std::string path;               ///< file it was loaded from
};

/// Finds backend plugins (libtactex_backend_<name>.so) on a search path and
/// instantiates them. Search order: explicit paths, then
/// ResourceSearchPath(ResourceKind::kPlugin) (resources.hpp).
class PluginLoader {
 public:
  explicit PluginLoader(std::vector<std::string> extra_paths = {});

  const std::vector<std::string>& search_path() const { return search_path_; }
  /// Throws std::runtime_error naming the backend and every path tried (unknown
  /// name, missing symbol, ABI mismatch, name mismatch).
  LoadedBackend Load(const std::string& name) const;
  /// Names of the backends found on the search path.
  std::vector<std::string> Available() const;
  static std::string LibraryFileName(const std::string& name);

 private:
  std::vector<std::string> search_path_;
};

}  // namespace tactex::hal
