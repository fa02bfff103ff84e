#include "tactex/hal/plugin_loader.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <stdexcept>

#include "tactex/hal/resources.hpp"

namespace tactex::hal {
namespace {

namespace fs = std::filesystem;

bool ValidName(const std::string& n) {
  static const std::regex kName("[a-z0-9_]{1,64}");
  return std::regex_match(n, kName);
}

}  // namespace

PluginLoader::PluginLoader(std::vector<std::string> extra_paths) : search_path_(std::move(extra_paths)) {
  for (auto& p : ResourceSearchPath(ResourceKind::kPlugin)) search_path_.push_back(std::move(p));
}

std::string PluginLoader::LibraryFileName(const std::string& name) {
  return "libtactex_backend_" + name + ".so";
}

LoadedBackend PluginLoader::Load(const std::string& name) const {
  if (!ValidName(name)) {
    throw std::runtime_error("backend name '" + name + "' is invalid (allowed: 1-64 of a-z, 0-9, _)");
  }
  const std::string file = LibraryFileName(name);
  std::string tried;
  for (const auto& dir : search_path_) {
    const fs::path path = fs::path(dir) / file;
    tried += "\n  " + path.string();
    if (!fs::exists(path)) {
      tried += " (not found)";
      continue;
    }
    void* raw = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!raw) {
      throw std::runtime_error("backend '" + name + "': cannot load " + path.string() + ": " + dlerror());
    }
    std::shared_ptr<void> lib(raw, [](void* h) { dlclose(h); });
    auto fn = reinterpret_cast<TactexRegisterBackendFn>(dlsym(raw, TACTEX_REGISTER_BACKEND_SYMBOL));
    if (!fn) {
      throw std::runtime_error("backend '" + name + "': " + path.string() + " does not export " +
                               TACTEX_REGISTER_BACKEND_SYMBOL + "()");
    }
    const TactexBackendRegistration* reg = fn();
    if (!reg || reg->abi_version != kHalAbiVersion) {
      throw std::runtime_error("backend '" + name + "': " + path.string() + " was built against HAL ABI " +
                               (reg ? std::to_string(reg->abi_version) : std::string("?")) +
                               ", this program uses " + std::to_string(kHalAbiVersion));
    }
    if (!reg->name || name != reg->name || !reg->create || !reg->destroy) {
      throw std::runtime_error("backend '" + name + "': " + path.string() + " registers as '" +
                               (reg->name ? reg->name : "") + "' or lacks create/destroy");
    }
    LoadedBackend out;
    out.library = lib;
    out.path = path.string();
    out.backend = std::unique_ptr<Backend, void (*)(Backend*)>(reg->create(), reg->destroy);
    if (!out.backend) throw std::runtime_error("backend '" + name + "': create() returned null");
    return out;
  }
  throw std::runtime_error("backend '" + name + "' not found; tried:" + tried +
                           "\n(set " + ResourceEnvVar(ResourceKind::kPlugin) + " to add a directory)");
}

std::vector<std::string> PluginLoader::Available() const {
  std::vector<std::string> out;
  static const std::regex kFile("libtactex_backend_([a-z0-9_]+)\\.so");
  for (const auto& dir : search_path_) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      std::smatch m;
      const std::string f = e.path().filename().string();
      if (std::regex_match(f, m, kFile) &&
          std::find(out.begin(), out.end(), m[1].str()) == out.end()) {
        out.push_back(m[1].str());
      }
    }
  }
  return out;
}

}  // namespace tactex::hal
