#pragma once

#include <memory>
#include <string>

#include "tactex/hal/hand_description.hpp"
#include "tactex/hal/interfaces.hpp"
#include "tactex/hal/status.hpp"

namespace tactex::hal {

/// What a backend is configured with. Backend-specific options arrive as
/// YAML text and are parsed (and validated) by the backend itself.
struct BackendConfig {
  std::shared_ptr<const HandDescription> hand;  ///< required
  double control_period_s = 0.04;  ///< paper's T [s]
  std::string options_yaml;        ///< backend-specific options
};

/// A hardware backend, implemented by a plugin. Capabilities are separate
/// interfaces, queried explicitly; nullptr means "not provided". The
/// lifecycle is enforced by HardwareHandle, not by the backend.
class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;

  // lifecycle (paper-independent, ros2_control style)
  virtual Status OnConfigure(const BackendConfig& config) = 0;
  virtual Status OnActivate() = 0;
  virtual Status OnDeactivate() = 0;

  /// Advances one control period: the simulation steps its physics, a real
  /// driver waits for the next cycle of its wall-clock schedule.
  virtual Status Advance() = 0;
  /// Backend time [s] since activation.
  virtual double Now() const = 0;

  virtual JointInterface* joints() = 0;
  virtual TactileInterface* pads() = 0;
  virtual CartesianInterface* cartesian() { return nullptr; }
  /// The object in front of the hand, for backends that host one.
  virtual SceneInterface* scene() { return nullptr; }
};

/// Bumped whenever Backend or the structs above change layout.
inline constexpr unsigned kHalAbiVersion = 2;

}  // namespace tactex::hal

extern "C" {
/// What a plugin's registration function returns.
struct TactexBackendRegistration {
  unsigned abi_version;  ///< must equal tactex::hal::kHalAbiVersion
  const char* name;      ///< backend name, e.g. "stub"
  tactex::hal::Backend* (*create)();
  void (*destroy)(tactex::hal::Backend*);
};
/// Every plugin exports exactly this symbol.
typedef const TactexBackendRegistration* (*TactexRegisterBackendFn)();
}

#define TACTEX_REGISTER_BACKEND_SYMBOL "tactex_register_backend"
