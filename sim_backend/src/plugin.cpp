// The plugin's one exported symbol (no static-constructor registration).
#include "sim_backend.hpp"

namespace {

tactex::hal::Backend* Create() { return new tactex::sim::SimBackend(); }
void Destroy(tactex::hal::Backend* b) { delete b; }

const TactexBackendRegistration kRegistration{tactex::hal::kHalAbiVersion, "sim", &Create, &Destroy};

}  // namespace

extern "C" __attribute__((visibility("default"))) const TactexBackendRegistration* tactex_register_backend() {
  return &kRegistration;
}
