// a backend built against an older HAL ABI
#include "tactex/hal/backend.hpp"

namespace {
const TactexBackendRegistration kOld{tactex::hal::kHalAbiVersion + 100, "oldabi", nullptr, nullptr};
}
extern "C" __attribute__((visibility("default"))) const TactexBackendRegistration* tactex_register_backend() {
  return &kOld;
}
